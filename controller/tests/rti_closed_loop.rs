//! The real-time iteration closed with an ideal plant (next state = set-point): tracking of a
//! followable reference, and limits plus the braking condition under large references.

mod common;

use std::time::Duration;

use controller::config::OscillationModelConfig;
use controller::dims::*;
use controller::{
    CycleInput, ManualClock, MpcConfig, Mpmca, PlanSource, SafetyFilter, StandInModel,
};

struct Run {
    /// Per cycle: (ŷ, y^e of the applied step, y_o of the applied step).
    outputs: Vec<(OutputVector, OutputVector, OutputVector)>,
    sources: Vec<PlanSource>,
    worst_executed: f64,
    worst_planned: f64,
}

fn run(config: MpcConfig, cycles: usize, reference: impl Fn(f64) -> OutputVector) -> Run {
    let n = config.horizon_steps;
    let dt = config.cycle_time;
    let neutral = common::neutral_axes(&config);
    let safety = SafetyFilter::new(&config.limits);
    // The configured real-time solver (the default: augmented Lagrangian / Riccati).
    let solver = controller::SolverSettings::default().build(n);
    let mut mpmca = Mpmca::new(config, StandInModel::new(neutral), solver, neutral).unwrap();
    let clock = ManualClock::new(Duration::ZERO);
    let (mut q, mut v) = (neutral, AxisVector::zeros());
    let mut pred = vec![OutputVector::zeros(); n];
    let mut r = Run {
        outputs: Vec::new(),
        sources: Vec::new(),
        worst_executed: f64::NEG_INFINITY,
        worst_planned: f64::NEG_INFINITY,
    };
    for cycle in 0..cycles {
        let t = cycle as f64 * dt;
        for (k, p) in pred.iter_mut().enumerate() {
            *p = reference(t + k as f64 * dt);
        }
        let input = CycleInput {
            position: q,
            velocity: v,
            reference: pred[0],
            reference_prediction: &pred,
        };
        let amax = mpmca.config().limits.acceleration_max;
        let out = mpmca.step(&input, &clock, None).unwrap().clone();
        r.outputs
            .push((pred[0], out.output_expected[0], out.output_expected_om[0]));
        r.sources.push(out.source);
        let sp = out.setpoint;
        for (a, a_max) in sp.acceleration.iter().zip(amax.iter()) {
            assert!(a.abs() <= a_max * (1.0 + 1e-12));
        }
        q = AxisVector::from(sp.position);
        v = AxisVector::from(sp.velocity);
        r.worst_executed = r.worst_executed.max(safety.violation(&q, &v));
        if out.source == PlanSource::Solved {
            for x in &mpmca.plan().x[1..] {
                let qp = x.fixed_rows::<N_AXES>(0).into_owned();
                let vp = x.fixed_rows::<N_AXES>(IV).into_owned();
                r.worst_planned = r.worst_planned.max(safety.violation(&qp, &vp));
            }
        }
    }
    r
}

/// A small lateral doublet (±0.2 m/s², 1 s each) starting at 0.5 s: the rail alone can
/// reproduce it exactly (stand-in: fy = −q̈0 at level attitude), well inside its limits.
fn doublet(t: f64) -> OutputVector {
    let fy = if (0.5..1.5).contains(&t) {
        0.2
    } else if (1.5..2.5).contains(&t) {
        -0.2
    } else {
        0.0
    };
    OutputVector::new(0.0, fy, 9.81, 0.0, 0.0, 0.0)
}

fn rms_error(outputs: &[(OutputVector, OutputVector, OutputVector)], use_om: bool) -> f64 {
    let (mut e2, mut s2) = (0.0, 0.0);
    for (r, ye, yo) in outputs {
        let y = if use_om { yo } else { ye };
        e2 += (y - r).norm_squared();
        s2 += (r[1]).powi(2);
    }
    (e2 / s2).sqrt()
}

