//! Experiments II and III (issue 8): the α grid, the averaging, the committed hover-trial
//! fixtures and a tiny end-to-end run of each experiment.

use cuebench::closed_loop_experiments::{
    aggregate, experiment_alpha_grid, hover_trial_csv, hover_trial_path, prediction_scenario,
    run_cwa_experiment, run_prediction_experiment, CueingFigures, CwaExperimentSettings,
    PredictionExperimentSettings, Predictor, TrialResult, TRIAL_DURATION_S,
};
use cuebench::run_folder::ChannelValues;
use cuebench::scenario::{PredictionMethod, Scenario};
use cuebench::vehicle::Vehicle;
use std::path::Path;

#[test]
fn alpha_grid_is_13_log_spaced_values_from_0_1_to_10() {
    let a = experiment_alpha_grid();
    // Issue 8: 13 values, log-spaced, covering 0.1–10.
    assert_eq!(a.len(), 13);
    assert_eq!(a[0], 0.1);
    assert_eq!(a[12], 10.0);
    // Log-spaced: constant ratio 100^(1/12) = 10^(1/6) between neighbours (analytic).
    let r = 10f64.powf(1.0 / 6.0);
    for w in a.windows(2) {
        assert!((w[1] / w[0] - r).abs() < 1e-12, "{w:?}");
    }
    // The middle value is the geometric mean of the ends: 1.
    assert!((a[6] - 1.0).abs() < 1e-12);
    // The experiment set is the grid plus the PMP.
    let set = Predictor::experiment_set();
    assert_eq!(set.len(), 14);
    assert_eq!(set[13], Predictor::Pmp);
}

fn result(trial: u32, predictor: Predictor, j_y: f64, e0: f64) -> TrialResult {
    TrialResult {
        trial,
        predictor,
        figures: CueingFigures {
            j_y,
            e: [e0, 2.0 * e0, 0.0, 0.0, 0.0, 1.0].into(),
            j_y_step: Some(2.0 * j_y),
            e_per_sample_step: Some([10.0 * e0, 0.0, 0.0, 0.0, 0.0, 0.0].into()),
        },
        wall_time_s: 0.0,
        cycles: 0,
        early_stop: None,
    }
}

#[test]
fn aggregation_averages_each_predictor_over_its_trials() {
    let edp = Predictor::Edp { alpha: 2.5 };
    let other = Predictor::Edp { alpha: 0.1 };
    let results = vec![
        result(1, edp, 1.0, 0.5),
        result(1, Predictor::Pmp, 0.2, 0.1),
        result(2, edp, 3.0, 1.5),
        result(2, Predictor::Pmp, 0.4, 0.3),
    ];
    let m = aggregate(&results, &[other, edp, Predictor::Pmp]);
    // `other` has no results and is left out; the order follows the predictor list.
    assert_eq!(m.len(), 2);
    assert_eq!(m[0].predictor, edp);
    assert_eq!(m[0].trials, 2);
    // Means by hand: (1 + 3)/2 = 2, e_fx (0.5 + 1.5)/2 = 1, e_fy (1 + 3)/2 = 2, e_wz 1.
    assert!((m[0].figures.j_y - 2.0).abs() < 1e-15);
    let want: ChannelValues = [1.0, 2.0, 0.0, 0.0, 0.0, 1.0].into();
    assert_eq!(m[0].figures.e, want);
    // PMP: (0.2 + 0.4)/2 = 0.3, e_fx (0.1 + 0.3)/2 = 0.2.
    assert!((m[1].figures.j_y - 0.3).abs() < 1e-15);
    assert!((m[1].figures.e.fx - 0.2).abs() < 1e-15);
}

