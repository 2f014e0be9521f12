//! The structured Riccati recursion against the LQ optimality conditions and the dense dynamics.

mod common;

use controller::dims::*;
use controller::qp::QpSolution;
use controller::riccati::{lq_stationarity_residual, HessianShift, Riccati, RowTerms};

#[test]
fn riccati_solves_unconstrained_lq_exactly() {
    let config = common::config_with_horizon(40);
    let qp = common::random_qp(&config, 11, 3.0);
    let n = qp.stages();
    let mut r = Riccati::new(n);
    r.factor(&qp, &HessianShift::zeros(n))
        .expect("positive definite");
    let mut sol = QpSolution::zeros(n);
    let zx = vec![StateVector::zeros(); n + 1];
    let zu = vec![InputVector::zeros(); n];
    r.solve(&qp, &zx, &zu, &mut sol.x, &mut sol.u);
    // Stationarity of the input gradients (adjoint recursion, independent of the factorisation):
    // zero up to rounding, relative to the gradient scale of the cost (≈ the linear terms).
    let scale = qp.cost.iter().map(|c| c.rv.amax()).fold(0.0, f64::max);
    let res = lq_stationarity_residual(&qp, &sol.x, &sol.u);
    assert!(
        res < 1e-9 * scale.max(1.0),
        "stationarity residual {res:e} (scale {scale:e})"
    );
    // The structured dynamics products equal the dense matrices.
    for k in [0, n / 2, n - 1] {
        let d = &qp.dynamics[k];
        let (a, b, c) = (d.a_dense(), d.b_dense(), d.c_dense());
        let x = sol.x[k];
        let u = sol.u[k];
        assert!((d.apply(&x, &u) - (a * x + b * u + c)).amax() < 1e-12);
        let w = sol.x[k + 1];
        assert!((d.at_mul(&w) - a.transpose() * w).amax() < 1e-12);
        assert!((d.bt_mul(&w) - b.transpose() * w).amax() < 1e-12);
        assert!((sol.x[k + 1] - (a * x + b * u + c)).amax() < 1e-12);
    }
}

#[test]
fn columns_in_one_sweep_are_the_homogeneous_solves_of_their_rows() {
    let config = common::config_with_horizon(40);
    let qp = common::random_qp(&config, 5, 3.0);
    let n = qp.stages();
    let mut r = Riccati::new(n);
    r.factor(&qp, &HessianShift::zeros(n))
        .expect("positive definite");
    let unit_x = |i: usize, a: f64| StateVector::from_fn(|j, _| if j == i { a } else { 0.0 });
    // A braking-like row (position and velocity of axis 3), a terminal state row and an input
    // row of stage 0.
    let rows = [
        RowTerms {
            stage: 7,
            lin_x: unit_x(3, 0.6) + unit_x(IV + 3, 0.8),
            lin_u: InputVector::zeros(),
        },
        RowTerms {
            stage: n,
            lin_x: unit_x(1, 1.0),
            lin_u: InputVector::zeros(),
        },
        RowTerms {
            stage: 0,
            lin_x: StateVector::zeros(),
            lin_u: InputVector::from_fn(|i, _| if i == 2 { 1.0 } else { 0.0 }),
        },
    ];
    let lin_x: Vec<StateVector> = (0..=n).map(|k| unit_x(k % NX, 0.1)).collect();
    let lin_u = vec![InputVector::repeat(0.05); n];
    let mut sol = QpSolution::zeros(n);
    let mut col_x = vec![vec![StateVector::zeros(); n + 1]; rows.len()];
    let mut col_u = vec![vec![InputVector::zeros(); n]; rows.len()];
    r.solve_with_columns(
        &qp,
        &lin_x,
        &lin_u,
        &mut sol.x,
        &mut sol.u,
        &rows,
        col_x.iter_mut(),
        col_u.iter_mut(),
    );
    // Bit for bit the separate solves.
    let mut alone = QpSolution::zeros(n);
    r.solve(&qp, &lin_x, &lin_u, &mut alone.x, &mut alone.u);
    assert_eq!((&sol.x, &sol.u), (&alone.x, &alone.u));
    for (j, row) in rows.iter().enumerate() {
        let mut x = vec![StateVector::zeros(); n + 1];
        let mut u = vec![InputVector::zeros(); n];
        r.solve_homogeneous(&qp, row, &mut x, &mut u);
        assert_eq!((&x, &u), (&col_x[j], &col_u[j]), "row {j}");
        // Independently: each column is stationary for the QP's Hessian with only the row's
        // terms as its linear terms, x_0 = 0 and no affine dynamics term (adjoint recursion).
        let mut h = qp.clone();
        h.x0 = StateVector::zeros();
        h.terminal_qv = StateVector::zeros();
        for c in h.cost.iter_mut() {
            c.qv = StateVector::zeros();
            c.rv = InputVector::zeros();
        }
        for d in h.dynamics.iter_mut() {
            d.c_om = OmVector::zeros();
        }
        if row.stage == n {
            h.terminal_qv = row.lin_x;
        } else {
            h.cost[row.stage].qv = row.lin_x;
            h.cost[row.stage].rv = row.lin_u;
        }
        let res = lq_stationarity_residual(&h, &col_x[j], &col_u[j]);
        let size = col_u[j].iter().map(|v| v.amax()).fold(0.0, f64::max);
        assert!(size > 1e-6, "row {j}: a column that moves nothing");
        assert!(res < 1e-9, "row {j}: stationarity residual {res:e}");
    }
}
