//! The sweep path from a spec on one machine, as the experiment commands of Experiments II and
//! III run it: plan (checked against the report's layout) → run every point locally → merge
//! into the report, in a new run folder.

use std::path::Path;

use super::local_runner::{run_all_observed, LocalRunObserver};
use super::sweep_merge::{check_layout, merge, MergeOutcome};
use super::sweep_plan::{write_plan, Plan};
use super::sweep_spec::SweepSpec;
use crate::run_folder::{utc_timestamp, RunFolder};

/// Writes the plan of `spec` into `dir` ([`write_plan`]) and checks its points fit the report
/// the spec names ([`check_layout`]).
pub fn plan_sweep(spec: &SweepSpec, dir: &Path) -> anyhow::Result<Plan> {
    let plan = write_plan(spec, dir)?;
    check_layout(&plan)?;
    Ok(plan)
}

/// Plans `spec` into `folder/sweep`, runs every point with `jobs` at once (reporting to
/// `observer`) and merges the report into `folder`; an error if a point failed or is missing.
pub fn plan_run_merge(
    spec: &SweepSpec,
    folder: &Path,
    jobs: usize,
    observer: &mut dyn LocalRunObserver,
) -> anyhow::Result<MergeOutcome> {
    let plan = plan_sweep(spec, &folder.join("sweep"))?;
    run_all_observed(&plan, jobs, observer)?;
    let o = merge(&plan, folder)?;
    if !o.missing.is_empty() {
        anyhow::bail!("{} point(s) missing after the run", o.missing.len());
    }
    Ok(o)
}

/// An experiment command's body: a new run folder `<out>/<name>-<UTC now>` and
/// [`plan_run_merge`] in it; returns the folder and the report.
pub fn run_experiment_sweep(
    spec: &SweepSpec,
    out: &Path,
    name: &str,
    jobs: usize,
    observer: &mut dyn LocalRunObserver,
) -> anyhow::Result<(RunFolder, MergeOutcome)> {
    let folder = RunFolder::create(out, name, &utc_timestamp(std::time::SystemTime::now()))?;
    let o = plan_run_merge(spec, folder.path(), jobs, observer)?;
    Ok((folder, o))
}
