//! The controller as a real child process (`cuebench mpmca`), killed with SIGKILL.
//!
//! The plant node and the vehicle node run in this process on loopback UDP in lockstep, with
//! a 1 s reply timeout (a live CWA answers in about a millisecond, so even a loaded machine
//! does not make it late; a dead one costs 1 s per cycle, and the stop takes about five
//! cycles). When the plant has applied the cycle of state `kill_after`
//! it holds (inside `MotionServer::apply`, before it sends the next state) until the child is
//! killed and reaped, so the kill always falls between the same two cycles and the run is
//! reproducible. Both recordings are then read back: the plant node's own recording and the
//! child's `--record` file (its writer flushes every row before the reply is sent).

use std::net::{SocketAddr, UdpSocket};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use anyhow::Context;
use hil::rsi::{CycleOutcome, PlantStatus as WireStatus, RobotState};
use hil::runtime::{MotionServer, Pacing, PlantNode, ServerControl, VehicleNode};
use plant::PlantStatus;

use super::check::Check;
use super::figure::Figure;
use super::plant_evidence::{recording_evidence, PlantEvidence};
use super::recording_check::check_recording;
use super::recording_server::Tick;
use super::regress_scenario::Expectation;
use super::scenario_run::{expectation_checks, ExpectationInput, ScenarioRun};
use crate::nodes::plant_server::ReportRetention;
use crate::nodes::PlantServer;
use crate::scenario::{ClockMode, Scenario};
use crate::session::{
    build_plant_server, build_vehicle_source, plant_node_settings, session_cycles,
    vehicle_node_settings, SessionParts,
};

/// Lockstep reply timeout of the plant node in this scenario.
pub const KILL_REPLY_TIMEOUT: Duration = Duration::from_secs(1);
/// Cycles a controlled stop may take beyond the scenario's end before the run is cut.
const STOP_GUARD_CYCLES: u64 = 500;

/// The plant with the kill hook and the session's end (as `RecordingServer`'s).
struct KillSwitch<'a> {
    server: &'a mut PlantServer,
    kill_after: u64,
    cycles: u64,
    applied: u64,
    request: mpsc::Sender<u64>,
    killed: mpsc::Receiver<()>,
    tick: Tick,
}

impl MotionServer for KillSwitch<'_> {
    fn state(&mut self, cycle: u64) -> RobotState {
        self.server.state(cycle)
    }

    fn status(&self) -> WireStatus {
        self.server.status()
    }

    fn apply(&mut self, outcome: &CycleOutcome) -> ServerControl {
        let control = self.server.apply(outcome);
        self.applied += 1;
        (self.tick)(1);
        if outcome.cycle == self.kill_after && self.request.send(outcome.cycle).is_ok() {
            // Wait for the kill; if the main thread is gone, go on (the run reports it).
            let _ = self.killed.recv_timeout(Duration::from_secs(60));
        }
        let stopping = self
            .server
            .last_report()
            .is_some_and(|r| r.status == PlantStatus::Stopping);
        if control == ServerControl::Finish || (self.applied >= self.cycles && !stopping) {
            ServerControl::Finish
        } else {
            ServerControl::Continue
        }
    }
}

/// Kills `child` if it still runs and reaps it.
fn reap(child: &mut Child) -> std::io::Result<std::process::ExitStatus> {
    if child.try_wait()?.is_none() {
        child.kill()?;
    }
    child.wait()
}

/// A free loopback UDP port for the child's reference socket (bound, read, released: another
/// process could take it in between, which would make the child fail to bind, reported as an
/// error of this scenario).
fn free_loopback_port() -> std::io::Result<SocketAddr> {
    UdpSocket::bind("127.0.0.1:0")?.local_addr()
}

/// Whether the plant recording's last row is the final state it sent (`status` 2, issue 21).
fn final_state_check(path: &Path) -> Check {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let mut lines = text.lines();
    let status = lines.next().and_then(|header| {
        let column = header.split(',').position(|c| c.starts_with("status ["))?;
        let last = lines.last()?;
        last.split(',').nth(column)?.parse::<f64>().ok()
    });
    Check::new(
        "plant recording ends with the final state",
        status == Some(2.0),
        format!("last row status {status:?}, 2 expected"),
    )
}

