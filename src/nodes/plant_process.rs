//! `cuebench plant` as a library call: the CMS emulator as its own process, the robot side of
//! RSI (robot-initiated towards `sensor`, or the legacy hello mode on `listen`), from a
//! scenario's `[plant]` section and its one clock mode. The CLI parses flags into
//! [`PlantProcess`] and prints the [`PlantProcessEnd`].

use std::net::SocketAddr;
use std::path::PathBuf;

use anyhow::Context;
use hil::runtime::{PlantNode, PlantReport};
use plant::RunSummary;

use crate::foxglove::{LiveView, PlantMessages, Producer, Topic};
use crate::nodes::plant_server::ReportRetention;
use crate::run::resolve_with_realtime_flag;
use crate::scenario::limits::check_cycles;
use crate::session::{build_plant_server, motion_bind_address, plant_node_settings, SessionParts};

/// What `cuebench plant` runs.
#[derive(Debug, Clone)]
pub struct PlantProcess {
    /// Scenario name or TOML file (its `[plant]` and `[clock]` sections).
    pub scenario: String,
    /// `--realtime`: a layer on the scenario's `[clock] mode`.
    pub realtime: bool,
    /// The sensor's RSI address (robot-initiated), or `None` with `listen`.
    pub sensor: Option<SocketAddr>,
    /// With `sensor`: the plant's own address (default from the sensor's, `motion_bind_address`).
    pub bind: Option<SocketAddr>,
    /// Legacy hello mode: wait here for a controller's hello.
    pub listen: Option<SocketAddr>,
    /// Cycles to run (default: the scenario's duration).
    pub cycles: Option<u64>,
    /// Consecutive late replies before the protocol asks for a controlled stop.
    pub late_limit: u32,
    /// Protocol-level CSV recording.
    pub record: Option<PathBuf>,
    /// Serve the plant's topics live to Foxglove at this address.
    pub live: Option<SocketAddr>,
}

/// How the plant process ended.
#[derive(Debug)]
pub struct PlantProcessEnd {
    /// The node's protocol report (cycles, replies, jitter, overruns).
    pub report: PlantReport,
    /// The emulator's session summary (clearance, stop).
    pub summary: RunSummary,
    /// Whether the session was paced on the wall clock.
    pub realtime: bool,
}

/// Runs the plant process to its end; `log` gets the progress lines (addresses, live view).
pub fn run_plant_process(
    p: &PlantProcess,
    log: &mut dyn FnMut(String),
) -> anyhow::Result<PlantProcessEnd> {
    let scenario = resolve_with_realtime_flag(&p.scenario, p.realtime)?;
    let parts = SessionParts::from_scenario(&scenario)?;
    let dt = parts.timing.cycle_s;
    if let Some(c) = p.cycles {
        check_cycles(c, dt).map_err(|m| anyhow::anyhow!("--cycles {m}"))?;
    }
    let cycles = p.cycles.unwrap_or(parts.timing.cycles);
    let mut server = build_plant_server(&scenario, &parts, ReportRetention::Newest)?;
    let live = match p.live {
        Some(addr) => {
            let view = LiveView::start(
                addr,
                &Topic::of(&[Producer::Plant, Producer::Frames, Producer::Log]),
                None,
                Some(PlantMessages::new(
                    &parts.cms,
                    Some((parts.plant.imu.offset_h, dt)),
                )),
                0,
            )?;
            log(format!("plant: live view on ws://{}", view.local_addr()));
            let tap = view.tap();
            server.set_report_tap(Box::new(move |r| tap.report(r)));
            Some(view)
        }
        None => None,
    };
    let (local, sensor) = match (p.sensor, p.listen) {
        (Some(sensor), _) => (
            p.bind.unwrap_or_else(|| motion_bind_address(sensor)),
            Some(sensor),
        ),
        (None, Some(listen)) => (listen, None),
        (None, None) => anyhow::bail!("give --sensor HOST:PORT (or the legacy --listen ADDR)"),
    };
    let mut settings = plant_node_settings(local, sensor, dt, cycles, parts.timing.clock);
    settings.record = p.record.clone();
    settings.server.late_limit = p.late_limit;
    let node = PlantNode::bind(settings).with_context(|| format!("binding {local}"))?;
    log(match sensor {
        Some(s) => format!(
            "plant: robot-initiated RSI from {} to the sensor at {s}",
            node.local_addr()?
        ),
        None => format!(
            "plant: waiting for a hello on {} (legacy mode)",
            node.local_addr()?
        ),
    });
    let outcome = node.run(&mut server);
    if let Some(view) = live {
        let stats = view.finish();
        log(format!(
            "plant: live view: {} client(s), {} frames sent",
            stats.server.clients, stats.server.frames_sent
        ));
    }
    let report = outcome.context("plant node")?;
    Ok(PlantProcessEnd {
        report,
        summary: server.summary().clone(),
        realtime: parts.timing.realtime(),
    })
}
