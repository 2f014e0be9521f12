//! Issue 20, "errors surface": a controller error inside a real `cuebench run` reaches the
//! session's report and the exit status in words, the record up to it is kept, and the
//! controller asks the plant for a controlled stop. Before, the
//! cueing client kept the error, the session bailed out and `run` deleted the run folder; and
//! before that the error was swallowed and the plant just stopped on missing commands.
//!
//! The error is the MPMCA's wiring error (`InputError::ReferenceLength`, what a horizon
//! mismatch gave before the loader checked the two keys), provoked by the hidden test hook
//! `--fault-controller-from-cycle`, which hands the MPMCA one prediction sample too few.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn a_controller_error_is_in_the_summary_and_the_exit_status_and_the_record_is_kept() {
    let base =
        std::env::temp_dir().join(format!("cuebench-controller-error-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    // A short horizon keeps the debug-build solves fast. Lockstep (the default): the failed
    // controller asks for a controlled stop, so the session ends at once.
    let scenario = base.join("short.toml");
    std::fs::write(
        &scenario,
        "name = \"short\"\nduration = 1.0\n[prediction]\nhorizon_steps = 40\n\
         [controller.mpmca]\nhorizon_steps = 40\n",
    )
    .unwrap();
    let out = base.join("runs");
    let o = Command::new(env!("CARGO_BIN_EXE_cuebench"))
        .arg("run")
        .arg("--scenario")
        .arg(&scenario)
        .args([
            "--realtime",
            "--quiet",
            "--json",
            "--fault-controller-from-cycle",
            "5",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .expect("cuebench runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    // The words of the error: the cycle it began and the controller's own message (39 of
    // the 40 samples the horizon needs).
    let cause = "MPMCA at cycle 5: reference prediction has 39 samples, the MPC config needs \
                 horizon_steps = 40";
    assert!(!o.status.success(), "exit status {:?}: {stderr}", o.status);
    assert!(
        stderr.contains("the controller failed") && stderr.contains(cause),
        "{stderr}"
    );
    // The run folder is kept, its summary names the error.
    let folders: Vec<PathBuf> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(folders.len(), 1, "{folders:?}");
    let folder = &folders[0];
    assert!(stderr.contains(&folder.display().to_string()), "{stderr}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(folder.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(
        summary["controller_error"].as_str(),
        Some(cause),
        "{summary}"
    );
    // The JSON report printed is the summary.
    let printed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(printed["controller_error"], summary["controller_error"]);
    // The record: the five cycles answered before the error (cycles 0..=4), then nothing.
    let recording = std::fs::read_to_string(folder.join("recording.csv")).unwrap();
    assert_eq!(recording.lines().count(), 1 + 5, "{recording}");
    // The plant stopped because the failed controller asked it to (RSI `<Stop>1</Stop>` in
    // the reply to the state of cycle 5), not on missing commands after a wait per cycle.
    let stop = &summary["plant"]["stop"];
    assert_eq!(stop["reason"].as_str(), Some("stop requested"), "{summary}");
    assert_eq!(stop["cycle"].as_u64(), Some(5), "{summary}");
    assert_eq!(
        summary["protocol"]["replies_late"].as_u64(),
        Some(0),
        "{summary}"
    );
    let _ = std::fs::remove_dir_all(&base);
}
