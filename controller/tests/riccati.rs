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

/// The minimiser of the dynamics-constrained LQ problem behind `qp` with the Hessian shifts
/// and extra linear terms of a Riccati solve, from its dense KKT system (nalgebra LU): the
/// variables z = [u_0, x_1, u_1, x_2, …, u_{N−1}, x_N] and the multipliers of
/// x_{k+1} − A_k x_k − B_k u_k = c_k. Returns (x, u) with x_0 = qp.x0.
fn dense_kkt_minimiser(
    qp: &controller::qp::StageQp,
    shift: &HessianShift,
    lin_x: &[StateVector],
    lin_u: &[InputVector],
) -> (Vec<StateVector>, Vec<InputVector>) {
    use nalgebra::{DMatrix, DVector};
    let n = qp.stages();
    let blk = NU + NX;
    let (nz, nc) = (n * blk, n * NX);
    let iu = |k: usize| k * blk;
    let ix = |k: usize| (k - 1) * blk + NU; // x_k, k ≥ 1
    let mut kkt = DMatrix::<f64>::zeros(nz + nc, nz + nc);
    let mut rhs = DVector::<f64>::zeros(nz + nc);
    // Q̃_k: the QP's Q_k (terminal Q_N at k = N) + diag(x shift) + Σ_j w_j g_j g_j'.
    let q_shifted = |k: usize| {
        let mut q = if k == n { qp.terminal_q } else { qp.cost[k].q };
        for i in 0..NX {
            q[(i, i)] += shift.x_diag[k][i];
        }
        for (row, &w) in qp.state[k].brake.iter().zip(shift.brake_weight[k].iter()) {
            let mut g = StateVector::zeros();
            g[row.axis] = row.coef_q;
            g[IV + row.axis] = row.coef_v;
            q += w * g * g.transpose();
        }
        q
    };
    for k in 0..n {
        let c = &qp.cost[k];
        let mut r = c.r;
        for i in 0..NU {
            r[(i, i)] += shift.u_diag[k][i];
        }
        kkt.view_mut((iu(k), iu(k)), (NU, NU)).copy_from(&r);
        let mut gu = c.rv + lin_u[k];
        if k == 0 {
            gu += c.s.transpose() * qp.x0;
        } else {
            kkt.view_mut((ix(k), ix(k)), (NX, NX))
                .copy_from(&q_shifted(k));
            kkt.view_mut((ix(k), iu(k)), (NX, NU)).copy_from(&c.s);
            kkt.view_mut((iu(k), ix(k)), (NU, NX))
                .copy_from(&c.s.transpose());
            rhs.rows_mut(ix(k), NX).copy_from(&-(c.qv + lin_x[k]));
        }
        rhs.rows_mut(iu(k), NU).copy_from(&-gu);
    }
    kkt.view_mut((ix(n), ix(n)), (NX, NX))
        .copy_from(&q_shifted(n));
    rhs.rows_mut(ix(n), NX)
        .copy_from(&-(qp.terminal_qv + lin_x[n]));
    for k in 0..n {
        let d = &qp.dynamics[k];
        let (a, b) = (d.a_dense(), d.b_dense());
        let row = nz + k * NX;
        let mut con = DMatrix::<f64>::zeros(NX, nz);
        con.view_mut((0, ix(k + 1)), (NX, NX))
            .copy_from(&StateMatrix::identity());
        con.view_mut((0, iu(k)), (NX, NU)).copy_from(&-b);
        let mut b_k = d.c_dense();
        if k == 0 {
            b_k += a * qp.x0;
        } else {
            con.view_mut((0, ix(k)), (NX, NX)).copy_from(&-a);
        }
        kkt.view_mut((row, 0), (NX, nz)).copy_from(&con);
        kkt.view_mut((0, row), (nz, NX)).copy_from(&con.transpose());
        rhs.rows_mut(row, NX).copy_from(&b_k);
    }
    let z = kkt.lu().solve(&rhs).expect("the KKT matrix is regular");
    let mut x = vec![qp.x0; n + 1];
    let mut u = vec![InputVector::zeros(); n];
    for k in 0..n {
        u[k] = InputVector::from_fn(|i, _| z[iu(k) + i]);
        x[k + 1] = StateVector::from_fn(|i, _| z[ix(k + 1) + i]);
    }
    (x, u)
}

#[test]
fn factor_and_solve_match_the_dense_kkt_solution_with_shifts_and_brake_rows() {
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};
    let config = common::config_with_horizon(6);
    let qp = common::random_qp(&config, 5, 2.0);
    let n = qp.stages();
    let mut rng = StdRng::seed_from_u64(17);
    let mut shift = HessianShift::zeros(n);
    for k in 0..=n {
        shift.x_diag[k] = StateVector::from_fn(|_, _| rng.random::<f64>());
        // A handful of weighted braking rows per state (rows with nonzero coefficients).
        for j in 0..NB {
            let row = &qp.state[k].brake[j];
            if (row.coef_q != 0.0 || row.coef_v != 0.0) && rng.random::<f64>() < 0.1 {
                shift.brake_weight[k][j] = 10.0 * rng.random::<f64>();
            }
        }
    }
    let weighted = shift
        .brake_weight
        .iter()
        .flat_map(|w| w.iter())
        .filter(|w| **w != 0.0);
    assert!(
        weighted.count() >= 5,
        "the test must exercise the braking rows"
    );
    for k in 0..n {
        shift.u_diag[k] = InputVector::from_fn(|_, _| rng.random::<f64>());
    }
    let lin_x: Vec<_> = (0..=n)
        .map(|_| StateVector::from_fn(|_, _| rng.random::<f64>() - 0.5))
        .collect();
    let lin_u: Vec<_> = (0..n)
        .map(|_| InputVector::from_fn(|_, _| rng.random::<f64>() - 0.5))
        .collect();
    let (xd, ud) = dense_kkt_minimiser(&qp, &shift, &lin_x, &lin_u);
    let scale_x = xd.iter().map(|v| v.amax()).fold(0.0, f64::max);
    let scale_u = ud.iter().map(|v| v.amax()).fold(0.0, f64::max);
    assert!(scale_x > 1e-3 && scale_u > 1e-3);
    let mut r = Riccati::new(n);
    let mut x = vec![StateVector::zeros(); n + 1];
    let mut u = vec![InputVector::zeros(); n];
    for (path, portable) in [("dispatched", false), ("portable", true)] {
        if portable {
            r.factor_portable(&qp, &shift)
        } else {
            r.factor(&qp, &shift)
        }
        .expect("positive definite");
        r.solve(&qp, &lin_x, &lin_u, &mut x, &mut u);
        let ex = (0..=n).map(|k| (x[k] - xd[k]).amax()).fold(0.0, f64::max) / scale_x;
        let eu = (0..n).map(|k| (u[k] - ud[k]).amax()).fold(0.0, f64::max) / scale_u;
        println!("{path}: relative error x {ex:.2e}, u {eu:.2e}");
        assert!(ex < 1e-12 && eu < 1e-12, "{path}: ex {ex:e} eu {eu:e}");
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
        &qp, &lin_x, &lin_u, &mut sol.x, &mut sol.u, &rows, &mut col_x, &mut col_u,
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
