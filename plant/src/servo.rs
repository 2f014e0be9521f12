//! The axis servo loops: per axis a stiff PD law on the reference from the supervisor, with
//! velocity, acceleration and gravity feed-forward,
//!   τ_i = J_i [k (q_ref − q) + c (q̇_ref − q̇) + q̈_ref] − τ_grav,i,
//! where J_i is the joint-space inertia seen by axis i with every other axis held (the diagonal
//! of the mass matrix, the cabin taken as rigid) and k, c are in acceleration units. J_i and the
//! gravity torque are recomputed every physics step from the current pose, so the loop keeps
//! its bandwidth √k over the whole workspace. The PD part is integrated implicitly by rapier
//! (joint spring and joint damping in force units: J_i k, J_i c); the feed-forward is an
//! explicit generalised force.

use serde::{Deserialize, Serialize};

use crate::error::PlantError;

/// Servo loop gains (acceleration units, i.e. per unit of joint-space inertia).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ServoConfig {
    /// Position gain k (1/s²). Default 1e6 (bandwidth 1000 rad/s): a soft servo would shift
    /// the cabin modes (DESIGN.md section 6).
    pub stiffness: f64,
    /// Velocity gain c (1/s). Default 2000 (critically damped at k = 1e6).
    pub damping: f64,
    /// Fraction of the acceleration and gravity feed-forward applied, in [0, 1]. Default 1.
    pub feedforward: f64,
}

impl Default for ServoConfig {
    fn default() -> Self {
        ServoConfig {
            stiffness: 1e6,
            damping: 2e3,
            feedforward: 1.0,
        }
    }
}

impl ServoConfig {
    pub(crate) fn validate(&self) -> Result<(), PlantError> {
        let bad = |field: &str, v: f64, range: &str| PlantError::Config {
            field: format!("servo.{field}"),
            message: format!("must be {range}, got {v}"),
        };
        if !(self.stiffness.is_finite() && self.stiffness > 0.0) {
            return Err(bad("stiffness", self.stiffness, "finite and > 0"));
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return Err(bad("damping", self.damping, "finite and ≥ 0"));
        }
        if !(0.0..=1.0).contains(&self.feedforward) {
            return Err(bad("feedforward", self.feedforward, "in [0, 1]"));
        }
        Ok(())
    }
}
