//! A SISO system with a pure input delay, discretised exactly under zero-order hold, including a
//! delay that is not a whole number of samples.

use super::discrete_state_space::zoh_matrices;
use super::{DelayLine, LtiError, StateSpace, TransferFunction};
use nalgebra::{DMatrix, DVector};

/// `G(s)·e^{−sτ}` with proper, delay-free `G`, discretised exactly for piecewise-constant input
/// at `dt`. Writing `τ = m·dt + τf` (`0 ≤ τf < dt`), the input seen during step k is `u[k−m−1]`
/// for the first `τf` seconds and `u[k−m]` after, so
/// `x[k+1] = Φ x[k] + Γ₁ u[k−m−1] + Γ₀ u[k−m]` with `Φ = e^{A dt}`,
/// `Γ₀ = ∫₀^{dt−τf} e^{As} ds B`, `Γ₁ = e^{A(dt−τf)} ∫₀^{τf} e^{As} ds B`, and
/// `y[k] = C x[k] + D u(k dt − τ)`. With `τf = 0` this is an exact `m`-sample delay line in front
/// of the ZOH system. The past inputs live in a [`DelayLine`] inside [`DelayedSisoState`].
#[derive(Debug, Clone, PartialEq)]
pub struct DelayedSiso {
    phi: DMatrix<f64>,
    gamma0: DVector<f64>,
    gamma1: DVector<f64>,
    c: DVector<f64>,
    d: f64,
    whole_samples: usize,
    fractional: bool,
    dt: f64,
}

/// State of a [`DelayedSiso`]: plant state and input history. `Clone` copies both.
#[derive(Debug, Clone, PartialEq)]
pub struct DelayedSisoState {
    /// Plant state x[k].
    pub x: DVector<f64>,
    /// Past inputs, newest first.
    pub inputs: DelayLine,
    scratch: DVector<f64>,
}

impl DelayedSisoState {
    /// Number of values in [`Self::write_flat`]: plant states plus stored inputs.
    pub fn flat_len(&self) -> usize {
        self.x.len() + self.inputs.max_delay() + 1
    }

    /// Appends the state as flat values (plant state, then inputs newest first).
    pub fn write_flat(&self, out: &mut Vec<f64>) {
        out.extend(self.x.iter().copied());
        out.extend(self.inputs.history());
    }

    /// Reads the state back from flat values (the layout of [`Self::write_flat`]); returns the
    /// number of values consumed. Panics if `values` is shorter than [`Self::flat_len`].
    pub fn read_flat(&mut self, values: &[f64]) -> usize {
        let n = self.x.len();
        let len = self.flat_len();
        self.x.copy_from_slice(&values[..n]);
        self.inputs.set_history(values[n..len].iter().copied());
        len
    }
}

