//! What a session writes into its run folder: `recording.csv` (one row per 12 ms cycle),
//! `summary.json` (eq. (27) J_y, eq. (28) e, eq. (29) D, RMS(f^e − f^m), solver-time
//! percentiles, plant and protocol figures), `recording.mcap` (the same signals, the robot's
//! frames and events, for Foxglove) and PNG plots like Fig. 14/15.

use anyhow::Context;

use crate::foxglove::write_session_mcap;
use crate::run_folder::{write_run_plots, RunFolder, RunInfo, Summary};
use crate::scenario::Scenario;
use crate::session::{SessionParts, SessionResult};

/// Version of the layout of `summary.json` (raised when a key changes meaning or goes away).
pub const SUMMARY_FORMAT_VERSION: u32 = 3;

fn run_info(scenario: &Scenario, result: &SessionResult) -> RunInfo {
    RunInfo {
        scenario: scenario.name.clone(),
        controller: scenario.controller_label().to_string(),
        prediction: scenario.prediction_label(),
        cycle_dt: scenario.prediction.dt,
        wall_time: result.wall_time_s,
        hover_score_start: crate::metrics::HOVER_SCORE_START_S,
    }
}

/// Writes `result` into `folder`: `recording.csv`, `recording.mcap`, `summary.json` (the
/// summary's metrics with the plant's and the protocol's figures, `controller_error` (null,
/// or the controller's error in words), [`SUMMARY_FORMAT_VERSION`] and the folder) and the plots (with the step budget of `scenario`'s clock mode); returns
/// the summary and the JSON text written.
pub fn write_outputs(
    folder: &RunFolder,
    scenario: &Scenario,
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
        "velocity_usage_max": crate::json_output::per_axis(&p.velocity_usage_max),
        "acceleration_usage_max": crate::json_output::per_axis(&p.acceleration_usage_max),
        "position_excess_max": crate::json_output::per_axis(&p.position_excess_max),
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
    let budget = SessionParts::from_scenario(scenario)?
        .step_budget()
        .map(|b| b.as_secs_f64());
    write_run_plots(folder.path(), &result.records, budget)?;
    Ok((summary, text))
}
