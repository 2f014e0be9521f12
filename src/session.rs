//! One closed-loop session in one process: the vehicle, the controller and the emulated plant as
//! three nodes on loopback UDP, through the same protocol code the separate processes use
//! (`cuebench plant`, `cuebench mpmca`, `cuebench vehicle`). Shared by `cuebench run`, the
//! experiments and the end-to-end tests.

use std::net::SocketAddr;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::Context;
use controller::washout::Cwa;
use controller::{MpcConfig, Mpmca, QpSolver};
use hil::preallocation::preallocation;
use hil::rsi::{ClientSettings, ServerSettings};
use hil::runtime::{
    MpmcaEnd, MpmcaNode, MpmcaNodeSettings, Pacing, PlantNode, PlantNodeSettings, PlantReport,
    ReferenceLink, ReferenceMode, VehicleNode, VehicleNodeSettings, VehicleReport,
};
use models::cms::{AxisVector, Cms, N_AXES};
use plant::{CycleReport, Plant, PlantConfig, RunSummary};

use crate::foxglove::LiveTap;
use crate::nodes::plant_server::ReportRetention;
use crate::nodes::{CueingClient, CueingController, FeltMotion, PlantServer, VehicleSource};
use crate::run_folder::CycleRecord;
use crate::scenario::{cycles_in, ClockMode, ControllerKind, Scenario, SessionTiming};
pub use crate::scenario::{measurement_lag_cycles, STEP_BUDGET_FRACTION};
use crate::vehicle::Vehicle;

/// The controller, plant and vehicle configurations of a scenario, validated, and the timing
/// derived from them.
pub struct SessionParts {
    /// The kinematic model (fixture).
    pub cms: Cms,
    /// Plant configuration (`[plant]`).
    pub plant: PlantConfig,
    /// MPMCA configuration (`[controller.mpmca]`).
    pub mpc: MpcConfig,
    /// N, the cycle, the session's cycles, the measurement lag, the step budget and the clock
    /// mode ([`Scenario::timing`]), which every node of the session reads.
    pub timing: SessionTiming,
}

impl SessionParts {
    /// The typed sections of `scenario` (checked when it was loaded, see
    /// `scenario::consistency`).
    pub fn from_scenario(scenario: &Scenario) -> anyhow::Result<Self> {
        Ok(Self {
            cms: Cms::default_fixture(),
            plant: scenario.plant.clone(),
            mpc: scenario.controller.mpmca.clone(),
            timing: scenario.timing(),
        })
    }
}

impl SessionParts {
    /// The control cycle, s (the scenario's [`SessionTiming::cycle_s`]).
    pub fn cycle_s(&self) -> f64 {
        self.timing.cycle_s
    }

    /// Cycles between a command and the state message that carries its measured effect
    /// ([`SessionTiming::measurement_lag_cycles`], see [`align_measurements`]).
    pub fn measurement_lag_cycles(&self) -> usize {
        self.timing.measurement_lag_cycles
    }

    /// The MPMCA step's wall-time budget ([`SessionTiming::step_budget`]: 0.8 of the cycle in
    /// real time, none in lockstep).
    pub fn step_budget(&self) -> Option<Duration> {
        self.timing.step_budget
    }
}

/// How much later than the end of its segment the sample aligned by [`measurement_lag_cycles`]
/// was taken, s: `lag·cycle − delay`, in [−cycle/2, cycle/2], 0 for a delay of whole cycles
/// (the rest a frequency-domain analysis removes, `--measured-delay-s`).
pub fn measurement_residual_delay_s(delay_s: f64, cycle_s: f64) -> f64 {
    let rest = measurement_lag_cycles(delay_s, cycle_s) as f64 * cycle_s - delay_s;
    // Round-off of a whole-cycle delay (4 × 0.012 − 0.048) is no delay.
    if rest.abs() < 1e-12 {
        0.0
    } else {
        rest
    }
}

