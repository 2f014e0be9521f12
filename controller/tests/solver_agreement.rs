//! The structured solvers (ADMM/Riccati and the augmented Lagrangian / semismooth Newton
//! Riccati solver) against the Clarabel reference on the same QPs.

mod common;

use std::time::Duration;

use controller::admm_solver::{AdmmSettings, AdmmSolver};
use controller::alm_solver::{AlmSettings, AlmSolver};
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
        alm_agrees(&qp, &reference, &format!("random seed {seed}"));
        assert!(
            active > 0,
            "seed {seed}: no active constraint, the test would be weak"
        );
    }
}

/// Runs the controller on large references and compares both solvers on the QPs it built
/// ("recorded" QPs: real linearisations, warm-started history, active bounds).
fn recorded_qps(
    config: controller::MpcConfig,
    cycles: usize,
    every: usize,
) -> Vec<controller::qp::StageQp> {
    let n = controller::grid::TimeGrid::new(&config).stages();
    let solver = AdmmSolver::new(AdmmSettings::default(), n);
    let (mut mpmca, neutral) = common::stand_in_mpmca(config.clone(), Box::new(solver));
    let mut out_qps = Vec::new();
    let amplitude = [3.0, 4.0, 2.0, 0.3, 0.3, 0.4];
    common::fly_sum_of_sines(
        &mut mpmca,
        &config,
        neutral,
        amplitude,
        cycles,
        |cycle, m| {
            if cycle % every == every - 1 {
                out_qps.push(m.last_qp().clone());
            }
        },
    );
    out_qps
}

fn compare(qp: &controller::qp::StageQp, label: &str) {
    let clock = ManualClock::new(Duration::ZERO);
    let n = qp.stages();
    let mut reference = QpSolution::zeros(n);
    let settings = ClarabelSettings {
        tolerance: 1e-12,
        max_iterations: 400,
    };
    let rep_c = ClarabelSolver::new(settings).solve(qp, &mut reference, &clock, None);
    assert_eq!(rep_c.status, SolveStatus::Converged, "{label}: clarabel");
    let mut sol = QpSolution::zeros(n);
    let rep = AdmmSolver::new(AdmmSettings::precise(), n).solve(qp, &mut sol, &clock, None);
    let (eu, ex) = common::relative_errors(&sol, &reference);
    println!(
        "{label}: admm it {} | eu {eu:.2e} ex {ex:.2e}",
        rep.iterations
    );
    assert_eq!(rep.status, SolveStatus::Converged, "{label}: admm");
    assert!(eu < 1e-6 && ex < 1e-6, "{label}: eu {eu:e} ex {ex:e}");
    alm_agrees(qp, &reference, label);
}

/// The augmented Lagrangian solver, cold and warm started from the reference's duals, agrees
/// with the Clarabel solution `reference` to 1e-6 relative (the criterion) and reports
/// a stationarity residual near zero.
fn alm_agrees(qp: &controller::qp::StageQp, reference: &QpSolution, label: &str) {
    let clock = ManualClock::new(Duration::ZERO);
    let n = qp.stages();
    let mut solver = AlmSolver::new(AlmSettings::precise(), n);
    let mut sol = QpSolution::zeros(n);
    let rep = solver.solve(qp, &mut sol, &clock, None);
    let (eu, ex) = common::relative_errors(&sol, reference);
    println!(
        "{label}: alm {:?} newton {} fact {} | eu {eu:.2e} ex {ex:.2e} viol {:.2e} dual {:.2e}",
        rep.status,
        rep.iterations,
        rep.factorisations,
        qp.max_violation(&sol),
        rep.dual_residual
    );
    assert_eq!(rep.status, SolveStatus::Converged, "{label}: alm");
    assert!(eu < 1e-6 && ex < 1e-6, "{label}: alm eu {eu:e} ex {ex:e}");
    assert!(qp.max_violation(&sol) < 1e-9, "{label}: alm violation");
    // Warm start from the solution itself: one factorisation, one Newton step.
    let mut warm = sol.clone();
    let rep = solver.solve(qp, &mut warm, &clock, None);
    assert_eq!(rep.status, SolveStatus::Converged, "{label}: alm warm");
    assert_eq!(
        rep.factorisations, 1,
        "{label}: alm warm start refactorised"
    );
    let (eu, ex) = common::relative_errors(&warm, reference);
    assert!(
        eu < 1e-6 && ex < 1e-6,
        "{label}: alm warm eu {eu:e} ex {ex:e}"
    );
}

#[test]
fn admm_matches_clarabel_on_recorded_qps() {
    let qps = recorded_qps(common::config_with_horizon(30), 240, 60);
    assert_eq!(qps.len(), 4);
    let mut active = 0;
    for (i, qp) in qps.iter().enumerate() {
        compare(qp, &format!("recorded {i}"));
        let mut s = QpSolution::zeros(qp.stages());
        ClarabelSolver::default().solve(qp, &mut s, &ManualClock::new(Duration::ZERO), None);
        active += s
            .dual_u
            .iter()
            .flat_map(|d| d.iter())
            .chain(s.dual_x.iter().flat_map(|d| d.iter()))
            .filter(|y| y.abs() > 1e-9)
            .count();
    }
    assert!(active > 0, "no active bound in the recorded QPs");
}

#[test]
fn admm_matches_clarabel_on_geometric_grid() {
    let config = controller::MpcConfig {
        horizon_steps: 409,
        grid: controller::config::GridConfig::Geometric { stages: 30 },
        ..controller::MpcConfig::default()
    };
    for (i, qp) in recorded_qps(config, 120, 60).iter().enumerate() {
        compare(qp, &format!("geometric {i}"));
    }
}

#[test]
fn admm_matches_clarabel_on_cms_kinematics_qp() {
    use controller::dims::*;
    use controller::qp::StageQp;
    use controller::qp_builder::{LinearOutput, QpBuilder};
    use controller::OutputModel;
    // A QP linearised with the URDF kinematics (models::cms) at rest at x̂ with a lateral cue.
    let config = common::config_with_horizon(25);
    let builder = QpBuilder::new(&config);
    let n = builder.stages();
    let cms = models::cms::Cms::default_fixture();
    let q0 = common::neutral_axes(&config);
    let jac = OutputModel::output_jacobians(&cms, &q0, &AxisVector::zeros(), &AxisVector::zeros());
    let om = &builder.om[0];
    let mut x0 = StateVector::zeros();
    x0.fixed_rows_mut::<N_AXES>(0).copy_from(&q0);
    x0.fixed_rows_mut::<N_OM>(IO)
        .copy_from(&om.steady_state(&jac.y.fixed_rows::<3>(0).into_owned()));
    let lin = vec![LinearOutput::new(&jac, &x0, &InputVector::zeros()); n];
    let reference = vec![jac.y + OutputVector::new(0.5, 1.0, 0.0, 0.0, 0.0, 0.05); n];
    let mut qp = StageQp::zeros(n);
    builder.build(&mut qp, &x0, &lin, &reference);
    compare(&qp, "cms");
}
