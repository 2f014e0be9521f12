//! PMP: continuity, exactness with an exact pilot, the role of δd.

use super::*;
use crate::helicopter::{
    default_model, head_reference, ControlInputs, HelicopterModel, HelicopterOutputs,
    HelicopterState, HelicopterStepper, HelicopterStepperSettings,
};
use crate::pilot::{PilotModel, PilotParameters, PilotSettings};

const N: usize = 409;

/// A helicopter state displaced from trim (every block's internal variable), as in the models
/// crate's closed-loop test.
fn disturbed(model: &HelicopterModel, stepper: &HelicopterStepper) -> HelicopterState {
    let mut x = stepper.trim_state();
    for (i, n) in model.state_names().iter().enumerate() {
        if n.ends_with("_xi0") {
            x.vector_mut()[i] = 0.1;
        }
    }
    x
}

/// Main simulation at `dt` with the exact pilot model as the "human" (no remnant), the PMP
/// observing every step; predicts at step `at` and returns (ŷp, the main simulation's ŷ from
/// `at` on).
fn run_exact(dt: f64, at: usize) -> (Vec<[f64; 6]>, Vec<[f64; 6]>) {
    let model = default_model().unwrap();
    let main = HelicopterStepper::new(&model, &HelicopterStepperSettings { dt }).unwrap();
    let human = PilotModel::new(&PilotParameters::default(), &PilotSettings { dt }).unwrap();
    let mut pmp = PilotModelPrediction::new(
        &model,
        &PilotParameters::default(),
        &PmpSettings::default(),
        dt,
    )
    .unwrap();
    let mut x = disturbed(&model, &main);
    let mut hs = human.rest_state();
    let mut delta = ControlInputs::default();
    let mut prediction = vec![[0.0; 6]; N];
    let mut reference = Vec::new();
    for k in 0..at + N {
        let observed = main.outputs(&x, &delta);
        delta = human.step(&mut hs, &observed);
        pmp.observe(&observed);
        if k == at {
            pmp.predict(&x, &delta, &mut prediction);
        }
        let y = head_reference(&main.step(&mut x, &delta));
        if k >= at {
            reference.push(y);
        }
    }
    (prediction, reference)
}

#[test]
fn exact_pilot_without_remnant_predicts_the_main_simulation_exactly() {
    // Same model, same step, same pilot: δd = 0 and the prediction simulation repeats the main
    // simulation's arithmetic, so the 409 samples (4.9 s) are bit-identical.
    let (prediction, reference) = run_exact(0.012, 150);
    assert_eq!(prediction.len(), reference.len());
    let moving = reference.iter().map(|r| r[3].abs()).fold(0.0, f64::max);
    assert!(
        moving > 1e-3,
        "the disturbed helicopter must be moving: {moving}"
    );
    for (i, (p, r)) in prediction.iter().zip(&reference).enumerate() {
        assert_eq!(p, r, "sample {i}");
    }
}

#[test]
fn first_sample_is_continuous_with_the_reference_through_the_offset() {
    // A main simulation at 6 ms whose "human" is not the model (inputs unrelated to it): δd =
    // δ − δm ≠ 0. With the offset, ŷp[0] equals the current ŷ (the 6 ms and 12 ms steppers
    // share C and D, so to rounding); without it, it does not.
    let model = default_model().unwrap();
    let main = HelicopterStepper::new(&model, &HelicopterStepperSettings { dt: 0.006 }).unwrap();
    let mut x = disturbed(&model, &main);
    let applied = ControlInputs::from_array([0.05, -0.04, 0.02, 0.03]);
    let mut with = PilotModelPrediction::new(
        &model,
        &PilotParameters::default(),
        &PmpSettings::default(),
        0.012,
    )
    .unwrap();
    let mut without = PilotModelPrediction::new(
        &model,
        &PilotParameters::default(),
        &PmpSettings {
            input_offset: InputOffset::None,
        },
        0.012,
    )
    .unwrap();
    for k in 0..200 {
        let observed = main.outputs(&x, &applied);
        if k % 2 == 0 {
            with.observe(&observed);
            without.observe(&observed);
        }
        main.step(&mut x, &applied);
    }
    let current = head_reference(&main.outputs(&x, &applied));
    let mut p = vec![[0.0; 6]; N];
    with.predict(&x, &applied, &mut p);
    for c in 0..6 {
        assert!(
            (p[0][c] - current[c]).abs() < 1e-12,
            "channel {c}: {} vs {}",
            p[0][c],
            current[c]
        );
    }
    let mut q = vec![[0.0; 6]; N];
    without.predict(&x, &applied, &mut q);
    let jump: f64 = (0..6)
        .map(|c| (q[0][c] - current[c]).abs())
        .fold(0.0, f64::max);
    assert!(jump > 1e-3, "without δd the prediction should jump: {jump}");
}

#[test]
fn six_ms_main_simulation_with_exact_pilot_is_predicted_closely() {
    // Human at 6 ms, prediction at 12 ms: the only differences are the pilot's sampling of its
    // observations and δd held constant. Over the first second (83 samples) the prediction
    // stays within 10 % of the signal's own excursion in every channel (measured: 0.4–6 %,
    // fz the largest).
    let model = default_model().unwrap();
    let main = HelicopterStepper::new(&model, &HelicopterStepperSettings { dt: 0.006 }).unwrap();
    let human = PilotModel::new(&PilotParameters::default(), &PilotSettings { dt: 0.006 }).unwrap();
    let mut pmp = PilotModelPrediction::new(
        &model,
        &PilotParameters::default(),
        &PmpSettings::default(),
        0.012,
    )
    .unwrap();
    let mut x = disturbed(&model, &main);
    let mut hs = human.rest_state();
    let mut delta = ControlInputs::default();
    let mut prediction = vec![[0.0; 6]; N];
    let mut reference = Vec::new();
    let at = 300; // 1.8 s, an even step (an MPMCA cycle)
    for k in 0..at + 2 * 84 {
        let observed: HelicopterOutputs = main.outputs(&x, &delta);
        delta = human.step(&mut hs, &observed);
        if k % 2 == 0 {
            pmp.observe(&observed);
            if k == at {
                pmp.predict(&x, &delta, &mut prediction);
            }
        }
        let y = head_reference(&main.step(&mut x, &delta));
        if k >= at && (k - at) % 2 == 0 {
            reference.push(y);
        }
    }
    for c in 0..6 {
        let excursion = reference
            .iter()
            .map(|r| (r[c] - reference[0][c]).abs())
            .fold(1e-6, f64::max);
        let err = (0..84)
            .map(|i| (prediction[i][c] - reference[i][c]).abs())
            .fold(0.0, f64::max);
        assert!(
            err < 0.1 * excursion,
            "channel {c}: error {err}, excursion {excursion}"
        );
    }
}
