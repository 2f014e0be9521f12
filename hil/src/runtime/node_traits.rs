//! The traits the root package implements for the real plant, controller and vehicle; every
//! runtime of this crate (UDP nodes, the virtual-clock pair) drives them the same way.

use crate::reference::Reference;
use crate::rsi::{Correction, CycleOutcome, PlantStatus, RobMessage, RobotState};
use std::time::Duration;

/// What a [`MotionServer`] wants after a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ServerControl {
    /// Run the next cycle.
    Continue,
    /// End the session (the runtime sends one last state with [`PlantStatus::Ended`]).
    Finish,
}

/// The plant behind the motion channel (the CMS emulator, or a dummy).
///
/// Per cycle k the runtime calls `state(k)` and sends it, waits for the reply or the deadline,
/// then calls `apply` with the outcome. When `outcome.stop` is `Some` the plant must start a
/// controlled stop (DESIGN.md section 6) and report [`PlantStatus::Stopping`] from then on.
pub trait MotionServer {
    /// The measured state at the start of cycle `cycle` (SI units, see [`RobotState`]).
    fn state(&mut self, cycle: u64) -> RobotState;
    /// Safety status sent with the next state. Default: running.
    fn status(&self) -> PlantStatus {
        PlantStatus::Running
    }
    /// Advance the plant by one cycle with `outcome.correction` (fresh, or the one held from
    /// an earlier cycle when late; `None` before any reply).
    fn apply(&mut self, outcome: &CycleOutcome) -> ServerControl;
}

/// The controller behind the motion channel (the MPMCA, the CWA, or a dummy).
pub trait MotionClient {
    /// The correction for the state in `message` (its IPOC is echoed by the runtime).
    /// `reference` is the newest reference when the node has a reference channel (in lockstep
    /// the one for this cycle's time). `None`: send no reply this cycle (the plant counts it
    /// late).
    fn on_state(
        &mut self,
        message: &RobMessage,
        reference: Option<&Reference>,
    ) -> Option<Correction>;

    /// Whether the replies ask the robot for a controlled stop (`<Stop>1</Stop>`): asked after
    /// each [`MotionClient::on_state`], `true` once the controller can no longer compute
    /// commands (its error is its own to report). Default: never.
    fn requests_stop(&self) -> bool {
        false
    }
}

/// The vehicle behind the reference channel (helicopter + pilot + prediction, or a dummy).
pub trait ReferenceSource {
    /// Vehicle step (6 ms in the paper set-up).
    fn step_duration(&self) -> Duration;
    /// Vehicle simulation time, s.
    fn time(&self) -> f64;
    /// Write the reference at the current time into `out` (`out.time` = [`Self::time`]).
    fn reference(&mut self, out: &mut Reference);
    /// Advance one step; `false` when the source is exhausted (the node ends).
    fn advance(&mut self) -> bool;
    /// Whether the source has reached the last step the session needs. In pull mode the node
    /// waits up to `VehicleNodeSettings::pull_patience` for the next pull before that (a slow
    /// controller cycle is not the end of the session), and only `idle_timeout` after it.
    /// Default: never (the node always waits `pull_patience`).
    fn finished(&self) -> bool {
        false
    }
}