/// What a session produced.
pub struct SessionResult {
    /// One record per control cycle, `measured` and `position_measured` aligned to the cycle
    /// whose command produced them (see [`align_measurements`]), vehicle velocity filled in.
    pub records: Vec<CycleRecord>,
    /// The plant's report of every cycle.
    pub plant_reports: Vec<CycleReport>,
    /// The plant's extremes, minimum clearance and stop.
    pub plant_summary: RunSummary,
    /// Protocol counters and jitter of the plant node.
    pub plant_node: PlantReport,
    /// Wall time of the closed loop, s.
    pub wall_time_s: f64,
    /// Cycles by which `measured` was shifted.
    pub measurement_lag_cycles: usize,
    /// Why the MPMCA node ended (a dead vehicle ends the session early, after a washout).
    pub mpmca_end: MpmcaEnd,
    /// The vehicle node's counters and how it ended (at once on the MPMCA's end message).
    pub vehicle_node: VehicleReport,
    /// The control inputs [δr, δp, δψ, δc] the helicopter received at every vehicle step
    /// (`vehicle.dt`, from t = 0; empty for an excitation source).
    pub vehicle_inputs: Vec<[f64; 4]>,
    /// The reference ŷ at every vehicle step (`vehicle.dt`, from t = 0; empty for an
    /// excitation source), for eq. (27)/(28) at the paper's ts.
    pub vehicle_references: Vec<[f64; 6]>,
    /// The controller's first error, in words with its cycle (e.g. `MPMCA at cycle 5:
    /// reference prediction has 408 samples, ...`): from that cycle on it answered nothing,
    /// so the records end there and the plant stopped on the missing commands. `None`: no
    /// error. [`run_session`] turns it into its error; [`run_session_live`] returns it for
    /// the caller's report (`cuebench run` writes it into `summary.json` and fails).
    pub controller_error: Option<String>,
}

/// Progress callback: called with the number of cycles done.
pub type Progress = Box<dyn Fn(u64) + Send>;

/// The measured signals of the motion commanded in cycle k arrive with the state message of
/// cycle k + lag ([`measurement_lag_cycles`]). Shifts `measured` and `position_measured` back
/// by `lag` cycles (the last `lag` rows get NaN), so row k compares y^e and y^m of the same
/// motion: the aligned position is the row's set-point reached, the aligned f^m the segment's
/// specific force. Quantities that vary within the segment (ω, the tilt of gravity) are
/// sampled at its end, where y^e_k evaluates them at its start, so they lead y^e by up to one
/// cycle.
pub fn align_measurements(records: &mut [CycleRecord], lag: usize) {
    let n = records.len();
    for k in 0..n {
        if k + lag < n {
            records[k].measured = records[k + lag].measured;
            records[k].position_measured = records[k + lag].position_measured;
        } else {
            records[k].measured = [f64::NAN; 6];
            records[k].position_measured = [f64::NAN; 8];
        }
    }
}

/// The controller node's logic for a scenario (MPMCA with a CWA beside it, or the CWA alone).
pub fn build_controller(
    scenario: &Scenario,
    parts: &SessionParts,
    start: AxisVector,
    sink: crate::nodes::cueing_client::RecordSink,
) -> anyhow::Result<CueingClient> {
    build_controller_with_solver(scenario, parts, start, sink, None)
}

/// As [`build_controller`], with the MPMCA's QP solver given (`None`: the configured real-time
/// solver, `[controller.solver]`, as every session uses). The regression suite passes a solver
/// that fails on chosen cycles (`regress::FaultySolver`); ignored for the CWA.
pub fn build_controller_with_solver(
    scenario: &Scenario,
    parts: &SessionParts,
    start: AxisVector,
    sink: crate::nodes::cueing_client::RecordSink,
    solver: Option<Box<dyn QpSolver + Send>>,
) -> anyhow::Result<CueingClient> {
    let dt = parts.timing.cycle_s;
    let cwa = || {
        Cwa::new(parts.cms.clone(), &scenario.controller.cwa, dt)
            .map_err(|e| anyhow::anyhow!("{}: [controller.cwa] {e}", scenario.name))
    };
    let (controller, shadow) = match scenario.controller.kind {
        ControllerKind::Mpmca => {
            let stages = parts.mpc.horizon_steps;
            let solver = solver.unwrap_or_else(|| scenario.controller.solver.build(stages));
            let mpmca = Mpmca::new(parts.mpc.clone(), parts.cms.clone(), solver, start)
                .map_err(|e| anyhow::anyhow!("{}: [controller.mpmca] {e}", scenario.name))?;
            let budget = parts.step_budget();
            (
                CueingController::Mpmca {
                    mpmca: Box::new(mpmca),
                    budget,
                },
                Some(cwa()?),
            )
        }
        ControllerKind::Cwa => (CueingController::Cwa(Box::new(cwa()?)), None),
    };
    let mut client = CueingClient::new(controller, shadow, dt, parts.timing.horizon_steps, sink);
    // Real time: the first plan exists before the plant's first deadline (issue 21).
    client
        .warm_up(start)
        .map_err(|e| anyhow::anyhow!("{}: {e}", scenario.name))?;
    Ok(client)
}

