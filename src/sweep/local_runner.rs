//! `sweep run --all`: every incomplete point of a plan on worker threads of this machine,
//! through the same per-point code as a cluster job ([`run_point`]).

use std::sync::atomic::AtomicU64;
use std::sync::Arc;

use super::point_run::{run_point, PointOutcome};
use super::sweep_plan::Plan;
use crate::closed_loop_experiments::SharedProgress;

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
