//! The one interface every QP solver implements, with an explicit status (STYLE.md item 7).

use std::time::Duration;

use crate::clock::Clock;
use crate::qp::{QpSolution, StageQp};

/// How a solve ended. Only `Converged` solutions may be applied.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SolveStatus {
    /// Primal and dual residuals below the tolerances.
    Converged,
    /// Iteration limit reached first.
    IterationLimit,
    /// Time budget exhausted first.
    OutOfTime,
    /// The problem has no feasible point (e.g. x_0 cannot stop inside its limits).
    Infeasible,
    /// A non-finite number appeared (bad data or numerical breakdown).
    NonFinite,
}

impl SolveStatus {
    /// The status as a word (snake case, as in recordings and JSON): `converged`,
    /// `iteration_limit`, `out_of_time`, `infeasible`, `non_finite`.
    pub fn name(self) -> &'static str {
        match self {
            SolveStatus::Converged => "converged",
            SolveStatus::IterationLimit => "iteration_limit",
            SolveStatus::OutOfTime => "out_of_time",
            SolveStatus::Infeasible => "infeasible",
            SolveStatus::NonFinite => "non_finite",
        }
    }
}

/// Outcome of one solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveReport {
    /// Status.
    pub status: SolveStatus,
    /// Iterations (ADMM iterations, or interior-point iterations).
    pub iterations: usize,
    /// Matrix factorisations performed.
    pub factorisations: usize,
    /// Low-rank correction columns computed (the ALM's homogeneous Riccati solves, one per
    /// changed row; 0 for solvers without them).
    pub correction_columns: usize,
    /// Wall time of the solve by the injected clock.
    pub solve_time: Duration,
    /// Final primal residual (∞-norm, constraint units).
    pub primal_residual: f64,
    /// Final dual residual (∞-norm, cost-gradient units); NaN when the solver did not compute
    /// it (the ALM checks it only when its last Newton steps used low-rank corrections).
    pub dual_residual: f64,
}

impl SolveReport {
    /// The report of a solve that has not produced anything yet: `NonFinite`, no iterations,
    /// NaN residuals (solvers fill it in as they go).
    pub fn unsolved() -> Self {
        Self {
            status: SolveStatus::NonFinite,
            iterations: 0,
            factorisations: 0,
            correction_columns: 0,
            solve_time: Duration::ZERO,
            primal_residual: f64::NAN,
            dual_residual: f64::NAN,
        }
    }
}

/// One solve in progress: its clock, start and budget, and the checks every structured solver
/// makes before it starts. [`SolveTimer::begin`] reads the clock once, rejects a solution sized
/// for another horizon or a QP with a non-finite entry (`NonFinite`), and replaces a non-finite
/// warm start by zeros; [`SolveTimer::finish`] stamps a report with its status and solve time.
pub struct SolveTimer<'c> {
    clock: &'c dyn Clock,
    start: Duration,
    budget: Option<Duration>,
}

impl<'c> SolveTimer<'c> {
    /// Starts the solve of `qp` into `solution` by `clock` within `budget` (None: no limit).
    /// `Err` holds the finished report of a solve that cannot start (status `NonFinite`).
    pub fn begin(
        qp: &StageQp,
        solution: &mut QpSolution,
        clock: &'c dyn Clock,
        budget: Option<Duration>,
    ) -> Result<Self, SolveReport> {
        let timer = Self {
            clock,
            start: clock.now(),
            budget,
        };
        let n = qp.stages();
        if solution.stages() != n || !qp.is_finite() {
            return Err(timer.finish(SolveReport::unsolved(), SolveStatus::NonFinite));
        }
        if !solution.is_finite() {
            *solution = QpSolution::zeros(n);
        }
        Ok(timer)
    }

