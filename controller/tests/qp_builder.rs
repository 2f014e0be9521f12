//! The QP builder's stage costs against the textbook products of eq. (8) with the OM output
//! (14): Q = Cy'W Cy + Wx, S = Cy'W Dy, R = Dy'W Dy + Wu, q = Cy'W(ey − ŷ) − Wx x̂,
//! r = Dy'W(ey − ŷ), with W = 2·(grid weight)·Wy, computed here with nalgebra's products
//! (the builder forms them as row axpys of W^½·Cy).

mod common;

use controller::dims::*;
use controller::qp::StageQp;
use controller::qp_builder::QpBuilder;

fn max_abs<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> f64 {
    m.amax()
}

#[test]
fn stage_costs_are_the_weighted_output_products_of_eq_8() {
    let config = common::config_with_horizon(40);
    let builder = QpBuilder::new(&config);
    let w = &config.weights;
    for seed in 0..3 {
        let p = common::random_problem(&config, seed, 3.0);
        let n = p.lin.len();
        let mut qp = StageQp::zeros(n);
        builder.build(&mut qp, &p.x0, &p.lin, &p.reference);
        for k in 0..n {
            let (cy, dy, ey) = builder.om_output(k, &p.lin[k]);
            let w2 = 2.0 * builder.grid.weight[k];
            let wy = OutputVector::from_fn(|j, _| w2 * w.output[j] * w.output[j]);
            let wm = nalgebra::SMatrix::<f64, NY, NY>::from_diagonal(&wy);
            let mut q = cy.transpose() * wm * cy;
            let mut qv = cy.transpose() * wm * (ey - p.reference[k]);
            for i in 0..2 * N_AXES {
                let wx = w2 * w.state[i] * w.state[i];
                q[(i, i)] += wx;
                qv[i] -= wx * config.neutral[i];
            }
            let s = cy.transpose() * wm * dy;
            let mut r = dy.transpose() * wm * dy;
            for i in 0..NU {
                r[(i, i)] += w2 * w.input[i] * w.input[i];
            }
            let rv = dy.transpose() * wm * (ey - p.reference[k]);
            let c = &qp.cost[k];
            let close = |got: f64, want: f64, scale: f64| (got - want).abs() <= 1e-12 * scale;
            for (name, got, want, scale) in [
                ("Q", max_abs(&(c.q - q)), 0.0, max_abs(&q)),
                ("S", max_abs(&(c.s - s)), 0.0, max_abs(&s)),
                ("R", max_abs(&(c.r - r)), 0.0, max_abs(&r)),
                ("q", max_abs(&(c.qv - qv)), 0.0, max_abs(&qv)),
                ("r", max_abs(&(c.rv - rv)), 0.0, max_abs(&rv)),
            ] {
                assert!(
                    close(got, want, scale.max(1e-300)),
                    "seed {seed} stage {k}: {name} differs by {got:e} (scale {scale:e})"
                );
            }
            // The row products make Q and R exactly symmetric.
            assert_eq!(c.q, c.q.transpose(), "seed {seed} stage {k}");
            assert_eq!(c.r, c.r.transpose(), "seed {seed} stage {k}");
        }
    }
}

#[test]
fn linearisation_damping_adds_the_weighted_input_deviation_to_the_objective() {
    // Expected value by hand: the damping adds Σ_k w_k·ε·(‖u_k − ū_k‖² − ‖ū_k‖²) to the
    // objective (the constant w_k·ε·‖ū_k‖² is not part of a QP's objective), so the difference
    // of the two objectives at a point is that sum; at u = ū it is −Σ w_k·ε·‖ū_k‖².
    let config = common::config_with_horizon(30);
    let builder = QpBuilder::new(&config);
    let p = common::random_problem(&config, 7, 3.0);
    let n = p.lin.len();
    let mut plain = StageQp::zeros(n);
    builder.build(&mut plain, &p.x0, &p.lin, &p.reference);
    let u_lin: Vec<InputVector> = (0..n)
        .map(|k| InputVector::from_fn(|i, _| ((k * 7 + i * 3) % 11) as f64 * 0.3 - 1.5))
        .collect();
    let eps = 0.2;
    let mut damped = plain.clone();
    builder.damp_linearisation(&mut damped, &u_lin, eps);
    let mut sol = controller::qp::QpSolution::zeros(n);
    for k in 0..n {
        sol.u[k] = InputVector::from_fn(|i, _| ((k * 5 + i) % 13) as f64 * 0.25 - 1.0);
        sol.x[k + 1] = StateVector::from_fn(|i, _| ((k + i) % 5) as f64 * 0.1);
    }
    let expected: f64 = (0..n)
        .map(|k| {
            builder.grid.weight[k]
                * eps
                * ((sol.u[k] - u_lin[k]).norm_squared() - u_lin[k].norm_squared())
        })
        .sum();
    let got = damped.objective(&sol) - plain.objective(&sol);
    assert!(
        (got - expected).abs() <= 1e-10 * expected.abs().max(1.0),
        "objective difference {got} against Σ w_k·ε·(‖u−ū‖² − ‖ū‖²) = {expected}"
    );
    // Only R's diagonal and r change.
    for k in 0..n {
        assert_eq!(damped.cost[k].q, plain.cost[k].q);
        assert_eq!(damped.cost[k].s, plain.cost[k].s);
        let dr = damped.cost[k].r - plain.cost[k].r;
        assert_eq!(dr, dr.transpose());
        assert!((dr[(0, 1)]).abs() == 0.0, "stage {k}: off-diagonal change");
    }
}

#[test]
fn the_cost_factor_gives_each_stages_curvature_as_the_dense_hessian_does() {
    // The factored Hessian (Z, V and the diagonals) must describe the same Q, S and R, also
    // after the linearisation damping: d'Hd from the dense matrices against the factor's for
    // directions with every component in play.
    let config = common::config_with_horizon(30);
    let builder = QpBuilder::new(&config);
    let p = common::random_problem(&config, 4, 3.0);
    let n = p.lin.len();
    let mut qp = StageQp::zeros(n);
    builder.build(&mut qp, &p.x0, &p.lin, &p.reference);
    let u_lin = vec![InputVector::repeat(0.3); n];
    let mut damped = qp.clone();
    builder.damp_linearisation(&mut damped, &u_lin, 0.2);
    for q in [&qp, &damped] {
        for (k, c) in q.cost.iter().enumerate() {
            let f = c
                .factor
                .as_ref()
                .expect("the builder factors every stage cost");
            let dx = StateVector::from_fn(|i, _| ((k * 3 + i * 7) % 9) as f64 * 0.2 - 0.8);
            let du = InputVector::from_fn(|i, _| ((k + i * 5) % 7) as f64 * 0.3 - 0.9);
            let dense = dx.dot(&(c.q * dx)) + 2.0 * dx.dot(&(c.s * du)) + du.dot(&(c.r * du));
            let factored = f.curvature(&dx, &du);
            assert!(dense > 0.0);
            assert!(
                (factored - dense).abs() <= 1e-12 * dense,
                "stage {k}: factor {factored} against dense {dense}"
            );
        }
    }
    // The damping shows in the factor's input diagonal.
    let (plain_r, damped_r) = (
        &qp.cost[3].factor.as_ref().unwrap().r_diag,
        &damped.cost[3].factor.as_ref().unwrap().r_diag,
    );
    let added = 2.0 * builder.grid.weight[3] * 0.2;
    assert!(((damped_r - plain_r).amax() - added).abs() <= 1e-12 * added);
}
