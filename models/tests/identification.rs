//! Identification of the OM (paper section 4.1) on synthetic records of a known OM: the truth
//! is DESIGN.md §4's corrected Table 2, simulated in continuous time (RK4, 1 ms) and sampled at
//! the MPMCA's 12 ms, so every expected number below is the configured truth or an analytic
//! property of the DFT.

use models::identification::{
    estimate_bla, identify_axis, synthesize_record, AmplitudeShape, IdentificationError,
    IdentificationInput, LineSelection, Multisine, MultisineSettings, OmCoefficients,
    SyntheticRecord, SyntheticRecordSettings,
};
use models::lti::{Complex, Polynomial, StateSpace, TransferFunction};
use models::oscillation::{OscillationAxis, OscillationModel};
use rustfft::FftPlanner;

fn design() -> Multisine {
    Multisine::design(&MultisineSettings::default()).unwrap()
}

/// An input path f̂ → f^e unlike identity: a second-order high-pass at 0.5 rad/s (ζ 0.7, like
/// a washout) times a lead-lag 0.8 (0.05 s + 1)/(0.1 s + 1) (scaling and phase).
fn washout_like_path() -> StateSpace {
    let hp = TransferFunction::new(
        Polynomial::new(vec![1.0, 0.0, 0.0]),
        Polynomial::second_order(0.7, 0.5),
    )
    .unwrap();
    let ll = TransferFunction::new(
        Polynomial::new(vec![0.8 * 0.05, 0.8]),
        Polynomial::new(vec![0.1, 1.0]),
    )
    .unwrap();
    StateSpace::from_transfer_function(&hp)
        .unwrap()
        .series(&StateSpace::from_transfer_function(&ll).unwrap())
        .unwrap()
}

fn record(
    d: &Multisine,
    path: Option<&StateSpace>,
    axis: &OscillationAxis,
    noise: f64,
) -> SyntheticRecord {
    let settings = SyntheticRecordSettings {
        lead_in_samples: d.samples_per_period(),
        periods: 4,
        measured_noise_std_mps2: noise,
        noise_seed: 17,
        ..SyntheticRecordSettings::default()
    };
    synthesize_record(d, path, &axis.state_space().unwrap(), &settings).unwrap()
}

fn identify(d: &Multisine, r: &SyntheticRecord) -> models::identification::IdentifiedOm {
    let input = IdentificationInput::for_design(
        d,
        d.samples_per_period(),
        &r.reference,
        &r.expected,
        &r.measured,
    );
    identify_axis(&input).unwrap()
}

/// (ω relative error, ζ absolute error) of poles and zeros.
fn errors(got: &OscillationAxis, want: &OscillationAxis) -> [f64; 4] {
    [
        (got.poles.omega / want.poles.omega - 1.0).abs(),
        (got.poles.zeta - want.poles.zeta).abs(),
        (got.zeros.omega / want.zeros.omega - 1.0).abs(),
        (got.zeros.zeta - want.zeros.zeta).abs(),
    ]
}

#[test]
fn multisine_lines_lie_on_fft_bins_without_leakage() {
    let d = design();
    let n = d.samples_per_period();
    let lines = d.lines();
    // Paper section 4.1: 15 sines between 0.3 and 45 rad/s, distinct and ascending.
    assert_eq!(lines.len(), 15);
    assert!(lines[0].omega_rad_s >= 0.3 && lines[14].omega_rad_s <= 45.0);
    assert!(lines.windows(2).all(|w| w[1].bin > w[0].bin));
    // Default resolution 2π/(3490 · 0.012 s) = 0.150026 rad/s, so bin 2 = 0.30005 rad/s is the
    // lowest line and bin 299 = 44.86 rad/s the highest (hand computation).
    assert_eq!((lines[0].bin, lines[14].bin), (2, 299));
    // DFT of one period: a cosine A cos(2πki/N + φ) on bin k gives A N/2 e^{jφ} there and
    // nothing elsewhere (analytic).
    let mut x: Vec<Complex> = d
        .samples(n)
        .into_iter()
        .map(|v| Complex::new(v, 0.0))
        .collect();
    FftPlanner::<f64>::new().plan_fft_forward(n).process(&mut x);
    let peak = lines.iter().map(|l| l.amplitude_mps2).fold(0.0, f64::max) * n as f64 / 2.0;
    for (k, xk) in x.iter().enumerate().take(n / 2).skip(1) {
        match lines.iter().find(|l| l.bin == k) {
            Some(l) => {
                let want = Complex::from_polar(l.amplitude_mps2 * n as f64 / 2.0, l.phase_rad);
                assert!(
                    (*xk - want).norm() < 1e-9 * peak,
                    "bin {k}: {} vs {want}",
                    *xk
                );
            }
            None => assert!(
                xk.norm() < 1e-10 * peak,
                "leakage at bin {k}: {}",
                xk.norm()
            ),
        }
    }
    // Periodic to the last bit, and the continuous value agrees with the samples.
    assert_eq!(d.sample(5), d.sample(5 + 3 * n));
    assert!((d.value(5.0 * 0.012) - d.sample(5)).abs() < 1e-12);
    // Constant displacement below 1.5 rad/s: the 0.30005 rad/s line has 0.1 (0.30005/1.5)².
    assert!((lines[0].amplitude_mps2 - 0.1 * (lines[0].omega_rad_s / 1.5).powi(2)).abs() < 1e-15);
    assert_eq!(lines[14].amplitude_mps2, 0.1);
}

