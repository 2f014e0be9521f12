//! `cuebench run`: the main job. Vehicle, controller and emulated plant in closed loop (three
//! nodes on loopback UDP, lockstep by default), written into a new run folder:
//! `recording.csv` (one row per 12 ms cycle), `summary.json` (eq. (27) J_y, eq. (28) e,
//! eq. (29) D, RMS(f^e − f^m), solver-time percentiles, plant and protocol figures),
//! `recording.mcap` (the same signals, the robot's frames and events, for Foxglove),
//! `scenario.toml` (the merged scenario) and PNG plots like Fig. 14/15. `--live` serves the
//! session to Foxglove while it runs.

use std::net::SocketAddr;
use std::path::PathBuf;

use anyhow::Context;
use cuebench::foxglove::{
    session_label, write_session_mcap, LiveView, PlantMessages, Producer, RecordMessages, Topic,
    LIVE_DEFAULT_ADDR,
};
use cuebench::run_folder::{utc_timestamp, write_run_plots, RunFolder, RunInfo, Summary};
use cuebench::scenario::limits::check_duration;
use cuebench::scenario::resolve;
use cuebench::session::{run_session_with_fault, SessionParts, SessionResult};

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
    let mut scenario = resolve(&args.scenario)?;
    let mut overrides = toml::Table::new();
    if let Some(d) = args.duration {
        check_duration(d).map_err(|m| anyhow::anyhow!("--duration-s {m}"))?;
        overrides.insert("duration".into(), toml::Value::Float(d));
    }
    if args.realtime {
        let mut clock = toml::Table::new();
        clock.insert("mode".into(), toml::Value::String("realtime".into()));
        overrides.insert("clock".into(), toml::Value::Table(clock));
    }
    if !overrides.is_empty() {
        // One layer for the command line, so the saved scenario.toml is what ran.
        scenario = scenario.with_layer("(command line)", overrides)?;
    }
    let folder = RunFolder::create(
        &args.out,
        &scenario.name,
        &utc_timestamp(std::time::SystemTime::now()),
    )?;
    folder.write_scenario(&scenario.merged_toml())?;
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
        Some(addr) => match start_live(addr, &scenario) {
            Ok(view) => Some(view),
            Err(e) => {
                let _ = std::fs::remove_dir_all(folder.path());
                return Err(e);
            }
        },
        None => None,
    };
    let result = run_session_with_fault(
        &scenario,
        Some(Box::new(move |n| {
            if n % 25 == 0 {
                progress_bar.set_position(n);
            }
        })),
        live.as_ref().map(|v| v.tap()),
        args.fault_controller_from_cycle,
    )
    .with_context(|| format!("session `{}`", scenario.name));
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
    let result = match result {
        Ok(r) => r,
        Err(e) => {
            // Nothing was recorded (the recording is written after the session): leave no
            // half-made run folder behind.
            let _ = std::fs::remove_dir_all(folder.path());
            return Err(e);
        }
    };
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
    if let Some(e) = &result.controller_error {
        anyhow::bail!(
            "session `{}`: the controller failed: {e} (the record up to it is in {})",
            scenario.name,
            folder.path().display()
        );
    }
    // A session that ended early did not run as asked: say why, and fail (the folder keeps
    // everything recorded up to the end).
    if let hil::runtime::MpmcaEnd::VehicleDead(_) = result.mpmca_end {
        anyhow::bail!(
            "session `{}` ended early: {} (run folder {})",
            scenario.name,
            result.mpmca_end,
            folder.path().display()
        );
    }
    if let Some(stop) = &result.plant_summary.stop {
        anyhow::bail!(
            "session `{}` ended in a plant safety stop ({stop}); its record is in {}",
            scenario.name,
            folder.path().display()
        );
    }
    Ok(())
}

