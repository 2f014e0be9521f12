//! Solver faults (issue 9): the MPMCA's QP solver (the real default solver behind
//! `regress::FaultySolver`) times out or fails on chosen cycles; the controller's fallback
//! (an unfinished iterate when a solve runs out of time after a Newton step; otherwise the
//! shifted previous plan for `cycles_before_braking` = 5 cycles, then the jerk-limited
//! braking plan) must keep the machine inside its limits without the plant having to stop.

mod regress_common;
use regress_common::{assert_common_criteria, figure, run};

#[test]
fn solver_out_of_time_for_three_cycles_applies_the_unfinished_iterates() {
    let r = run("solver-timeout");
    assert_common_criteria(&r);
    // Solves 40, 41, 42 report OutOfTime after their Newton steps: with `apply_iterate` (the
    // default) each applies its iterate, and none is a failed cycle.
    assert_eq!(figure(&r, "controller_cycles_iterate"), 3.0);
    assert!(r.figure("controller_cycles_shifted_plan").is_none());
    assert!(r.figure("controller_cycles_braking").is_none());
    assert_eq!(figure(&r, "stopped"), 0.0);
}

#[test]
fn solver_failing_for_twenty_cycles_brakes_and_keeps_positions_and_velocities_inside() {
    let r = run("solver-failure");
    // Solves 40..60 return NonFinite (with a NaN solution): 5 cycles on the shifted plan,
    // then the remaining 15 on the braking plan.
    assert_eq!(figure(&r, "controller_cycles_braking"), 15.0);
    assert!(figure(&r, "controller_cycles_shifted_plan") >= 5.0);
    assert_eq!(figure(&r, "stopped"), 0.0, "the plant never had to stop");
    assert_eq!(figure(&r, "position_excess_max"), 0.0);
    assert!(figure(&r, "peak_velocity_ratio") <= 1.0);
    // The braking plan is jerk-limited (`braking_ramp` 0.5 s by default): it never steps the
    // acceleration to the limit, so the servo does not overshoot it (unramped, this run
    // peaked at 1.0048·a_max and needed a waiver; ramped 0.986).
    let acc = figure(&r, "peak_acceleration_ratio");
    assert!(acc <= 1.0, "peak |q̈|/limit {acc}");
    assert_common_criteria(&r);
}