/// Runs `scenario` closed loop: three nodes on 127.0.0.1 in threads of this process. A
/// controller error is an error here (with its cycle and cause).
pub fn run_session(
    scenario: &Scenario,
    progress: Option<Progress>,
) -> anyhow::Result<SessionResult> {
    let result = run_session_live(scenario, progress, None)?;
    if let Some(e) = &result.controller_error {
        anyhow::bail!("the controller failed: {e}");
    }
    Ok(result)
}

/// [`run_session`], handing every record and plant report to `live` as well (the Foxglove
/// live view; the tap never blocks, so the session runs as without it). A controller error
/// is returned in [`SessionResult::controller_error`] with what was recorded up to it.
pub fn run_session_live(
    scenario: &Scenario,
    progress: Option<Progress>,
    live: Option<LiveTap>,
) -> anyhow::Result<SessionResult> {
    run_session_with_fault(scenario, progress, live, None)
}

/// [`run_session_live`] with, for `Some(k)`, the MPMCA handed a prediction one sample short
/// from answered cycle k on ([`CueingClient::with_reference_length_fault`]): the test hook
/// of the error path (`cuebench run --fault-controller-from-cycle`).
pub fn run_session_with_fault(
    scenario: &Scenario,
    progress: Option<Progress>,
    live: Option<LiveTap>,
    controller_fault_from: Option<u64>,
) -> anyhow::Result<SessionResult> {
    let parts = SessionParts::from_scenario(scenario)?;
    let timing = parts.timing;
    let (dt, cycles) = (timing.cycle_s, timing.cycles);

    let mut server = build_plant_server(scenario, &parts, ReportRetention::All)?;
    if let Some(tap) = live.clone() {
        server.set_report_tap(Box::new(move |r| tap.report(r)));
    }
    let start = server.plant().position();
    let vehicle = Vehicle::from_scenario(scenario)
        .map_err(|e| anyhow::anyhow!("{}: [vehicle] {e}", scenario.name))?;
    let mut source = VehicleSource::new(vehicle, dt, cycles);
    if source.vehicle().feels_motion() {
        // The pilot sits in the emulated cabin (see `nodes::felt_motion`).
        let felt = FeltMotion::new();
        server = server.with_felt_motion(felt.clone());
        source = source.with_felt_motion(felt);
    }

    let records: Arc<Mutex<Vec<CycleRecord>>> = Arc::new(Mutex::new(Vec::with_capacity(
        preallocation(cycles.saturating_add(1)),
    )));
    let sink_records = Arc::clone(&records);
    let sink: crate::nodes::cueing_client::RecordSink = Box::new(move |r: &CycleRecord| {
        if let Some(tap) = &live {
            tap.record(r);
        }
        if let Ok(mut v) = sink_records.lock() {
            v.push(*r);
            if let Some(p) = &progress {
                p(v.len() as u64);
            }
        }
    });
    let mut client = build_controller(scenario, &parts, start, sink)?;
    if let Some(from) = controller_fault_from {
        client = client.with_reference_length_fault(from);
    }

    // Robot-initiated, as on the real machine: the MPMCA binds and waits, the plant sends its
    // first state to it.
    let loopback = SocketAddr::from(([127, 0, 0, 1], 0));
    let mpmca_node = MpmcaNode::bind(with_vehicle_liveness(
        mpmca_node_settings(loopback, None, loopback, timing.clock),
        scenario,
    ))
    .context("binding the MPMCA node")?;
    let sensor = mpmca_node.motion_addr()?;
    let plant_node = PlantNode::bind(plant_node_settings(
        loopback,
        Some(sensor),
        dt,
        cycles,
        timing.clock,
    ))
    .context("binding the plant node")?;
    let reference_addr = mpmca_node
        .reference_addr()?
        .context("the MPMCA node has no reference socket")?;
    let vehicle_node =
        VehicleNode::bind(vehicle_node_settings(reference_addr, cycles, timing.clock))
            .context("binding the vehicle node")?;

    let t0 = Instant::now();
    let (plant_out, vehicle_out, mpmca_out) = std::thread::scope(|s| {
        let p = s.spawn(|| {
            let report = plant_node.run(&mut server);
            (report, server)
        });
        let v = s.spawn(|| {
            let report = vehicle_node.run(&mut source);
            (report, source)
        });
        let m = mpmca_node.run(&mut client);
        (p.join(), v.join(), m)
    });
    let wall_time_s = t0.elapsed().as_secs_f64();
    let (plant_report, mut server) =
        plant_out.map_err(|_| anyhow::anyhow!("the plant node panicked"))?;
    let plant_report = plant_report.context("plant node")?;
    let (vehicle_report, source) =
        vehicle_out.map_err(|_| anyhow::anyhow!("the vehicle node panicked"))?;
    let vehicle_report = vehicle_report.context("vehicle node")?;
    let controller_error = client.error().map(str::to_string);
    let mpmca_end = mpmca_out.context("MPMCA node")?.end;
    drop(client);

    let mut records = Arc::try_unwrap(records)
        .map_err(|_| anyhow::anyhow!("records still shared"))?
        .into_inner()
        .map_err(|_| anyhow::anyhow!("records poisoned"))?;
    let lag = parts.measurement_lag_cycles();
    align_measurements(&mut records, lag);
    let vehicle_inputs = source
        .vehicle()
        .applied_log()
        .iter()
        .map(|d| d.to_array())
        .collect();
    let vehicle_references = source.vehicle().reference_log().to_vec();
    let velocities = source.velocity_log();
    for (k, r) in records.iter_mut().enumerate() {
        if let Some(v) = velocities.get(k) {
            r.vehicle_velocity = *v;
        }
    }
    let plant_summary = server.summary().clone();
    Ok(SessionResult {
        records,
        plant_reports: server.take_reports(),
        plant_summary,
        plant_node: plant_report,
        wall_time_s,
        measurement_lag_cycles: lag,
        mpmca_end,
        vehicle_node: vehicle_report,
        vehicle_inputs,
        vehicle_references,
        controller_error,
    })
}

