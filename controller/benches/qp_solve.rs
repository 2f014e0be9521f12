//! Benchmarks of the real-time QP path at the paper configuration (Table 1: N = 409 at 12 ms):
//! one structured Riccati factorisation (run-time dispatched and portable code paths side by
//! side), one Riccati solve, and the augmented Lagrangian solver on a QP recorded from the
//! closed loop, warm started from its own solution (the per-cycle floor: one factorisation and
//! one Newton step) and cold started. Run: `cargo bench -p controller --bench qp_solve`.

use std::hint::black_box;
use std::time::Duration;

use controller::dims::*;
use controller::qp::{QpSolution, StageQp};
use controller::riccati::{HessianShift, Riccati, RowTerms};
use controller::{AlmSettings, AlmSolver, ManualClock, MpcConfig, QpSolver, StandInModel};
use criterion::{criterion_group, criterion_main, Criterion};

#[path = "../tests/common/mod.rs"]
mod common;

/// A QP of the closed loop after 2 s of a moderate multi-axis reference, with the solution the
/// controller found for it.
fn recorded_qp() -> (StageQp, QpSolution) {
    let config = MpcConfig::default();
    let n = config.horizon_steps;
    let solver = AlmSolver::new(AlmSettings::default(), n);
    let (mut mpmca, neutral) = common::stand_in_mpmca(config.clone(), Box::new(solver));
    let amplitude = [1.5, 2.0, 1.0, 0.1, 0.1, 0.2];
    common::fly_sum_of_sines(&mut mpmca, &config, neutral, amplitude, 170, |_, _| {});
    let qp = mpmca.last_qp().clone();
    let clock = ManualClock::new(Duration::ZERO);
    let mut sol = QpSolution::zeros(n);
    let mut solver = AlmSolver::new(AlmSettings::precise(), n);
    solver.solve(&qp, &mut sol, &clock, None);
    (qp, sol)
}

fn bench(c: &mut Criterion) {
    let (qp, solution) = recorded_qp();
    let n = qp.stages();
    let shift = HessianShift::zeros(n);
    let mut riccati = Riccati::new(n);
    let mut group = c.benchmark_group("qp_solve");
    group.sample_size(30);
    group.bench_function("riccati_factor_409", |b| {
        b.iter(|| riccati.factor(black_box(&qp), &shift).unwrap())
    });
    // The closed loop's case: the plant's steps between solves leave the QP and the factor's
    // storage out of the caches (a 64 MiB pass evicts the last level).
    let mut evict = vec![0u8; 64 << 20];
    group.bench_function("riccati_factor_409_cold", |b| {
        b.iter_batched(
            || {
                for (i, v) in evict.iter_mut().enumerate().step_by(64) {
                    *v = v.wrapping_add(i as u8);
                }
            },
            |_| riccati.factor(black_box(&qp), &shift).unwrap(),
            criterion::BatchSize::PerIteration,
        )
    });
    group.bench_function("riccati_factor_409_portable", |b| {
        b.iter(|| riccati.factor_portable(black_box(&qp), &shift).unwrap())
    });
    let lin_x = vec![StateVector::zeros(); n + 1];
    let lin_u = vec![InputVector::zeros(); n];
    let mut x = vec![StateVector::zeros(); n + 1];
    let mut u = vec![InputVector::zeros(); n];
    riccati.factor(&qp, &shift).unwrap();
    group.bench_function("riccati_solve_409", |b| {
        b.iter(|| riccati.solve(black_box(&qp), &lin_x, &lin_u, &mut x, &mut u))
    });
    // A step's Newton point with two new correction columns (rows at stages 200 and 400):
    // in one sweep, and as three separate solves.
    let rows: Vec<RowTerms> = [200, 400]
        .map(|stage| RowTerms {
            stage,
            lin_x: StateVector::from_fn(|i, _| if i == 3 { 1.0 } else { 0.0 }),
            lin_u: InputVector::zeros(),
        })
        .to_vec();
    let mut col_x = vec![vec![StateVector::zeros(); n + 1]; 2];
    let mut col_u = vec![vec![InputVector::zeros(); n]; 2];
    group.bench_function("riccati_solve_409_2_columns_one_sweep", |b| {
        b.iter(|| {
            riccati.solve_with_columns(
                black_box(&qp),
                &lin_x,
                &lin_u,
                &mut x,
                &mut u,
                &rows,
                &mut col_x,
                &mut col_u,
            )
        })
    });
    group.bench_function("riccati_solve_409_2_columns_apart", |b| {
        b.iter(|| {
            riccati.solve(black_box(&qp), &lin_x, &lin_u, &mut x, &mut u);
            for ((row, cx), cu) in rows.iter().zip(&mut col_x).zip(&mut col_u) {
                riccati.solve_homogeneous(&qp, row, cx, cu);
            }
        })
    });
    let clock = ManualClock::new(Duration::ZERO);
    let mut alm = AlmSolver::new(AlmSettings::default(), n);
    let mut sol = solution.clone();
    group.bench_function("alm_warm_409", |b| {
        b.iter(|| {
            sol.copy_from(&solution);
            alm.solve(black_box(&qp), &mut sol, &clock, None)
        })
    });
    group.bench_function("alm_cold_409", |b| {
        b.iter(|| {
            let mut cold = QpSolution::zeros(n);
            alm.solve(black_box(&qp), &mut cold, &clock, None)
        })
    });
    let config = MpcConfig::default();
    let builder = controller::qp_builder::QpBuilder::new(&config);
    let neutral = AxisVector::from_column_slice(&config.neutral[..N_AXES]);
    let model = StandInModel::new(neutral);
    let lin: Vec<_> = (0..n)
        .map(|k| {
            let (x, u) = (solution.x[k], solution.u[k]);
            let q = x.fixed_rows::<N_AXES>(0).into_owned();
            let v = x.fixed_rows::<N_AXES>(IV).into_owned();
            let jac = controller::OutputModel::output_jacobians(&model, &q, &v, &u);
            controller::qp_builder::LinearOutput::new(&jac, &x, &u)
        })
        .collect();
    let reference = vec![OutputVector::new(0.3, -0.2, 9.81, 0.01, 0.02, -0.01); n];
    let mut built = StageQp::zeros(n);
    group.bench_function("qp_build_409", |b| {
        b.iter(|| builder.build(&mut built, black_box(&qp.x0), &lin, &reference))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
