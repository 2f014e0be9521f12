//! The OM discretisation against the independent oracle (python-control ZOH at 12 ms).

use controller::config::OscillationModelConfig;
use controller::oscillation_model::DiscreteOm;
use nalgebra::Vector3;

fn oracle() -> serde_json::Value {
    let text = include_str!("../../fixtures/controller/om_zoh_12ms.json");
    serde_json::from_str(text).expect("fixture parses")
}

#[test]
fn zoh_transfer_functions_match_oracle() {
    let om = DiscreteOm::new(&OscillationModelConfig::default(), 0.012);
    let o = oracle();
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        let (num, den) = om.axis_transfer_function(i);
        let get = |key: &str| -> Vec<f64> {
            o["OM"][axis][key]
                .as_array()
                .expect("array")
                .iter()
                .map(|v| v.as_f64().expect("number"))
                .collect()
        };
        let (num_ref, den_ref) = (get("num_z"), get("den_z"));
        for c in 0..3 {
            assert!(
                (num[c] - num_ref[c]).abs() < 1e-9,
                "axis {axis} num[{c}]: {} vs oracle {}",
                num[c],
                num_ref[c]
            );
            assert!(
                (den[c] - den_ref[c]).abs() < 1e-9,
                "axis {axis} den[{c}]: {} vs oracle {}",
                den[c],
                den_ref[c]
            );
        }
    }
}

#[test]
fn steady_state_passes_force_with_unit_dc_gain() {
    // Unit DC gain (eq. (12)): at the steady state the OM output equals the input force.
    let om = DiscreteOm::new(&OscillationModelConfig::default(), 0.012);
    let f = Vector3::new(0.3, -1.2, 9.81);
    let o = om.steady_state(&f);
    let y = om.c * o + om.d * f;
    assert!(
        (y - f).amax() < 1e-9,
        "OM output at steady state {y:?} vs force {f:?}"
    );
    assert!(
        (om.a * o + om.b * f - o).amax() < 1e-12,
        "steady state is not stationary"
    );
}

#[test]
fn excluded_om_is_identity_pass_through() {
    let om = DiscreteOm::new(&OscillationModelConfig::Excluded, 0.012);
    let f = Vector3::new(1.0, 2.0, 3.0);
    let o = om.steady_state(&f);
    assert_eq!(om.c * o + om.d * f, f);
}
