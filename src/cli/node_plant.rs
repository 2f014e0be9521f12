//! `cuebench plant --sensor HOST:PORT`: the CMS emulator as its own process, the robot side of
//! RSI. As a KRC does, it sends its first state to the sensor address its RSI configuration
//! names and runs the session on its own clock; the sensor side (`cuebench mpmca
//! --rsi-listen`, `identify --rsi-listen`, a ROS driver) binds first and waits.
//! `--listen ADDR` is the legacy hello mode (the plant waits for a `<Sen>` with IPOC 0; not
//! standard RSI, kept for older bench scripts).

use std::net::{SocketAddr, ToSocketAddrs};
use std::path::PathBuf;

use cuebench::foxglove::LIVE_DEFAULT_ADDR;
use cuebench::nodes::plant_process::{run_plant_process, PlantProcess};
use hil::clock::JitterSummary;

/// Options of `cuebench plant`.
#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("peer").required(true).args(["sensor", "listen"])))]
pub struct Args {
    /// The sensor PC's RSI address (HOST:PORT, the `IP_NUMBER` and `PORT` of a KRC's RSI
    /// Ethernet configuration): the plant sends its first state there, robot-initiated.
    #[arg(long, value_parser = resolve_address)]
    pub sensor: Option<SocketAddr>,
    /// With `--sensor`: the plant's own address (default: an ephemeral port on loopback for a
    /// loopback sensor, on every interface otherwise).
    #[arg(long, requires = "sensor")]
    pub bind: Option<SocketAddr>,
    /// Legacy hello mode: wait on this address for a controller's hello (`mpmca --cms`).
    #[arg(long)]
    pub listen: Option<SocketAddr>,
    /// Scenario (name or TOML file) whose `[plant]` section configures the emulator.
    #[arg(long, default_value = "default")]
    pub scenario: String,
    /// Pace cycles on the wall clock (the robot's 12 ms clock) instead of lockstep (overrides
    /// the scenario's `[clock] mode`).
    #[arg(long)]
    pub realtime: bool,
    /// Cycles to run, at most 86400 s of cycles (default: the scenario's duration).
    #[arg(long)]
    pub cycles: Option<u64>,
    /// Consecutive late replies after which the protocol asks for a controlled stop (as the
    /// `Timeout` of a KRC's RSI ETHERNET object). The emulator's own safety stops earlier,
    /// after `[plant.safety] missing_cycles_max` missing commands.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub late_limit: u32,
    /// Protocol-level recording (CSV, flushed as it goes).
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Serve the plant's topics (robot frames, measured velocities, state, events) live to
    /// Foxglove (`foxglove.websocket.v1`) at ADDR, default 127.0.0.1:8765 (loopback).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = LIVE_DEFAULT_ADDR)]
    pub live: Option<SocketAddr>,
}

/// `HOST:PORT` to a socket address (the first IPv4 one, else the first).
fn resolve_address(text: &str) -> Result<SocketAddr, String> {
    let all: Vec<SocketAddr> = text
        .to_socket_addrs()
        .map_err(|e| format!("`{text}` is not HOST:PORT: {e}"))?
        .collect();
    all.iter()
        .find(|a| a.is_ipv4())
        .or(all.first())
        .copied()
        .ok_or_else(|| format!("`{text}` resolves to no address"))
}

fn ms(us: f64) -> String {
    format!("{:.3}", us / 1000.0)
}

fn summary_ms(s: &JitterSummary) -> String {
    format!(
        "p50 {} ms, p99 {} ms, max {} ms over {}",
        ms(s.p50_us),
        ms(s.p99_us),
        ms(s.max_us),
        s.count
    )
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let process = PlantProcess {
        scenario: args.scenario,
        realtime: args.realtime,
        sensor: args.sensor,
        bind: args.bind,
        listen: args.listen,
        cycles: args.cycles,
        late_limit: args.late_limit,
        record: args.record,
        live: args.live,
    };
    let end = run_plant_process(&process, &mut |line| eprintln!("{line}"))?;
    let (report, s) = (&end.report, &end.summary);
    println!(
        "plant: {} cycles, {} fresh, {} late, {} stale, {} unknown IPOC, {} foreign, {} \
         undecodable replies, min clearance {:.3} m, stop {}",
        report.cycles,
        report.server.fresh,
        report.server.late,
        report.server.stale,
        report.server.unknown_ipoc,
        report.server.foreign,
        report.decode_errors.total(),
        s.clearance_min_m,
        s.stop.as_ref().map_or("none".into(), |e| e.to_string())
    );
    if end.realtime {
        println!(
            "plant: cycle-start lateness {}; period {}; period while stopping {}; overruns {}",
            summary_ms(&report.jitter),
            summary_ms(&report.period),
            summary_ms(&report.period_stopping),
            report.overruns
        );
    }
    Ok(())
}
