//! The augmented Lagrangian solver under a time budget: its estimates of how long a
//! factorisation or a Newton step takes decide what still fits, and one slow measurement must
//! not forbid the work for good.

mod common;

use std::cell::Cell;
use std::time::Duration;

use controller::alm_solver::{AlmSettings, AlmSolver};
use controller::qp::QpSolution;
use controller::wall_time::WINDOW;
use controller::{Clock, QpSolver, SolveStatus};

/// A clock that advances by `tick` per reading, and by `slow` more while `slow_mode` is set
/// (a preempted process: every piece of work it times looks long).
struct PreemptedClock {
    now: Cell<Duration>,
    tick: Duration,
    slow: Duration,
    slow_mode: Cell<bool>,
}

impl Clock for PreemptedClock {
    fn now(&self) -> Duration {
        let t = self.now.get();
        let extra = if self.slow_mode.get() {
            self.slow
        } else {
            Duration::ZERO
        };
        self.now.set(t + self.tick + extra);
        t
    }
}

#[test]
fn one_preempted_solve_does_not_forbid_newton_steps_for_good() {
    let config = common::config_with_horizon(25);
    let qp = common::random_qp(&config, 3, 6.0);
    let n = qp.stages();
    let clock = PreemptedClock {
        now: Cell::new(Duration::ZERO),
        tick: Duration::from_micros(1),
        slow: Duration::from_millis(20),
        slow_mode: Cell::new(true),
    };
    // Room for a cold start on this QP (the default limits are for warm-started cycles).
    let settings = AlmSettings {
        max_iterations: 500,
        max_outer_iterations: 100,
        ..AlmSettings::default()
    };
    let mut solver = AlmSolver::new(settings, n);
    // An unbudgeted solve while preempted: every factorisation and Newton step measures about
    // 20 ms per clock reading, so the step estimate is far above the budget below.
    let mut sol = QpSolution::zeros(n);
    let first = solver.solve(&qp, &mut sol, &clock, None);
    assert_eq!(first.status, SolveStatus::Converged);
    assert!(first.iterations >= 2, "the QP should need Newton steps");
    clock.slow_mode.set(false);
    // Back at full speed, with a budget that fits the whole solve many times over (its clock
    // readings at 1 µs each stay far below 5 ms). A refused step is never measured, so only
    // the relaxation of the step estimate lets steps run again: 20 ms·(3/4)^k falls below the
    // budget after k = 5 refusals. The factorisation estimate needs no relaxation: the first
    // factorisation of every solve is measured, and the slow samples leave its window after
    // WINDOW − 1 fresh ones (the cold solve left 16 of them there). Once a step has run in a
    // solve, that solve's own measurement is its step estimate.
    let budget = Some(Duration::from_millis(5));
    let reports: Vec<_> = (0..30)
        .map(|_| {
            let mut sol = QpSolution::zeros(n);
            solver.solve(&qp, &mut sol, &clock, budget)
        })
        .collect();
    let first_step = reports.iter().position(|r| r.iterations > 0).unwrap();
    assert_eq!(first_step, 5, "{reports:?}");
    for r in &reports[..first_step] {
        assert_eq!(
            (r.status, r.iterations, r.factorisations),
            (SolveStatus::OutOfTime, 0, 1)
        );
    }
    let first_converged = reports
        .iter()
        .position(|r| r.status == SolveStatus::Converged)
        .unwrap_or_else(|| panic!("no budgeted solve converged: {reports:?}"));
    assert!(
        first_converged < WINDOW,
        "converged first at {first_converged}: {reports:?}"
    );
    // From then on every solve is the unbudgeted one: same steps, same factorisations.
    for r in &reports[first_converged..] {
        assert_eq!(r.status, SolveStatus::Converged, "{reports:?}");
        assert_eq!(
            (r.iterations, r.factorisations),
            (first.iterations, first.factorisations)
        );
    }
}
