//! `cuebench vehicle --mpmca ADDR`: the vehicle simulation (helicopter, pilot, prediction
//! module) as its own process, sending ŷ and ŷp on the reference channel.

use std::net::SocketAddr;

use anyhow::Context;
use cuebench::run::resolve_with_realtime_flag;
use cuebench::session::{build_vehicle_source, vehicle_node_settings};
use hil::runtime::VehicleNode;

/// Options of `cuebench vehicle`.
#[derive(clap::Args)]
pub struct Args {
    /// The MPMCA's reference address.
    #[arg(long)]
    pub mpmca: SocketAddr,
    /// Scenario (name or TOML file) whose `[vehicle]` and `[prediction]` sections apply.
    #[arg(long, default_value = "default")]
    pub scenario: String,
    /// Push references on the wall clock instead of answering the MPMCA's pulls (lockstep;
    /// overrides the scenario's `[clock] mode`).
    #[arg(long)]
    pub realtime: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let scenario = resolve_with_realtime_flag(&args.scenario, args.realtime)?;
    let timing = scenario.timing();
    let cycles = timing.cycles;
    let mut source = build_vehicle_source(&scenario, timing.cycle_s, cycles)?;
    let node = VehicleNode::bind(vehicle_node_settings(args.mpmca, cycles, timing.clock))
        .context("binding the vehicle node")?;
    eprintln!(
        "vehicle: {} references to the MPMCA at {} from {} ({} s)",
        if timing.realtime() {
            "pushing"
        } else {
            "answering pulls for"
        },
        args.mpmca,
        node.local_addr()?,
        scenario.duration
    );
    let report = node.run(&mut source).context("vehicle node")?;
    let s = report.sender;
    println!(
        "vehicle: {} steps; {} references sent, {} pulls answered ({} stale), {} foreign \
         datagrams; ended: {}",
        report.steps,
        s.sent,
        s.pulls,
        s.stale_pulls,
        s.foreign,
        match report.mpmca_left_at {
            Some(t) => format!("the MPMCA left the session at vehicle time {t:.3} s"),
            None if timing.realtime() => "its last step".to_string(),
            None => "no pull came within the patience".to_string(),
        }
    );
    Ok(())
}
