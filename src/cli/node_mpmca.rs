//! `cuebench mpmca --cms ADDR --reference ADDR`: the motion-cueing controller as its own
//! process. It says hello to the plant (or the real machine) at `--cms`, listens for the
//! vehicle's references at `--reference`, and optionally streams one CSV row per cycle
//! (flushed per row, so a killed process leaves a parseable file).

use std::io::LineWriter;
use std::net::SocketAddr;
use std::path::PathBuf;

use anyhow::Context;
use cuebench::run_folder::RecordingWriter;
use cuebench::scenario::resolve;
use cuebench::session::{
    build_controller, motion_bind_address, mpmca_node_settings, neutral_position,
    with_vehicle_liveness, SessionParts,
};
use hil::runtime::{MpmcaNode, MpmcaNodeSettings};

/// Longest wait for the plant's first state after the first hello.
const CMS_CONNECT_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(30);

/// Options of `cuebench mpmca`.
#[derive(clap::Args)]
pub struct Args {
    /// The plant (emulator or real CMS) RSI address.
    #[arg(long)]
    pub cms: SocketAddr,
    /// Where to listen for the vehicle's references.
    #[arg(long, default_value = "127.0.0.1:49153")]
    pub reference: SocketAddr,
    /// Scenario (name or TOML file) whose `[controller]` section configures the controller.
    #[arg(long, default_value = "default")]
    pub scenario: String,
    /// Real-time references (pushed by the vehicle) and a solve-time budget.
    #[arg(long)]
    pub realtime: bool,
    /// Stream every cycle to this CSV file (the run folder's `recording.csv` columns).
    #[arg(long)]
    pub record: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let mut scenario = resolve(&args.scenario)?;
    if args.realtime {
        scenario.clock.mode = cuebench::scenario::ClockMode::Realtime;
    }
    let parts = SessionParts::from_scenario(&scenario)?;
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
    let sink = Box::new(move |r: &cuebench::run_folder::CycleRecord| {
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
    let settings = with_vehicle_liveness(
        mpmca_node_settings(
            motion_bind_address(args.cms),
            args.cms,
            args.reference,
            args.realtime,
        ),
        &scenario,
        parts.mpc.cycle_time,
    );
    // Nothing listening at --cms must not mean waiting forever without a word.
    let settings = MpmcaNodeSettings {
        connect_timeout: Some(CMS_CONNECT_TIMEOUT),
        ..settings
    };
    let node = MpmcaNode::bind(settings).context("binding the MPMCA node")?;
    eprintln!(
        "mpmca: motion socket {}, references on {}",
        node.motion_addr()?,
        args.reference
    );
    let report = match node.run(&mut client) {
        Err(hil::runtime::NodeError::NoPeer(waited)) => anyhow::bail!(
            "MPMCA node: no state from the plant at {} within {} s of saying hello (is `cuebench \
             plant` or the CMS running there?)",
            args.cms,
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
    if let hil::runtime::MpmcaEnd::VehicleDead(_) = report.end {
        anyhow::bail!("MPMCA node: {}", report.end);
    }
    Ok(())
}
