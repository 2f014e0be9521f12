//! Generator of `fixtures/identification/synthetic_y.csv`, the recording `tests/identify_cli.rs`
//! runs `cuebench identify` on, and the check that the committed file is what it generates.
//!
//! The record: the lateral OM of DESIGN.md §4 ([0.46, 58.6]/[0.06, 21.1]) behind a
//! washout-like input path f̂ → f^e, excited by a 15-line multisine (0.3–45 rad/s, seed 8) at
//! the MPMCA's 12 ms with a 1745-sample period (20.94 s), one period of lead-in and two
//! analysed periods, white noise 0.01 m/s² on f^m (seed 3). Regenerate with
//! `CUEBENCH_REGENERATE_FIXTURES=1 cargo test --test identify_fixture`.

use models::identification::{
    synthesize_record, Multisine, MultisineSettings, SyntheticRecordSettings,
};
use models::lti::{Polynomial, StateSpace, TransferFunction};
use models::oscillation::OscillationModel;
use std::fmt::Write as _;
use std::path::PathBuf;

const PATH: &str = "fixtures/identification/synthetic_y.csv";

fn washout_like_path() -> StateSpace {
    // Second-order high-pass at 0.5 rad/s (ζ 0.7) times 0.8 (0.05 s + 1)/(0.1 s + 1).
    let hp = TransferFunction::new(
        Polynomial::new(vec![1.0, 0.0, 0.0]),
        Polynomial::second_order(0.7, 0.5),
    )
    .unwrap();
    let ll = TransferFunction::new(
        Polynomial::new(vec![0.04, 0.8]),
        Polynomial::new(vec![0.1, 1.0]),
    )
    .unwrap();
    StateSpace::from_transfer_function(&hp)
        .unwrap()
        .series(&StateSpace::from_transfer_function(&ll).unwrap())
        .unwrap()
}

fn generate() -> String {
    let design = Multisine::design(&MultisineSettings {
        samples_per_period: 1745,
        ..MultisineSettings::default()
    })
    .unwrap();
    let settings = SyntheticRecordSettings {
        lead_in_samples: 1745,
        periods: 2,
        measured_noise_std_mps2: 0.01,
        noise_seed: 3,
        ..SyntheticRecordSettings::default()
    };
    let om = OscillationModel::default().y.state_space().unwrap();
    let r = synthesize_record(&design, Some(&washout_like_path()), &om, &settings).unwrap();
    let mut s = String::from(
        "time [s],specific_force_reference_y [m/s^2],specific_force_expected_y [m/s^2],\
         specific_force_measured_y [m/s^2]\n",
    );
    for i in 0..r.time_s.len() {
        writeln!(
            s,
            "{:.3},{:.5},{:.5},{:.5}",
            r.time_s[i], r.reference[i], r.expected[i], r.measured[i]
        )
        .unwrap();
    }
    s
}

#[test]
fn committed_fixture_is_what_the_generator_makes() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(PATH);
    let text = generate();
    if std::env::var_os("CUEBENCH_REGENERATE_FIXTURES").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    // Deterministic: a second generation gives the same bytes.
    assert_eq!(text, generate());
    let committed = std::fs::read_to_string(&path).expect("fixture present");
    assert!(
        committed == text,
        "{PATH} differs from the generator output; regenerate it"
    );
    // 1 + 3 · 1745 lines, under the 200 kB budget for fixtures of this kind.
    assert_eq!(committed.lines().count(), 1 + 3 * 1745);
    assert!(committed.len() < 200_000, "{} bytes", committed.len());
}
