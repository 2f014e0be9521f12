//! Fallback on forced failures: shifted previous plan for `cycles_before_braking` cycles, then
//! the braking plan; set-points always finite and inside the limits. Every test runs the default
//! real-time solver (the ALM), as sessions do.

mod common;

use std::time::Duration;

use controller::dims::*;
use controller::qp::{QpSolution, StageQp};
use controller::{
    AxisSetpoint, Clock, CycleInput, ManualClock, PlanSource, QpSolver, SafetyFilter, SolveReport,
    SolveStatus,
};

/// A solver that converges normally for the first `good` solves, then fails with `status`,
/// writing NaN into the solution (the controller must never pass it on).
struct FailingSolver {
    inner: Box<dyn QpSolver + Send>,
    good: usize,
    calls: usize,
    status: SolveStatus,
}

impl QpSolver for FailingSolver {
    fn name(&self) -> &'static str {
        "failing"
    }
    fn solve(
        &mut self,
        qp: &StageQp,
        sol: &mut QpSolution,
        clock: &dyn Clock,
        budget: Option<Duration>,
    ) -> SolveReport {
        self.calls += 1;
        let mut rep = self.inner.solve(qp, sol, clock, budget);
        if self.calls > self.good {
            for u in sol.u.iter_mut() {
                *u = InputVector::repeat(f64::NAN);
            }
            rep.status = self.status;
        }
        rep
    }
}

fn lateral_reference(t: f64) -> OutputVector {
    // A sustained lateral cue that keeps the rail moving.
    OutputVector::new(0.0, if t < 3.0 { -0.8 } else { 0.8 }, 9.81, 0.0, 0.0, 0.0)
}

#[test]
fn failures_follow_shifted_plan_then_brake() {
    let n = 30;
    let mut config = common::config_with_horizon(n);
    // The unramped braking plan (the default ramped one: the test below).
    config.fallback.braking_ramp = 0.0;
    let neutral = common::neutral_axes(&config);
    let good = 60;
    let solver = FailingSolver {
        inner: common::default_solver(n),
        good,
        calls: 0,
        status: SolveStatus::IterationLimit,
    };
    let safety = SafetyFilter::new(&config.limits);
    let cycles_before_braking = config.fallback.cycles_before_braking;
    let (mut mpmca, _) = common::stand_in_mpmca(config, Box::new(solver));
    let clock = ManualClock::new(Duration::ZERO);
    let (mut q, mut v) = (neutral, AxisVector::zeros());
    let mut pred = vec![OutputVector::zeros(); n];
    let mut sources = Vec::new();
    let mut speed_at_failure = 0.0;
    for cycle in 0..good + 150 {
        let t = cycle as f64 * 0.012;
        for (k, p) in pred.iter_mut().enumerate() {
            *p = lateral_reference(t + k as f64 * 0.012);
        }
        let input = CycleInput {
            position: q,
            velocity: v,
            reference: pred[0],
            reference_prediction: &pred,
        };
        let out = mpmca.step(&input, &clock, None).unwrap();
        let sp = out.setpoint;
        assert!(sp
            .position
            .iter()
            .chain(&sp.velocity)
            .chain(&sp.acceleration)
            .all(|x| x.is_finite()));
        q = AxisVector::from(sp.position);
        v = AxisVector::from(sp.velocity);
        assert!(
            safety.violation(&q, &v) <= 1e-9,
            "cycle {cycle}: limits violated"
        );
        if cycle == good - 1 {
            speed_at_failure = v.amax();
        }
        sources.push(out.source);
    }
    // Expected sequence from the fallback rule: Solved while the solver works, ShiftedPlan for
    // cycles_before_braking cycles, then Braking.
    assert!(sources[..good].iter().all(|s| *s == PlanSource::Solved));
    assert!(sources[good..good + cycles_before_braking]
        .iter()
        .all(|s| *s == PlanSource::ShiftedPlan));
    assert!(sources[good + cycles_before_braking..]
        .iter()
        .all(|s| *s == PlanSource::Braking));
    assert!(
        speed_at_failure > 0.01,
        "the test needs motion at the failure ({speed_at_failure})"
    );
    // 150 cycles (1.8 s) of braking at ≥ 0.245 rad/s² stop every axis (max speed 2.05 rad/s
    // would need ≤ 8.4 s, but the motion here is far slower): rest within 1e-12.
    assert!(v.amax() < 1e-12, "not at rest after braking: {v:?}");
}

