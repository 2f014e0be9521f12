//! Solver faults (issue 9): the MPMCA's QP solver (the real ADMM solver behind
//! `regress::FaultySolver`) times out or fails on chosen cycles; the controller's fallback
//! (shifted previous plan for `cycles_before_braking` = 5 cycles, then braking) must keep the
//! machine inside its limits without the plant having to stop.

mod regress_common;
use regress_common::{assert_common_criteria, figure, run};

#[test]
fn solver_out_of_time_for_three_cycles_follows_the_shifted_plan() {
    let r = run("solver-timeout");
    assert_common_criteria(&r);
    // Solves 40, 41, 42 report OutOfTime: three cycles on the shifted plan, fewer than the 5
    // before braking.
    assert!(figure(&r, "controller_cycles_shifted_plan") >= 3.0);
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
    // both sides so a fix (ratio ≤ 1) or a regression (> 1.02) shows up.
    let acc = figure(&r, "peak_acceleration_ratio");
    assert!(acc > 1.0 && acc <= 1.02, "peak |q̈|/limit {acc}");
    assert_common_criteria(&r);
}
