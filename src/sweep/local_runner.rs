//! `sweep run --all`: every incomplete point of a plan on worker threads of this machine,
//! through the same per-point code as a cluster job ([`run_point`]).

use std::sync::atomic::AtomicU64;
use std::sync::Arc;

use super::point_run::{run_point, PointOutcome};
use super::sweep_plan::Plan;
use crate::closed_loop_experiments::{cycles_per_session, SharedProgress};

/// What a local run did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LocalRunSummary {
    /// Points run now.
    pub ran: usize,
    /// Points that were complete already.
    pub skipped: usize,
    /// Points that failed: index and error text.
    pub failed: Vec<(usize, String)>,
}

/// Runs every point of `plan` with `jobs` worker threads; a failing point does not stop the
/// others. `progress` gets the control cycles done over the points run.
pub fn run_all(plan: &Plan, jobs: usize, progress: Option<SharedProgress>) -> LocalRunSummary {
    let indices: Vec<usize> = (0..plan.len()).collect();
    let done = Arc::new(AtomicU64::new(0));
    let outcomes = crate::closed_loop_experiments::run_parallel(&indices, jobs, |&i| {
        let cb = crate::closed_loop_experiments::shared_session_progress(&done, progress.clone());
        run_point(plan, i, cb)
    });
    let mut s = LocalRunSummary::default();
    for (i, o) in outcomes.into_iter().enumerate() {
        match o {
            Ok(PointOutcome::Ran(_)) => s.ran += 1,
            Ok(PointOutcome::AlreadyComplete) => s.skipped += 1,
            Err(e) => s.failed.push((i, format!("{e:#}"))),
        }
    }
    s
}

impl LocalRunSummary {
    /// An error listing the failed points (`point I: error` a line), if any failed.
    pub fn failure(&self) -> Option<anyhow::Error> {
        if self.failed.is_empty() {
            return None;
        }
        let list: Vec<String> = self
            .failed
            .iter()
            .map(|(i, e)| format!("point {i}: {e}"))
            .collect();
        Some(anyhow::anyhow!(
            "{} point(s) failed:\n{}",
            self.failed.len(),
            list.join("\n")
        ))
    }
}

/// Control cycles of all of `plan`'s sessions (the points share the first point's duration
/// in a sweep); 0 for an empty plan.
pub fn total_cycles(plan: &Plan) -> anyhow::Result<u64> {
    let duration = plan
        .manifest
        .point
        .first()
        .map(|p| plan.scenario(p).map(|s| s.duration))
        .transpose()?
        .unwrap_or(0.0);
    Ok(plan.len() as u64 * cycles_per_session(duration))
}

/// Where a local run of a plan reports (the command line's progress bar).
pub trait LocalRunObserver {
    /// The run of `plan` with `jobs` at once starts: `total_cycles` ([`total_cycles`]) to go;
    /// the returned sink gets the cycles done.
    fn started(&mut self, plan: &Plan, total_cycles: u64, jobs: usize) -> Option<SharedProgress>;
    /// The run ended with `summary` (before a failure is returned).
    fn finished(&mut self, summary: &LocalRunSummary);
}

/// [`run_all`] reporting to `observer`, failing with [`LocalRunSummary::failure`] when a
/// point failed.
pub fn run_all_observed(
    plan: &Plan,
    jobs: usize,
    observer: &mut dyn LocalRunObserver,
) -> anyhow::Result<LocalRunSummary> {
    let total = total_cycles(plan)?;
    let progress = observer.started(plan, total, jobs);
    let s = run_all(plan, jobs, progress);
    observer.finished(&s);
    match s.failure() {
        Some(e) => Err(e),
        None => Ok(s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_points_are_listed_one_a_line() {
        let s = LocalRunSummary {
            ran: 1,
            skipped: 0,
            failed: vec![(2, "boom".into()), (5, "bad scenario".into())],
        };
        let e = s.failure().unwrap().to_string();
        assert_eq!(
            e,
            "2 point(s) failed:\npoint 2: boom\npoint 5: bad scenario"
        );
        assert!(LocalRunSummary::default().failure().is_none());
    }
}
