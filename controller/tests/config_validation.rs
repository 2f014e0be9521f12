//! Configuration validation names the field and the reason; the defaults are the paper's.

use controller::config::{GridConfig, MpcConfig};
use controller::grid::TimeGrid;

#[test]
fn defaults_are_the_paper_configuration_and_valid() {
    let c = MpcConfig::default();
    c.validate().expect("defaults are valid");
    // Table 1 text: Tp = 4.9 s at 12 ms, N = 409 (409 · 0.012 = 4.908 s).
    assert_eq!(c.horizon_steps, 409);
    assert!((c.horizon_time() - 4.908).abs() < 1e-12);
    assert_eq!(c.weights.output, [1.0, 1.0, 0.5, 10.0, 10.0, 10.0]);
    assert_eq!(c.weights.input, [0.2, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.2]);
    assert_eq!(
        c.neutral[..8],
        [4.45, -1.15, -1.44, 1.42, 1.51, 0.30, -1.51, 1.55]
    );
}

#[test]
fn bad_fields_are_named() {
    let mut c = MpcConfig::default();
    c.weights.input[3] = 0.0;
    let e = c.validate().unwrap_err();
    assert_eq!(e.field, "weights.input[3]");
    assert!(e.to_string().contains("weights.input[3]") && e.to_string().contains("> 0"));

    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let mut c = MpcConfig::default();
        c.fallback.braking_ramp = bad;
        let e = c.validate().unwrap_err();
        assert_eq!(e.field, "fallback.braking_ramp");
        assert!(e.to_string().contains(&format!("got {bad}")), "{e}");
    }

    let mut c = MpcConfig::default();
    c.neutral[2] = -3.0; // outside axis 2's -2.1447 .. -0.8727
    assert_eq!(c.validate().unwrap_err().field, "neutral[2]");

    let mut c = MpcConfig::default();
    c.limits.position_min[0] = 10.0;
    assert!(c
        .validate()
        .unwrap_err()
        .field
        .starts_with("limits.position_min[0]"));

    let c = MpcConfig {
        grid: GridConfig::Geometric { stages: 1 },
        ..MpcConfig::default()
    };
    assert_eq!(c.validate().unwrap_err().field, "grid.geometric.stages");

    let c = MpcConfig {
        cycle_time: f64::NAN,
        ..MpcConfig::default()
    };
    assert_eq!(c.validate().unwrap_err().field, "cycle_time");
}

#[test]
fn config_parses_from_json_with_defaults_filled_in() {
    let c: MpcConfig =
        serde_json::from_str(r#"{"horizon_steps": 100, "grid": {"geometric": {"stages": 40}}}"#)
            .expect("parses");
    assert_eq!(c.horizon_steps, 100);
    assert_eq!(c.weights, MpcConfig::default().weights);
    assert!(
        serde_json::from_str::<MpcConfig>(r#"{"horizon_step": 100}"#).is_err(),
        "unknown field accepted"
    );
}

#[test]
fn geometric_grid_covers_the_horizon() {
    let c = MpcConfig {
        grid: GridConfig::Geometric { stages: 60 },
        ..MpcConfig::default()
    };
    let g = TimeGrid::new(&c);
    assert_eq!(g.stages(), 60);
    // First step is the cycle, steps grow, the sum is Tp = 4.908 s, weights sum to 1.
    assert_eq!(g.dt[0], 0.012);
    assert!(g.dt.windows(2).take(58).all(|w| w[1] > w[0]));
    assert!((g.time[60] - 4.908).abs() < 1e-12);
    assert!((g.weight.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    let u = TimeGrid::new(&MpcConfig::default());
    assert!(u.is_uniform() && (u.weight[0] - 1.0 / 409.0).abs() < 1e-18);
}
