//! `cargo bench -p models --bench prediction`: cost of the helicopter and pilot steppers and of
//! one PMP-style prediction (copy both states, run 4.9 s ahead at 6 ms = 817 steps, computing the
//! head reference each step). Prints median and percentiles. Under `cargo test --all-targets`
//! (no `--bench` argument) it runs a few iterations only, as a smoke test.

use models::helicopter::{
    default_model, head_reference, ControlInputs, HelicopterOutputs, HelicopterStepper,
    HelicopterStepperSettings,
};
use models::pilot::{PilotModel, PilotParameters, PilotSettings};
use std::hint::black_box;
use std::time::Instant;

fn percentiles(name: &str, mut samples_us: Vec<f64>) {
    samples_us.sort_by(f64::total_cmp);
    let q = |p: f64| samples_us[((samples_us.len() - 1) as f64 * p).round() as usize];
    println!(
        "{name:<40} median {:>9.2} µs   p90 {:>9.2} µs   p99 {:>9.2} µs   max {:>9.2} µs   (n = {})",
        q(0.5),
        q(0.9),
        q(0.99),
        q(1.0),
        samples_us.len()
    );
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let reps = if full { 500 } else { 3 };
    let model = default_model().expect("default fixture");
    let heli = HelicopterStepper::new(&model, &HelicopterStepperSettings::default()).unwrap();
    let pilot = PilotModel::new(&PilotParameters::default(), &PilotSettings::default()).unwrap();
    let mut hs = heli.trim_state();
    hs.vector_mut()[0] = 0.1;
    let mut ps = pilot.rest_state();
    let mut delta = ControlInputs::default();
    // Warm up into a non-trivial state.
    for _ in 0..1000 {
        let y = heli.outputs(&hs, &delta);
        delta = pilot.step(&mut ps, &y);
        heli.step(&mut hs, &delta);
    }

    let mut t_heli = Vec::with_capacity(reps);
    let mut t_pilot = Vec::with_capacity(reps);
    let mut t_pred = Vec::with_capacity(reps);
    let mut prediction = vec![[0.0; 6]; 817];
    for _ in 0..reps {
        let mut h = hs.clone();
        let t = Instant::now();
        for _ in 0..1000 {
            black_box(heli.step(&mut h, black_box(&delta)));
        }
        t_heli.push(t.elapsed().as_secs_f64() * 1e6 / 1000.0);

        let mut p = ps.clone();
        let obs = HelicopterOutputs {
            u: 0.1,
            theta: 0.01,
            ..Default::default()
        };
        let t = Instant::now();
        for _ in 0..1000 {
            black_box(pilot.step(&mut p, black_box(&obs)));
        }
        t_pilot.push(t.elapsed().as_secs_f64() * 1e6 / 1000.0);

        let t = Instant::now();
        let (mut h, mut p) = (hs.clone(), ps.clone());
        let mut d = delta;
        for row in prediction.iter_mut() {
            let y = heli.outputs(&h, &d);
            d = pilot.step(&mut p, &y);
            *row = head_reference(&heli.step(&mut h, &d));
        }
        black_box(&prediction);
        t_pred.push(t.elapsed().as_secs_f64() * 1e6);
    }
    percentiles("helicopter step (15 states)", t_heli);
    percentiles("pilot step (4 loops, delay lines)", t_pilot);
    percentiles("PMP prediction: copy + 817 steps (4.9 s)", t_pred);
}
