//! The emulator's configuration: timing, servo, mount, IMU, safety, collision.

use models::cms::{AxisVector, Cms, N_AXES};
use serde::{Deserialize, Serialize};

use crate::clearance::CollisionConfig;
use crate::error::PlantError;
use crate::imu::ImuConfig;
use crate::mount::MountConfig;
use crate::servo::ServoConfig;
use crate::supervisor::SafetyConfig;

/// Everything [`crate::Plant::new`] needs besides the kinematic model. Every field has a
/// documented default (`PlantConfig::default()`); TOML/JSON scenario files may give any subset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantConfig {
    /// Physics step (s). Default 0.001.
    pub step_s: f64,
    /// Physics steps per control cycle. Default 12 (12 ms cycles, Table 1).
    pub cycle_steps: usize,
    /// Transport delay between a command's arrival and the motion reaching it (s), a whole
    /// number of physics steps, at least one cycle. Default 0.048.
    pub transport_delay_s: f64,
    /// Initial axis positions (at rest); `None` (default) for the neutral pose x̂ of Table 1.
    pub initial_position: Option<[f64; N_AXES]>,
    /// Servo loops.
    pub servo: ServoConfig,
    /// Compliant cabin mount.
    pub mount: MountConfig,
    /// IMU.
    pub imu: ImuConfig,
    /// Limits enforcement and controlled stop.
    pub safety: SafetyConfig,
    /// Collision safety.
    pub collision: CollisionConfig,
}

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig {
            step_s: 0.001,
            cycle_steps: 12,
            transport_delay_s: 0.048,
            initial_position: None,
            servo: ServoConfig::default(),
            mount: MountConfig::default(),
            imu: ImuConfig::default(),
            safety: SafetyConfig::default(),
            collision: CollisionConfig::default(),
        }
    }
}

impl PlantConfig {
    /// Checks every field against its range and the kinematic model `cms` (the initial pose
    /// inside its position limits, the collision links among its links); the first problem
    /// found is returned with its dotted field path, e.g. `mount.axes[1].damping_ratio`.
    /// [`crate::Plant::new`] calls this, and so does a scenario's loader (with the fixture), so
    /// a bad `[plant]` value fails when the file is read.
    pub fn validate(&self, cms: &Cms) -> Result<(), PlantError> {
        self.delay_steps()?;
        self.servo.validate()?;
        self.safety.validate()?;
        self.imu.validate(self.step_s)?;
        // The mount's discrete gains scale with the mass; whether they exist does not.
        for (axis, mode) in self.mount.axes.iter().enumerate() {
            crate::mount::discrete_gains(mode, 1.0, self.step_s, axis)?;
        }
        if let Some(q) = self.initial_position {
            if let Some(v) = cms.limits().position_violation(&AxisVector::from(q)) {
                return Err(PlantError::Config {
                    field: format!("initial_position[{}]", v.axis),
                    message: format!("{} is outside [{}, {}]", v.value, v.min, v.max),
                });
            }
        }
        self.collision.validate(cms).map(|_| ())
    }

    /// The control (RSI) cycle, s: `step_s × cycle_steps` (Table 1: 0.001 × 12 = 0.012). A
    /// scenario's loader checks it equals the controller's cycle.
    pub fn cycle_s(&self) -> f64 {
        self.step_s * self.cycle_steps as f64
    }

    /// The delay in physics steps, after checking step, cycle and delay.
    pub(crate) fn delay_steps(&self) -> Result<usize, PlantError> {
        let bad = |field: &str, message: String| PlantError::Config {
            field: field.to_string(),
            message,
        };
        if !(self.step_s.is_finite() && self.step_s > 0.0 && self.step_s <= 0.01) {
            return Err(bad(
                "step_s",
                format!("must be in (0, 0.01] s, got {}", self.step_s),
            ));
        }
        if self.cycle_steps == 0 || self.cycle_steps > 1000 {
            return Err(bad(
                "cycle_steps",
                format!("must be in 1..=1000, got {}", self.cycle_steps),
            ));
        }
        let d = self.transport_delay_s / self.step_s;
        let n = d.round();
        if !(d.is_finite() && (d - n).abs() < 1e-6 && n >= self.cycle_steps as f64 && n <= 1e5) {
            return Err(bad(
                "transport_delay_s",
                format!(
                    "must be a whole number of {} s steps, at least one cycle ({} steps), got {} s",
                    self.step_s, self.cycle_steps, self.transport_delay_s
                ),
            ));
        }
        Ok(n as usize)
    }
}
