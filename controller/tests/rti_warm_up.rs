//! `Mpmca::warm_up`: the first real-time cycle starts from a converged plan with the solver's
//! storage touched (issue 21). What it saves is wall time of the first solve (cold caches and
//! first-touch pages, measured by `scripts/realtime_starts.sh`, not here); what this test
//! checks is that it costs the session nothing: the first cycle after a warm-up applies the
//! same set-point from the same kind of plan, with no more work, and the OM estimate is the
//! one the controller started with.

mod common;

use std::time::Duration;

use controller::dims::*;
use controller::{CycleInput, ManualClock, MpcConfig, Mpmca, PlanSource, StandInModel};

/// The rest reference ŷ = [0, 0, g, 0, 0, 0] (H frame, z down), what a hover starts near.
fn rest() -> OutputVector {
    OutputVector::from_column_slice(&[0.0, 0.0, models::helicopter::GRAVITY, 0.0, 0.0, 0.0])
}

fn controller(config: &MpcConfig) -> Mpmca<StandInModel> {
    let neutral = common::neutral_axes(config);
    let solver = controller::SolverSettings::default().build(config.horizon_steps);
    Mpmca::new(config.clone(), StandInModel::new(neutral), solver, neutral).unwrap()
}

/// First cycle at rest: (status source, iterations, factorisations, set-point acceleration).
fn first_cycle(
    mpmca: &mut Mpmca<StandInModel>,
    config: &MpcConfig,
) -> (PlanSource, usize, usize, [f64; N_AXES]) {
    let prediction = vec![rest(); config.horizon_steps];
    let input = CycleInput {
        position: common::neutral_axes(config),
        velocity: AxisVector::zeros(),
        reference: rest(),
        reference_prediction: &prediction,
    };
    let clock = ManualClock::new(Duration::ZERO);
    let out = mpmca.step(&input, &clock, None).unwrap();
    (
        out.source,
        out.report.iterations,
        out.report.factorisations,
        out.setpoint.acceleration,
    )
}

#[test]
fn warm_up_leaves_the_first_cycle_as_it_was() {
    let config = MpcConfig::default();
    let clock = ManualClock::new(Duration::ZERO);
    let mut cold = controller(&config);
    let (cold_source, cold_iterations, cold_factorisations, cold_u) =
        first_cycle(&mut cold, &config);
    let mut warm = controller(&config);
    warm.warm_up(common::neutral_axes(&config), rest(), 3, &clock)
        .unwrap();
    let (warm_source, warm_iterations, warm_factorisations, warm_u) =
        first_cycle(&mut warm, &config);
    eprintln!(
        "first cycle at rest: cold {cold_iterations} iterations / {cold_factorisations} \
         factorisations, warm {warm_iterations} / {warm_factorisations}"
    );
    assert_eq!(cold_source, PlanSource::Solved);
    assert_eq!(warm_source, PlanSource::Solved);
    assert!(warm_factorisations <= cold_factorisations);
    assert!(warm_iterations <= cold_iterations);
    // Both converge to the rest plan; the set-points agree to the solver's tolerance (the
    // accelerations at rest are ~0 m/s², so this is an absolute bound).
    for (c, w) in cold_u.iter().zip(warm_u.iter()) {
        assert!((c - w).abs() < 1e-6, "cold {c} warm {w}");
    }
    // The warm-up's own cycles leave no trace in the OM estimate: the first cycle started
    // from the configured one, as the cold controller's did (both then advance by set-points
    // that agree to round-off, ~1e-17 m/s²).
    let om_gap = (cold.om_state() - warm.om_state()).amax();
    assert!(om_gap < 1e-12, "OM estimates differ by {om_gap}");
}
