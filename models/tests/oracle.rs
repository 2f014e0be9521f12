//! Checks against the independent reference figures in `fixtures/oracle/` (python-control 0.10,
//! exact delays; provenance in fixtures/oracle/README.md).

use models::helicopter::{default_model, OnAxisTransferFunctions, INPUT_NAMES, OUTPUT_NAMES};
use models::lti::{Complex, TransferFunction};
use models::oscillation::OscillationModel;
use models::pilot::{neuromuscular, LoopAnalysisSettings, PilotLoop, PilotParameters};

const FREQRESP: &str = include_str!("../../fixtures/oracle/freqresp.csv");
const PILOT_LOOPS: &str = include_str!("../../fixtures/oracle/pilot_loops.json");
const OM_ZOH: &str = include_str!("../../fixtures/oracle/om_zoh_12ms.json");

/// Rows (system, ω, magnitude, phase_deg) of freqresp.csv. The file prints ω rounded to about
/// six digits; the oracle evaluated the exact grid (60 log-spaced points, 0.05–100 rad/s, per its
/// README), so each row's ω is replaced by the grid value it rounds from (checked to 1e-5).
fn oracle_rows() -> Vec<(String, f64, f64, f64)> {
    let grid = models::lti::log_space(0.05, 100.0, 60);
    FREQRESP
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let num = |i: usize| f[i].trim().parse::<f64>().unwrap();
            let printed = num(1);
            let exact = grid
                .iter()
                .copied()
                .min_by(|a, b| (a - printed).abs().total_cmp(&(b - printed).abs()))
                .unwrap();
            assert!(
                (exact - printed).abs() < 1e-5 * printed,
                "{printed} not on the grid"
            );
            (f[0].to_string(), exact, num(2), num(3))
        })
        .collect()
}

fn assert_matches(name: &str, h: Complex, omega: f64, magnitude: f64, phase_deg: f64) {
    let rel = (h.norm() - magnitude).abs() / magnitude;
    assert!(
        rel < 1e-6,
        "{name} at {omega}: |H| {} vs {magnitude}",
        h.norm()
    );
    // The oracle phase is unwrapped only within the principal value: compare modulo 360°.
    let d = h.arg().to_degrees() - phase_deg;
    let d = d - 360.0 * (d / 360.0).round();
    assert!(
        d.abs() < 1e-5,
        "{name} at {omega}: phase {} vs {phase_deg}",
        h.arg().to_degrees()
    );
}

#[test]
fn transfer_functions_match_oracle_frequency_responses() {
    let t = OnAxisTransferFunctions::default();
    let om = OscillationModel::default();
    let nms = neuromuscular(&PilotParameters::default().neuromuscular).unwrap();
    let systems: Vec<(&str, TransferFunction)> = vec![
        ("H_z_dc", t.height_from_collective.clone()),
        ("H_psi_dpsi", t.heading_from_pedals.clone()),
        ("H_theta_dp", t.pitch_from_cyclic.clone()),
        ("H_u_dp", t.forward_velocity_from_cyclic()),
        ("H_phi_dr", t.roll_from_cyclic.clone()),
        ("H_v_dr", t.lateral_velocity_from_cyclic()),
        ("Y_nms", nms),
        ("OM_x", om.x.transfer_function().unwrap()),
        ("OM_y", om.y.transfer_function().unwrap()),
        ("OM_z", om.z.transfer_function().unwrap()),
    ];
    let rows = oracle_rows();
    for (name, tf) in &systems {
        let mine: Vec<_> = rows.iter().filter(|r| r.0 == *name).collect();
        assert_eq!(mine.len(), 60, "{name}: oracle rows");
        for (_, w, m, p) in mine {
            assert_matches(name, tf.frequency_response(*w), *w, *m, *p);
        }
    }
}

#[test]
fn helicopter_fixture_matches_oracle_frequency_responses() {
    // The committed state-space fixture (not the TFs) against the oracle.
    let model = default_model().unwrap();
    let idx = |names: &[&str], n: &str| names.iter().position(|x| *x == n).unwrap();
    let channels = [
        ("H_z_dc", "delta_c", "h"),
        ("H_psi_dpsi", "delta_psi", "psi"),
        ("H_theta_dp", "delta_p", "theta"),
        ("H_u_dp", "delta_p", "u"),
        ("H_phi_dr", "delta_r", "phi"),
        ("H_v_dr", "delta_r", "v"),
    ];
    let rows = oracle_rows();
    for (name, input, output) in channels {
        let (i, o) = (idx(&INPUT_NAMES, input), idx(&OUTPUT_NAMES, output));
        for (_, w, m, p) in rows.iter().filter(|r| r.0 == name) {
            let h = model.system().frequency_response(*w).unwrap()[(o, i)];
            assert_matches(name, h, *w, *m, *p);
        }
    }
}

#[test]
fn pilot_loops_match_oracle_crossover_and_phase_margin() {
    let oracle: serde_json::Value = serde_json::from_str(PILOT_LOOPS).unwrap();
    let params = PilotParameters::default();
    let settings = LoopAnalysisSettings::default();
    for (key, l) in [
        ("height", PilotLoop::Height),
        ("heading", PilotLoop::Heading),
        ("pitch_inner", PilotLoop::PitchInner),
        ("roll_inner", PilotLoop::RollInner),
    ] {
        let a = l.analyse(&params, &settings).unwrap();
        let wc = oracle[key]["crossover_rad_s"].as_f64().unwrap();
        let pm = oracle[key]["phase_margin_deg"].as_f64().unwrap();
        let (my_wc, my_pm) = (
            a.margins.crossover_rad_s.unwrap(),
            a.margins.phase_margin_deg.unwrap(),
        );
        // Oracle printed to 4 decimals (rad/s) and 2 decimals (deg), at most 0.1° for height.
        assert!((my_wc - wc).abs() < 1e-3, "{key}: ωc {my_wc} vs {wc}");
        assert!((my_pm - pm).abs() < 0.06, "{key}: PM {my_pm} vs {pm}");
        assert!(a.closed_loop_stable, "{key}");
    }
    // The paper: height crosses over at 2.8 rad/s, heading at 0.92 rad/s (section 5.2.2).
    let h = PilotLoop::Height.analyse(&params, &settings).unwrap();
    assert!((2.8..2.95).contains(&h.margins.crossover_rad_s.unwrap()));
}

#[test]
fn oscillation_model_zoh_matches_oracle_discrete_transfer_functions() {
    let oracle: serde_json::Value = serde_json::from_str(OM_ZOH).unwrap();
    let dt = oracle["dt_s"].as_f64().unwrap();
    let om = OscillationModel::default();
    for (key, axis) in [("x", &om.x), ("y", &om.y), ("z", &om.z)] {
        let d = axis.discretize(dt).unwrap();
        let tf = d.to_transfer_function(0, 0).unwrap();
        let lead = tf.den().leading();
        let vec = |k: &str| -> Vec<f64> {
            oracle["OM"][key][k]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        };
        for (mine, theirs, what) in [
            (tf.num().coefficients(), vec("num_z"), "num"),
            (tf.den().coefficients(), vec("den_z"), "den"),
        ] {
            assert_eq!(mine.len(), theirs.len(), "{key} {what}");
            for (a, b) in mine.iter().zip(&theirs) {
                assert!(
                    (a / lead - b).abs() < 1e-10,
                    "{key} {what}: {} vs {b}",
                    a / lead
                );
            }
        }
        let dc = d.dc_gain().unwrap()[(0, 0)];
        assert!((dc - oracle["OM"][key]["dc_gain"].as_f64().unwrap()).abs() < 1e-12);
    }
}
