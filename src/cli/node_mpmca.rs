//! `cuebench mpmca --rsi-listen ADDR --reference ADDR`: the motion-cueing controller as its own
//! process, the sensor side of RSI. As facing the real machine, it binds `--rsi-listen` (the
//! address the robot's RSI configuration names) and waits for the robot's first `<Rob>` (our
//! emulator, `cuebench plant --sensor ADDR`, or a real KRC); it listens for the vehicle's
//! references at `--reference` and optionally streams one CSV row per cycle (flushed per row,
//! so a killed process leaves a parseable file). `--cms ADDR` is the legacy hello mode
//! towards `cuebench plant --listen`.

use std::net::SocketAddr;
use std::path::PathBuf;

use cuebench::foxglove::LIVE_DEFAULT_ADDR;
use cuebench::nodes::mpmca_process::{run_mpmca_process, MpmcaProcess};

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
    let process = MpmcaProcess {
        scenario: args.scenario,
        realtime: args.realtime,
        rsi_listen: args.rsi_listen,
        robot_timeout_s: args.robot_timeout_s,
        cms: args.cms,
        reference: args.reference,
        record: args.record,
        live: args.live,
    };
    let end = run_mpmca_process(&process, &mut |line| eprintln!("{line}"))?;
    let report = &end.report;
    println!(
        "mpmca: {} cycles answered; reference timeouts {}; invalid corrections {}; ended: {}",
        end.cycles, report.reference_timeouts, report.invalid_corrections, report.end
    );
    if let Some(e) = &end.controller_error {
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
