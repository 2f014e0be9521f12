//! The vehicle: continuity, determinism, replay, preview, and a stable synthetic hover.

use super::*;
use crate::scenario::{by_name, from_overlay_str, Scenario};

fn frames(s: &Scenario, cycles: usize) -> Vec<ReferenceFrame> {
    let mut v = Vehicle::from_scenario(s).unwrap();
    (0..cycles).map(|_| v.next_cycle().clone()).collect()
}

#[test]
fn default_vehicle_sends_continuous_pmp_predictions_every_cycle() {
    // 3 s of the default scenario (synthetic pilot, PMP): N = 409 rows at 12 ms, and row 0
    // equals ŷ at every cycle (δd continuity, Fig. 7).
    let s = Scenario::default_embedded();
    let f = frames(&s, 250);
    for (j, fr) in f.iter().enumerate() {
        assert_eq!(fr.prediction.len(), 409);
        assert!((fr.time - j as f64 * 0.012).abs() < 1e-12);
        for c in 0..6 {
            assert!(
                (fr.prediction[0][c] - fr.reference[c]).abs() < 1e-12,
                "cycle {j} channel {c}"
            );
        }
    }
    // The synthetic pilot is not the prediction model: after 2 s the 1 s-ahead prediction
    // differs from what happened (but stays within 1 m/s² / 0.2 rad/s of it).
    let (a, b) = (&f[150], &f[150 + 83]);
    let diff: Vec<f64> = (0..6)
        .map(|c| (a.prediction[83][c] - b.reference[c]).abs())
        .collect();
    assert!(diff.iter().any(|d| *d > 1e-6), "{diff:?}");
    assert!(
        diff[..3].iter().all(|d| *d < 1.0) && diff[3..].iter().all(|d| *d < 0.2),
        "{diff:?}"
    );
}

#[test]
fn same_seed_same_flight_other_seed_other_flight() {
    let s = Scenario::default_embedded();
    let a = frames(&s, 100);
    let b = frames(&s, 100);
    assert_eq!(a, b);
    let other = from_overlay_str("[vehicle]\nseed = 2\n", "seed2.toml").unwrap();
    let c = frames(&other, 100);
    assert_ne!(a.last().unwrap().reference, c.last().unwrap().reference);
}

