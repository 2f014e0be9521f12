//! The timing of a session, derived once from a validated scenario: the horizon N, the control
//! cycle, the session's cycles, the transport delay's lag, the MPMCA step's budget and the clock
//! mode. Each is stated by the scenario once (or twice and checked equal at load,
//! `consistency.rs`) and derived here only; the session, the three nodes, the client and the
//! plant read this value instead of recomputing it.

use std::time::Duration;

use super::scenario_sections::ClockMode;
use super::Scenario;

/// Share of the cycle the MPMCA's whole step may take in real time; the rest is left for I/O
/// and recording.
pub const STEP_BUDGET_FRACTION: f64 = 0.8;

/// What a session's nodes need to know about time, derived from one scenario
/// ([`Scenario::timing`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SessionTiming {
    /// N: samples of the prediction ŷp the vehicle sends and stages of the MPMCA's horizon
    /// (`prediction.horizon_steps` = `controller.mpmca.horizon_steps`; Table 1: 409).
    pub horizon_steps: usize,
    /// The control cycle, s (`controller.mpmca.cycle_time` = `prediction.dt` =
    /// `plant.step_s × plant.cycle_steps`; Table 1: 0.012).
    pub cycle_s: f64,
    /// Control cycles of the session: round(`duration` / cycle).
    pub cycles: u64,
    /// Cycles between a command and the state message that carries its measured effect:
    /// [`measurement_lag_cycles`] of `plant.transport_delay_s`.
    pub measurement_lag_cycles: usize,
    /// Lockstep or real time (`[clock] mode`; the command line's `--realtime` overrides it as a
    /// layer before anything is derived). It sets the plant's pacing, the reference channel's
    /// mode (pull or push) and whether the MPMCA gets a budget, so these cannot disagree.
    pub clock: ClockMode,
    /// The MPMCA step's wall-time budget: [`STEP_BUDGET_FRACTION`] of the cycle in real time,
    /// `None` in lockstep (so runs are bit-reproducible).
    pub step_budget: Option<Duration>,
    /// Cycles the controller still runs on the rest reference after the vehicle's death:
    /// round(`clock.washout` / cycle).
    pub washout_cycles: u64,
}

impl SessionTiming {
    /// Whether the session runs on the wall clock.
    pub fn realtime(&self) -> bool {
        self.clock == ClockMode::Realtime
    }
}

impl Scenario {
    /// The session's timing (see [`SessionTiming`]). The loader has checked that the cycle and
    /// the horizon stated in `[prediction]`, `[controller.mpmca]` and `[plant]` agree, so each
    /// is read from the controller's section.
    pub fn timing(&self) -> SessionTiming {
        let mpc = &self.controller.mpmca;
        let cycle_s = mpc.cycle_time;
        SessionTiming {
            horizon_steps: mpc.horizon_steps,
            cycle_s,
            cycles: cycles_in(self.duration, cycle_s),
            measurement_lag_cycles: measurement_lag_cycles(self.plant.transport_delay_s, cycle_s),
            clock: self.clock.mode,
            step_budget: (self.clock.mode == ClockMode::Realtime)
                .then(|| Duration::from_secs_f64(cycle_s * STEP_BUDGET_FRACTION)),
            washout_cycles: cycles_in(self.clock.washout, cycle_s),
        }
    }
}

/// Whole cycles of `cycle_s` in `seconds` (rounded to the nearest).
pub fn cycles_in(seconds: f64, cycle_s: f64) -> u64 {
    (seconds / cycle_s).round() as u64
}

/// Cycles between the row of a command and the row whose state message carries the IMU sample
/// of its motion, for a transport delay of `delay_s` and a cycle of `cycle_s` (s):
/// `round(delay/cycle)`, the one owner of this lag.
///
/// Why no extra protocol cycle: the command of cycle k is the set-point x_{k+1} that ends the
/// segment over which the controller's y^e_k holds (its initial state x_k is the previous
/// set-point, `controller/src/rti.rs`); the plant accepts it at plant time kT and reaches it at
/// kT + D (`plant/src/delay_line.rs`), so the segment runs over the plant's cycle k + D/T − 1
/// and the sample that ends it goes out with the state of cycle k + D/T
/// (`nodes/plant_server.rs` sends each cycle's report with the next state). The wait for the
/// next state is the cycle by which the set-point leads the segment. With a stiff mount f^m
/// then equals f^e without delay (`tests/measured_alignment.rs`).
pub fn measurement_lag_cycles(delay_s: f64, cycle_s: f64) -> usize {
    (delay_s / cycle_s).round() as usize
}