/// Starts the live view of `scenario` at `addr` (every topic) and says where it is.
fn start_live(
    addr: SocketAddr,
    scenario: &cuebench::scenario::Scenario,
) -> anyhow::Result<LiveView> {
    let parts = SessionParts::from_scenario(scenario)?;
    let topics = Topic::of(&[
        Producer::Controller,
        Producer::Plant,
        Producer::Frames,
        Producer::Log,
    ]);
    let view = LiveView::start(
        addr,
        &topics,
        Some(RecordMessages::new(
            parts.cms.clone(),
            parts.plant.imu.offset_h,
            parts.cycle_s(),
            session_label(scenario),
        )),
        Some(PlantMessages::new(&parts.cms, None)),
        parts.measurement_lag_cycles(),
    )?;
    eprintln!(
        "live view: ws://{} (Foxglove: Open connection, Foxglove WebSocket)",
        view.local_addr()
    );
    Ok(view)
}

/// Version of the layout of `summary.json` (raised when a key changes meaning or goes away).
pub const SUMMARY_FORMAT_VERSION: u32 = 3;

fn run_info(scenario: &cuebench::scenario::Scenario, result: &SessionResult) -> RunInfo {
    RunInfo {
        scenario: scenario.name.clone(),
        controller: scenario.controller_label().to_string(),
        prediction: scenario.prediction_label(),
        cycle_dt: scenario.prediction.dt,
        wall_time: result.wall_time_s,
        hover_score_start: cuebench::metrics::HOVER_SCORE_START_S,
    }
}

/// Writes recording, summary and plots; returns the summary and its JSON (with the plant and
/// protocol figures).
pub fn write_outputs(
    folder: &RunFolder,
    scenario: &cuebench::scenario::Scenario,
    result: &SessionResult,
) -> anyhow::Result<(Summary, String)> {
    let mut writer = folder.recording()?;
    for r in &result.records {
        writer
            .write(r)
            .with_context(|| format!("writing {}", folder.file("recording.csv").display()))?;
    }
    writer.finish()?;
    write_session_mcap(folder.path(), scenario, result, &scenario.merged_toml())?;
    let summary = Summary::from_records(&result.records, &run_info(scenario, result));
    let mut json: serde_json::Value = serde_json::from_str(&summary.to_json())?;
    let p = &result.plant_summary;
    let node = &result.plant_node;
    json["plant"] = serde_json::json!({
        "clearance_min_m": p.clearance_min_m,
        "velocity_usage_max": cuebench::json_output::per_axis(&p.velocity_usage_max),
        "acceleration_usage_max": cuebench::json_output::per_axis(&p.acceleration_usage_max),
        "position_excess_max": cuebench::json_output::per_axis(&p.position_excess_max),
        "stop": p.stop.as_ref().map(|s| serde_json::json!({
            "cycle": s.cycle,
            "reason": s.reason.to_string(),
            "detail": s.reason,
        })),
    });
    json["protocol"] = serde_json::json!({
        "plant_cycles": node.cycles,
        "replies_fresh": node.server.fresh,
        "replies_late": node.server.late,
        "datagrams_foreign": node.server.foreign,
        "datagrams_undecodable": {
            "total": node.decode_errors.total(),
            "framing": node.decode_errors.framing,
            "syntax": node.decode_errors.syntax,
            "schema": node.decode_errors.schema,
            "bad_number": node.decode_errors.bad_number,
            "non_finite": node.decode_errors.non_finite,
            "out_of_range": node.decode_errors.out_of_range,
        },
        "replies_stale": node.server.stale,
        "cycle_jitter_us": node.jitter,
        "overruns": node.overruns,
        "measurement_lag_cycles": result.measurement_lag_cycles,
    });
    json["controller_error"] = serde_json::json!(result.controller_error);
    json["format_version"] = serde_json::json!(SUMMARY_FORMAT_VERSION);
    json["run_folder"] = serde_json::json!(folder.path().display().to_string());
    let text = serde_json::to_string_pretty(&json)?;
    std::fs::write(folder.file("summary.json"), &text)
        .with_context(|| format!("writing {}", folder.file("summary.json").display()))?;
    let budget = cuebench::session::SessionParts::from_scenario(scenario)?
        .step_budget()
        .map(|b| b.as_secs_f64());
    write_run_plots(folder.path(), &result.records, budget)?;
    Ok((summary, text))
}
