//! Scenarios: TOML descriptions of a run. The defaults are embedded
//! (`fixtures/scenarios/default.toml`); registered scenarios and users' files are overlays on
//! them (deep merge); one registry serves the CLI, the tests and the benchmarks.

mod consistency;
mod deep_merge;
pub mod limits;
#[allow(clippy::module_inception)]
mod scenario;
mod scenario_error;
mod scenario_registry;
mod scenario_sections;
mod session_timing;

pub use deep_merge::deep_merge;
pub use scenario::{Scenario, DEFAULT_SCENARIO_FILE, DEFAULT_SCENARIO_TOML};
pub use scenario_error::{KeyConflict, ScenarioError};
pub use scenario_registry::{
    by_name, from_file, from_overlay_str, registered_names, registry, resolve, ScenarioEntry,
};
pub use scenario_sections::{
    ClockMode, ClockSettings, ControllerKind, ControllerSettings, PredictionMethod,
    PredictionSettings,
};
pub use session_timing::{cycles_in, measurement_lag_cycles, SessionTiming, STEP_BUDGET_FRACTION};

#[cfg(test)]
mod tests;