/// Runs the scenario with `binary` (the `cuebench` executable) as the controller process.
pub fn run_killed_controller(
    scenario: &Scenario,
    binary: &Path,
    kill_after: u64,
    expect: &Expectation,
    dir: &Path,
    tick: Tick,
) -> anyhow::Result<ScenarioRun> {
    let parts = SessionParts::from_scenario(scenario)?;
    let dt = parts.mpc.cycle_time;
    let cycles = session_cycles(scenario, dt);
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let scenario_file = dir.join("scenario.toml");
    std::fs::write(&scenario_file, scenario.merged_toml())
        .with_context(|| format!("writing {}", scenario_file.display()))?;
    let plant_csv = dir.join("plant.csv");
    let child_csv = dir.join("controller.csv");
    let child_log = dir.join("controller.log");

    let mut server = build_plant_server(scenario, &parts, ReportRetention::All)?;
    let loopback = SocketAddr::from(([127, 0, 0, 1], 0));
    // Robot-initiated, as `run`: the child binds `sensor_addr` and waits; the plant sends its
    // first state there (repeated until the child answers, so the start order does not matter).
    let sensor_addr = free_loopback_port().context("finding a free port")?;
    let mut settings = plant_node_settings(
        loopback,
        Some(sensor_addr),
        dt,
        cycles + STOP_GUARD_CYCLES,
        ClockMode::Lockstep,
    );
    settings.pacing = Pacing::Lockstep {
        reply_timeout: KILL_REPLY_TIMEOUT,
    };
    settings.record = Some(plant_csv.clone());
    settings.accept_timeout = Duration::from_secs(60);
    let plant_node = PlantNode::bind(settings).context("binding the plant node")?;
    let reference_addr = free_loopback_port().context("finding a free port")?;
    let mut source = build_vehicle_source(scenario, dt, cycles)?;
    let mut vehicle_settings = vehicle_node_settings(reference_addr, cycles, ClockMode::Lockstep);
    // After the kill nobody pulls: end soon.
    vehicle_settings.pull_patience = Duration::from_secs(5);
    vehicle_settings.idle_timeout = Duration::from_secs(5);
    let vehicle_node = VehicleNode::bind(vehicle_settings).context("binding the vehicle node")?;

    let log = std::fs::File::create(&child_log)
        .with_context(|| format!("creating {}", child_log.display()))?;
    let mut child = Command::new(binary)
        .arg("mpmca")
        .arg("--rsi-listen")
        .arg(sensor_addr.to_string())
        .arg("--reference")
        .arg(reference_addr.to_string())
        .arg("--scenario")
        .arg(&scenario_file)
        .arg("--record")
        .arg(&child_csv)
        .stdin(Stdio::null())
        .stdout(log.try_clone()?)
        .stderr(log)
        .spawn()
        .with_context(|| format!("starting {} mpmca", binary.display()))?;

    let (request_tx, request_rx) = mpsc::channel();
    let (killed_tx, killed_rx) = mpsc::channel();
    let mut switch = KillSwitch {
        server: &mut server,
        kill_after,
        cycles,
        applied: 0,
        request: request_tx,
        killed: killed_rx,
        tick,
    };
    let mut kill_status = None;
    let (plant_out, _vehicle_out) = std::thread::scope(|s| {
        let p = s.spawn(|| plant_node.run(&mut switch));
        let v = s.spawn(|| vehicle_node.run(&mut source));
        loop {
            match request_rx.recv_timeout(Duration::from_millis(100)) {
                Ok(_) => {
                    kill_status = Some(reap(&mut child));
                    let _ = killed_tx.send(());
                    break;
                }
                Err(mpsc::RecvTimeoutError::Timeout) if !p.is_finished() => {}
                Err(_) => break,
            }
        }
        (p.join(), v.join())
    });
    // Whatever happened, the child does not outlive the scenario.
    let final_status = reap(&mut child);
    let child_says = || {
        format!(
            "the controller process ({}) exited {}; its log {}:\n{}",
            binary.display(),
            final_status
                .as_ref()
                .map_or_else(|e| e.to_string(), |s| s.to_string()),
            child_log.display(),
            std::fs::read_to_string(&child_log).unwrap_or_default()
        )
    };
    let plant_report = plant_out
        .map_err(|_| anyhow::anyhow!("the plant node panicked"))?
        .with_context(|| format!("plant node; {}", child_says()))?;
    let kill_status = kill_status
        .with_context(|| format!("the plant ended before the kill cycle; {}", child_says()))?
        .context("killing the controller process")?;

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
    let log_text = std::fs::read_to_string(&child_log).unwrap_or_default();
    let mut run = ScenarioRun::default();
    run.figures
        .push(Figure::count("cycles_run", plant_report.cycles));
    run.figures
        .push(Figure::count("cycles_late", plant_report.server.late));
    run.figures.extend(evidence.figures());
    // The plant node records a row per cycle applied, then its final state (`status` 2):
    // `plant_rows` counts the cycle rows, as for every other scenario.
    let plant_check = check_recording(&plant_csv);
    let (_, c) = recording_evidence("plant", &plant_check, plant_report.cycles + 1);
    run.figures.push(Figure::count(
        "plant_rows",
        plant_check.rows.saturating_sub(1),
    ));
    run.checks.push(c);
    run.checks.push(final_state_check(&plant_csv));
    // The child answered states 0..=kill_after, each recorded before its reply was sent.
    let (f, c) = recording_evidence("controller", &check_recording(&child_csv), kill_after + 1);
    run.figures.extend(f);
    run.checks.push(c);
    run.figures
        .push(Figure::count("replies_fresh", plant_report.server.fresh));
    #[cfg(unix)]
    let by_sigkill = {
        use std::os::unix::process::ExitStatusExt;
        kill_status.signal() == Some(9)
    };
    #[cfg(not(unix))]
    let by_sigkill = !kill_status.success();
    run.checks.push(Check::new(
        "controller process killed by SIGKILL",
        by_sigkill,
        format!("{kill_status}"),
    ));
    run.checks.push(Check::new(
        "controller process did not panic",
        !log_text.contains("panicked"),
        format!("log {}", child_log.display()),
    ));
    run.checks.extend(evidence.checks());
    run.checks.extend(expectation_checks(
        expect,
        &ExpectationInput {
            summary: &summary,
            late: plant_report.server.late,
            foreign: plant_report.server.foreign,
            statuses: &Default::default(),
        },
    ));
    Ok(run)
}
