//! The saved `scenario.toml` is the scenario that ran (issues 19 and 20): `cuebench run` with
//! a user file and command-line overrides writes the typed spec back, every default expanded
//! (`[plant]` and `[controller.mpmca]` included) and the overrides applied; running that file again gives the same recording, to
//! the last bit, in every column that does not measure wall time.

use std::path::{Path, PathBuf};
use std::process::Command;

fn run(args: &[&str], out: &Path) -> PathBuf {
    let o = Command::new(env!("CARGO_BIN_EXE_cuebench"))
        .arg("run")
        .args(args)
        .args(["--quiet", "--json", "--out"])
        .arg(out)
        .output()
        .expect("cuebench runs");
    assert!(
        o.status.success(),
        "cuebench run {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(dirs.len(), 1, "one run folder in {}", out.display());
    dirs.pop().unwrap()
}

/// The recording without its wall-time columns (solver time and the deadline misses counted
/// from it): header and rows as text.
fn deterministic_columns(folder: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(folder.join("recording.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !header[i].starts_with("solver_time") && !header[i].starts_with("deadline"))
        .collect();
    assert!(keep.len() + 2 == header.len(), "header {header:?}");
    std::iter::once(lines.clone().count().to_string())
        .chain(text.lines().map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            keep.iter().map(|&i| cells[i]).collect::<Vec<_>>().join(",")
        }))
        .collect()
}

#[test]
fn the_saved_scenario_reproduces_the_run() {
    let base = std::env::temp_dir().join(format!("cuebench-round-trip-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    // Non-default values in both typed sections (issue 20): IMU noise with its own seed (it
    // changes every measured row, so the second run shows it was read back) and a shorter
    // shifted-plan fallback.
    let user = base.join("user.toml");
    std::fs::write(
        &user,
        "[plant.imu]\nspecific_force_noise_std = 0.02\nseed = 5\n\
         [controller.mpmca.fallback]\ncycles_before_braking = 4\n",
    )
    .unwrap();
    let first = run(
        &["--scenario", user.to_str().unwrap(), "--duration", "1.5"],
        &base.join("a"),
    );
    let saved = first.join("scenario.toml");
    let text = std::fs::read_to_string(&saved).unwrap();
    // The override is what was saved, and the typed sections are written out in full.
    let table: toml::Table = text.parse().unwrap();
    assert_eq!(table["duration"].as_float(), Some(1.5), "{text}");
    let plant = table["plant"].as_table().expect("[plant] saved");
    assert_eq!(plant["transport_delay_s"].as_float(), Some(0.048));
    assert_eq!(
        plant["imu"]["specific_force_noise_std"].as_float(),
        Some(0.02)
    );
    assert_eq!(plant["imu"]["seed"].as_integer(), Some(5));
    assert!(
        ["servo", "mount", "safety", "collision"]
            .iter()
            .all(|k| plant.contains_key(*k)),
        "{text}"
    );
    let mpmca = table["controller"]["mpmca"]
        .as_table()
        .expect("[controller.mpmca] saved");
    assert_eq!(mpmca["horizon_steps"].as_integer(), Some(409));
    assert_eq!(
        mpmca["fallback"]["cycles_before_braking"].as_integer(),
        Some(4)
    );
    assert!(
        mpmca.contains_key("limits") && mpmca.contains_key("weights"),
        "{text}"
    );
    // The saved file is the typed spec: it loads to the scenario that ran.
    let loaded = cuebench::scenario::resolve(saved.to_str().unwrap()).unwrap();
    let ran = cuebench::scenario::resolve(user.to_str().unwrap()).unwrap();
    assert_eq!(loaded.plant, ran.plant);
    assert_eq!(loaded.controller, ran.controller);

    let second = run(&["--scenario", saved.to_str().unwrap()], &base.join("b"));
    let (a, b) = (
        deterministic_columns(&first),
        deterministic_columns(&second),
    );
    // 1.5 s at 12 ms = 125 cycles, and the row answering the plant's final state.
    assert_eq!(a[0], "126");
    assert_eq!(a.len(), b.len());
    for (k, (ra, rb)) in a.iter().zip(&b).enumerate() {
        assert_eq!(ra, rb, "row {k} differs");
    }
    let _ = std::fs::remove_dir_all(&base);
}
