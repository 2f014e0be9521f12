//! Shared by the `regress_*` tests: run one registered regression scenario by name.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::Arc;

use cuebench::regress::{regress_registry, run_one, RegressContext, ScenarioRun};

pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures")
}

/// A context whose recordings go to `<target tmp>/regress-tests/<test>/` (one folder per
/// test, so tests running in parallel never share a file).
pub fn context(test: &str) -> RegressContext {
    RegressContext {
        golden_dir: fixtures().join("golden"),
        out_dir: PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join("regress-tests")
            .join(test),
        controller_binary: Some(PathBuf::from(env!("CARGO_BIN_EXE_cuebench"))),
    }
}

/// Runs the registered regression scenario `name` for test `test`.
pub fn run_for(test: &str, name: &str) -> ScenarioRun {
    let entry = regress_registry(&fixtures())
        .into_iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no regression scenario `{name}`"));
    run_one(&entry, &context(test), Arc::new(|_| {})).unwrap_or_else(|e| panic!("{name}: {e:#}"))
}

/// Runs scenario `name` in a folder of its own.
pub fn run(name: &str) -> ScenarioRun {
    run_for(name, name)
}

/// The plant recording of scenario `name` run by [`run_for`] for `test`.
pub fn plant_recording(test: &str, name: &str) -> String {
    let path = context(test).out_dir.join(name).join("plant.csv");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

pub fn figure(run: &ScenarioRun, name: &str) -> f64 {
    run.figure(name)
        .unwrap_or_else(|| panic!("figure `{name}` missing: {:?}", run.figures))
}

/// The criteria every fault scenario must meet (issue 9): no axis leaves its limits; once
/// commands are missing the stop starts within `missing_cycles_max`; after a stop the plant
/// is at rest; recordings hold every cycle, parseable. Each is a check the run made; this
/// asserts they were made and held.
pub fn assert_common_criteria(run: &ScenarioRun) {
    let limits = run
        .checks
        .iter()
        .find(|c| c.name.starts_with("inside limits"))
        .expect("the run checks the limits");
    assert!(limits.passed, "{}", limits.detail);
    for c in &run.checks {
        assert!(c.passed, "criterion `{}` failed: {}", c.name, c.detail);
    }
    assert!(run.check("plant recording whole").is_some());
    assert_eq!(
        figure(run, "plant_rows"),
        figure(run, "cycles_run"),
        "the plant recording holds one row per cycle applied"
    );
    if figure(run, "stopped") == 1.0 {
        assert!(run.check("stopped under control").is_some_and(|c| c.passed));
    }
}
