//! The typed sections of a scenario other than `[vehicle]` (which lives with the vehicle).

use controller::washout::CwaSettings;
use controller::{MpcConfig, SolverSettings};
use models::prediction::{EdpSettings, PmpSettings};
use serde::Deserialize;

/// Which predictor produces ŷp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PredictionMethod {
    /// Pilot-model prediction (section 5.2.2, Fig. 7); needs a helicopter source.
    Pmp,
    /// Exponential decay prediction, eq. (16).
    Edp,
    /// The exact future of a doublet or sum-of-sines source.
    Preview,
}

/// The `[prediction]` section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PredictionSettings {
    /// The predictor.
    pub method: PredictionMethod,
    /// Samples N of ŷp (Table 1: 409).
    pub horizon_steps: usize,
    /// Spacing of the samples, s (Table 1: 0.012); an integer multiple of `vehicle.dt`.
    pub dt: f64,
    /// Used when `method = "edp"`.
    pub edp: EdpSettings,
    /// Used when `method = "pmp"`.
    pub pmp: PmpSettings,
}

/// Which controller drives the motion channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// The model predictive motion cueing algorithm (section 3).
    Mpmca,
    /// The classic washout algorithm (appendix A).
    Cwa,
}

/// The `[controller]` section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSettings {
    /// The controller used.
    pub kind: ControllerKind,
    /// The MPMCA's problem (`[controller.mpmca]`, the controller's [`MpcConfig`]: every key
    /// optional, defaults the paper's Table 1; units in its field docs and in
    /// `fixtures/scenarios/default.toml`), typed and range-checked when the scenario is loaded.
    pub mpmca: MpcConfig,
    /// The CWA's settings.
    pub cwa: CwaSettings,
    /// The MPMCA's QP solver and its settings (`[controller.solver]`, default the ALM with
    /// its default settings), apart from the problem in `[controller.mpmca]`.
    #[serde(default)]
    pub solver: SolverSettings,
}

/// How time advances.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClockMode {
    /// As fast as possible, bit-reproducible.
    Lockstep,
    /// Paced by the plant, deadlines enforced.
    Realtime,
}

/// The `[clock]` section.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClockSettings {
    /// Lockstep or real time.
    pub mode: ClockMode,
    /// Real time: no reference from the vehicle for this long, s, declares it dead.
    pub vehicle_silence: f64,
    /// Lockstep: the longest wait for the reference of one cycle, s; unanswered (after a first
    /// reference), it declares the vehicle dead.
    pub vehicle_wait: f64,
    /// After the vehicle's death: how long the controller still runs on the rest reference
    /// so the simulator washes out, s; then the session ends.
    pub washout: f64,
}