#[test]
fn non_finite_measurement_is_a_failed_cycle_with_finite_setpoint() {
    let n = 20;
    let config = common::config_with_horizon(n);
    let (mut mpmca, neutral) = common::stand_in_mpmca(config, common::default_solver(n));
    let clock = ManualClock::new(Duration::ZERO);
    let pred = vec![OutputVector::new(0.0, 0.0, 9.81, 0.0, 0.0, 0.0); n];
    let mut q = neutral;
    q[3] = f64::NAN;
    let input = CycleInput {
        position: q,
        velocity: AxisVector::zeros(),
        reference: pred[0],
        reference_prediction: &pred,
    };
    let out = mpmca.step(&input, &clock, None).unwrap();
    assert_eq!(out.report.status, SolveStatus::NonFinite);
    assert_eq!(out.source, PlanSource::ShiftedPlan);
    assert!(out.setpoint.position.iter().all(|x| x.is_finite()));
    // Wrong reference length is a wiring error, reported, not a panic.
    let short = vec![OutputVector::zeros(); n - 1];
    let input = CycleInput {
        position: neutral,
        velocity: AxisVector::zeros(),
        reference: pred[0],
        reference_prediction: &short,
    };
    let e = mpmca.step(&input, &clock, None).unwrap_err();
    assert!(e.to_string().contains("19 samples") && e.to_string().contains("20"));
}

#[test]
fn out_of_time_is_reported_and_falls_back() {
    let n = 20;
    let config = common::config_with_horizon(n);
    let (mut mpmca, neutral) = common::stand_in_mpmca(config, common::default_solver(n));
    // Every clock reading advances 1 ms; a 2 ms budget expires within the first iterations.
    let clock = ManualClock::new(Duration::from_millis(1));
    let pred = vec![OutputVector::new(0.0, 1.0, 9.81, 0.0, 0.0, 0.0); n];
    let input = CycleInput {
        position: neutral,
        velocity: AxisVector::zeros(),
        reference: pred[0],
        reference_prediction: &pred,
    };
    let out = mpmca
        .step(&input, &clock, Some(Duration::from_millis(2)))
        .unwrap();
    assert_eq!(out.report.status, SolveStatus::OutOfTime);
    assert_eq!(out.source, PlanSource::ShiftedPlan);
    // The shifted initial plan is all-zero accelerations from rest: the robot holds still.
    assert_eq!(out.setpoint.acceleration, [0.0; N_AXES]);
}

/// A solver that converges normally but reports every converged solve as out of time: its
/// result is a finished iterate the controller may only apply with `fallback.apply_iterate`.
struct LateSolver {
    inner: Box<dyn QpSolver + Send>,
}

impl QpSolver for LateSolver {
    fn name(&self) -> &'static str {
        "late"
    }
    fn solve(
        &mut self,
        qp: &StageQp,
        sol: &mut QpSolution,
        clock: &dyn Clock,
        budget: Option<Duration>,
    ) -> SolveReport {
        let mut rep = self.inner.solve(qp, sol, clock, budget);
        if rep.status == SolveStatus::Converged {
            rep.status = SolveStatus::OutOfTime;
        }
        rep
    }
}

