//! The structured Riccati recursion against the LQ optimality conditions and the dense dynamics.

mod common;

use controller::dims::*;
use controller::qp::QpSolution;
use controller::riccati::{lq_stationarity_residual, HessianShift, Riccati};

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
