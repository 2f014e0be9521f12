//! The washout filters of appendix A, eq. (30)–(32), realised so that the translational
//! channel yields consistent position, velocity and acceleration, discretised exactly (ZOH).

use nalgebra::{Matrix3, Matrix4, Vector3};

/// Denominator of (30) and (31): (s + 0.5)²(s + 0.3) = s³ + 1.3 s² + 0.55 s + 0.075.
const DEN: [f64; 3] = [0.075, 0.55, 1.3];
/// Numerator gain of the low-pass (31): unit DC gain, 0.075 / 0.075.
const LOW_PASS_GAIN: f64 = 0.075;
/// Pole of the angular-rate high-pass (32), s/(s + 0.5), rad/s.
const RATE_POLE: f64 = 0.5;

/// One translational axis: x = u / D(s) in controllable canonical form (x1, ẋ1 = x2, ẍ1 = x3).
///
/// With u the scaled specific-force deviation (m/s²):
/// - high-passed specific force f_hp = Hhpf u = s³ x1 (eq. 30), motion acceleration a = −f_hp,
///   velocity −x3, position −x2 (= −s x1, which washes out: a step in u returns it to 0);
/// - low-passed specific force f_lp = Hlpf u = 0.075 x1 (eq. 31), for tilt coordination.
#[derive(Debug, Clone, Copy)]
pub struct TranslationalWashout {
    phi: Matrix3<f64>,
    gamma: Vector3<f64>,
    x: [Vector3<f64>; 3],
}

/// Output of one axis of [`TranslationalWashout`] (head frame at the neutral pose).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TranslationalCue {
    /// Motion position, m.
    pub position: f64,
    /// Motion velocity, m/s.
    pub velocity: f64,
    /// Motion acceleration, m/s² (= −f_hp).
    pub acceleration: f64,
    /// High-passed specific force f_hp of eq. (30), m/s².
    pub specific_force_high_pass: f64,
    /// Low-passed specific force f_lp of eq. (31), m/s².
    pub specific_force_low_pass: f64,
}

fn companion() -> Matrix3<f64> {
    Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -DEN[0], -DEN[1], -DEN[2])
}

impl TranslationalWashout {
    /// Three axes at rest, stepping every `dt` s (ZOH on the input).
    pub fn new(dt: f64) -> Self {
        // Exact ZOH: exp([[A, B], [0, 0]] dt) = [[Φ, Γ], [0, 1]].
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(companion() * dt));
        m[(2, 3)] = dt;
        let e = m.exp();
        Self {
            phi: e.fixed_view::<3, 3>(0, 0).into_owned(),
            gamma: e.fixed_view::<3, 1>(0, 3).into_owned(),
            x: [Vector3::zeros(); 3],
        }
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.x = [Vector3::zeros(); 3];
    }

    /// Advances one step with input `u` (m/s², held over the step) and returns the cue of
    /// each axis at the end of the step (the acceleration with the new input).
    pub fn step(&mut self, u: &[f64; 3]) -> [TranslationalCue; 3] {
        std::array::from_fn(|i| {
            self.x[i] = self.phi * self.x[i] + self.gamma * u[i];
            let x = self.x[i];
            let f_hp = u[i] - DEN[2] * x[2] - DEN[1] * x[1] - DEN[0] * x[0];
            TranslationalCue {
                position: -x[1],
                velocity: -x[2],
                acceleration: -f_hp,
                specific_force_high_pass: f_hp,
                specific_force_low_pass: LOW_PASS_GAIN * x[0],
            }
        })
    }
}

/// The angular-rate high-pass (32) on three axes, with its integral (the washed-out angle):
/// z' = −0.5 z + u, angle = z, rate ω_hp = u − 0.5 z = Hhpω u.
#[derive(Debug, Clone, Copy)]
pub struct RotationalWashout {
    decay: f64,
    gain: f64,
    z: [f64; 3],
}

/// Output of one axis of [`RotationalWashout`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationalCue {
    /// Washed-out angle, rad (∫ ω_hp).
    pub angle: f64,
    /// High-passed rate ω_hp of eq. (32), rad/s.
    pub rate: f64,
}

impl RotationalWashout {
    /// Three axes at rest, stepping every `dt` s (ZOH on the input).
    pub fn new(dt: f64) -> Self {
        let decay = (-RATE_POLE * dt).exp();
        Self {
            decay,
            gain: (1.0 - decay) / RATE_POLE,
            z: [0.0; 3],
        }
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.z = [0.0; 3];
    }

    /// Advances one step with input `u` (scaled rates, rad/s).
    pub fn step(&mut self, u: &[f64; 3]) -> [RotationalCue; 3] {
        std::array::from_fn(|i| {
            self.z[i] = self.decay * self.z[i] + self.gain * u[i];
            RotationalCue {
                angle: self.z[i],
                rate: u[i] - RATE_POLE * self.z[i],
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_responses_match_the_analytic_inverse_laplace_transforms() {
        // A step input is held exactly by ZOH, so samples equal the continuous response.
        // (30): s²/((s+.5)²(s+.3)) = 2.25/(s+.3) − 1.25/(s+.5) − 1.25/(s+.5)² (partial
        // fractions by hand) → h(t) = 2.25e^{−0.3t} − 1.25e^{−0.5t} − 1.25 t e^{−0.5t}.
        // (31): 0.075/(s D(s)) → 1 − 0.075·Σ residues; checked at t = 40 s: ≈ 1 (DC gain 1).
        // The position −s·x1 of a step washes out: final value lim s·(−1/D(s)) = 0.
        let dt = 0.012;
        let mut w = TranslationalWashout::new(dt);
        let mut peak_position: f64 = 0.0;
        for k in 1..=5000 {
            let c = w.step(&[1.0, 0.0, 0.0])[0];
            let t = k as f64 * dt;
            let h = 2.25 * (-0.3 * t).exp() - 1.25 * (-0.5 * t).exp() - 1.25 * t * (-0.5 * t).exp();
            assert!(
                (c.specific_force_high_pass - h).abs() < 1e-9,
                "t = {t}: {} vs {h}",
                c.specific_force_high_pass
            );
            peak_position = peak_position.max(c.position.abs());
            if k == 5000 {
                assert!((c.specific_force_low_pass - 1.0).abs() < 1e-4, "{c:?}");
                assert!(c.position.abs() < 1e-3 && c.velocity.abs() < 1e-3, "{c:?}");
            }
        }
        // 1/D(s) impulse response peak: the displacement is finite, of order u / 0.55.
        assert!(
            peak_position > 0.5 && peak_position < 10.0,
            "{peak_position}"
        );
    }

    #[test]
    fn rate_high_pass_matches_its_exponential() {
        // (32) step response e^{−0.5t}; the angle (1 − e^{−0.5t}) / 0.5 → 2.
        let dt = 0.012;
        let mut w = RotationalWashout::new(dt);
        for k in 1..=1000 {
            let c = w.step(&[0.0, 1.0, 0.0])[1];
            let t = k as f64 * dt;
            assert!((c.rate - (-0.5 * t).exp()).abs() < 1e-12);
            assert!((c.angle - (1.0 - (-0.5 * t).exp()) / 0.5).abs() < 1e-12);
        }
    }
}
