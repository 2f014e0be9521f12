//! The structured ADMM/Riccati solver against the Clarabel reference on the same QPs.

mod common;

use std::time::Duration;

use controller::admm_solver::{AdmmSettings, AdmmSolver};
use controller::clarabel_solver::{ClarabelSettings, ClarabelSolver};
use controller::qp::QpSolution;
use controller::{ManualClock, QpSolver, SolveStatus};

#[test]
fn admm_matches_clarabel_on_random_qps() {
    let clock = ManualClock::new(Duration::ZERO);
    let config = common::config_with_horizon(25);
    for seed in 0..8 {
        let qp = common::random_qp(&config, seed, 6.0);
        let n = qp.stages();
        let mut reference = QpSolution::zeros(n);
        let rep_c = ClarabelSolver::new(ClarabelSettings {
            tolerance: 1e-12,
            max_iterations: 400,
        })
        .solve(&qp, &mut reference, &clock, None);
        assert_eq!(rep_c.status, SolveStatus::Converged);
        let mut sol = QpSolution::zeros(n);
        let mut admm = AdmmSolver::new(AdmmSettings::precise(), n);
        let rep = admm.solve(&qp, &mut sol, &clock, None);
        let (eu, ex) = common::relative_errors(&sol, &reference);
        let active = reference
            .dual_u
            .iter()
            .flat_map(|d| d.iter())
            .filter(|v| v.abs() > 1e-9)
            .count()
            + reference
                .dual_x
                .iter()
                .flat_map(|d| d.iter())
                .filter(|v| v.abs() > 1e-9)
                .count()
            + reference
                .dual_brake
                .iter()
                .flat_map(|d| d.iter())
                .filter(|v| v.abs() > 1e-9)
                .count();
        println!(
            "seed {seed}: admm {:?} it {} fact {} | clarabel it {} | eu {eu:.2e} ex {ex:.2e} active {active} viol {:.2e} J {:.9e} {:.9e}",
            rep.status, rep.iterations, rep.factorisations, rep_c.iterations,
            qp.max_violation(&sol), qp.objective(&sol), qp.objective(&reference)
        );
        assert_eq!(rep.status, SolveStatus::Converged);
        assert!(eu < 1e-6 && ex < 1e-6, "seed {seed}: eu {eu:e} ex {ex:e}");
        assert!(
            active > 0,
            "seed {seed}: no active constraint, the test would be weak"
        );
    }
}
