//! Table 3 (issue 8) on the emulator, lateral axis: one 1 m/s² doublet in fy (2–4 s) with and
//! without the oscillation model in the MPMCA, through `cuebench experiment oscillation`.
//! Criterion from issue 8 (the paper reports a factor of about 4): with the OM the lateral
//! RMS(f^e − f^m) falls by at least 2.

use std::process::Command;

#[test]
fn the_om_at_least_halves_the_lateral_expected_minus_measured_error() {
    let out = std::env::temp_dir().join(format!("cuebench-osc-test-{}", std::process::id()));
    let output = Command::new(env!("CARGO_BIN_EXE_cuebench"))
        .args([
            "experiment",
            "oscillation",
            "--axes",
            "y",
            "--duration",
            "4.6",
        ])
        .arg("--out")
        .arg(&out)
        .arg("--json")
        .output()
        .expect("cuebench runs");
    assert!(
        output.status.success(),
        "experiment failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON report");
    // The `--json` envelope (src/json_output.rs): the run folder made under --out.
    assert_eq!(
        report["format_version"],
        cuebench::json_output::JSON_FORMAT_VERSION
    );
    assert!(std::path::Path::new(report["run_folder"].as_str().unwrap()).starts_with(&out));
    let row = &report["rows"][0];
    let with = row["rms_with_om"].as_f64().unwrap();
    let without = row["rms_without_om"].as_f64().unwrap();
    println!("fy: RMS(f^e - f^m) with OM {with:.4}, without {without:.4} m/s²");
    assert!(with.is_finite() && without.is_finite() && with > 0.0);
    assert!(
        without >= 2.0 * with,
        "the OM should at least halve the lateral error: with {with}, without {without}"
    );
    assert_eq!(
        report["verdict"]["lateral_halved"],
        serde_json::Value::Bool(true)
    );
    let _ = std::fs::remove_dir_all(&out);
}