/// Cycles of `dt` s in a session of `scenario` (`scenario.timing().cycles` at the control
/// cycle; the identification experiments also count at their own sample time).
pub fn session_cycles(scenario: &Scenario, dt: f64) -> u64 {
    cycles_in(scenario.duration, dt)
}

/// The emulated plant of a scenario behind the motion channel.
pub fn build_plant_server(
    scenario: &Scenario,
    parts: &SessionParts,
    retention: ReportRetention,
) -> anyhow::Result<PlantServer> {
    let plant = Plant::new(&parts.cms, parts.plant.clone())
        .map_err(|e| anyhow::anyhow!("{}: [plant] {e}", scenario.name))?;
    Ok(PlantServer::new(plant, retention))
}

/// The vehicle of a scenario behind the reference channel, for `cycles` cycles of `dt`, for a
/// vehicle node apart from the emulator (its own process, or beside a real machine). A pilot
/// who feels the motion is refused: only [`run_session`] seats him in the emulated cabin.
pub fn build_vehicle_source(
    scenario: &Scenario,
    dt: f64,
    cycles: u64,
) -> anyhow::Result<VehicleSource> {
    if scenario.vehicle.synthetic.feels_motion() {
        anyhow::bail!(
            "{}: vehicle.synthetic.motion_perception / biodynamic_feedthrough need the pilot in \
             the emulated cabin, which only the in-process session (`cuebench run`, the \
             experiments) provides; a separate vehicle node does not receive the cabin's motion",
            scenario.name
        );
    }
    let vehicle = Vehicle::from_scenario(scenario)
        .map_err(|e| anyhow::anyhow!("{}: [vehicle] {e}", scenario.name))?;
    Ok(VehicleSource::new(vehicle, dt, cycles))
}

/// In lockstep, the longest a node waits for its peer's next message before it gives up.
pub const LOCKSTEP_PATIENCE: Duration = Duration::from_secs(60);

/// Plant node settings: cycles of `dt` s, paced by `clock` ([`SessionTiming::clock`]):
/// lockstep ([`LOCKSTEP_PATIENCE`] guard against a dead peer) or real time (reply deadline =
/// one cycle, on the robot's clock). `local` is the
/// motion socket's address. `sensor` `Some`: robot-initiated, the first state goes to the
/// sensor there (what a KRC does, and what `run` and `regress` use); `None`: the legacy hello
/// mode, listening at `local`.
pub fn plant_node_settings(
    local: SocketAddr,
    sensor: Option<SocketAddr>,
    dt: f64,
    cycles: u64,
    clock: ClockMode,
) -> PlantNodeSettings {
    let cycle = Duration::from_secs_f64(dt);
    PlantNodeSettings {
        listen: local,
        sensor,
        server: ServerSettings {
            cycle,
            reply_deadline: cycle,
            ..ServerSettings::default()
        },
        pacing: if clock == ClockMode::Realtime {
            Pacing::RealTime
        } else {
            // Lockstep: the plant waits for every reply; the timeout only guards against a dead
            // controller (one cycle of a loaded machine in a debug build can take seconds).
            Pacing::Lockstep {
                reply_timeout: LOCKSTEP_PATIENCE,
            }
        },
        max_cycles: cycles,
        ..PlantNodeSettings::default()
    }
}