#[test]
fn committed_hover_trials_are_reproduced_by_their_generator() {
    // fixtures/pilot/hover_trial_{1..5}.csv were written by examples/record_hover_trials.rs;
    // the generator must reproduce them byte for byte (same seed → same flight).
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/pilot");
    for seed in 1..=5u32 {
        let path = hover_trial_path(&dir, seed);
        let committed = std::fs::read_to_string(&path).expect("fixture present");
        let fresh = hover_trial_csv(u64::from(seed), TRIAL_DURATION_S).unwrap();
        assert!(
            committed == fresh,
            "{} differs from its generator",
            path.display()
        );
        // 60 s at 6 ms: 10 000 rows (+ header) — the paper's 60 s trials.
        assert_eq!(committed.lines().count(), 10_001);
    }
    // Different pilots fly different trials.
    let a = std::fs::read_to_string(hover_trial_path(&dir, 1)).unwrap();
    let b = std::fs::read_to_string(hover_trial_path(&dir, 2)).unwrap();
    assert_ne!(a, b);
}

#[test]
fn replaying_a_committed_trial_flies_its_recorded_hover_for_the_whole_minute() {
    // The hovering helicopter is open-loop unstable, so a replay stays in the flown hover only
    // if it applies the very inputs the pilot applied. Inputs rounded to 6 digits (the first
    // version of these fixtures) reproduced the flight to 1e-6 for the first seconds and left
    // it after about 50 s. Expected values: the live synthetic flight of the same seed.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/pilot");
    for seed in [1u32, 5] {
        let mut live_s = Scenario::default_embedded();
        live_s.duration = TRIAL_DURATION_S;
        live_s.vehicle.seed = u64::from(seed);
        live_s.prediction.method = PredictionMethod::Edp;
        let alpha = live_s.prediction.edp.alpha;
        let replay_s = prediction_scenario(
            &hover_trial_path(&dir, seed),
            TRIAL_DURATION_S,
            Predictor::Edp { alpha },
        );
        let mut live = Vehicle::from_scenario(&live_s).unwrap();
        let mut replay = Vehicle::from_scenario(&replay_s).unwrap();
        let cycles = (TRIAL_DURATION_S / live_s.prediction.dt).round() as usize;
        for c in 0..cycles {
            let want = live.next_cycle().reference;
            let got = replay.next_cycle().reference;
            assert_eq!(got, want, "trial {seed}, cycle {c}");
        }
    }
}

