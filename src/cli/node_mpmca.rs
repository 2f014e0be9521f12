//! `cuebench mpmca --rsi-listen ADDR --reference ADDR`: the motion-cueing controller as its own
//! process, the sensor side of RSI. As facing the real machine, it binds `--rsi-listen` (the
//! address the robot's RSI configuration names) and waits for the robot's first `<Rob>` (our
//! emulator, `cuebench plant --sensor ADDR`, or a real KRC); it listens for the vehicle's
//! references at `--reference` and optionally streams one CSV row per cycle (flushed per row,
//! so a killed process leaves a parseable file). `--cms ADDR` is the legacy hello mode
//! towards `cuebench plant --listen`.

use std::io::LineWriter;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use cuebench::foxglove::{
    session_label, LiveView, Producer, RecordMessages, Topic, LIVE_DEFAULT_ADDR,
};
use cuebench::run::resolve_with_realtime_flag;
use cuebench::run_folder::RecordingWriter;
use cuebench::session::{
    build_controller, motion_bind_address, mpmca_node_settings, neutral_position,
    with_vehicle_liveness, SessionParts,
};
use hil::runtime::MpmcaNode;

/// Longest wait for the plant's first state after the first hello.
const CMS_CONNECT_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(30);

/// Options of `cuebench mpmca`.
#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("motion").required(true).args(["rsi_listen", "cms"])))]
pub struct Args {
    /// Bind this address and wait for the robot's first `<Rob>` (the `IP_NUMBER`:`PORT` of
    /// the robot's RSI Ethernet configuration; the emulator's `plant --sensor`).
    #[arg(long)]
    pub rsi_listen: Option<SocketAddr>,
    /// Longest wait for the robot's first `<Rob>` at `--rsi-listen`, s.
    #[arg(long, default_value_t = 60.0, value_parser = positive_seconds)]
    pub robot_timeout_s: f64,
    /// Legacy hello mode: say hello to the plant at this address (`plant --listen`).
    #[arg(long)]
    pub cms: Option<SocketAddr>,
    /// Where to listen for the vehicle's references.
    #[arg(long, default_value = "127.0.0.1:49153")]
    pub reference: SocketAddr,
    /// Scenario (name or TOML file) whose `[controller]` section configures the controller.
    #[arg(long, default_value = "default")]
    pub scenario: String,
    /// Real time (overrides the scenario's `[clock] mode`): references pushed by the vehicle
    /// and a solve-time budget, both from the scenario's one clock mode.
    #[arg(long)]
    pub realtime: bool,
    /// Stream every cycle to this CSV file (the run folder's `recording.csv` columns).
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Serve the controller's topics live to Foxglove (`foxglove.websocket.v1`) at ADDR,
    /// default 127.0.0.1:8765 (loopback).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = LIVE_DEFAULT_ADDR)]
    pub live: Option<SocketAddr>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let scenario = resolve_with_realtime_flag(&args.scenario, args.realtime)?;
    let parts = SessionParts::from_scenario(&scenario)?;
    // Budget (in `build_controller`) and pacing (here) from the same derived clock mode.
    let clock = parts.timing.clock;
    let mut writer = match &args.record {
        Some(path) => Some(
            RecordingWriter::new(LineWriter::new(
                std::fs::File::create(path)
                    .with_context(|| format!("cannot create {}", path.display()))?,
            ))
            .with_context(|| format!("writing {}", path.display()))?,
        ),
        None => None,
    };
    let record_path = args.record.clone();
    let live = match args.live {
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
            eprintln!("mpmca: live view on ws://{}", view.local_addr());
            Some(view)
        }
        None => None,
    };
    let tap = live.as_ref().map(|v| v.tap());
    let sink = Box::new(move |r: &cuebench::run_folder::CycleRecord| {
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
    let settings = match (args.rsi_listen, args.cms) {
        (Some(listen), _) => {
            let mut s = mpmca_node_settings(listen, None, args.reference, clock);
            s.connect_timeout = Some(Duration::from_secs_f64(args.robot_timeout_s));
            s
        }
        (None, Some(cms)) => {
            // Nothing listening at --cms must not mean waiting forever without a word.
            let mut s =
                mpmca_node_settings(motion_bind_address(cms), Some(cms), args.reference, clock);
            s.connect_timeout = Some(CMS_CONNECT_TIMEOUT);
            s
        }
        (None, None) => anyhow::bail!("give --rsi-listen ADDR (or the legacy --cms ADDR)"),
    };
    let settings = with_vehicle_liveness(settings, &scenario);
    let node = MpmcaNode::bind(settings)
        .with_context(|| format!("binding the MPMCA's motion socket {}", settings.bind))?;
    match args.rsi_listen {
        Some(_) => eprintln!(
            "mpmca: waiting for the robot on {}, references on {}",
            node.motion_addr()?,
            args.reference
        ),
        None => eprintln!(
            "mpmca: motion socket {} (hello to {}), references on {}",
            node.motion_addr()?,
            settings
                .client
                .peer
                .map_or(String::new(), |p| p.to_string()),
            args.reference
        ),
    }
    let outcome = node.run(&mut client);
    if let Some(view) = live {
        let stats = view.finish();
        eprintln!(
            "mpmca: live view: {} client(s), {} frames sent",
            stats.server.clients, stats.server.frames_sent
        );
    }
    let report = match outcome {
        Err(hil::runtime::NodeError::NoPeer(waited)) => anyhow::bail!(
            "MPMCA node: no state from the robot {} within {} s (is `cuebench plant` or the CMS \
             running and pointed at this address?)",
            match (args.rsi_listen, args.cms) {
                (Some(l), _) => format!("on {l}"),
                (None, Some(c)) => format!("at {c} after saying hello"),
                (None, None) => String::new(),
            },
            waited.as_secs_f64()
        ),
        other => other.context("MPMCA node")?,
    };
    println!(
        "mpmca: {} cycles answered; reference timeouts {}; invalid corrections {}; ended: {}",
        client.cycles(),
        report.reference_timeouts,
        report.invalid_corrections,
        report.end
    );
    if let Some(e) = client.error() {
        anyhow::bail!("MPMCA node: the controller failed: {e}");
    }
    if let hil::runtime::MpmcaEnd::VehicleDead(_) = report.end {
        anyhow::bail!("MPMCA node: {}", report.end);
    }
    Ok(())
}

/// A duration in seconds, finite and > 0.
fn positive_seconds(text: &str) -> Result<f64, String> {
    let v: f64 = text
        .parse()
        .map_err(|e| format!("`{text}` is not a number: {e}"))?;
    if !(v.is_finite() && v > 0.0 && v <= 86_400.0) {
        return Err(format!("`{text}` must be in (0, 86400] s"));
    }
    Ok(v)
}
