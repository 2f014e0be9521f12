//! Where `cuebench bench mpc` takes its reference ŷ and prediction ŷp from: a synthetic sum of
//! sines and doublets on every channel (predicted perfectly), or a scenario's vehicle (its
//! reference and its own prediction, e.g. the recorded hover with PMP).

use controller::dims::OutputVector;

use crate::nodes::cueing_client::REST_REFERENCE;
use crate::scenario::resolve;
use crate::vehicle::Vehicle;

/// The bench's default fade-in of the synthetic reference (s): see [`synthetic_reference`].
pub const DEFAULT_FADE_IN_S: f64 = 2.0;

/// Synthetic reference ŷ(t) in H, [fx, fy, fz (m/s²), ωx, ωy, ωz (rad/s)]: the rest value
/// [0, 0, 9.81, 0, 0, 0] plus, per channel j, w(t)·`amplitude`·amp_j·(½·three sines + a ±1
/// doublet of 1 s halves repeating every 8 + j s), where w rises from 0 to 1 over the first
/// `fade_in` s as a raised cosine, w(t) = ½(1 − cos(π t / fade_in)), and is 1 after (and for
/// `fade_in` = 0). The fade makes the reference start at rest, where the bench warms the
/// controller up, as a vehicle's cues do; without it the first cycle asks for a step of up to
/// `amplitude`·amp_j at once.
pub fn synthetic_reference(t: f64, amplitude: f64, fade_in: f64) -> OutputVector {
    let rest = REST_REFERENCE;
    let w = if t < fade_in {
        0.5 * (1.0 - (std::f64::consts::PI * t / fade_in).cos())
    } else {
        1.0
    };
    let amp = [0.6, 0.8, 0.5, 0.08, 0.08, 0.1];
    OutputVector::from_fn(|j, _| {
        let jf = j as f64;
        let sines =
            (0.7 * t + jf).sin() + 0.5 * (1.9 * t + 2.0 * jf).sin() + 0.25 * (4.3 * t).sin();
        let period = 8.0 + jf;
        let tau = t % period;
        let doublet = if tau < 1.0 {
            1.0
        } else if tau < 2.0 {
            -1.0
        } else {
            0.0
        };
        rest[j] + w * amplitude * amp[j] * (0.5 * sines + doublet)
    })
}

/// The bench's reference source.
pub enum ReferenceSource {
    /// [`synthetic_reference`] with this amplitude scale and fade-in.
    Synthetic {
        /// Scale of the cues (1: a few m/s² and tenths of rad/s).
        amplitude: f64,
        /// Length of the fade-in from rest (s).
        fade_in: f64,
    },
    /// A scenario's vehicle.
    Vehicle(Box<Vehicle>),
}

impl ReferenceSource {
    /// The synthetic reference for `name == "synthetic"` (amplitude scale and fade-in
    /// length in s, see [`synthetic_reference`]), else the vehicle of scenario `name` (a
    /// registered name or a file); errors name `--reference`.
    pub fn new(name: &str, amplitude: f64, fade_in: f64) -> anyhow::Result<Self> {
        if name == "synthetic" {
            return Ok(Self::Synthetic { amplitude, fade_in });
        }
        let context = |e: &dyn std::fmt::Display| anyhow::anyhow!("--reference {name}: {e}");
        let scenario = resolve(name).map_err(|e| context(&e))?;
        let vehicle = Vehicle::from_scenario(&scenario).map_err(|e| context(&e))?;
        Ok(Self::Vehicle(Box::new(vehicle)))
    }

    /// The reference prediction of cycle `cycle` (sample 0: the reference now), `prediction`
    /// holding the controller's horizon at its cycle time `dt` (s); a scenario whose prediction
    /// has another spacing or too few rows is an error (`name` is the scenario's).
    pub fn fill(
        &mut self,
        name: &str,
        cycle: usize,
        dt: f64,
        prediction: &mut [OutputVector],
    ) -> anyhow::Result<()> {
        match self {
            Self::Synthetic { amplitude, fade_in } => {
                let t = cycle as f64 * dt;
                for (k, p) in prediction.iter_mut().enumerate() {
                    *p = synthetic_reference(t + k as f64 * dt, *amplitude, *fade_in);
                }
            }
            Self::Vehicle(v) => {
                let frame = v.next_cycle();
                let n = prediction.len();
                if (frame.prediction_dt - dt).abs() > 1e-12 || frame.prediction.len() < n {
                    anyhow::bail!(
                        "--reference {name}: the scenario predicts {} rows {} s apart; the \
                         bench needs {n} rows {dt} s apart (the controller's horizon and cycle)",
                        frame.prediction.len(),
                        frame.prediction_dt
                    );
                }
                for (p, row) in prediction.iter_mut().zip(&frame.prediction) {
                    *p = OutputVector::from(*row);
                }
                prediction[0] = OutputVector::from(frame.reference);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_synthetic_reference_starts_at_rest_plus_its_sines_and_the_first_doublet_half() {
        // t = 0: channel j is rest_j + amp_j·(½(sin j + ½ sin 2j) + 1) (sin 0 = 0, τ = 0 < 1).
        let y = synthetic_reference(0.0, 1.0, 0.0);
        let expect_fy = 0.8 * (0.5 * (1.0_f64.sin() + 0.5 * 2.0_f64.sin()) + 1.0);
        assert!((y[1] - expect_fy).abs() < 1e-15, "{}", y[1]);
        assert!(
            (y[2] - (9.81 + 0.5 * (0.5 * (2.0_f64.sin() + 0.5 * 4.0_f64.sin()) + 1.0))).abs()
                < 1e-15
        );
        // Zero amplitude is the rest reference.
        let rest = synthetic_reference(3.7, 0.0, 0.0);
        assert_eq!(rest, OutputVector::new(0.0, 0.0, 9.81, 0.0, 0.0, 0.0));
    }

    #[test]
    fn the_fade_in_starts_at_rest_and_reaches_the_full_reference_at_its_end() {
        let rest = OutputVector::from_column_slice(&REST_REFERENCE);
        let fade = 2.0;
        assert_eq!(synthetic_reference(0.0, 1.0, fade), rest);
        // Halfway, w = ½(1 − cos(π/2)) = ½ of the unfaded cue about rest.
        let (half, full) = (
            synthetic_reference(1.0, 1.0, fade),
            synthetic_reference(1.0, 1.0, 0.0),
        );
        for j in 0..6 {
            let expect = rest[j] + 0.5 * (full[j] - rest[j]);
            assert!(
                (half[j] - expect).abs() < 1e-12,
                "channel {j}: {} vs {expect}",
                half[j]
            );
        }
        // From the fade's end on, the reference is the unfaded one.
        for t in [2.0, 2.5, 9.3] {
            assert_eq!(
                synthetic_reference(t, 1.5, fade),
                synthetic_reference(t, 1.5, 0.0)
            );
        }
    }

    #[test]
    fn a_scenario_predicting_too_few_rows_is_an_error_naming_both_counts() {
        let mut source = ReferenceSource::new("default", 1.0, DEFAULT_FADE_IN_S).unwrap();
        let mut prediction = vec![OutputVector::zeros(); 2000];
        let e = source
            .fill("default", 0, 0.012, &mut prediction)
            .unwrap_err();
        let m = e.to_string();
        assert!(m.contains("409 rows") && m.contains("2000 rows"), "{m}");
    }
}
