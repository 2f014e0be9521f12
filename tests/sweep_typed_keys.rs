//! Issue 20: a sweep overrides keys of the typed `[plant]` and `[controller.mpmca]` with dotted
//! paths on the merged TOML, before the scenario is typed: each point's scenario carries the
//! value as the typed field, and a misspelt or mistyped key fails at planning, naming the point
//! and the key.

use cuebench::scenario::Scenario;
use cuebench::sweep::{point_scenarios, SweepSpec};

fn spec(axis_key: &str, values: &str) -> SweepSpec {
    SweepSpec::from_toml_str(
        &format!(
            "[sweep]\nname = \"typed\"\n[set]\nduration = 1.2\ncontroller.mpmca.fallback.braking_ramp = 0.05\n\
             [[axis]]\nname = \"a\"\nkey = \"{axis_key}\"\nvalues = {values}\n"
        ),
        "typed.toml",
    )
    .unwrap()
}

#[test]
fn a_sweep_sets_typed_keys_by_dotted_path() {
    let points = point_scenarios(&spec("plant.transport_delay_s", "[0.024, 0.06]")).unwrap();
    assert_eq!(points.len(), 2);
    for ((_, text), (delay, lag)) in points.iter().zip([(0.024, 2), (0.06, 5)]) {
        let table: toml::Table = text.parse().unwrap();
        let s = Scenario::from_layers(vec![("point".into(), table)]).unwrap();
        assert_eq!(s.plant.transport_delay_s, delay);
        // 24 ms and 60 ms at 12 ms cycles.
        assert_eq!(s.timing().measurement_lag_cycles, lag);
        assert_eq!(s.controller.mpmca.fallback.braking_ramp, 0.05);
    }
}

#[test]
fn a_wrong_typed_key_in_a_sweep_fails_at_planning_naming_point_and_key() {
    let e = point_scenarios(&spec("plant.transport_delay", "[0.024]"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("point 0")
            && e.contains("`plant.transport_delay`")
            && e.contains("unknown field"),
        "{e}"
    );
    let e = point_scenarios(&spec("controller.mpmca.horizon_steps", "[\"many\"]"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`controller.mpmca.horizon_steps`") && e.contains("invalid type"),
        "{e}"
    );
}
