//! `cuebench mpmca` as a library call: the motion-cueing controller as its own process, the
//! sensor side of RSI. It binds `rsi_listen` and waits for the robot's first `<Rob>` (or, in
//! the legacy hello mode, says hello to the plant at `cms`), takes the vehicle's references at
//! `reference`, and optionally streams one CSV row per cycle (flushed per row, so a killed
//! process leaves a parseable file). Budget and pacing both come from the scenario's one
//! clock mode. The CLI parses flags into [`MpmcaProcess`] and prints the [`MpmcaProcessEnd`].

use std::io::LineWriter;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use hil::runtime::{MpmcaNode, MpmcaReport, NodeError};

use crate::foxglove::{session_label, LiveView, Producer, RecordMessages, Topic};
use crate::run::resolve_with_realtime_flag;
use crate::run_folder::{CycleRecord, RecordingWriter};
use crate::session::{
    build_controller, motion_bind_address, mpmca_node_settings, neutral_position,
    with_vehicle_liveness, SessionParts,
};

/// Longest wait for the plant's first state after the first hello (legacy mode).
const CMS_CONNECT_TIMEOUT: Duration = Duration::from_secs(30);

/// What `cuebench mpmca` runs.
#[derive(Debug, Clone)]
pub struct MpmcaProcess {
    /// Scenario name or TOML file (its `[controller]` and `[clock]` sections).
    pub scenario: String,
    /// `--realtime`: a layer on the scenario's `[clock] mode`.
    pub realtime: bool,
    /// Bind here and wait for the robot's first `<Rob>`, or `None` with `cms`.
    pub rsi_listen: Option<SocketAddr>,
    /// Longest wait for the robot's first `<Rob>` at `rsi_listen`, s.
    pub robot_timeout_s: f64,
    /// Legacy hello mode: the plant's address.
    pub cms: Option<SocketAddr>,
    /// Where to listen for the vehicle's references.
    pub reference: SocketAddr,
    /// Stream every cycle to this CSV file.
    pub record: Option<PathBuf>,
    /// Serve the controller's topics live to Foxglove at this address.
    pub live: Option<SocketAddr>,
}

/// How the controller process ended (the run itself ended; `controller_error` and a dead
/// vehicle in `report.end` are failures the caller reports).
#[derive(Debug)]
pub struct MpmcaProcessEnd {
    /// Cycles the controller answered.
    pub cycles: u64,
    /// The node's report.
    pub report: MpmcaReport,
    /// The controller's error in words, when it failed.
    pub controller_error: Option<String>,
}

/// Runs the controller process to its end; `log` gets the progress lines.
pub fn run_mpmca_process(
    p: &MpmcaProcess,
    log: &mut dyn FnMut(String),
) -> anyhow::Result<MpmcaProcessEnd> {
    let scenario = resolve_with_realtime_flag(&p.scenario, p.realtime)?;
    let parts = SessionParts::from_scenario(&scenario)?;
    // Budget (in `build_controller`) and pacing (here) from the same derived clock mode.
    let clock = parts.timing.clock;
    let mut writer = match &p.record {
        Some(path) => Some(
            RecordingWriter::new(LineWriter::new(
                std::fs::File::create(path)
                    .with_context(|| format!("cannot create {}", path.display()))?,
            ))
            .with_context(|| format!("writing {}", path.display()))?,
        ),
        None => None,
    };
    let record_path = p.record.clone();
    let live = match p.live {
        Some(addr) => {
            let view = LiveView::start(
                addr,
                &Topic::of(&[Producer::Controller, Producer::Frames, Producer::Log]),
                Some(RecordMessages::new(
                    parts.cms.clone(),
                    parts.plant.imu.offset_h,
                    parts.cycle_s(),
                    session_label(&scenario),
                )),
                None,
                parts.measurement_lag_cycles(),
            )?;
            log(format!("mpmca: live view on ws://{}", view.local_addr()));
            Some(view)
        }
        None => None,
    };
    let tap = live.as_ref().map(|v| v.tap());
    let sink = Box::new(move |r: &CycleRecord| {
        if let Some(t) = &tap {
            t.record(r);
        }
        if let Some(w) = &mut writer {
            if let Err(e) = w.write(r) {
                eprintln!(
                    "mpmca: cannot write {}: {e}",
                    record_path
                        .as_ref()
                        .map_or(String::new(), |p| p.display().to_string())
                );
            }
        }
    });
    // The controller starts from the neutral pose; the first state message resets it to the
    // plant's measured position.
    let mut client = build_controller(&scenario, &parts, neutral_position(&parts.mpc), sink)?;
    let settings = match (p.rsi_listen, p.cms) {
        (Some(listen), _) => {
            let mut s = mpmca_node_settings(listen, None, p.reference, clock);
            s.connect_timeout = Some(Duration::from_secs_f64(p.robot_timeout_s));
            s
        }
        (None, Some(cms)) => {
            // Nothing listening at --cms must not mean waiting forever without a word.
            let mut s =
                mpmca_node_settings(motion_bind_address(cms), Some(cms), p.reference, clock);
            s.connect_timeout = Some(CMS_CONNECT_TIMEOUT);
            s
        }
        (None, None) => anyhow::bail!("give --rsi-listen ADDR (or the legacy --cms ADDR)"),
    };
    let settings = with_vehicle_liveness(settings, &scenario);
    let node = MpmcaNode::bind(settings)
        .with_context(|| format!("binding the MPMCA's motion socket {}", settings.bind))?;
    log(match p.rsi_listen {
        Some(_) => format!(
            "mpmca: waiting for the robot on {}, references on {}",
            node.motion_addr()?,
            p.reference
        ),
        None => format!(
            "mpmca: motion socket {} (hello to {}), references on {}",
            node.motion_addr()?,
            settings
                .client
                .peer
                .map_or(String::new(), |p| p.to_string()),
            p.reference
        ),
    });
    let outcome = node.run(&mut client);
    if let Some(view) = live {
        let stats = view.finish();
        log(format!(
            "mpmca: live view: {} client(s), {} frames sent",
            stats.server.clients, stats.server.frames_sent
        ));
    }
    let report = match outcome {
        Err(NodeError::NoPeer(waited)) => anyhow::bail!(
            "MPMCA node: no state from the robot {} within {} s (is `cuebench plant` or the CMS \
             running and pointed at this address?)",
            match (p.rsi_listen, p.cms) {
                (Some(l), _) => format!("on {l}"),
                (None, Some(c)) => format!("at {c} after saying hello"),
                (None, None) => String::new(),
            },
            waited.as_secs_f64()
        ),
        other => other.context("MPMCA node")?,
    };
    Ok(MpmcaProcessEnd {
        cycles: client.cycles(),
        report,
        controller_error: client.error().map(str::to_owned),
    })
}