    /// The solve's clock.
    pub fn clock(&self) -> &'c dyn Clock {
        self.clock
    }

    /// The clock reading at the start of the solve.
    pub fn start(&self) -> Duration {
        self.start
    }

    /// The wall-time budget of the solve (None: no limit).
    pub fn budget(&self) -> Option<Duration> {
        self.budget
    }

    /// Time since the start of the solve by the solve's clock (one reading).
    pub fn elapsed(&self) -> Duration {
        self.clock.now().saturating_sub(self.start)
    }

    /// `report` with `status` and the solve time up to now (one clock reading).
    pub fn finish(&self, mut report: SolveReport, status: SolveStatus) -> SolveReport {
        report.status = status;
        report.solve_time = self.elapsed();
        report
    }
}

/// A solver of its own (ALM, ADMM, Clarabel): it implements only the body of a solve, and
/// [`QpSolver::solve`] for it first runs [`SolveTimer::begin`], so every such solver checks its
/// input and times itself the same way. Wrappers that delegate implement [`QpSolver`] directly.
pub trait TimedQpSolver {
    /// Short name for reports.
    fn name(&self) -> &'static str;

    /// [`QpSolver::solve`] after the checks of [`SolveTimer::begin`]: `qp` and `sol` have the
    /// same number of stages, `qp` is finite and `sol` a finite warm start.
    fn solve_timed(&mut self, qp: &StageQp, sol: &mut QpSolution, t: &SolveTimer) -> SolveReport;
}

impl<S: TimedQpSolver> QpSolver for S {
    fn name(&self) -> &'static str {
        TimedQpSolver::name(self)
    }

    fn solve(
        &mut self,
        qp: &StageQp,
        solution: &mut QpSolution,
        clock: &dyn Clock,
        budget: Option<Duration>,
    ) -> SolveReport {
        match SolveTimer::begin(qp, solution, clock, budget) {
            Ok(timer) => self.solve_timed(qp, solution, &timer),
            Err(report) => report,
        }
    }
}

/// A QP solver for [`StageQp`].
pub trait QpSolver {
    /// Short name for reports.
    fn name(&self) -> &'static str;

    /// Solves `qp`. On entry `solution` holds the warm start (primal and duals; solvers that
    /// cannot warm start ignore it); on exit it holds the result, valid when the status is
    /// `Converged`. `budget` limits the wall time measured by `clock` (None: no limit).
    fn solve(
        &mut self,
        qp: &StageQp,
        solution: &mut QpSolution,
        clock: &dyn Clock,
        budget: Option<Duration>,
    ) -> SolveReport;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::ManualClock;

    #[test]
    fn a_solution_sized_for_another_horizon_ends_the_solve_as_non_finite_after_one_tick() {
        let qp = StageQp::zeros(3);
        let mut sol = QpSolution::zeros(4);
        let clock = ManualClock::new(Duration::from_millis(1));
        let report = match SolveTimer::begin(&qp, &mut sol, &clock, None) {
            Ok(_) => panic!("a 4-stage solution was accepted for a 3-stage QP"),
            Err(report) => report,
        };
        assert_eq!(report.status, SolveStatus::NonFinite);
        // Two readings of a 1 ms ticking clock: start at 0, finish at 1 ms.
        assert_eq!(report.solve_time, Duration::from_millis(1));
        assert_eq!(report.iterations, 0);
    }

    #[test]
    fn a_non_finite_warm_start_is_replaced_by_zeros() {
        let qp = StageQp::zeros(2);
        let mut sol = QpSolution::zeros(2);
        sol.u[1][3] = f64::NAN;
        let clock = ManualClock::new(Duration::from_millis(2));
        let timer =
            SolveTimer::begin(&qp, &mut sol, &clock, None).expect("a finite 2-stage QP starts");
        assert_eq!(sol.u[1][3], 0.0);
        assert!(sol.is_finite());
        assert_eq!(timer.start(), Duration::ZERO);
        // The second reading is one 2 ms tick after the start.
        let report = timer.finish(SolveReport::unsolved(), SolveStatus::Converged);
        assert_eq!(report.status, SolveStatus::Converged);
        assert_eq!(report.solve_time, Duration::from_millis(2));
    }
}
