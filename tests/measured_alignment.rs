//! The session's alignment of the measured signals (`session::align_measurements` with
//! `session::measurement_lag_cycles`): row k must hold the measurement of the motion commanded
//! in cycle k. Checked on the lateral identification experiment (MPMCA without OM, an fy sum
//! of sines, 1.5 s period, 8 lines, lead-in + 2 analysed periods) against an emulator whose
//! mount is stiff (`MountConfig::stiff`, 400 rad/s, ζ 0.7) and whose IMU sits at the head
//! point, so that nothing but timing separates f^m from f^e.
//!
//! Expected values, from the timing (plant/src/delay_line.rs, src/nodes/plant_server.rs,
//! controller/src/rti.rs): the MPMCA's y^e of cycle k is the output over the segment from its
//! initial state x_k to the set-point x_{k+1} it sends; the plant reaches that set-point one
//! transport delay D after accepting it, so the segment is the plant's cycle k + D/T − 1, whose
//! IMU sample goes out with the state of cycle k + D/T. Aligned with that lag, a stiff chain
//! is a unit gain without delay: the delay fitted to the phase of f^m/f^e at the excited
//! lines is 0 up to the servo and mount (≪ 1 ms), and the aligned rail position equals the
//! rail set-point of the same row up to the servo's tracking error. One cycle off, the delay
//! is ∓12 ms and the position differs by one cycle's travel.

use cuebench::identify::{channel_index, AxisExperiment, ClosedLoopSettings};
use cuebench::session::run_session;
use plant::MountConfig;

/// Delay τ (s) of `measured` behind `expected` fitted to their cross-spectral phase at the
/// `bins` of one period of `n` samples, over `periods` whole periods: minimises
/// Σ (arg H_b + ω_b τ)² with H_b = X_m(b)/X_e(b). Also returns the largest |1 − |H_b|| and
/// each line's (ω_b, −arg H_b / ω_b).
fn delay_and_gain(
    expected: &[f64],
    measured: &[f64],
    n: usize,
    bins: &[usize],
    dt: f64,
) -> (f64, f64, Vec<(f64, f64)>) {
    let len = expected.len();
    let periods = len / n;
    assert_eq!(periods * n, len);
    let dft = |x: &[f64], b: usize| {
        // Bin b of one period is bin b·periods of the whole record.
        let k = (b * periods) as f64;
        let (mut re, mut im) = (0.0, 0.0);
        for (i, v) in x.iter().enumerate() {
            let ph = -std::f64::consts::TAU * k * i as f64 / len as f64;
            re += v * ph.cos();
            im += v * ph.sin();
        }
        (re, im)
    };
    let (mut num, mut den, mut gain_err) = (0.0, 0.0, 0.0f64);
    let mut lines = Vec::new();
    for &b in bins {
        let (er, ei) = dft(expected, b);
        let (mr, mi) = dft(measured, b);
        // H = M / E.
        let e2 = er * er + ei * ei;
        let hr = (mr * er + mi * ei) / e2;
        let hi = (mi * er - mr * ei) / e2;
        let w = std::f64::consts::TAU * b as f64 / (n as f64 * dt);
        let phase = hi.atan2(hr);
        num += -phase * w;
        den += w * w;
        gain_err = gain_err.max((1.0 - hr.hypot(hi)).abs());
        lines.push((w, -phase / w));
    }
    (num / den, gain_err, lines)
}

#[test]
fn a_stiff_chain_is_measured_without_delay_in_the_row_of_its_command() {
    let settings = ClosedLoopSettings {
        period_s: Some(1.5),
        periods: 2,
        line_count: Some(8),
    };
    let mut experiment = AxisExperiment::new('y', &settings).unwrap();
    // The experiment's own shape (period, lines, duration) plus a stiff mount and the IMU at
    // the head point, as one more scenario layer.
    let s = &experiment.scenario;
    let layer: toml::Table = toml::from_str(&format!(
        "duration = {}\n\
         [vehicle.sum_of_sines]\nperiod = {}\ncount = {}\n\
         [plant.imu]\noffset_h = [0.0, 0.0, 0.0]\n",
        s.duration, s.vehicle.sum_of_sines.period, s.vehicle.sum_of_sines.count
    ))
    .unwrap();
    let mut layer = layer;
    let plant = layer["plant"].as_table_mut().unwrap();
    plant.insert(
        "mount".into(),
        toml::Value::try_from(MountConfig::stiff()).unwrap(),
    );
    experiment.scenario = s.with_layer("stiff-mount test", layer).unwrap();
    let result = run_session(&experiment.scenario, None).unwrap();
    assert!(result.plant_summary.stop.is_none(), "plant stopped");
    let dt = experiment.sample_time_s();
    let layout = experiment.layout;
    let used = experiment.samples();
    assert!(result.records.len() >= used);
    let window = &result.records[layout.lead_in_samples..used];
    let c = channel_index('y');
    let expected: Vec<f64> = window.iter().map(|r| r.expected[c]).collect();
    let measured: Vec<f64> = window.iter().map(|r| r.measured[c]).collect();
    let (tau, gain_err, lines) = delay_and_gain(
        &expected,
        &measured,
        layout.samples_per_period,
        &experiment.bins,
        dt,
    );
    for (w, t) in &lines {
        eprintln!("ω = {w:6.2} rad/s: delay {:+.2} ms", t * 1e3);
    }
    eprintln!(
        "lag {} cycles: fitted delay {:+.3} ms, max |1 − |H|| = {gain_err:.4}",
        result.measurement_lag_cycles,
        tau * 1e3
    );
    assert!(
        tau.abs() < 1e-3,
        "f^m_y is {:+.2} ms behind f^e_y in the aligned rows (expected 0 ± 1 ms; one cycle \
         off would be ∓12 ms)",
        tau * 1e3
    );
    assert!(
        gain_err < 0.05,
        "|f^m/f^e| differs from 1 by {gain_err} at an excited line"
    );
    // Rail: the aligned measured position of row k is the set-point sent in row k.
    let (mut err2, mut travel2) = (0.0, 0.0);
    for pair in window.windows(2) {
        let (r, next) = (&pair[0], &pair[1]);
        err2 += (r.position_measured[0] - r.position_setpoint[0]).powi(2);
        travel2 += (next.position_setpoint[0] - r.position_setpoint[0]).powi(2);
    }
    let (err, travel) = (err2.sqrt(), travel2.sqrt());
    eprintln!("rail: rms(q^m − q^sp) {err:.3e}, rms travel per cycle {travel:.3e} (root sums)");
    assert!(
        err < 0.05 * travel,
        "aligned rail position differs from its row's set-point by {err:.3e} (root sum), \
         one cycle's travel is {travel:.3e}"
    );
}
