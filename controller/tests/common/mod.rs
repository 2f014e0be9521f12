//! Shared helpers for the controller's integration tests: problem generators.
#![allow(dead_code)]

use controller::dims::*;
use controller::qp::StageQp;
use controller::qp_builder::{LinearOutput, QpBuilder};
use controller::{MpcConfig, Mpmca, OutputModel, QpSolver, SolverSettings, StandInModel};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// The paper's configuration at a shorter horizon (the Clarabel comparisons run at small N).
pub fn config_with_horizon(n: usize) -> MpcConfig {
    MpcConfig {
        horizon_steps: n,
        ..MpcConfig::default()
    }
}

pub fn neutral_axes(config: &MpcConfig) -> AxisVector {
    AxisVector::from_column_slice(&config.neutral[..N_AXES])
}

/// The default real-time solver (the ALM with its default settings, as every session uses)
/// for `stages` stages.
pub fn default_solver(stages: usize) -> Box<dyn QpSolver + Send> {
    SolverSettings::default().build(stages)
}

/// An MPMCA for `config` on the stand-in output model, starting at rest at its neutral pose,
/// with `solver`; and that pose.
pub fn stand_in_mpmca(
    config: MpcConfig,
    solver: Box<dyn QpSolver + Send>,
) -> (Mpmca<StandInModel>, AxisVector) {
    let neutral = neutral_axes(&config);
    let mpmca = Mpmca::new(config, StandInModel::new(neutral), solver, neutral)
        .expect("a valid configuration and a solver sized for it");
    (mpmca, neutral)
}

/// Flies `mpmca` for `cycles` control cycles of `config.cycle_time` from rest at `neutral`,
/// closed with an ideal plant (the next measured state is the set-point), on a sum of sines
/// predicted perfectly over `config.horizon_steps` samples: channel j is
/// `offset_j + amplitude_j · sin/cos(ω_j t)` (H; m/s², rad/s; fz about 9.81 m/s²), with ω
/// 1.1, 0.6, 0.8, 0.9, 0.5, 0.3 rad/s. `each(cycle, mpmca)` sees the controller after every
/// step (its `last_qp` is then a "recorded" QP: real linearisation, warm-started history).
pub fn fly_sum_of_sines<M: OutputModel>(
    mpmca: &mut Mpmca<M>,
    config: &MpcConfig,
    neutral: AxisVector,
    amplitude: [f64; 6],
    cycles: usize,
    mut each: impl FnMut(usize, &Mpmca<M>),
) {
    use controller::{CycleInput, ManualClock};
    let dt = config.cycle_time;
    let clock = ManualClock::new(std::time::Duration::ZERO);
    let (mut q, mut v) = (neutral, AxisVector::zeros());
    let mut pred = vec![OutputVector::zeros(); config.horizon_steps];
    let a = amplitude;
    for cycle in 0..cycles {
        let t = cycle as f64 * dt;
        for (k, p) in pred.iter_mut().enumerate() {
            let tk = t + k as f64 * dt;
            *p = OutputVector::new(
                a[0] * (1.1 * tk).sin(),
                a[1] * (0.6 * tk).cos(),
                9.81 + a[2] * (0.8 * tk).sin(),
                a[3] * (0.9 * tk).sin(),
                a[4] * (0.5 * tk).sin(),
                a[5] * (0.3 * tk).sin(),
            );
        }
        let input = CycleInput {
            position: q,
            velocity: v,
            reference: pred[0],
            reference_prediction: &pred,
        };
        let out = mpmca.step(&input, &clock, None).unwrap();
        q = AxisVector::from(out.setpoint.position);
        v = AxisVector::from(out.setpoint.velocity);
        each(cycle, mpmca);
    }
}

/// A random QP: random stoppable x0 near the neutral pose, random linearisation inputs, a
/// dynamically consistent rollout through the stand-in model, and a large random reference
/// (so input, velocity and braking bounds become active).
pub fn random_qp(config: &MpcConfig, seed: u64, reference_amplitude: f64) -> StageQp {
    let p = random_problem(config, seed, reference_amplitude);
    let mut qp = StageQp::zeros(p.lin.len());
    QpBuilder::new(config).build(&mut qp, &p.x0, &p.lin, &p.reference);
    qp
}

