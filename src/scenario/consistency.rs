//! Facts that two sections of a scenario state twice, checked when the scenario is loaded, so a
//! mismatch is an error naming both keys before any session starts:
//! - the horizon: `prediction.horizon_steps` (what the vehicle sends) and
//!   `controller.mpmca.horizon_steps` (what the MPMCA's grid and QP are sized for);
//! - the cycle time: `prediction.dt`, `controller.mpmca.cycle_time` and the plant's
//!   `plant.step_s × plant.cycle_steps` (s).
//!
//! The typed `[controller.mpmca]`, `[controller.solver]` and `[plant]` sections are also
//! range-checked here, so a bad value fails at load time naming its key (e.g.
//! `plant.mount.axes[1].damping_ratio`), not after a minute of set-up.

use models::cms::Cms;

use super::scenario_error::KeyConflict;
use super::{Scenario, ScenarioError};

/// Tolerance on cycle times stated in different units of the same fact, s.
const CYCLE_TOLERANCE_S: f64 = 1e-9;

impl Scenario {
    /// Range checks of the typed `[controller.mpmca]`, `[controller.solver]` and `[plant]`
    /// (the plant's against the kinematic fixture every session uses) and their consistency
    /// with `[prediction]` (see the module doc). Called by the loader.
    pub(super) fn check_typed_sections(&self) -> Result<(), ScenarioError> {
        let mpc = &self.controller.mpmca;
        mpc.validate().map_err(|e| {
            self.key_error(&format!("controller.mpmca.{}", e.field), e.reason.clone())
        })?;
        self.controller.solver.validate().map_err(|e| {
            self.key_error(&format!("controller.solver.{}", e.field), e.reason.clone())
        })?;
        let plant = &self.plant;
        plant
            .validate(&Cms::default_fixture())
            .map_err(|e| match e {
                plant::PlantError::Config { field, message } => {
                    self.key_error(&format!("plant.{field}"), message)
                }
                other => self.key_error("plant", other.to_string()),
            })?;
        let p = &self.prediction;
        if p.horizon_steps != mpc.horizon_steps {
            return Err(self.inconsistent(
                ("prediction.horizon_steps", p.horizon_steps.to_string()),
                (
                    "controller.mpmca.horizon_steps",
                    mpc.horizon_steps.to_string(),
                ),
                "the vehicle's prediction has as many samples as the MPMCA's horizon",
            ));
        }
        if (p.dt - mpc.cycle_time).abs() > CYCLE_TOLERANCE_S {
            return Err(self.inconsistent(
                ("prediction.dt", p.dt.to_string()),
                ("controller.mpmca.cycle_time", mpc.cycle_time.to_string()),
                "the prediction is sampled at the controller's cycle",
            ));
        }
        let plant_cycle = plant.cycle_s();
        if (plant_cycle - mpc.cycle_time).abs() > CYCLE_TOLERANCE_S {
            return Err(self.inconsistent(
                (
                    "plant.step_s × plant.cycle_steps",
                    format!("{} × {} = {plant_cycle}", plant.step_s, plant.cycle_steps),
                ),
                ("controller.mpmca.cycle_time", mpc.cycle_time.to_string()),
                "the plant's RSI cycle is the controller's cycle",
            ));
        }
        Ok(())
    }

    fn inconsistent(&self, a: (&str, String), b: (&str, String), rule: &str) -> ScenarioError {
        // For a product such as `plant.step_s × plant.cycle_steps`, the file of its first
        // factor.
        let file = |key: &str| {
            self.file_of_key(key.split(' ').next().unwrap_or(key))
                .to_string()
        };
        ScenarioError::Inconsistent(Box::new(KeyConflict {
            file_a: file(a.0),
            key_a: a.0.to_string(),
            value_a: a.1,
            file_b: file(b.0),
            key_b: b.0.to_string(),
            value_b: b.1,
            rule: rule.to_string(),
        }))
    }
}
