//! Settings of the classic washout algorithm (paper appendix A).

use serde::Deserialize;

/// Settings of the classic washout algorithm and its Cartesian control law (appendix A).
///
/// Defaults (`Default`) are the values of the embedded default scenario
/// (`fixtures/scenarios/default.toml`, section `[controller.cwa]`); a test keeps them equal.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CwaSettings {
    /// Scale on the specific-force deviation from rest, all axes (appendix A: 0.1).
    pub force_scale: f64,
    /// Scale on the angular rates, all axes (appendix A: 0.3).
    pub rate_scale: f64,
    /// Tilt-coordination rate limit, rad/s (> 0; default 0.05, below the ≈ 3 °/s perception
    /// threshold).
    pub tilt_rate_max: f64,
    /// Tilt-coordination angle limit, rad (in (0, π/2); default 0.35).
    pub tilt_angle_max: f64,
    /// Proportional gain on the head orientation error of the first-priority task, 1/s (> 0;
    /// default 20).
    pub orientation_gain: f64,
    /// Proportional gain on the head position error of the second-priority task, 1/s (> 0;
    /// default 10).
    pub position_gain: f64,
    /// Damped least-squares factor λ² added to J Jᵀ in every task inversion (≥ 0; default 0.01).
    pub damping: f64,
    /// Gain of the third task, a joint-space return to the neutral pose x̂ in the null space of
    /// the first two, 1/s (≥ 0; default 0.5).
    pub null_space_gain: f64,
}

impl Default for CwaSettings {
    fn default() -> Self {
        Self {
            force_scale: 0.1,
            rate_scale: 0.3,
            tilt_rate_max: 0.05,
            tilt_angle_max: 0.35,
            orientation_gain: 20.0,
            position_gain: 10.0,
            damping: 0.01,
            null_space_gain: 0.5,
        }
    }
}

impl CwaSettings {
    /// Check every value; the error names the field (relative to this section) and the reason.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let positive = [
            ("tilt_rate_max", self.tilt_rate_max),
            ("orientation_gain", self.orientation_gain),
            ("position_gain", self.position_gain),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err((name, format!("must be finite and > 0, got {v}")));
            }
        }
        let non_negative = [
            ("force_scale", self.force_scale),
            ("rate_scale", self.rate_scale),
            ("damping", self.damping),
            ("null_space_gain", self.null_space_gain),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err((name, format!("must be finite and ≥ 0, got {v}")));
            }
        }
        if !(self.tilt_angle_max > 0.0 && self.tilt_angle_max < std::f64::consts::FRAC_PI_2) {
            return Err((
                "tilt_angle_max",
                format!("must lie in (0, π/2) rad, got {}", self.tilt_angle_max),
            ));
        }
        Ok(())
    }
}
