//! Motion-channel and solver faults on the virtual-clock pair (`hil::sim::MotionPair`).
//!
//! Why the pair and not UDP: every fault here is a matter of *time* (a reply after the 12 ms
//! deadline, a 100 ms freeze), and in lockstep over UDP nothing is ever late. The pair runs the
//! real RSI server and client machines, the real emulator (`PlantServer`), the real controller
//! (`CueingClient`) and the real vehicle, paced in real time on a virtual clock: faults act as
//! they would on the machine, and the run is bit-reproducible from its seed. The UDP transport
//! and the node loops are exercised by the sessions and by the SIGKILL scenario.

use std::io::LineWriter;
use std::path::Path;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use anyhow::Context;
use controller::QpSolver;
use hil::rsi::{ClientSettings, Correction, SenMessage, ServerSettings, RSI_MAX_DATAGRAM};
use hil::runtime::{MotionClient, Pacing};
use hil::sim::{Intruder, MotionPair, PairReport, PairSettings};

use super::check::Check;
use super::faulty_client::FaultyClient;
use super::faulty_solver::{FaultySolver, SolverFault};
use super::figure::{Figure, Tolerance};
use super::plant_evidence::{recording_evidence, PlantEvidence};
use super::recording_check::check_recording;
use super::recording_server::{RecordingServer, Tick};
use super::regress_scenario::{Expectation, PairFault};
use super::scenario_run::{expectation_checks, status_counts, ExpectationInput, ScenarioRun};
use crate::nodes::plant_server::ReportRetention;
use crate::run_folder::{CycleRecord, RecordingWriter, Summary};
use crate::scenario::Scenario;
use crate::session::{
    build_controller_with_solver, build_plant_server, build_vehicle_source, session_cycles,
    SessionParts,
};

/// Time the controller takes from a state to its reply on the virtual clock.
pub const PAIR_COMPUTE_TIME: Duration = Duration::from_millis(2);

/// Cycles a controlled stop may take beyond the scenario's end before the run is cut.
pub const STOP_GUARD_CYCLES: u64 = 2000;