#[test]
fn synthetic_pilot_hovers_stably_for_a_minute() {
    // The perturbed pilot must keep the (unstable, integrating) helicopter in hover: body
    // speed stays below 2 m/s and attitude rates below 0.5 rad/s over 60 s (EDP: the
    // predictor does not matter here and PMP would cost 5000 prediction runs).
    let s = from_overlay_str("[prediction]\nmethod = \"edp\"\n", "edp.toml").unwrap();
    let mut v = Vehicle::from_scenario(&s).unwrap();
    let mut max_speed: f64 = 0.0;
    let mut max_rate: f64 = 0.0;
    for _ in 0..5000 {
        let f = v.next_cycle();
        let u = f.helicopter_velocity;
        max_speed = max_speed.max((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt());
        max_rate = max_rate.max(f.reference[3].abs().max(f.reference[4].abs()));
    }
    assert!(
        max_speed < 2.0 && max_rate < 0.5,
        "speed {max_speed} rate {max_rate}"
    );
    assert!(
        max_speed > 0.01,
        "the remnant and gusts must move it: {max_speed}"
    );
}

#[test]
fn replaying_the_applied_inputs_reproduces_the_flight_bit_for_bit() {
    let s = from_overlay_str("duration = 2.0\n", "short.toml").unwrap();
    let mut v = Vehicle::from_scenario(&s).unwrap();
    let flown: Vec<ReferenceFrame> = (0..150).map(|_| v.next_cycle().clone()).collect();
    let csv = RecordedInputs {
        dt: 0.006,
        inputs: v.applied_log().to_vec(),
    }
    .to_csv();
    let recorded = RecordedInputs::parse(&csv, "flown.csv", 0.006).unwrap();
    let mut settings = s.vehicle.clone();
    settings.source = VehicleSource::Recorded;
    let mut r = Vehicle::new(&settings, &s.prediction, Some(recorded), 2.0).unwrap();
    for (j, f) in flown.iter().enumerate() {
        assert_eq!(r.next_cycle(), f, "cycle {j}");
    }
}

#[test]
fn preview_of_an_excitation_is_its_exact_future() {
    let s = by_name("doublet-fy").unwrap();
    let e = Excitation::Doublet(s.vehicle.doublet.clone());
    let f = frames(&s, 10);
    let last = f.last().unwrap();
    for i in [0, 100, 408] {
        assert_eq!(last.prediction[i], e.value(last.time + i as f64 * 0.012));
    }
    // 1 m/s² doublet from 2 s: at t = 0.108 s + 2 s ahead (row 158 → 2.004 s) it is +1.
    assert_eq!(f[9].prediction[158][1], 1.0);
    assert!(last.helicopter_velocity[0].is_nan());
}

#[test]
fn recorded_fixture_loads_and_covers_a_minute() {
    // fixtures/pilot/hover_trial_1.csv: the applied inputs of the default synthetic pilot
    // (seed 1), made by `cargo run --example record_hover_trials`.
    let s = by_name("hover-recorded").unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(&s.vehicle.recorded.file);
    let r = RecordedInputs::read(&path, 0.006).unwrap();
    assert!(r.duration() >= 60.0, "{}", r.duration());
    // Its first 2 s are the live synthetic flight bit for bit (inputs at round-trip precision;
    // tests/prediction_experiment.rs checks the whole minute).
    let live = frames(&Scenario::default_embedded(), 150);
    let mut settings = s.vehicle.clone();
    settings.source = VehicleSource::Recorded;
    let mut v = Vehicle::new(&settings, &s.prediction, Some(r), 60.0).unwrap();
    for f in &live {
        let g = v.next_cycle();
        assert_eq!(g.reference, f.reference, "t {}", f.time);
    }
}

/// A stick that plays back scripted raw axes, then reports no reading (`None`).
struct ScriptedStick {
    axes: Vec<[f64; 4]>,
    next: usize,
}

impl StickSource for ScriptedStick {
    fn poll(&mut self) -> Option<[f64; 4]> {
        let a = self.axes.get(self.next).copied();
        self.next += 1;
        a
    }
}

/// `[vehicle.gamepad]` as the identity: left x → δr, left y → δp, right x → δψ, right y → δc,
/// sign 1, no dead zone, no expo, scale 1, trim 0.
fn identity_gamepad(v: &mut VehicleSettings) {
    v.source = VehicleSource::Gamepad;
    let axes = [
        StickAxis::LeftX,
        StickAxis::LeftY,
        StickAxis::RightX,
        StickAxis::RightY,
    ];
    let g = &mut v.gamepad;
    for (m, axis) in [&mut g.roll, &mut g.pitch, &mut g.pedals, &mut g.collective]
        .into_iter()
        .zip(axes)
    {
        *m = AxisMapping {
            axis,
            sign: 1.0,
            dead_zone: 0.0,
            expo: 0.0,
            scale: 1.0,
            trim: 0.0,
        };
    }
}

#[test]
fn a_stick_replaying_the_synthetic_inputs_flies_the_same_flight_bit_for_bit() {
    // Independent reference: the synthetic flight itself. Through the identity mapping the stick
    // delivers exactly the pilot's applied inputs, so every frame (reference, PMP prediction
    // from the estimated pilot state, inputs) must match.
    let s = from_overlay_str("duration = 2.0\n", "short.toml").unwrap();
    let mut v = Vehicle::from_scenario(&s).unwrap();
    let flown: Vec<ReferenceFrame> = (0..150).map(|_| v.next_cycle().clone()).collect();
    let axes: Vec<[f64; 4]> = v.applied_log().iter().map(|d| d.to_array()).collect();
    let peak = axes.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(peak < 1.0, "inputs must fit the stick range, peak {peak}");
    let mut settings = s.vehicle.clone();
    identity_gamepad(&mut settings);
    let stick = Box::new(ScriptedStick { axes, next: 0 });
    let mut g = Vehicle::with_stick(&settings, &s.prediction, stick, 2.0).unwrap();
    for (j, f) in flown.iter().enumerate() {
        assert_eq!(g.next_cycle(), f, "cycle {j}");
    }
}

#[test]
fn a_lost_stick_holds_the_last_inputs() {
    // Two vehicle steps of deflection, then `None`: every later step applies the second
    // sample (mapped by the identity), not zero and not NaN.
    let s = Scenario::default_embedded();
    let mut settings = s.vehicle.clone();
    identity_gamepad(&mut settings);
    let held = [0.1, -0.05, 0.02, 0.03];
    let stick = Box::new(ScriptedStick {
        axes: vec![[0.2, 0.2, 0.2, 0.2], held],
        next: 0,
    });
    let mut g = Vehicle::with_stick(&settings, &s.prediction, stick, 1.0).unwrap();
    for _ in 0..5 {
        g.next_cycle();
    }
    let log = g.applied_log();
    assert_eq!(log[0].to_array(), [0.2; 4]);
    assert!(log[1..].iter().all(|d| d.to_array() == held));
    assert!(g.next_cycle().reference.iter().all(|x| x.is_finite()));
}

#[test]
fn hover_gamepad_scenario_is_a_realtime_gamepad_flight() {
    let s = by_name("hover-gamepad").unwrap();
    assert_eq!(s.vehicle.source, VehicleSource::Gamepad);
    assert_eq!(s.clock.mode, crate::scenario::ClockMode::Realtime);
    // Documented defaults (fixtures/scenarios/default.toml): mode 2, pitch inverted.
    assert_eq!(s.vehicle.gamepad.pitch.axis, StickAxis::RightY);
    assert_eq!(s.vehicle.gamepad.pitch.sign, -1.0);
    // A gamepad source without a stick is refused, naming what is missing.
    let e = Vehicle::new(&s.vehicle, &s.prediction, None, 1.0)
        .err()
        .unwrap();
    assert!(e.to_string().contains("needs its stick"), "{e}");
}

#[cfg(not(feature = "gamepad"))]
#[test]
fn without_the_feature_the_gamepad_source_says_how_to_build_it() {
    let s = by_name("hover-gamepad").unwrap();
    let e = Vehicle::from_scenario(&s).err().unwrap().to_string();
    assert!(e.contains("--features gamepad"), "{e}");
}

#[test]
fn a_bad_gamepad_key_is_named_in_the_scenario_error() {
    let e = from_overlay_str("[vehicle.gamepad.pedals]\nexpo = 2.0\n", "pad.toml")
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("pad.toml") && e.contains("vehicle.gamepad.pedals.expo"),
        "{e}"
    );
}