#[test]
fn tiny_prediction_experiment_gives_finite_figures_and_files() {
    let settings = PredictionExperimentSettings {
        trials: vec![1],
        trials_dir: Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/pilot"),
        duration: 0.6,
        predictors: vec![Predictor::Edp { alpha: 2.5 }, Predictor::Pmp],
        jobs: 2,
    };
    let report = run_prediction_experiment(&settings, None).unwrap();
    assert_eq!(report.sessions.len(), 2);
    assert_eq!(report.means.len(), 2);
    for m in &report.means {
        // J_y (27) is a sum of norms over 50 cycles: finite and positive (y^e ≠ ŷ in general:
        // the MPMCA cannot track ŷ exactly).
        assert!(m.figures.j_y.is_finite() && m.figures.j_y > 0.0, "{m:?}");
        assert!(
            m.figures.e.fz.is_finite() && m.figures.e.wx.is_finite(),
            "{m:?}"
        );
    }
    assert_eq!(report.early_stops(), 0);
    assert!(report.pmp_below_every_edp.is_some());
    // 0.6 s at 12 ms: 50 cycles per session; a session with fewer must carry its stop event.
    for s in &report.sessions {
        assert!(s.cycles >= 50 || s.early_stop.is_some(), "{s:?}");
        assert!(s.cycles < 50 || s.early_stop.is_none(), "{s:?}");
    }
    let dir = std::env::temp_dir().join(format!("cuebench-predexp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("fig18.png");
    report.plot(&png).unwrap();
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
    assert_eq!(json["means"][1]["predictor"]["method"], "pmp");
    assert!(json["means"][0]["j_y"].as_f64().unwrap().is_finite());
    // CSV: a header and one line per predictor.
    assert_eq!(report.means_csv().lines().count(), 3);
    assert_eq!(report.sessions_csv().lines().count(), 3);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn tiny_cwa_experiment_scores_both_algorithms() {
    let settings = CwaExperimentSettings {
        seeds: vec![1],
        duration: 0.6,
        hover_score_start: 0.1,
        jobs: 2,
    };
    let r = run_cwa_experiment(&settings, None).unwrap();
    assert_eq!(r.pilots.len(), 1);
    let p = &r.pilots[0];
    // D (29) is a mean speed, m/s: finite and ≥ 0; the hover starts at rest, so over 0.6 s the
    // helicopter stays slow (< 1 m/s).
    for d in [p.d_mpmca, p.d_cwa] {
        let d = d.expect("record reaches past the window start");
        assert!(d.is_finite() && (0.0..1.0).contains(&d), "{d}");
    }
    assert!(p.j_y_mpmca.is_finite() && p.j_y_cwa.is_finite());
    assert_eq!(r.csv().lines().count(), 2);
}

#[test]
fn the_motion_perceiving_pilot_hovers_differently_with_the_mpmca_and_the_cwa() {
    // Issue 18: before, the pilot felt nothing, so D was bit-identical for both algorithms
    // (0.178991 and 0.223982 for seeds 1 and 2 at 30 s with either). Now the vestibular
    // channels act on the cabin's measured motion, and the CWA (rates scaled by 0.3, tilt
    // coordination) moves the cabin differently from the MPMCA: D must differ. 3 s, D from
    // 1 s (the motion channel acts after its 0.2 s delay).
    let settings = CwaExperimentSettings {
        seeds: vec![1],
        duration: 3.0,
        hover_score_start: 1.0,
        jobs: 2,
    };
    let r = run_cwa_experiment(&settings, None).unwrap();
    let p = &r.pilots[0];
    let (m, c) = (p.d_mpmca.unwrap(), p.d_cwa.unwrap());
    println!("D mpmca {m:.6}, D cwa {c:.6} m/s");
    assert!(p.early_stops.is_empty(), "{:?}", p.early_stops);
    assert!(
        (m - c).abs() > 1e-6 * m.abs().max(c.abs()),
        "D no longer identical: {m} vs {c}"
    );
    assert_eq!(r.mean_d_difference, Some(m - c));
}

#[test]
fn the_paper_forms_sum_the_six_ms_steps_with_the_cycle_rows_among_them() {
    // One 0.6 s session of trial 1 (PMP). The vehicle's step log holds ŷ at every 6 ms step;
    // its even steps are the cycles' references bit for bit (the frame of cycle k is ŷ at step
    // 2k), so the paper's eq. (27) with y^e held is the 12 ms J_y plus the odd steps' terms.
    let trial = hover_trial_path(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/pilot"),
        1,
    );
    let s = prediction_scenario(&trial, 0.6, Predictor::Pmp);
    let r = cuebench::session::run_session(&s, None).unwrap();
    let log = &r.vehicle_references;
    let rows: Vec<_> = r
        .records
        .iter()
        .filter(|c| c.expected.iter().all(|v| v.is_finite()))
        .collect();
    // 0.6 s at 12 ms: 50 cycles and the row answering the plant's final state.
    assert_eq!(rows.len(), 51);
    assert!(log.len() >= 100, "{} steps", log.len());
    let w = cuebench::metrics::wy_diagonal();
    let mut odd = 0.0;
    let mut even = 0;
    for (k, c) in rows.iter().enumerate() {
        let Some(step) = log.get(2 * k) else { continue };
        assert_eq!(*step, c.reference, "cycle {k}");
        even += 1;
        if let Some(next) = log.get(2 * k + 1) {
            odd += (0..6)
                .map(|i| w[i] * (c.expected[i] - next[i]).powi(2))
                .sum::<f64>()
                .sqrt();
        }
    }
    assert!(even >= 50);
    let (f, summary) = cuebench::closed_loop_experiments::figures_of(&s, 0.1, &r);
    let j12 = summary.cueing_cost_j_y;
    let j6 = f.j_y_step.unwrap();
    assert!(odd > 0.0);
    assert!(
        (j6 - (j12 + odd)).abs() <= 1e-9 * j6,
        "J_y 6 ms {j6} vs 12 ms {j12} + odd steps {odd}"
    );
    // Eq. (28) as printed: every channel a finite, non-negative sum here (ŷ never exactly 0
    // on a step with error in this trial's first 0.6 s, or the channel would be +∞).
    let e = f.e_per_sample_step.unwrap();
    assert!(e.iter().all(|x| *x >= 0.0), "{e:?}");
}