/// Set-points and sources of 150 cycles on the lateral reference, closed with an ideal plant.
fn lateral_run(
    solver: Box<dyn QpSolver + Send>,
    apply_iterate: bool,
) -> Vec<(AxisSetpoint, PlanSource)> {
    let n = 30;
    let mut config = common::config_with_horizon(n);
    config.fallback.apply_iterate = apply_iterate;
    let neutral = common::neutral_axes(&config);
    let safety = SafetyFilter::new(&config.limits);
    let (mut mpmca, _) = common::stand_in_mpmca(config, solver);
    let clock = ManualClock::new(Duration::ZERO);
    let (mut q, mut v) = (neutral, AxisVector::zeros());
    let mut pred = vec![OutputVector::zeros(); n];
    let mut out_all = Vec::new();
    for cycle in 0..150 {
        let t = cycle as f64 * 0.012;
        for (k, p) in pred.iter_mut().enumerate() {
            *p = lateral_reference(t + k as f64 * 0.012);
        }
        let input = CycleInput {
            position: q,
            velocity: v,
            reference: pred[0],
            reference_prediction: &pred,
        };
        // The budget only selects the budgeted code path: the manual clock never advances.
        let out = mpmca
            .step(&input, &clock, Some(Duration::from_millis(10)))
            .unwrap();
        let sp = out.setpoint;
        q = AxisVector::from(sp.position);
        v = AxisVector::from(sp.velocity);
        assert!(
            safety.violation(&q, &v) <= 1e-9,
            "cycle {cycle}: limits violated"
        );
        if out.source == PlanSource::Iterate {
            assert_eq!(out.failed_cycles, 0);
        }
        out_all.push((sp, out.source));
    }
    out_all
}

#[test]
fn an_applied_iterate_is_followed_like_a_solved_plan() {
    let n = 30;
    let alm = || common::default_solver(n);
    let honest = lateral_run(alm(), true);
    assert!(honest.iter().all(|(_, s)| *s == PlanSource::Solved));
    // The same converged solutions, reported out of time: applied as iterates, the set-points
    // are bit for bit those of the converged run (the iterate is continued as warm start and
    // linearisation trajectory exactly as the converged plan would be).
    let late = lateral_run(Box::new(LateSolver { inner: alm() }), true);
    assert!(late.iter().all(|(_, s)| *s == PlanSource::Iterate));
    for (k, ((a, _), (b, _))) in honest.iter().zip(&late).enumerate() {
        assert_eq!(a, b, "cycle {k}");
    }
    assert!(
        late.iter()
            .any(|(sp, _)| sp.velocity.iter().any(|v| v.abs() > 0.01)),
        "the test needs motion"
    );
    // Without the option the same reports fall back: shifted plan, then braking.
    let strict = lateral_run(Box::new(LateSolver { inner: alm() }), false);
    let before = controller::MpcConfig::default()
        .fallback
        .cycles_before_braking;
    assert!(strict[..before]
        .iter()
        .all(|(_, s)| *s == PlanSource::ShiftedPlan));
    assert!(strict[before..]
        .iter()
        .all(|(_, s)| *s == PlanSource::Braking));
}

