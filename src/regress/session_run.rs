//! Nominal regression scenarios: `session::run_session` (three nodes on loopback UDP,
//! lockstep), the recording written and read back, figures from the plant's reports and the
//! controller's records.

use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use anyhow::Context;

use super::figure::{Figure, Tolerance};
use super::pair_run::session_info;
use super::plant_evidence::{recording_evidence, PlantEvidence};
use super::recording_check::check_recording;
use super::recording_server::Tick;
use super::regress_scenario::Expectation;
use super::scenario_run::{expectation_checks, status_counts, ExpectationInput, ScenarioRun};
use crate::run_folder::{RecordingWriter, Summary};
use crate::scenario::Scenario;
use crate::session::{run_session, SessionParts};

/// Runs `scenario` closed loop; the recording goes into `dir/recording.csv` and
/// `dir/recording.mcap`.
pub fn run_nominal(
    scenario: &Scenario,
    expect: &Expectation,
    dir: &Path,
    tick: Tick,
) -> anyhow::Result<ScenarioRun> {
    let parts = SessionParts::from_scenario(scenario)?;
    let dt = parts.mpc.cycle_time;
    let done = Arc::new(AtomicU64::new(0));
    let progress = Box::new(move |n: u64| {
        let before = done.swap(n, Ordering::Relaxed);
        if n > before {
            tick(n - before);
        }
    });
    let result = run_session(scenario, Some(progress))?;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join("recording.csv");
    let file =
        std::fs::File::create(&path).with_context(|| format!("creating {}", path.display()))?;
    let mut writer = RecordingWriter::new(std::io::BufWriter::new(file))?;
    for r in &result.records {
        writer
            .write(r)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    writer
        .finish()
        .with_context(|| format!("writing {}", path.display()))?;
    // The same session for Foxglove, as a `cuebench run` folder has it.
    crate::foxglove::write_session_mcap(dir, scenario, &result, &scenario.merged_toml())?;

    let evidence = PlantEvidence {
        reports: &result.plant_reports,
        summary: &result.plant_summary,
        limits: parts.cms.limits(),
        missing_cycles_max: parts.plant.safety.missing_cycles_max,
        cycle_s: dt,
        known_issue: expect.known_issue.as_ref(),
    };
    let statuses = status_counts(&result.records);
    let summary = Summary::from_records(&result.records, &session_info(scenario, dt));
    let node = &result.plant_node;
    let mut run = ScenarioRun::default();
    run.figures.push(Figure::count("cycles_run", node.cycles));
    run.figures
        .push(Figure::count("cycles_late", node.server.late));
    run.figures.extend(evidence.figures());
    // The controller records every state it answers: one per cycle plus the last state the
    // plant sends, marked ended.
    let (f, c) = recording_evidence(
        "controller",
        &check_recording(&path),
        node.server.states_sent,
    );
    run.figures.extend(f);
    run.checks.push(c);
    let rms = &summary.rms_expected_minus_measured;
    for (name, v, unit) in [
        ("cueing_cost_j_y", summary.cueing_cost_j_y, "1"),
        ("rms_fe_fm_x", rms.x, "m/s2"),
        ("rms_fe_fm_y", rms.y, "m/s2"),
        ("rms_fe_fm_z", rms.z, "m/s2"),
    ] {
        run.figures
            .push(Figure::measure(name, v, unit, Tolerance::SOLVER));
    }
    for (status, n) in &statuses {
        run.figures
            .push(Figure::count(&format!("controller_cycles_{status}"), *n));
    }
    run.checks.extend(evidence.checks());
    run.checks.extend(expectation_checks(
        expect,
        &ExpectationInput {
            summary: &result.plant_summary,
            late: node.server.late,
            foreign: node.server.foreign,
            statuses: &statuses,
        },
    ));
    Ok(run)
}