/// What the pair run injects.
pub enum PairInjection<'a> {
    /// Network and controller faults.
    Motion(&'a PairFault),
    /// Solver faults (perfect network).
    Solver(&'a [SolverFault]),
}

/// The intruder's datagram: a well-formed `<Sen>` for cycle 50 with a 1 m / 1 rad correction
/// on every axis (worse than random bytes: it decodes, so only the address check stops it).
pub fn intruder_payload() -> Vec<u8> {
    let message = SenMessage {
        ipoc: 12 * 51,
        correction: Correction {
            position: [1.0; 8],
            velocity: None,
            acceleration: None,
        },
        stop: false,
    };
    let mut buf = vec![0u8; RSI_MAX_DATAGRAM];
    let n = message.encode(&mut buf).unwrap_or(0);
    buf.truncate(n);
    buf
}

/// Runs `scenario` on the pair with `injection`; recordings go into `dir`.
pub fn run_pair(
    scenario: &Scenario,
    injection: PairInjection<'_>,
    expect: &Expectation,
    dir: &Path,
    tick: Tick,
) -> anyhow::Result<ScenarioRun> {
    let parts = SessionParts::from_scenario(scenario)?;
    let dt = parts.mpc.cycle_time;
    let cycles = session_cycles(scenario, dt);
    let mut server = build_plant_server(scenario, &parts, ReportRetention::All)?;
    let start = server.plant().position();
    let mut source = build_vehicle_source(scenario, dt, cycles)?;

    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let controller_csv = dir.join("controller.csv");
    let plant_csv = dir.join("plant.csv");
    let records: Arc<Mutex<Vec<CycleRecord>>> = Arc::new(Mutex::new(Vec::new()));
    let write_failed = Arc::new(Mutex::new(None::<String>));
    let mut writer = RecordingWriter::new(LineWriter::new(
        std::fs::File::create(&controller_csv)
            .with_context(|| format!("creating {}", controller_csv.display()))?,
    ))?;
    let (sink_records, sink_failed) = (Arc::clone(&records), Arc::clone(&write_failed));
    let sink = Box::new(move |r: &CycleRecord| {
        if let Err(e) = writer.write(r) {
            if let Ok(mut f) = sink_failed.lock() {
                f.get_or_insert(e.to_string());
            }
        }
        if let Ok(mut v) = sink_records.lock() {
            v.push(*r);
        }
    });
    let solver: Option<Box<dyn QpSolver + Send>> = match injection {
        PairInjection::Solver(faults) => Some(Box::new(FaultySolver::new(
            scenario.controller.solver.build(parts.mpc.horizon_steps),
            faults.to_vec(),
        ))),
        PairInjection::Motion(_) => None,
    };
    let client = build_controller_with_solver(scenario, &parts, start, sink, solver)?;

    let cycle = Duration::from_millis((dt * 1000.0).round() as u64);
    let mut settings = PairSettings {
        server: ServerSettings {
            cycle,
            reply_deadline: cycle,
            ..ServerSettings::default()
        },
        client: ClientSettings::default(),
        pacing: Pacing::RealTime,
        compute_time: PAIR_COMPUTE_TIME,
        max_cycles: cycles + STOP_GUARD_CYCLES,
        ..PairSettings::default()
    };
    let mut client_fault = None;
    if let PairInjection::Motion(f) = injection {
        settings.to_controller = f.to_controller.clone();
        settings.to_plant = f.to_plant.clone();
        settings.seed = f.seed;
        settings.intruder = f.intruder_every_ms.map(|every| Intruder {
            every: Duration::from_millis(every),
            payload: intruder_payload(),
        });
        client_fault = f.client;
    }
    let pair = MotionPair::new(settings);
    let mut recording = RecordingServer::create(
        &mut server,
        &plant_csv,
        cycles,
        cycles + STOP_GUARD_CYCLES,
        tick,
    )
    .with_context(|| format!("creating {}", plant_csv.display()))?;
    fn go<C: MotionClient>(
        pair: &MotionPair,
        plant: &mut RecordingServer<'_>,
        client: &mut C,
        source: &mut crate::nodes::VehicleSource,
    ) -> anyhow::Result<PairReport> {
        pair.run_with_reference(plant, client, source)
            .map_err(|e| anyhow::anyhow!("pair settings: {e}"))
    }
    let (report, corrupted) = match client_fault {
        Some(fault) => {
            let mut faulty = FaultyClient::new(client, fault);
            let r = go(&pair, &mut recording, &mut faulty, &mut source)?;
            (r, faulty.corrupted())
        }
        None => {
            let mut client = client;
            (go(&pair, &mut recording, &mut client, &mut source)?, 0)
        }
    };
    let plant_rows_written = recording
        .finish()
        .with_context(|| format!("writing {}", plant_csv.display()))?;
    if let Some(e) = write_failed.lock().ok().and_then(|f| f.clone()) {
        anyhow::bail!("writing {}: {e}", controller_csv.display());
    }
    let records = records
        .lock()
        .map_err(|_| anyhow::anyhow!("records poisoned"))?
        .clone();

    let reports = server.take_reports();
    let summary = server.summary().clone();
    let evidence = PlantEvidence {
        reports: &reports,
        summary: &summary,
        limits: parts.cms.limits(),
        missing_cycles_max: parts.plant.safety.missing_cycles_max,
        cycle_s: dt,
        known_issue: expect.known_issue.as_ref(),
    };
    let statuses = status_counts(&records);
    let mut run = ScenarioRun::default();
    run.figures.push(Figure::count("cycles_run", report.cycles));
    run.figures
        .push(Figure::count("cycles_late", report.server.late));
    run.figures.extend(evidence.figures());
    let (f, c) = recording_evidence("plant", &check_recording(&plant_csv), report.cycles);
    run.figures.extend(f);
    run.checks.push(c);
    let (f, c) = recording_evidence(
        "controller",
        &check_recording(&controller_csv),
        records.len() as u64,
    );
    run.figures.extend(f);
    run.checks.push(c);
    run.checks.push(Check::new(
        "plant rows written = cycles applied",
        plant_rows_written == report.cycles,
        format!("{plant_rows_written} rows, {} cycles", report.cycles),
    ));
    let net = report.network;
    for (name, v) in [
        ("datagrams_lost", net.lost),
        ("datagrams_duplicated", net.duplicated),
        ("datagrams_reordered", net.reordered),
        ("datagrams_corrupted", net.corrupted),
        ("datagrams_foreign", report.server.foreign),
        ("replies_stale", report.server.stale),
        (
            "decode_errors",
            report.server_decode_errors.total() + report.client_decode_errors.total(),
        ),
        ("replies_corrupted_by_controller", corrupted),
    ] {
        run.figures.push(Figure::count(name, v));
    }
    for (status, n) in &statuses {
        run.figures
            .push(Figure::count(&format!("controller_cycles_{status}"), *n));
    }
    if matches!(injection, PairInjection::Solver(_)) {
        let s = Summary::from_records(&records, &session_info(scenario, dt));
        run.figures.push(Figure::measure(
            "cueing_cost_j_y",
            s.cueing_cost_j_y,
            "1",
            Tolerance::SOLVER,
        ));
    }
    run.checks.extend(evidence.checks());
    run.checks.extend(expectation_checks(
        expect,
        &ExpectationInput {
            summary: &summary,
            late: report.server.late,
            foreign: report.server.foreign,
            statuses: &statuses,
        },
    ));
    Ok(run)
}

/// Run info for [`Summary::from_records`] (wall time is not a figure).
pub fn session_info(scenario: &Scenario, dt: f64) -> crate::run_folder::RunInfo {
    crate::run_folder::RunInfo {
        scenario: scenario.name.clone(),
        controller: scenario.controller_label().to_string(),
        prediction: scenario.prediction_label(),
        cycle_dt: dt,
        wall_time: 0.0,
        hover_score_start: crate::metrics::HOVER_SCORE_START_S,
    }
}
