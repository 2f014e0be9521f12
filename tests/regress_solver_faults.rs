//! Solver faults (issue 9): the MPMCA's QP solver (the real default solver behind
//! `regress::FaultySolver`) times out or fails on chosen cycles; the controller's fallback
//! (an unfinished iterate when a solve runs out of time after a Newton step; otherwise the
//! shifted previous plan for `cycles_before_braking` = 5 cycles, then braking) must keep the machine inside its limits without the plant having to stop.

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
    // Known issue (waived in the registry, strict): the braking plan commands the full
    // acceleration limit in a step and the emulator's servo overshoots it. Bounded here from
    // both sides so a fix (ratio ≤ 1) or a regression (> 1.02) shows up. With a 0.5 s
    // `braking_ramp` this run peaks at 0.986 instead of 1.0048 (not the default: config.rs).
    let acc = figure(&r, "peak_acceleration_ratio");
    assert!(acc > 1.0 && acc <= 1.02, "peak |q̈|/limit {acc}");
    assert_common_criteria(&r);
}