/// The reference channel's mode for `clock`: the vehicle pushes in real time, the MPMCA pulls
/// in lockstep.
fn reference_mode(clock: ClockMode) -> ReferenceMode {
    match clock {
        ClockMode::Realtime => ReferenceMode::Push,
        ClockMode::Lockstep => ReferenceMode::Pull,
    }
}

/// Where the motion socket binds to reach `peer`: loopback for a loopback peer, every
/// interface otherwise (a socket bound to 127.0.0.1 cannot send to another machine).
pub fn motion_bind_address(peer: SocketAddr) -> SocketAddr {
    match (peer.is_ipv4(), peer.ip().is_loopback()) {
        (true, true) => SocketAddr::from(([127, 0, 0, 1], 0)),
        (true, false) => SocketAddr::from(([0, 0, 0, 0], 0)),
        (false, true) => SocketAddr::from((std::net::Ipv6Addr::LOCALHOST, 0)),
        (false, false) => SocketAddr::from((std::net::Ipv6Addr::UNSPECIFIED, 0)),
    }
}

/// MPMCA node settings: the motion socket at `bind`; `plant` `None`: robot-initiated (wait
/// at `bind` for the robot's first `<Rob>`, as facing the real machine); `Some`: the legacy
/// hello mode towards the plant there. References are received at `reference_listen` (pull
/// in lockstep, push in real time: `clock`, [`SessionTiming::clock`]).
pub fn mpmca_node_settings(
    bind: SocketAddr,
    plant: Option<SocketAddr>,
    reference_listen: SocketAddr,
    clock: ClockMode,
) -> MpmcaNodeSettings {
    let defaults = ClientSettings::default();
    MpmcaNodeSettings {
        bind,
        client: ClientSettings {
            peer: plant,
            // Lockstep: the session is lost only after LOCKSTEP_PATIENCE without a state. The
            // default (1 s) counts from the last state received, so one controller cycle
            // slower than 1 s (a non-converging MPMCA solve in a debug build) ended the
            // controller node and the plant stopped on missing commands.
            idle_timeout: match clock {
                ClockMode::Realtime => defaults.idle_timeout,
                ClockMode::Lockstep => LOCKSTEP_PATIENCE,
            },
            ..defaults
        },
        reference: Some(ReferenceLink {
            listen: reference_listen,
            mode: reference_mode(clock),
            ..ReferenceLink::default()
        }),
        ..MpmcaNodeSettings::default()
    }
}

/// `settings` with the vehicle liveness of `scenario`'s `[clock]` (silence in real time, wait
/// in lockstep, washout in cycles, [`SessionTiming::washout_cycles`]).
pub fn with_vehicle_liveness(
    mut settings: MpmcaNodeSettings,
    scenario: &Scenario,
) -> MpmcaNodeSettings {
    if let Some(link) = settings.reference.as_mut() {
        let c = &scenario.clock;
        link.vehicle_silence = Duration::from_secs_f64(c.vehicle_silence);
        link.wait_timeout = Duration::from_secs_f64(c.vehicle_wait);
        link.washout_cycles = scenario.timing().washout_cycles;
    }
    settings
}

/// Vehicle node settings: sends to the MPMCA's reference socket `mpmca`, pushing in real time
/// and answering pulls in lockstep (`clock`, [`SessionTiming::clock`]).
pub fn vehicle_node_settings(
    mpmca: SocketAddr,
    cycles: u64,
    clock: ClockMode,
) -> VehicleNodeSettings {
    VehicleNodeSettings {
        mode: reference_mode(clock),
        max_steps: cycles + 1,
        pull_patience: LOCKSTEP_PATIENCE,
        ..VehicleNodeSettings::to(mpmca)
    }
}

/// The neutral pose x̂ of the MPC configuration, as an axis vector.
pub fn neutral_position(mpc: &MpcConfig) -> AxisVector {
    AxisVector::from_column_slice(&mpc.neutral[..N_AXES])
}
