//! Tilt coordination: the low-frequency specific force rendered by tilting the head so that
//! gravity supplies it (appendix A, after the University of Toronto CWA).

/// Standard gravity, m/s² (DESIGN.md section 3: g_W = [0, 0, +9.81]).
pub const GRAVITY: f64 = 9.81;

/// Rate- and angle-limited tilt angles [roll φ, pitch θ] (rad) about the neutral head frame.
///
/// With f = −a + R_HW g (eq. 6) and H z down, pitching nose-up by θ gives fx = −g sin θ and
/// rolling right by φ gives fy = g sin φ cos θ; so the targets are θ = asin(−fx_lp / g) and
/// φ = asin(fy_lp / (g cos θ)), clamped to ±`angle_max` and approached at ≤ `rate_max`.
#[derive(Debug, Clone, Copy)]
pub struct TiltCoordination {
    angle_max: f64,
    step_max: f64,
    dt: f64,
    angles: [f64; 2],
}

/// Tilt angles and rates after one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tilt {
    /// [roll φ, pitch θ], rad.
    pub angles: [f64; 2],
    /// [φ̇, θ̇], rad/s.
    pub rates: [f64; 2],
}

impl TiltCoordination {
    /// Level, stepping every `dt` s.
    pub fn new(dt: f64, rate_max: f64, angle_max: f64) -> Self {
        Self {
            angle_max,
            step_max: rate_max * dt,
            dt,
            angles: [0.0; 2],
        }
    }

    /// Back to level.
    pub fn reset(&mut self) {
        self.angles = [0.0; 2];
    }

    /// Advances toward the tilt that renders `[fx_lp, fy_lp]` (m/s², head frame).
    pub fn step(&mut self, specific_force_low_pass: [f64; 2]) -> Tilt {
        let lim = self.angle_max.sin();
        let pitch = (-specific_force_low_pass[0] / GRAVITY)
            .clamp(-lim, lim)
            .asin();
        let roll = (specific_force_low_pass[1] / (GRAVITY * pitch.cos()))
            .clamp(-lim, lim)
            .asin();
        let target = [roll, pitch];
        let mut rates = [0.0; 2];
        for i in 0..2 {
            let delta = (target[i] - self.angles[i]).clamp(-self.step_max, self.step_max);
            self.angles[i] += delta;
            rates[i] = delta / self.dt;
        }
        Tilt {
            angles: self.angles,
            rates,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_a_sustained_force_within_its_rate_limit() {
        // fy_lp = 0.5 m/s² → φ = asin(0.5/9.81) = 0.05099 rad; at 0.05 rad/s it takes 1.02 s.
        let mut t = TiltCoordination::new(0.01, 0.05, 0.35);
        let mut last = t.step([0.0, 0.5]);
        assert!((last.rates[0] - 0.05).abs() < 1e-12);
        for _ in 0..200 {
            last = t.step([0.0, 0.5]);
        }
        assert!((last.angles[0] - (0.5f64 / 9.81).asin()).abs() < 1e-12);
        assert_eq!(last.rates[0], 0.0);
        // Rendered force g sin φ cos θ equals the demand.
        assert!((GRAVITY * last.angles[0].sin() - 0.5).abs() < 1e-12);
        // Forward force fx = +1 needs nose-down pitch: θ = asin(−1/9.81) < 0.
        let mut t = TiltCoordination::new(0.01, 100.0, 0.35);
        let p = t.step([1.0, 0.0]);
        assert!((p.angles[1] - (-1.0f64 / 9.81).asin()).abs() < 1e-12);
        // Clamped at the angle limit.
        let p = t.step([100.0, 0.0]);
        assert!((p.angles[1] + 0.35).abs() < 1e-12);
    }
}
