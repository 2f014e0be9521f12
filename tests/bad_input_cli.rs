//! Issue 21: large and negative numbers on the command line and in a scenario file are clean
//! errors, given before any allocation or session (each of these panicked, aborted, hung or
//! was misparsed on the main of 2026-12-17).

use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn cuebench(args: &[&str]) -> (Output, Duration) {
    let t0 = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_cuebench"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("cuebench runs");
    (out, t0.elapsed())
}

/// The command fails at once with one clean error line that contains `needle`.
fn refused(args: &[&str], needle: &str) {
    let (out, took) = cuebench(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
    assert!(stderr.contains(needle), "{args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    assert!(!stderr.contains("memory allocation"), "{args:?}: {stderr}");
    // No session started: no plant waited for its controller (10 s accept timeout).
    assert!(took < Duration::from_secs(8), "{args:?} took {took:?}");
}

fn temp_scenario(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cuebench-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn huge_cycle_counts_are_range_errors_not_panics() {
    // `capacity overflow` and `memory allocation of 8000000000000 bytes failed` before.
    for cycles in ["18446744073709551615", "1000000000000", "0"] {
        refused(
            &[
                "plant",
                "--listen",
                "127.0.0.1:0",
                "--realtime",
                "--cycles",
                cycles,
            ],
            "--cycles must be in 1..=7200000",
        );
    }
}

#[test]
fn a_scenario_duration_of_1e300_is_refused_by_plant_and_run() {
    let path = temp_scenario("huge.toml", "duration = 1e300\n");
    let path = path.to_str().unwrap();
    refused(
        &["plant", "--listen", "127.0.0.1:0", "--scenario", path],
        "huge.toml",
    );
    let out_dir =
        std::env::temp_dir().join(format!("cuebench-bad-input-runs-{}", std::process::id()));
    refused(
        &[
            "run",
            "--scenario",
            path,
            "--out",
            out_dir.to_str().unwrap(),
            "--quiet",
        ],
        "`duration`: must be a number of seconds in (0, 86400], got 1e300",
    );
}

#[test]
fn negative_duration_gets_the_range_error_in_both_spellings() {
    // `--duration -1` was "unexpected argument '-1'" while `--duration=-1` got the range.
    let out_dir =
        std::env::temp_dir().join(format!("cuebench-bad-input-neg-{}", std::process::id()));
    for args in [
        ["--duration", "-1"].as_slice(),
        ["--duration=-1"].as_slice(),
    ] {
        let mut all = vec!["run", "--out", out_dir.to_str().unwrap(), "--quiet"];
        all.extend_from_slice(args);
        refused(
            &all,
            "--duration-s must be a number of seconds in (0, 86400], got -1.0",
        );
    }
}

#[test]
fn plant_record_into_a_missing_directory_names_file_operation_and_cause_once() {
    // Was "plant node: socket: No such file or directory (os error 2): No such file or
    // directory (os error 2)": no file, the wrong operation, the cause twice.
    let path = "/nonexistent-cuebench-21/plant.csv";
    let (out, _) = cuebench(&["plant", "--listen", "127.0.0.1:0", "--record", path]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "creating the recording {path}: No such file or directory"
        )),
        "{stderr}"
    );
    assert_eq!(
        stderr.matches("No such file or directory").count(),
        1,
        "{stderr}"
    );
    assert!(!stderr.contains("socket"), "{stderr}");
}

#[test]
fn identify_line_count_0_is_refused_before_the_session() {
    // Was refused only after the whole closed-loop session (39 s).
    let out_dir =
        std::env::temp_dir().join(format!("cuebench-bad-input-id-{}", std::process::id()));
    refused(
        &[
            "identify",
            "--axis",
            "y",
            "--line-count",
            "0",
            "--out",
            out_dir.to_str().unwrap(),
        ],
        "--line-count must be ≥ 1, got 0",
    );
}

#[test]
fn a_negative_or_non_finite_fade_in_is_refused_naming_the_flag() {
    for fade in ["-1", "NaN", "inf"] {
        refused(
            &["bench", "mpc", "--cycles", "1", "--fade-in-s", fade],
            "--fade-in-s must be a time of at least 0 s",
        );
    }
}