#[test]
fn hover_gusts_scales_the_default_noise_without_restating_it() {
    // Issue 16's strong-gust hover: 5× the default disturbance and 3× the remnant, as factors
    // on the default's RMS values (which it does not restate).
    let d = Scenario::default_embedded();
    let g = by_name("hover-gusts").unwrap();
    let (ds, gs) = (&d.vehicle.synthetic, &g.vehicle.synthetic);
    assert_eq!((ds.remnant_scale, ds.disturbance_scale), (1.0, 1.0));
    assert_eq!((gs.remnant_scale, gs.disturbance_scale), (3.0, 5.0));
    assert_eq!(gs.remnant_rms, ds.remnant_rms);
    assert_eq!(gs.disturbance_rms, ds.disturbance_rms);
    // The pilot and the helicopter are linear about the hover, so the cues' deviation from the
    // trim grows by a factor between the two scales (3 and 5) over 10 s of the same seed (EDP:
    // the predictor does not change the reference). Measured: fx 4.73, fy 3.56, wx 3.38.
    let edp = "[prediction]\nmethod = \"edp\"\n";
    let calm = from_overlay_str(edp, "calm.toml").unwrap();
    let mut gusty = from_overlay_str(edp, "gusty.toml").unwrap();
    gusty.vehicle.synthetic = gs.clone();
    let rms = |s: &Scenario, c: usize| {
        let f = frames(s, 834);
        let mean = f.iter().map(|fr| fr.reference[c]).sum::<f64>() / f.len() as f64;
        (f.iter()
            .map(|fr| (fr.reference[c] - mean).powi(2))
            .sum::<f64>()
            / f.len() as f64)
            .sqrt()
    };
    for c in [0, 1, 3] {
        let ratio = rms(&gusty, c) / rms(&calm, c);
        assert!(
            (2.5..=5.5).contains(&ratio),
            "channel {c}: rms ratio {ratio}"
        );
    }
}
