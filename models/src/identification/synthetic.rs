//! Synthetic records of a known system for validating the identification: the multisine f̂
//! (evaluated in continuous time) drives an input path G (f̂ → f^e, standing in for the
//! MPMCA's scaling and washout) and the OM Ho (f^e → f^m), both continuous LTI systems,
//! integrated by classic RK4 on sub-steps of the sample time and sampled every `dt`; optional
//! white measurement noise on f^m. Deterministic: same inputs and seed → same bits.

use super::error::IdentificationError;
use super::multisine::Multisine;
use super::split_mix::SplitMix64;
use crate::lti::StateSpace;

/// Settings of [`synthesize_record`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SyntheticRecordSettings {
    /// Samples before the first whole period (transient). Default one period is typical; the
    /// default here is 0 so the caller states it.
    pub lead_in_samples: usize,
    /// Whole periods after the lead-in. Default 4.
    pub periods: usize,
    /// RK4 sub-steps per sample. Default 12 (1 ms at the 12 ms MPMCA cycle).
    pub substeps_per_sample: usize,
    /// Standard deviation of white Gaussian noise added to f^m, m/s². Default 0.
    pub measured_noise_std_mps2: f64,
    /// Seed of the noise. Default 1.
    pub noise_seed: u64,
}

impl Default for SyntheticRecordSettings {
    fn default() -> Self {
        Self {
            lead_in_samples: 0,
            periods: 4,
            substeps_per_sample: 12,
            measured_noise_std_mps2: 0.0,
            noise_seed: 1,
        }
    }
}

/// A synthetic record, sample i at t = i · dt.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticRecord {
    /// Time, s.
    pub time_s: Vec<f64>,
    /// f̂, m/s².
    pub reference: Vec<f64>,
    /// f^e = G f̂, m/s².
    pub expected: Vec<f64>,
    /// f^m = Ho f^e (+ noise), m/s².
    pub measured: Vec<f64>,
}

/// Dense SISO state space as plain row-major arrays, for an allocation-free inner loop.
struct Siso {
    n: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
}

impl Siso {
    fn new(name: &'static str, s: &StateSpace) -> Result<Self, IdentificationError> {
        if s.n_inputs() != 1 || s.n_outputs() != 1 {
            return Err(IdentificationError::InvalidSystem {
                name,
                reason: format!(
                    "must be single-input single-output, has {} inputs and {} outputs",
                    s.n_inputs(),
                    s.n_outputs()
                ),
            });
        }
        let n = s.n_states();
        Ok(Self {
            n,
            a: (0..n * n).map(|i| s.a()[(i / n, i % n)]).collect(),
            b: (0..n).map(|i| s.b()[(i, 0)]).collect(),
            c: (0..n).map(|i| s.c()[(0, i)]).collect(),
            d: s.d()[(0, 0)],
        })
    }

    fn output(&self, x: &[f64], u: f64) -> f64 {
        self.c.iter().zip(x).map(|(c, x)| c * x).sum::<f64>() + self.d * u
    }

    fn derivative(&self, x: &[f64], u: f64, dx: &mut [f64]) {
        for ((dxi, row), bi) in dx.iter_mut().zip(self.a.chunks_exact(self.n)).zip(&self.b) {
            *dxi = row.iter().zip(x).map(|(a, x)| a * x).sum::<f64>() + bi * u;
        }
    }
}

/// Simulates `multisine` through `input_path` (None: f^e = f̂) and `oscillation` from zero
/// state. Both systems must be SISO; f̂ is sampled exactly as [`Multisine::sample`].
pub fn synthesize_record(
    multisine: &Multisine,
    input_path: Option<&StateSpace>,
    oscillation: &StateSpace,
    settings: &SyntheticRecordSettings,
) -> Result<SyntheticRecord, IdentificationError> {
    if settings.substeps_per_sample == 0 {
        return Err(IdentificationError::InvalidSetting {
            name: "substeps_per_sample",
            reason: "must be ≥ 1".into(),
        });
    }
    let sigma = settings.measured_noise_std_mps2;
    if !(sigma.is_finite() && sigma >= 0.0) {
        return Err(IdentificationError::InvalidSetting {
            name: "measured_noise_std_mps2",
            reason: format!("must be ≥ 0, got {sigma}"),
        });
    }
    let g = input_path.map(|s| Siso::new("input_path", s)).transpose()?;
    let h = Siso::new("oscillation", oscillation)?;
    let ng = g.as_ref().map_or(0, |g| g.n);
    let nx = ng + h.n;
    let dt = multisine.sample_time_s();
    let hstep = dt / settings.substeps_per_sample as f64;
    let samples = settings.lead_in_samples + settings.periods * multisine.samples_per_period();

    // Combined derivative: ẋ_G = A_G x_G + B_G u, e = C_G x_G + D_G u, ẋ_H = A_H x_H + B_H e.
    let expected_of = |x: &[f64], u: f64| g.as_ref().map_or(u, |g| g.output(&x[..ng], u));
    let deriv = |x: &[f64], u: f64, dx: &mut [f64]| {
        if let Some(g) = &g {
            g.derivative(&x[..ng], u, &mut dx[..ng]);
        }
        let e = expected_of(x, u);
        h.derivative(&x[ng..], e, &mut dx[ng..]);
    };
    let mut x = vec![0.0; nx];
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; nx],
        vec![0.0; nx],
        vec![0.0; nx],
        vec![0.0; nx],
        vec![0.0; nx],
    );
    let mut rng = SplitMix64::new(settings.noise_seed);
    let mut out = SyntheticRecord {
        time_s: Vec::with_capacity(samples),
        reference: Vec::with_capacity(samples),
        expected: Vec::with_capacity(samples),
        measured: Vec::with_capacity(samples),
    };
    for i in 0..samples {
        let t0 = i as f64 * dt;
        let u = multisine.sample(i);
        let e = expected_of(&x, u);
        let m = h.output(&x[ng..], e);
        out.time_s.push(t0);
        out.reference.push(u);
        out.expected.push(e);
        out.measured.push(
            m + if sigma > 0.0 {
                sigma * rng.standard_normal()
            } else {
                0.0
            },
        );
        for sub in 0..settings.substeps_per_sample {
            let t = t0 + sub as f64 * hstep;
            deriv(&x, multisine.value(t), &mut k1);
            let um = multisine.value(t + 0.5 * hstep);
            for q in 0..nx {
                tmp[q] = x[q] + 0.5 * hstep * k1[q];
            }
            deriv(&tmp, um, &mut k2);
            for q in 0..nx {
                tmp[q] = x[q] + 0.5 * hstep * k2[q];
            }
            deriv(&tmp, um, &mut k3);
            for q in 0..nx {
                tmp[q] = x[q] + hstep * k3[q];
            }
            deriv(&tmp, multisine.value(t + hstep), &mut k4);
            for q in 0..nx {
                x[q] += hstep / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
            }
        }
    }
    Ok(out)
}
