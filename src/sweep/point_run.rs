//! One sweep point as a job: runs its scenario in lockstep and writes `results/<id>/`
//! (`result.toml`: the figures merge reads, `summary.json`, `scenario.toml`) atomically: the
//! folder is written under a temporary name and renamed when complete, so a killed job leaves
//! no half result and a point whose folder exists is complete. A rerun skips it.

use std::io::Write;
use std::path::Path;

use super::sweep_plan::{ManifestPoint, Plan};
use crate::closed_loop_experiments::{figures_of, SessionFigures};
use crate::session::{run_session, Progress};

/// The figures file in a point's result folder.
pub const RESULT_FILE: &str = "result.toml";

/// What `run_point` did.
#[derive(Debug, Clone, PartialEq)]
pub enum PointOutcome {
    /// The session ran; its figures.
    Ran(Box<SessionFigures>),
    /// The point was complete already (before, or finished by another job meanwhile).
    AlreadyComplete,
}

/// Runs point `index` of `plan` unless it is complete.
pub fn run_point(
    plan: &Plan,
    index: usize,
    progress: Option<Progress>,
) -> anyhow::Result<PointOutcome> {
    let p = plan.point(index)?;
    let done = plan.result_dir(p);
    if done.exists() {
        return Ok(PointOutcome::AlreadyComplete);
    }
    let scenario = plan.scenario(p)?;
    let r = run_session(&scenario, progress)
        .map_err(|e| e.context(format!("sweep point {} ({})", p.index, p.id)))?;
    let (figures, summary) = figures_of(&scenario, plan.manifest.hover_score_start, &r);
    let results = plan.dir.join("results");
    std::fs::create_dir_all(&results)
        .map_err(|e| anyhow::anyhow!("creating {}: {e}", results.display()))?;
    let tmp = results.join(format!(
        ".{}.tmp-{}-{}",
        p.id,
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ));
    let written = write_result_dir(
        &tmp,
        &plan.manifest.axes,
        p,
        &figures,
        &summary.to_json(),
        &scenario.merged_toml(),
    );
    if let Err(e) = written {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    match std::fs::rename(&tmp, &done) {
        Ok(()) => Ok(PointOutcome::Ran(Box::new(figures))),
        Err(_) if done.exists() => {
            // Another job of the same point finished first; its result stands.
            let _ = std::fs::remove_dir_all(&tmp);
            Ok(PointOutcome::AlreadyComplete)
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            Err(anyhow::anyhow!(
                "moving {} to {}: {e}",
                tmp.display(),
                done.display()
            ))
        }
    }
}

fn write_result_dir(
    dir: &Path,
    axes: &[String],
    p: &ManifestPoint,
    figures: &SessionFigures,
    summary_json: &str,
    scenario_toml: &str,
) -> anyhow::Result<()> {
    std::fs::create_dir(dir).map_err(|e| anyhow::anyhow!("creating {}: {e}", dir.display()))?;
    let result = format!(
        "# Sweep point {} ({}); written by `cuebench sweep run`.\n{}",
        p.index,
        super::sweep_plan::coords_text(axes, &p.coords),
        toml::to_string(figures)?
    );
    for (name, text) in [
        (RESULT_FILE, result.as_str()),
        ("summary.json", summary_json),
        ("scenario.toml", scenario_toml),
    ] {
        let path = dir.join(name);
        let mut f = std::fs::File::create(&path)
            .map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
        f.write_all(text.as_bytes())
            .and_then(|_| f.sync_all())
            .map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
    }
    Ok(())
}

/// The figures of a complete point, `None` if it is not complete; a result folder that does
/// not parse is an error naming the file.
pub fn read_result(plan: &Plan, p: &ManifestPoint) -> anyhow::Result<Option<SessionFigures>> {
    let dir = plan.result_dir(p);
    if !dir.exists() {
        return Ok(None);
    }
    let file = dir.join(RESULT_FILE);
    let text = std::fs::read_to_string(&file)
        .map_err(|e| anyhow::anyhow!("reading {}: {e}", file.display()))?;
    let f: SessionFigures = toml::from_str(&text)
        .map_err(|e| anyhow::anyhow!("{}: {}", file.display(), e.to_string().trim_end()))?;
    Ok(Some(f))
}