/// What [`random_qp`] builds its QP from.
pub struct RandomProblem {
    pub x0: StateVector,
    pub lin: Vec<LinearOutput>,
    pub reference: Vec<OutputVector>,
}

/// The initial state, linearisations and reference of [`random_qp`].
pub fn random_problem(config: &MpcConfig, seed: u64, reference_amplitude: f64) -> RandomProblem {
    let mut rng = StdRng::seed_from_u64(seed);
    let builder = QpBuilder::new(config);
    let n = builder.stages();
    let model = StandInModel::new(neutral_axes(config));
    let l = &config.limits;
    // x0 must be able to stop with margin (else the QP is infeasible by construction).
    let mut strict = l.clone();
    for a in strict.acceleration_max.iter_mut() {
        *a *= 0.5;
    }
    let filter = controller::SafetyFilter::new(&strict);
    let mut x0 = StateVector::zeros();
    loop {
        for i in 0..N_AXES {
            let span = if l.position_max[i].is_finite() {
                0.3 * (l.position_max[i] - l.position_min[i]).min(1.0)
            } else {
                0.5
            };
            x0[i] = config.neutral[i] + span * (rng.random::<f64>() - 0.5);
            x0[IV + i] = 0.3 * l.velocity_max[i] * (rng.random::<f64>() - 0.5);
        }
        let q = x0.fixed_rows::<N_AXES>(0).into_owned();
        let v = x0.fixed_rows::<N_AXES>(IV).into_owned();
        if filter.violation(&q, &v) < 0.0 {
            break;
        }
    }
    let mut xs = vec![StateVector::zeros(); n + 1];
    let mut lin = Vec::with_capacity(n);
    xs[0] = x0;
    for k in 0..n {
        let x = xs[k];
        let u =
            InputVector::from_fn(|i, _| 0.5 * l.acceleration_max[i] * (rng.random::<f64>() - 0.5));
        let q = x.fixed_rows::<N_AXES>(0).into_owned();
        let v = x.fixed_rows::<N_AXES>(IV).into_owned();
        let jac = model.output_jacobians(&q, &v, &u);
        lin.push(LinearOutput::new(&jac, &x, &u));
        let dt = builder.grid.dt[k];
        let om = &builder.om[k];
        let mut next = StateVector::zeros();
        for i in 0..N_AXES {
            next[i] = q[i] + dt * v[i] + 0.5 * dt * dt * u[i];
            next[IV + i] = v[i] + dt * u[i];
        }
        let o = om.a * x.fixed_rows::<N_OM>(IO) + om.b * jac.y.fixed_rows::<3>(0);
        next.fixed_rows_mut::<N_OM>(IO).copy_from(&o);
        xs[k + 1] = next;
    }
    let phase: [f64; 6] = std::array::from_fn(|_| rng.random::<f64>() * std::f64::consts::TAU);
    let reference: Vec<OutputVector> = (0..n)
        .map(|k| {
            let t = builder.grid.time[k];
            OutputVector::from_fn(|j, _| {
                let base = if j == 2 { 9.81 } else { 0.0 };
                let amp = if j < 3 {
                    reference_amplitude
                } else {
                    0.2 * reference_amplitude
                };
                base + amp * (3.0 * t + phase[j]).sin()
            })
        })
        .collect();
    RandomProblem { x0, lin, reference }
}

/// ‖a − b‖₂ / ‖b‖₂ over the stacked inputs and over the stacked states.
pub fn relative_errors(
    a: &controller::qp::QpSolution,
    b: &controller::qp::QpSolution,
) -> (f64, f64) {
    let (mut du, mut nu, mut dx, mut nx) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..a.u.len() {
        du += (a.u[k] - b.u[k]).norm_squared();
        nu += b.u[k].norm_squared();
    }
    for k in 0..a.x.len() {
        dx += (a.x[k] - b.x[k]).norm_squared();
        nx += b.x[k].norm_squared();
    }
    ((du / nu).sqrt(), (dx / nx).sqrt())
}