#[test]
fn followable_doublet_is_tracked_within_one_percent() {
    // Wu is the paper's scaled by 1e-2: with the paper's Wu the optimum deliberately trades
    // accuracy for effort (pure rail: error share Wu/(Wy+Wu) = 0.04/1.04 ≈ 3.8 %), which the
    // second test checks.
    let mut config = common::config_with_horizon(40);
    config.oscillation_model = OscillationModelConfig::Excluded;
    for w in config.weights.input.iter_mut() {
        *w *= 0.1;
    }
    let r = run(config, 300, doublet);
    let rel = rms_error(&r.outputs, false);
    println!("relative rms tracking error (small Wu, no OM): {rel:.4}");
    assert!(rel < 0.01, "rms(y^e − ŷ)/rms(ŷ_y) = {rel}");
    assert!(r.sources.iter().all(|s| *s == PlanSource::Solved));
}

#[test]
fn paper_weights_track_doublet_within_effort_tradeoff() {
    // Analytic bound for the pure-rail answer: relative error Wu/(Wy+Wu) = 3.8 %; the MPC may
    // do better with tilt coordination but not worse than that plus the edge transients.
    let mut config = common::config_with_horizon(40);
    config.oscillation_model = OscillationModelConfig::Excluded;
    let r = run(config.clone(), 300, doublet);
    let rel = rms_error(&r.outputs, false);
    println!("relative rms tracking error (paper weights, no OM): {rel:.4}");
    assert!(rel < 0.045 && rel > 0.005, "rms(y^e − ŷ)/rms(ŷ_y) = {rel}");
    // With the OM included the OM output y_o is tracked instead.
    config.oscillation_model = OscillationModelConfig::default();
    let r = run(config, 300, doublet);
    let rel_om = rms_error(&r.outputs, true);
    println!("relative rms tracking error of y_o (paper weights, OM): {rel_om:.4}");
    // Regression bound: 0.127 measured with the first implementation (the OM's inverse needs
    // fast force transients at the doublet edges, which Wu penalises).
    assert!(rel_om < 0.15, "rms(y_o − ŷ)/rms(ŷ_y) = {rel_om}");
}

#[test]
fn large_references_never_violate_limits_or_braking() {
    // Large cues on every channel (several m/s², 0.5 rad/s) push axes into their limits.
    let config = common::config_with_horizon(30);
    let big = |t: f64| {
        OutputVector::new(
            4.0 * (0.9 * t).sin(),
            5.0 * (0.5 * t).sin().signum(),
            9.81 + 3.0 * (1.3 * t).sin(),
            0.5 * (0.7 * t).sin(),
            0.5 * (1.1 * t).cos(),
            0.6 * (0.4 * t).sin(),
        )
    };
    let r = run(config, 500, big);
    let solved = r
        .sources
        .iter()
        .filter(|s| **s == PlanSource::Solved)
        .count();
    println!(
        "worst executed violation {:.3e}, worst planned {:.3e}, solved {solved}/{}",
        r.worst_executed,
        r.worst_planned,
        r.sources.len()
    );
    assert!(
        r.worst_executed <= 1e-9,
        "executed state violates limits/braking: {}",
        r.worst_executed
    );
    // Planned states satisfy the braking condition at a_max up to the solver tolerance: rows
    // hold to eps_abs + eps_rel ≈ 1e-3 (m, m/s), so v² − 2a·d ≤ 2(a_max + v_max)·1e-3 < 1e-2.
    assert!(
        r.worst_planned <= 1e-2,
        "planned state violates limits/braking: {}",
        r.worst_planned
    );
    // Saturating references at a 0.36 s horizon are hard for ADMM within 200 iterations; the
    // point here is safety through the fallbacks. Regression bound: 31 % solved measured.
    assert!(
        solved * 4 >= r.sources.len(),
        "only {solved} of {} cycles solved",
        r.sources.len()
    );
}
