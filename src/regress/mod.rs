//! The emulated-hardware regression suite (`cuebench regress`): registered scenarios run in
//! lockstep or on the virtual-clock pair, each producing named figures compared with golden
//! values (`fixtures/golden/<scenario>.json`) and criteria checked on every run (inside the
//! limits, a controlled stop within `missing_cycles_max` once commands are missing, recordings
//! whole). Fault injection: motion-channel impairments and misbehaving controllers
//! (`hil::sim`), solver faults (`FaultySolver`), a controller process killed with SIGKILL.

mod check;
mod faulty_client;
mod faulty_solver;
mod figure;
mod golden;
mod killed_controller;
mod pair_run;
mod plant_evidence;
mod recording_check;
mod recording_server;
mod registry;
mod regress_scenario;
mod report;
mod runner;
mod scenario_run;
mod session_run;

pub use check::Check;
pub use faulty_client::{ClientFault, FaultyClient};
pub use faulty_solver::{FaultySolver, SolverFault};
pub use figure::{Figure, Tolerance};
pub use golden::{
    compare, describe_changes, golden_path, FigureComparison, GoldenError, GoldenFigure, GoldenFile,
};
pub use killed_controller::{run_killed_controller, KILL_REPLY_TIMEOUT};
pub use pair_run::{intruder_payload, run_pair, PairInjection, PAIR_COMPUTE_TIME};
pub use plant_evidence::{position_margin_min, stop_reason_name, PlantEvidence};
pub use recording_check::{check_recording, check_recording_text, RecordingCheck};
pub use recording_server::{RecordingServer, Tick, FAULT_RECORD_COLUMNS};
pub use registry::regress_registry;
pub use regress_scenario::{Expectation, PairFault, RegressKind, RegressScenario};
pub use report::{failure, json, passed, table};
pub use runner::{
    nominal_cycles, run_one, run_regress, scenario_of, select, RegressContext, RegressOptions,
    RegressProgress, ScenarioResult,
};
pub use scenario_run::{status_counts, ScenarioRun};
pub use session_run::run_nominal;
