//! End-to-end: `cuebench identify --from-csv` on the committed synthetic lateral recording
//! (fixtures/identification/synthetic_y.csv, made by tests/identify_fixture.rs from the
//! DESIGN.md §4 lateral OM [0.46, 58.6]/[0.06, 21.1]), and its error messages.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fixture() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/identification/synthetic_y.csv")
}

fn cuebench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cuebench"))
        .args(args)
        .output()
        .expect("run cuebench")
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cuebench-identify-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn identifies_the_lateral_om_of_the_fixture() {
    let out_dir = temp_dir("ok");
    let f = fixture();
    let out = cuebench(&[
        "identify",
        "--from-csv",
        f.to_str().unwrap(),
        "--axis",
        "y",
        "--truth",
        "default",
        "--json",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // The `--json` envelope (src/json_output.rs), naming the --out folder.
    assert_eq!(
        v["format_version"],
        cuebench::json_output::JSON_FORMAT_VERSION
    );
    assert_eq!(v["run_folder"], out_dir.to_str().unwrap());
    // The generator's design: 12 ms, 1745-sample period (detected), one period of lead-in.
    assert!((v["sample_time_s"].as_f64().unwrap() - 0.012).abs() < 1e-12);
    assert_eq!(v["samples_per_period"], 1745);
    assert_eq!(v["lead_in_samples"], 1745);
    let axes = v["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 1);
    let y = &axes[0];
    assert_eq!(y["axis"], "y");
    assert_eq!(y["periods"], 2);
    assert_eq!(
        y["lines"].as_array().unwrap().len(),
        15,
        "15 sines, paper section 4.1"
    );
    let num = |p: &[&str]| {
        p.iter()
            .fold(y, |v, k| &v[*k])
            .as_f64()
            .unwrap_or_else(|| panic!("{p:?}"))
    };
    // Truth [0.06, 21.1] poles: ω within 1 %, ζ within 0.01 (issue 8 asks 5 % / 0.02 on the
    // emulator); the zeros, above the 45 rad/s band for y, within 3 % / 0.02.
    assert!((num(&["poles", "omega"]) / 21.1 - 1.0).abs() < 0.01);
    assert!((num(&["poles", "zeta"]) - 0.06).abs() < 0.01);
    assert!((num(&["zeros", "omega"]) / 58.6 - 1.0).abs() < 0.03);
    assert!((num(&["zeros", "zeta"]) - 0.46).abs() < 0.02);
    // Table 2's ×10³ coefficients agree with the pairs: b2 = 10³/ω² (eq. 12 vs eq. 10).
    let b2 = y["coefficients_x1e3"][3].as_f64().unwrap();
    assert!((b2 - 1e3 / num(&["poles", "omega"]).powi(2)).abs() < 1e-9);
    assert!((num(&["errors", "pole_omega_relative"])).abs() < 0.01);
    // Files: the JSON and a PNG Bode plot.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("identify.json")).unwrap())
            .unwrap();
    assert_eq!(json["axes"][0]["axis"], "y");
    let png = std::fs::read(out_dir.join("bode_y.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
    let _ = std::fs::remove_dir_all(out_dir);
}

#[test]
fn truth_from_a_toml_file_sets_the_reported_errors() {
    // A configured lateral pole at 22.155 rad/s (5 % above the fixture's 21.1): the reported
    // relative error is then 21.1/22.155 − 1 ≈ −4.8 %, within the 1 % identification error.
    let dir = temp_dir("truth");
    let toml = "[x.zeros]\nzeta = 0.04\nomega = 36.4\n[x.poles]\nzeta = 0.13\nomega = 24.2\n\
                [y.zeros]\nzeta = 0.46\nomega = 58.6\n[y.poles]\nzeta = 0.06\nomega = 22.155\n\
                [z.zeros]\nzeta = 0.41\nomega = 46.5\n[z.poles]\nzeta = 0.10\nomega = 27.0\n";
    let truth = write(&dir, "truth.toml", toml);
    let f = fixture();
    let out = cuebench(&[
        "identify",
        "--from-csv",
        f.to_str().unwrap(),
        "--truth",
        &truth,
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let e = v["axes"][0]["errors"]["pole_omega_relative"]
        .as_f64()
        .unwrap();
    assert!((e - (21.1 / 22.155 - 1.0)).abs() < 0.01, "{e}");
    assert_eq!(v["axes"][0]["configured"]["poles"]["omega"], 22.155);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn text_table_shows_table2_form_and_the_configured_pair() {
    let f = fixture();
    let out = cuebench(&[
        "identify",
        "--from-csv",
        f.to_str().unwrap(),
        "--truth",
        "default",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("Table 2 form"), "{text}");
    assert!(
        text.contains("configured") && text.contains("[0.460, 58.60]/[0.060, 21.10]"),
        "{text}"
    );
}

fn fails_with(args: &[&str], needle: &str) {
    let out = cuebench(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(
        err.contains(needle),
        "{args:?}: stderr {err:?} lacks {needle:?}"
    );
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn errors_name_file_line_and_column() {
    let dir = temp_dir("err");
    let f = fixture();
    let f = f.to_str().unwrap();
    // The fixture has only y columns.
    fails_with(
        &["identify", "--from-csv", f, "--axis", "x"],
        "axis x: missing column(s) specific_force_reference_x",
    );
    // A bad number on data line 3 (file line 4), column 3.
    let text = std::fs::read_to_string(f).unwrap();
    let original: Vec<String> = text.lines().map(String::from).collect();
    let mut lines = original.clone();
    lines[3] = "0.036,0.1,abc,0.2".into();
    let bad = write(&dir, "bad.csv", &(lines.join("\n") + "\n"));
    fails_with(
        &["identify", "--from-csv", &bad],
        &format!("{bad}:4: column 3 `specific_force_expected_y`: cannot read `abc`"),
    );
    // One and a half periods: too short for lead-in + two periods.
    let short = write(
        &dir,
        "short.csv",
        &(original[..1 + 2 * 1745].join("\n") + "\n"),
    );
    fails_with(
        &["identify", "--from-csv", &short, "--period-samples", "1745"],
        "record too short: 3490 samples, need at least 5235",
    );
    // A constant reference: no excitation (no period to find).
    let mut flat = vec![lines[0].clone()];
    flat.extend((0..100).map(|i| format!("{:.3},0,0,0", i as f64 * 0.012)));
    let flat = write(&dir, "flat.csv", &(flat.join("\n") + "\n"));
    fails_with(&["identify", "--from-csv", &flat], "does not repeat");
    // A truth file that is not an OscillationModel.
    let truth = write(&dir, "truth.json", "{\"x\": 1}");
    fails_with(
        &["identify", "--from-csv", f, "--truth", &truth],
        "truth.json: not an OscillationModel",
    );
    // --rsi-listen and --cms: clear errors before any socket opens (tests/identify_remote.rs
    // runs them).
    fails_with(
        &["identify", "--rsi-listen", "10.0.0.2:49152"],
        "--rsi-listen 10.0.0.2:49152: one RSI session identifies one axis; give --axis x, y or z",
    );
    fails_with(
        &["identify", "--cms", "10.0.0.2:49152"],
        "one RSI session identifies one axis; give --axis x, y or z",
    );
    fails_with(
        &["identify", "--rsi-listen", "10.0.0.2", "--axis", "y"],
        "--rsi-listen 10.0.0.2: not an RSI address (host:port)",
    );
    fails_with(
        &["identify", "--cms", "10.0.0.2", "--axis", "y"],
        "--cms 10.0.0.2: not an RSI address (host:port)",
    );
    fails_with(
        &["identify", "--realtime", "--axis", "y"],
        "--realtime applies to --rsi-listen and --cms only",
    );
    fails_with(
        &["identify", "--connect-timeout-s", "3", "--axis", "y"],
        "--connect-timeout-s applies to --rsi-listen and --cms only",
    );
    fails_with(
        &["identify", "--from-csv", f, "--cms", "x"],
        "exclude each other",
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn identifies_from_a_run_folders_own_recording() {
    // Issue 19: `identify --from-csv` reads the `recording.csv` that `cuebench run` writes
    // (before, it asked for `specific_force_reference_y`). A short multisine run (3 s period,
    // lead-in and two periods; the CWA drives, since identification cancels whatever the
    // controller does between f̂ and f^e) on the default emulator, then the fit: the lateral
    // pole pair lands on the emulator's mount, calibrated to Table 2's y poles.
    let dir = temp_dir("own-recording");
    let scenario = write(
        &dir,
        "sos.toml",
        "base = \"sum-of-sines-fy\"\nduration = 9.5\n[controller]\nkind = \"cwa\"\n\
         [vehicle.sum_of_sines]\nperiod = 3.0\n",
    );
    let out = dir.join("runs");
    let run = cuebench(&[
        "run",
        "--scenario",
        &scenario,
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let folder = std::fs::read_dir(&out)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let recording = folder.join("recording.csv");
    let id = cuebench(&[
        "identify",
        "--from-csv",
        recording.to_str().unwrap(),
        "--axis",
        "y",
        "--json",
    ]);
    assert!(
        id.status.success(),
        "{}",
        String::from_utf8_lossy(&id.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&id.stdout).unwrap();
    let poles = &report["axes"][0]["poles"];
    let table2 = models::oscillation::OscillationModel::default().y.poles;
    let omega = poles["omega"].as_f64().unwrap();
    let zeta = poles["zeta"].as_f64().unwrap();
    assert!(
        (omega / table2.omega - 1.0).abs() < 0.03 && (zeta - table2.zeta).abs() < 0.02,
        "identified poles [{zeta}, {omega}] vs Table 2 [{}, {}]",
        table2.zeta,
        table2.omega
    );
    // The NaN tail of the aligned f^m is left out: 9.5 s = 792 cycles less the lag.
    let samples = report["samples"].as_u64().unwrap();
    assert!((780..792).contains(&samples), "{samples} samples");
    let _ = std::fs::remove_dir_all(dir);
}
