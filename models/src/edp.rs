//! Exponential decay prediction (EDP), paper eq. (16), decaying toward the rest values.

use crate::helicopter::GRAVITY;

/// Rest value of the reference `[fx, fy, fz, ωx, ωy, ωz]` (head frame, z down): level and still,
/// f = [0, 0, 9.81] m/s², ω = 0.
pub const REST_REFERENCE: [f64; 6] = [0.0, 0.0, GRAVITY, 0.0, 0.0, 0.0];

/// EDP: each channel decays from its current value toward its rest value,
/// `ŷp(tp) = rest + (ŷ(t) − rest)·e^{−α tp}` (eq. (16) with the rest value of DESIGN.md §5;
/// α = 0 is the constant prediction).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ExponentialDecayPrediction {
    /// Decay rate α, 1/s (≥ 0).
    pub alpha: f64,
    /// Rest values; default [`REST_REFERENCE`].
    pub rest: [f64; 6],
}

impl ExponentialDecayPrediction {
    /// EDP with rate `alpha` (1/s) toward [`REST_REFERENCE`].
    pub fn new(alpha: f64) -> Self {
        Self {
            alpha,
            rest: REST_REFERENCE,
        }
    }

    /// Fills `out[i]` with the prediction at `tp = i·dt` (i = 0 … out.len()−1; `out[0]` is the
    /// current value). Allocation-free. `dt` in s.
    pub fn predict_into(&self, current: &[f64; 6], dt: f64, out: &mut [[f64; 6]]) {
        for (i, row) in out.iter_mut().enumerate() {
            let decay = (-self.alpha * dt * i as f64).exp();
            for c in 0..6 {
                row[c] = self.rest[c] + (current[c] - self.rest[c]) * decay;
            }
        }
    }

    /// The N×6 prediction at `tp = i·dt`, i = 0 … n−1.
    pub fn predict(&self, current: &[f64; 6], dt: f64, n: usize) -> Vec<[f64; 6]> {
        let mut out = vec![[0.0; 6]; n];
        self.predict_into(current, dt, &mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decays_toward_rest_with_rate_alpha() {
        // After one time constant 1/α the deviation from rest is e^{−1} of the initial one.
        let edp = ExponentialDecayPrediction::new(2.0);
        let y = [1.0, -0.5, 12.0, 0.1, 0.0, -0.2];
        let p = edp.predict(&y, 0.012, 409);
        assert_eq!(p.len(), 409);
        assert_eq!(p[0], y);
        let t: f64 = 0.012 * 408.0;
        let e = (-2.0 * t).exp();
        assert!((p[408][2] - (9.81 + (12.0 - 9.81) * e)).abs() < 1e-12);
        assert!((p[408][0] - e).abs() < 1e-12);
        // α = 0 keeps the value constant (the paper's "constant" predictor).
        let c = ExponentialDecayPrediction::new(0.0).predict(&y, 0.012, 5);
        assert!(c.iter().all(|r| *r == y));
    }
}
