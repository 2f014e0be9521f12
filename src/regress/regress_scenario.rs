//! What a regression scenario is: a scenario overlay, how it runs (closed-loop session over
//! UDP, the virtual-clock pair with motion-channel faults, a faulty solver, or a controller
//! process killed with SIGKILL), and what it must show besides its golden figures.

use hil::sim::Impairments;

use super::faulty_client::ClientFault;
use super::faulty_solver::SolverFault;

/// How a regression scenario runs.
#[derive(Debug, Clone, PartialEq)]
pub enum RegressKind {
    /// `session::run_session`: vehicle, controller and plant as three nodes on loopback UDP
    /// in lockstep (the path `cuebench run` takes).
    Session,
    /// The plant and the controller on `hil::sim::MotionPair` (real RSI machines, real
    /// emulator, real controller, the vehicle in process) on a virtual clock in real-time
    /// pacing (12 ms cycles, 12 ms reply deadline), with the network impaired as given.
    Pair(Box<PairFault>),
    /// As `Pair` without network faults, the MPMCA's QP solver failing on chosen solves.
    SolverFault(Vec<SolverFault>),
    /// The plant node (UDP, lockstep) and the vehicle node in this process, the controller
    /// a child process (`cuebench mpmca`) killed with SIGKILL after it answered state
    /// `kill_after` (0-based).
    KilledController {
        /// The last state the child answers.
        kill_after: u64,
    },
}

/// Motion-channel faults of a `Pair` run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PairFault {
    /// Plant → controller impairments.
    pub to_controller: Impairments,
    /// Controller → plant impairments.
    pub to_plant: Impairments,
    /// Network seed (explicit: same seed, same run).
    pub seed: u64,
    /// Garbage datagrams from a third address every this many ms to both nodes.
    pub intruder_every_ms: Option<u64>,
    /// A misbehaving controller.
    pub client: Option<ClientFault>,
}

/// What a scenario must show beyond the common criteria (inside limits; a stop within
/// `missing_cycles_max` once commands are missing; at rest after a stop; recordings whole).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Expectation {
    /// `Some(true)`: the plant must stop; `Some(false)`: it must not; `None`: either.
    pub stop: Option<bool>,
    /// Stop reasons allowed (names of `plant_evidence::stop_reason_name`); empty: any.
    pub stop_reasons: &'static [&'static str],
    /// The cycle the stop must start in.
    pub stop_cycle: Option<u64>,
    /// Most late cycles allowed.
    pub late_max: Option<u64>,
    /// Least foreign datagrams the plant must have counted (and ignored).
    pub foreign_min: Option<u64>,
    /// Least MPMCA cycles on the shifted previous plan.
    pub shifted_plan_min: Option<u64>,
    /// Least MPMCA cycles on the braking plan.
    pub braking_min: Option<u64>,
    /// Least MPMCA cycles that applied the unfinished iterate of a solve out of time.
    pub iterate_min: Option<u64>,
    /// A known violation of the acceleration limit, waived up to a bound (strict: the run
    /// fails once the issue is gone, so the waiver is removed with the fix).
    pub known_issue: Option<KnownIssue>,
}

/// A known, bounded excess of the measured acceleration over its limit.
#[derive(Debug, Clone, PartialEq)]
pub struct KnownIssue {
    /// What causes it (printed with the check).
    pub note: &'static str,
    /// Largest measured |q̈| / limit accepted.
    pub acceleration_ratio_max: f64,
}

/// One registered regression scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct RegressScenario {
    /// Name (also the golden file's: `fixtures/golden/<name>.json`).
    pub name: String,
    /// One line for listings.
    pub summary: String,
    /// In the fast subset (`--fast`, CI).
    pub fast: bool,
    /// TOML overlay (may start with `base = "<registered scenario>"`).
    pub overlay: String,
    /// How it runs.
    pub kind: RegressKind,
    /// What it must show.
    pub expect: Expectation,
}