#[test]
fn a_ramped_braking_plan_limits_the_jerk_and_still_comes_to_rest() {
    // The failure scenario above with `fallback.braking_ramp` = 0.25 s: from the first
    // braking cycle on, each axis's set-point acceleration changes by at most a_max·dt/0.25
    // per cycle (no axis is near a position limit here, so none needs more), and the axes
    // still come to rest inside their limits.
    let n = 30;
    let ramp = 0.25;
    let dt = 0.012;
    let mut config = common::config_with_horizon(n);
    config.fallback.braking_ramp = ramp;
    let neutral = common::neutral_axes(&config);
    let good = 60;
    let solver = FailingSolver {
        inner: common::default_solver(n),
        good,
        calls: 0,
        status: SolveStatus::IterationLimit,
    };
    let safety = SafetyFilter::new(&config.limits);
    let amax = AxisVector::from_column_slice(&config.limits.acceleration_max);
    let cycles_before_braking = config.fallback.cycles_before_braking;
    let (mut mpmca, _) = common::stand_in_mpmca(config, Box::new(solver));
    let clock = ManualClock::new(Duration::ZERO);
    let (mut q, mut v) = (neutral, AxisVector::zeros());
    let mut a_prev = AxisVector::zeros();
    let mut pred = vec![OutputVector::zeros(); n];
    let (mut worst_ratio, mut braking_cycles, mut speed_at_braking) = (0.0_f64, 0, 0.0);
    for cycle in 0..good + 250 {
        let t = cycle as f64 * dt;
        for (k, p) in pred.iter_mut().enumerate() {
            *p = lateral_reference(t + k as f64 * dt);
        }
        let input = CycleInput {
            position: q,
            velocity: v,
            reference: pred[0],
            reference_prediction: &pred,
        };
        let out = mpmca.step(&input, &clock, None).unwrap();
        let sp = out.setpoint;
        let a = AxisVector::from(sp.acceleration);
        if out.source == PlanSource::Braking {
            if braking_cycles == 0 {
                speed_at_braking = v.amax();
            }
            braking_cycles += 1;
            for i in 0..N_AXES {
                let r = (a[i] - a_prev[i]).abs() / (amax[i] * dt / ramp);
                worst_ratio = worst_ratio.max(r);
            }
        }
        a_prev = a;
        q = AxisVector::from(sp.position);
        v = AxisVector::from(sp.velocity);
        assert!(
            safety.violation(&q, &v) <= 1e-9,
            "cycle {cycle}: limits violated"
        );
    }
    assert_eq!(braking_cycles, 250 - cycles_before_braking);
    assert!(
        speed_at_braking > 0.01,
        "the test needs motion ({speed_at_braking})"
    );
    // At most one jerk step per cycle (the rounding of a − a_prev aside).
    assert!(worst_ratio <= 1.0 + 1e-9, "jerk {worst_ratio} × the limit");
    assert!(v.amax() < 1e-12, "not at rest after braking: {v:?}");
    assert!(
        a_prev.amax() < 1e-9,
        "still accelerating at rest: {a_prev:?}"
    );
}

#[test]
fn a_ramped_brake_is_held_inside_the_qps_braking_chords() {
    // The rail 25 cm short of its upper limit, moving towards it at 0.675 m/s (inside the
    // chords; stopping needs ≥ 0.91 m/s² of its 1.078) with a ramped deceleration of only 0.1 m/s²: the next state
    // would leave the chords of the braking
    // set at a_b = 0.9·a_max (the QP's rows), so the acceleration is lowered until every row
    // holds (here within the limit); far from the limits nothing changes.
    let config = common::config_with_horizon(10);
    let builder = controller::qp_builder::QpBuilder::new(&config);
    let rows = builder.brake_rows();
    let safety = SafetyFilter::new(&config.limits);
    let dt = 0.012;
    let next_worst = |q: &AxisVector, v: &AxisVector, a: &AxisVector| {
        rows.iter()
            .filter(|r| r.upper.is_finite())
            .map(|r| {
                let i = r.axis;
                let (qn, vn) = (q[i] + v[i] * dt + 0.5 * a[i] * dt * dt, v[i] + a[i] * dt);
                r.coef_q * qn + r.coef_v * vn - r.upper
            })
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mut q = common::neutral_axes(&config);
    q[0] = config.limits.position_max[0] - 0.25;
    let mut v = AxisVector::zeros();
    v[0] = 0.675;
    let mut weak = AxisVector::zeros();
    weak[0] = -0.1;
    assert!(
        next_worst(&q, &v, &weak) > 0.0,
        "the test needs a weak brake"
    );

    let held = safety.inside_brake_rows(rows, &q, &v, &weak, dt);
    assert!(next_worst(&q, &v, &held) <= 1e-12, "{held:?}");
    assert!(held[0] < weak[0] && held[0] >= -config.limits.acceleration_max[0]);
    assert_eq!(held.fixed_rows::<7>(1), weak.fixed_rows::<7>(1));
    // At the neutral pose the same brake already keeps every row: unchanged, bit for bit.
    let q0 = common::neutral_axes(&config);
    assert!(next_worst(&q0, &v, &weak) <= 0.0);
    assert_eq!(safety.inside_brake_rows(rows, &q0, &v, &weak, dt), weak);
}