impl DelayedSiso {
    /// Discretise `tf` (its delay included) at `dt` s. Errors if the rational part is improper.
    pub fn new(tf: &TransferFunction, dt: f64) -> Result<Self, LtiError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(LtiError::InvalidParameter {
                name: "dt",
                reason: format!("sample time must be finite and > 0 s, got {dt}"),
            });
        }
        let ss = StateSpace::from_transfer_function(&tf.without_delay())?;
        let tau = tf.delay();
        // Whole samples, with a tolerance so 0.25 s at 5 ms is exactly 50 samples.
        let ratio = tau / dt;
        let rounded = ratio.round();
        let (whole, frac_s) = if (ratio - rounded).abs() < 1e-9 {
            (rounded as usize, 0.0)
        } else {
            (ratio.floor() as usize, tau - ratio.floor() * dt)
        };
        let (phi, g_full) = zoh_matrices(ss.a(), ss.b(), dt);
        let (gamma0, gamma1) = if frac_s == 0.0 {
            (g_full, DMatrix::zeros(ss.n_states(), 1))
        } else {
            let (_, g0) = zoh_matrices(ss.a(), ss.b(), dt - frac_s);
            let (_, g_frac) = zoh_matrices(ss.a(), ss.b(), frac_s);
            let (e_rest, _) = zoh_matrices(ss.a(), ss.b(), dt - frac_s);
            (g0, e_rest * g_frac)
        };
        Ok(Self {
            phi,
            gamma0: gamma0.column(0).into_owned(),
            gamma1: gamma1.column(0).into_owned(),
            c: ss.c().row(0).transpose(),
            d: ss.d()[(0, 0)],
            whole_samples: whole,
            fractional: frac_s > 0.0,
            dt,
        })
    }

    /// Sample time, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Whole samples of delay `m` (the delay is `m·dt` plus a fraction of a sample, if any).
    pub fn whole_samples(&self) -> usize {
        self.whole_samples
    }

    /// A rest state (zero plant state and zero input history).
    pub fn zero_state(&self) -> DelayedSisoState {
        let n = self.phi.nrows();
        DelayedSisoState {
            x: DVector::zeros(n),
            inputs: DelayLine::new(self.whole_samples + 1),
            scratch: DVector::zeros(n),
        }
    }

    /// One step with input `u[k]`: returns `y[k]` and advances the state. Allocation-free.
    pub fn step(&self, state: &mut DelayedSisoState, u: f64) -> f64 {
        state.inputs.push(u);
        let u_now = state.inputs.delayed(self.whole_samples);
        let u_before = state.inputs.delayed(self.whole_samples + 1);
        let u_out = if self.fractional { u_before } else { u_now };
        let y = self.c.dot(&state.x) + self.d * u_out;
        state.scratch.gemv(1.0, &self.phi, &state.x, 0.0);
        state.scratch.axpy(u_now, &self.gamma0, 1.0);
        if self.fractional {
            state.scratch.axpy(u_before, &self.gamma1, 1.0);
        }
        std::mem::swap(&mut state.x, &mut state.scratch);
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::Polynomial;

    fn plant() -> TransferFunction {
        // 12.5²(3s+1)/(s² + 2·0.3·12.5 s + 12.5²): a lead through the neuromuscular model.
        TransferFunction::new(
            Polynomial::new(vec![3.0, 1.0]).scale(156.25),
            Polynomial::second_order(0.3, 12.5),
        )
        .unwrap()
    }

    fn input(k: usize) -> f64 {
        (k as f64 * 0.05).sin() + if k % 17 < 5 { 1.0 } else { 0.0 }
    }

    #[test]
    fn whole_sample_delay_equals_shifted_undelayed_output() {
        // τ = 0.25 s at 5 ms is 50 samples: output must be the undelayed output 50 samples late.
        let dt = 0.005;
        let plain = DelayedSiso::new(&plant(), dt).unwrap();
        let delayed = DelayedSiso::new(&plant().with_delay(0.25).unwrap(), dt).unwrap();
        assert_eq!(delayed.whole_samples(), 50);
        let (mut sp, mut sd) = (plain.zero_state(), delayed.zero_state());
        let reference: Vec<f64> = (0..400).map(|k| plain.step(&mut sp, input(k))).collect();
        for k in 0..400 {
            let y = delayed.step(&mut sd, input(k));
            let expected = if k >= 50 { reference[k - 50] } else { 0.0 };
            assert!((y - expected).abs() < 1e-12, "k = {k}: {y} vs {expected}");
        }
    }

    #[test]
    fn fractional_delay_matches_fine_grid_simulation() {
        // τ = 0.25 s at 6 ms (41 samples + 4 ms) must equal a 1 ms simulation with a 250-sample
        // delay and each input held for 6 fine steps: both are exact ZOH solutions.
        let fine = DelayedSiso::new(&plant().with_delay(0.25).unwrap(), 0.001).unwrap();
        let coarse = DelayedSiso::new(&plant().with_delay(0.25).unwrap(), 0.006).unwrap();
        assert_eq!(coarse.whole_samples(), 41);
        let (mut sf, mut sc) = (fine.zero_state(), coarse.zero_state());
        for k in 0..300 {
            let yc = coarse.step(&mut sc, input(k));
            let mut yf = 0.0;
            for j in 0..6 {
                let y = fine.step(&mut sf, input(k));
                if j == 0 {
                    yf = y;
                }
            }
            assert!((yc - yf).abs() < 1e-10, "k = {k}: {yc} vs {yf}");
        }
    }
}