#[test]
fn phases_follow_the_seed() {
    let a = design();
    let b = design();
    assert_eq!(a, b, "same seed, same design");
    let c = Multisine::design(&MultisineSettings {
        seed: 9,
        ..MultisineSettings::default()
    })
    .unwrap();
    assert_eq!(a.bins(), c.bins());
    assert!(a
        .lines()
        .iter()
        .zip(c.lines())
        .all(|(x, y)| x.phase_rad != y.phase_rad));
}

#[test]
fn noise_free_recovery_of_all_three_axes() {
    // f^e = f̂ (no input path): the identified pairs must equal the configured ones up to the
    // RK4 and rounding error, far below the 1 % / 0.01 of the noisy case.
    let d = design();
    for axis in OscillationModel::default().axes() {
        let om = identify(&d, &record(&d, None, axis, 0.0));
        let e = errors(&om.fit.axis, axis);
        println!("noise-free {axis:?}: errors {e:?}, cost {}", om.fit.cost);
        assert!(e[0] < 1e-6 && e[2] < 1e-6, "ω errors {e:?}");
        assert!(e[1] < 1e-6 && e[3] < 1e-6, "ζ errors {e:?}");
        assert!(om.fit.cost < 1e-10, "eq. (11) cost {}", om.fit.cost);
        assert!(om
            .estimate
            .lines
            .iter()
            .all(|l| l.coherence_measured > 0.999_999));
    }
}

#[test]
fn input_path_cancels_in_the_ratio_of_cross_spectra() {
    // f^e = G f̂ with a washout-like G: eq. (9) divides S_f̂,fm by S_f̂,fe, so G cancels and the
    // lateral truth [0.46, 58.6]/[0.06, 21.1] comes back.
    let d = design();
    let axis = OscillationModel::default().y;
    let g = washout_like_path();
    let r = record(&d, Some(&g), &axis, 0.0);
    let om = identify(&d, &r);
    let e = errors(&om.fit.axis, &axis);
    println!("with input path: {:?}, errors {e:?}", om.fit.axis);
    assert!(e.iter().all(|x| *x < 1e-6), "errors {e:?}");
    // The path matters: the naive ratio f^m/f̂ (treating f̂ as the input) misses Ho by more
    // than 50 % at the lowest line, where |G(j0.3)| ≈ 0.8 · 0.3²/0.25 · … ≈ 0.27.
    let naive = estimate_bla(
        d.sample_time_s(),
        &r.reference,
        &r.reference,
        &r.measured,
        &d.layout(d.samples_per_period()),
        &d.line_selection(),
    )
    .unwrap();
    let truth = OmCoefficients::from_axis(&axis);
    let l0 = &naive.lines[0];
    let rel = (l0.response() / truth.frequency_response(l0.omega_rad_s) - 1.0).norm();
    assert!(rel > 0.5, "naive ratio error {rel}");
}

#[test]
fn noisy_recovery_within_one_percent_and_one_hundredth() {
    // White noise of 0.02 m/s² on f^m (a clean MEMS IMU at 12 ms), input path present, seed 17:
    // Issue 8 / the brief: ω within 1 %, ζ within 0.01.
    let d = design();
    let g = washout_like_path();
    for axis in OscillationModel::default().axes() {
        let om = identify(&d, &record(&d, Some(&g), axis, 0.02));
        let e = errors(&om.fit.axis, axis);
        println!("noisy {:?}: errors {e:?}", om.fit.axis);
        assert!(e[0] < 0.01, "pole ω error {}", e[0]);
        assert!(e[1] < 0.01, "pole ζ error {}", e[1]);
        // The zeros are weaker in the data: y's ω̄ = 58.6 rad/s lies above the top line at
        // 44.9 rad/s, so only its low-frequency effect is seen (measured: 1.1 %, 0.009).
        assert!(e[2] < 0.03, "zero ω̄ error {}", e[2]);
        assert!(e[3] < 0.02, "zero ζ̄ error {}", e[3]);
        // Noise shows in the quality figures: coherence below 1, finite SNR.
        let min_coh = om
            .estimate
            .lines
            .iter()
            .map(|l| l.coherence_measured)
            .fold(1.0, f64::min);
        assert!(min_coh < 0.999_999 && min_coh > 0.5, "coherence {min_coh}");
        assert!(om
            .estimate
            .lines
            .iter()
            .all(|l| l.snr.is_finite() && l.snr > 1.0));
    }
}

