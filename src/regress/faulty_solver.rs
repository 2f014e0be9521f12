//! A QP solver that fails on chosen cycles: the real structured solver wrapped behind the
//! public [`controller::QpSolver`] trait, for the solver-fault scenarios. The controller's
//! fallback (shifted previous plan, then braking, DESIGN.md section 5) must keep the machine
//! inside its limits.

use std::ops::Range;
use std::time::Duration;

use controller::qp::{QpSolution, StageQp};
use controller::{Clock, QpSolver, SolveReport, SolveStatus};

/// Which solves fail and how: solve number k (0-based; the MPMCA solves once per cycle, so
/// k is the cycle) fails with `status` when it lies in `cycles`.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverFault {
    /// Solves that fail.
    pub cycles: Range<u64>,
    /// What they report: `OutOfTime` (budget exhausted, the result is discarded) or
    /// `NonFinite` (the solution is overwritten with NaN, as a numerical breakdown leaves it,
    /// so a controller that applied it anyway would command NaN).
    pub status: SolveStatus,
}

/// The wrapper.
pub struct FaultySolver {
    inner: Box<dyn QpSolver + Send>,
    faults: Vec<SolverFault>,
    solves: u64,
    injected: u64,
}

impl FaultySolver {
    /// Wraps `inner`; `faults` say which solves fail.
    pub fn new(inner: Box<dyn QpSolver + Send>, faults: Vec<SolverFault>) -> Self {
        Self {
            inner,
            faults,
            solves: 0,
            injected: 0,
        }
    }

    /// Faults injected so far.
    pub fn injected(&self) -> u64 {
        self.injected
    }
}

impl QpSolver for FaultySolver {
    fn name(&self) -> &'static str {
        "faulty"
    }

    fn solve(
        &mut self,
        qp: &StageQp,
        solution: &mut QpSolution,
        clock: &dyn Clock,
        budget: Option<Duration>,
    ) -> SolveReport {
        let k = self.solves;
        self.solves += 1;
        let fault = self.faults.iter().find(|f| f.cycles.contains(&k)).cloned();
        let Some(fault) = fault else {
            return self.inner.solve(qp, solution, clock, budget);
        };
        self.injected += 1;
        let mut report = match fault.status {
            // Out of time: the solver ran (its iterate is a plausible partial result) but the
            // budget ended first.
            SolveStatus::OutOfTime => self.inner.solve(qp, solution, clock, budget),
            _ => SolveReport {
                status: fault.status,
                iterations: 0,
                factorisations: 0,
                correction_columns: 0,
                solve_time: Duration::ZERO,
                primal_residual: f64::NAN,
                dual_residual: f64::NAN,
            },
        };
        report.status = fault.status;
        if fault.status == SolveStatus::NonFinite {
            for u in &mut solution.u {
                u.fill(f64::NAN);
            }
            for x in &mut solution.x {
                x.fill(f64::NAN);
            }
            report.primal_residual = f64::NAN;
            report.dual_residual = f64::NAN;
        }
        report
    }
}
