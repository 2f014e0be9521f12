//! `cuebench plant --listen ADDR`: the CMS emulator as its own process, serving the RSI motion
//! channel to one MPMCA (the first peer that says hello; others are counted and dropped).

use std::net::SocketAddr;
use std::path::PathBuf;

use anyhow::Context;
use cuebench::nodes::plant_server::ReportRetention;
use cuebench::scenario::limits::check_cycles;
use cuebench::scenario::resolve;
use cuebench::session::{build_plant_server, plant_node_settings, session_cycles, SessionParts};
use hil::runtime::PlantNode;

/// Options of `cuebench plant`.
#[derive(clap::Args)]
pub struct Args {
    /// Address to listen on (RSI motion channel).
    #[arg(long, default_value = "127.0.0.1:49152")]
    pub listen: SocketAddr,
    /// Scenario (name or TOML file) whose `[plant]` section configures the emulator.
    #[arg(long, default_value = "default")]
    pub scenario: String,
    /// Pace cycles on the wall clock instead of lockstep.
    #[arg(long)]
    pub realtime: bool,
    /// Cycles to run, at most 86400 s of cycles (default: the scenario's duration).
    #[arg(long)]
    pub cycles: Option<u64>,
    /// Protocol-level recording (CSV, flushed as it goes).
    #[arg(long)]
    pub record: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let scenario = resolve(&args.scenario)?;
    let parts = SessionParts::from_scenario(&scenario)?;
    let dt = parts.mpc.cycle_time;
    if let Some(c) = args.cycles {
        check_cycles(c, dt).map_err(|m| anyhow::anyhow!("--cycles {m}"))?;
    }
    let cycles = args.cycles.unwrap_or_else(|| session_cycles(&scenario, dt));
    let mut server = build_plant_server(&scenario, &parts, ReportRetention::Newest)?;
    let mut settings = plant_node_settings(args.listen, dt, cycles, args.realtime);
    settings.record = args.record.clone();
    let node = PlantNode::bind(settings).with_context(|| format!("binding {}", args.listen))?;
    eprintln!("plant: listening on {}", node.local_addr()?);
    let report = node.run(&mut server).context("plant node")?;
    let s = server.summary();
    println!(
        "plant: {} cycles, {} fresh, {} late, {} foreign datagrams, min clearance {:.3} m, stop {}",
        report.cycles,
        report.server.fresh,
        report.server.late,
        report.server.foreign,
        s.clearance_min_m,
        s.stop.as_ref().map_or("none".into(), |e| format!("{e:?}"))
    );
    println!(
        "plant: cycle jitter {:?}, overruns {}",
        report.jitter, report.overruns
    );
    Ok(())
}