#[test]
fn a_known_measurement_delay_is_removed_before_the_fit() {
    // f^m recorded 4 samples (48 ms, the emulator's transport delay) after f^e: eq. (10) has no
    // delay term, so uncompensated the lateral model comes out wrong; with measured_delay_s =
    // 0.048 the truth returns (the shift is exactly e^{−jωτ} in the DFT of periodic data).
    let d = design();
    let axis = OscillationModel::default().y;
    let r = record(&d, None, &axis, 0.0);
    let delay = 4;
    let mut late = vec![r.measured[0]; delay];
    late.extend_from_slice(&r.measured[..r.measured.len() - delay]);
    let mut input = IdentificationInput::for_design(
        &d,
        d.samples_per_period(),
        &r.reference,
        &r.expected,
        &late,
    );
    let raw = identify_axis(&input).unwrap();
    let e_raw = errors(&raw.fit.axis, &axis);
    // Measured: the zeros absorb the delay's phase (ζ̄ off by ~1.0) and the pole frequency is
    // off by ~1.3 %, beyond the 1 % asked of the identification.
    assert!(e_raw[0] > 0.01 && e_raw[3] > 0.3, "raw {e_raw:?}");
    input.measured_delay_s = 0.048;
    let fixed = identify_axis(&input).unwrap();
    let e = errors(&fixed.fit.axis, &axis);
    assert!(e.iter().all(|x| *x < 1e-6), "compensated {e:?}");
}

#[test]
fn synthetic_records_are_deterministic() {
    let d = design();
    let axis = OscillationModel::default().x;
    let a = record(&d, None, &axis, 0.02);
    let b = record(&d, None, &axis, 0.02);
    assert_eq!(a, b);
}

#[test]
fn detected_lines_equal_the_design() {
    let d = design();
    let r = record(&d, None, &OscillationModel::default().z, 0.0);
    let est = estimate_bla(
        d.sample_time_s(),
        &r.reference,
        &r.expected,
        &r.measured,
        &d.layout(d.samples_per_period()),
        &LineSelection::Detect {
            relative_threshold: 1e-4,
        },
    )
    .unwrap();
    let bins: Vec<usize> = est.lines.iter().map(|l| l.bin).collect();
    assert_eq!(bins, d.bins());
    assert_eq!(est.periods, 4);
}

#[test]
fn error_cases_name_the_problem() {
    let d = design();
    let n = d.samples_per_period();
    let r = d.samples(n + n / 2);
    // Too short: one and a half periods, lead-in 0, two periods needed.
    let input = IdentificationInput::for_design(&d, 0, &r, &r, &r);
    let err = identify_axis(&input).unwrap_err();
    assert_eq!(
        err,
        IdentificationError::TooShortRecord {
            samples: n + n / 2,
            needed: 2 * n,
            lead_in_samples: 0,
            samples_per_period: n,
            min_periods: 2,
        }
    );
    assert!(
        err.to_string().contains("record too short: 5235 samples"),
        "{err}"
    );

    // No excitation: a constant reference (gravity on z) with detected lines.
    let flat = vec![9.81; 3 * n];
    let mut input = IdentificationInput::for_design(&d, 0, &flat, &flat, &flat);
    input.lines = LineSelection::Detect {
        relative_threshold: 1e-4,
    };
    assert!(matches!(
        identify_axis(&input),
        Err(IdentificationError::NoExcitation { .. })
    ));
    // The MPMCA did not follow f̂ at all (f^e zero): eq. (9) undefined.
    let r = d.samples(3 * n);
    let zero = vec![0.0; 3 * n];
    let err = identify_axis(&IdentificationInput::for_design(&d, 0, &r, &zero, &r)).unwrap_err();
    assert!(
        err.to_string().contains("expected f^e does not follow"),
        "{err}"
    );
    // NaN at sample 7 of f^m.
    let mut m = r.clone();
    m[7] = f64::NAN;
    assert_eq!(
        identify_axis(&IdentificationInput::for_design(&d, 0, &r, &r, &m)).unwrap_err(),
        IdentificationError::NonFinite {
            signal: "measured",
            index: 7
        }
    );
    // Lengths differ.
    assert!(matches!(
        identify_axis(&IdentificationInput::for_design(&d, 0, &r, &r[1..], &r)),
        Err(IdentificationError::LengthMismatch { .. })
    ));
    // 15 lines cannot fit between 0.3 and 1 rad/s at 0.15 rad/s resolution.
    let err = Multisine::design(&MultisineSettings {
        omega_max_rad_s: 1.0,
        ..MultisineSettings::default()
    })
    .unwrap_err();
    assert!(matches!(
        err,
        IdentificationError::InvalidSetting {
            name: "line_count",
            ..
        }
    ));
    // A non-positive corner of the amplitude shape is rejected.
    assert!(Multisine::design(&MultisineSettings {
        amplitude_shape: AmplitudeShape::ConstantDisplacementBelow { corner_rad_s: -1.0 },
        ..MultisineSettings::default()
    })
    .is_err());
}
