//! `cuebench run`: the main job. Vehicle, controller and emulated plant in closed loop (three
//! nodes on loopback UDP, lockstep by default), written into a new run folder
//! (`cuebench::run`: `recording.csv`, `summary.json`, `recording.mcap`, `scenario.toml` and
//! PNG plots like Fig. 14/15). `--live` serves the session to Foxglove while it runs. This file
//! parses the arguments, shows the progress and prints the summary.

use std::net::SocketAddr;
use std::path::PathBuf;

use cuebench::foxglove::LIVE_DEFAULT_ADDR;
use cuebench::run::{
    new_run_folder, run_session_in_folder, session_end_error, start_live_view, with_command_line,
    write_outputs, CommandLineOverrides,
};
use cuebench::scenario::limits::check_duration;
use cuebench::scenario::{resolve, ClockMode};

use super::progress::CycleProgress;

/// Options of `cuebench run`.
#[derive(clap::Args)]
pub struct Args {
    /// A registered scenario name or a TOML file overriding the embedded default.
    #[arg(long, default_value = "default")]
    pub scenario: String,
    /// Parent folder of the new run folder.
    #[arg(long, default_value = "runs")]
    pub out: PathBuf,
    /// Pace the plant on the wall clock (12 ms cycles, deadlines enforced) instead of lockstep.
    #[arg(long)]
    pub realtime: bool,
    /// Session length in seconds, in (0, 86400] (overrides the scenario's `duration`).
    #[arg(long = "duration-s", alias = "duration", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Print the summary as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Serve the session live to Foxglove (WebSocket protocol `foxglove.websocket.v1`) at
    /// ADDR, default 127.0.0.1:8765 (loopback); the same topics as `recording.mcap`.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = LIVE_DEFAULT_ADDR)]
    pub live: Option<SocketAddr>,
    /// Test hook: from this answered cycle on, hand the MPMCA a prediction one sample short,
    /// so its step fails as on a horizon mismatch (the error path's integration test).
    #[arg(long, hide = true)]
    pub fault_controller_from_cycle: Option<u64>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let scenario = resolve(&args.scenario)?;
    if let Some(d) = args.duration {
        check_duration(d).map_err(|m| anyhow::anyhow!("--duration-s {m}"))?;
    }
    let overrides = CommandLineOverrides {
        duration_s: args.duration,
        clock: args.realtime.then_some(ClockMode::Realtime),
    };
    let scenario = with_command_line(scenario, overrides)?;
    let folder = new_run_folder(&args.out, &scenario)?;
    let cycles = scenario.timing().cycles;
    let bar = CycleProgress::new(
        &scenario.name,
        cycles,
        "{prefix} [{bar:40}] {pos}/{len} cycles  {elapsed_precise} elapsed, eta {eta}",
        args.quiet,
    );
    bar.set_prefix(format!(
        "{} ({})",
        scenario.name,
        scenario.controller_label()
    ));
    let progress_bar = bar.clone();
    let live = match args.live {
        Some(addr) => match start_live_view(addr, &scenario) {
            Ok(view) => {
                eprintln!(
                    "live view: ws://{} (Foxglove: Open connection, Foxglove WebSocket)",
                    view.local_addr()
                );
                Some(view)
            }
            Err(e) => {
                folder.discard();
                return Err(e);
            }
        },
        None => None,
    };
    let result = run_session_in_folder(
        &scenario,
        &folder,
        Some(Box::new(move |n| {
            if n % 25 == 0 {
                progress_bar.set_position(n);
            }
        })),
        live.as_ref().map(|v| v.tap()),
        args.fault_controller_from_cycle,
    );
    if let Some(view) = live {
        let stats = view.finish();
        eprintln!(
            "live view: {} client(s), {} frames sent, {} dropped (queue full {}, slow client {})",
            stats.server.clients,
            stats.server.frames_sent,
            stats.dropped_taps + stats.server.dropped_queue_full + stats.server.dropped_slow_client,
            stats.dropped_taps + stats.server.dropped_queue_full,
            stats.server.dropped_slow_client
        );
    }
    let result = result?;
    bar.finish();
    let (summary, json) = write_outputs(&folder, &scenario, &result)?;
    if args.json {
        println!("{json}");
    } else {
        println!("{}", summary.table());
        let p = &result.plant_summary;
        println!(
            "plant: min clearance {:.3} m, stop {}, late replies {}",
            p.clearance_min_m,
            p.stop
                .as_ref()
                .map_or("none".to_string(), |s| s.to_string()),
            result.plant_node.server.late
        );
        if let Some(e) = &result.controller_error {
            println!("controller error: {e}");
        }
        println!("run folder: {}", folder.path().display());
    }
    match session_end_error(&scenario.name, &result, folder.path()) {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
