//! A sweep through a real Slurm (issue 22): `cuebench sweep slurm --submit` on the one-node
//! cluster `.ci/slurm-up` starts; the merged report must equal a local `sweep run --all` +
//! `sweep merge` to the byte. Without a reachable Slurm the test says so on stderr and passes,
//! unless CI or CUEBENCH_REQUIRE_SLURM is set: then it fails.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// Longest wait for the array and the merge job (4 points of 3 s on a 2-core node take well
/// under a minute in the dev profile).
const JOB_TIMEOUT: Duration = Duration::from_secs(600);

const SPEC: &str = r#"
[sweep]
name = "slurm-test-cwa"
report = "cwa"
hover_score_start = 1.0
[set]
duration = 3.0
[[axis]]
name = "pilot"
key = "vehicle.seed"
values = [3, 4]
[[axis]]
name = "controller"
key = "controller.kind"
values = ["mpmca", "cwa"]
"#;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_cuebench")
}

fn run(args: &[&str], dir: Option<&Path>) -> String {
    let mut c = Command::new(bin());
    c.args(args);
    if let Some(d) = dir {
        c.arg(d);
    }
    let o = c.output().expect("the cuebench binary runs");
    assert!(
        o.status.success(),
        "cuebench {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Why Slurm cannot be used here, or `None` when `sinfo` reaches a controller.
fn slurm_unavailable() -> Option<String> {
    match Command::new("sinfo").args(["-h", "-o", "%t"]).output() {
        Err(e) => Some(format!("sinfo: {e}")),
        Ok(o) if !o.status.success() => Some(format!(
            "sinfo failed: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        )),
        Ok(o) if String::from_utf8_lossy(&o.stdout).trim().is_empty() => {
            Some("sinfo lists no node".into())
        }
        Ok(_) => None,
    }
}

fn required() -> bool {
    ["CI", "CUEBENCH_REQUIRE_SLURM"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|x| !x.is_empty()))
}

/// Whether Slurm still knows job `id` as pending or running.
fn queued(id: &str) -> bool {
    Command::new("squeue")
        .args(["-h", "-o", "%i", "-j", id])
        .output()
        .map(|o| !String::from_utf8_lossy(&o.stdout).trim().is_empty())
        .unwrap_or(false)
}

fn logs(dir: &Path) -> String {
    let mut s = String::new();
    if let Ok(rd) = std::fs::read_dir(dir.join("slurm")) {
        let mut files: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
        files.sort();
        for f in files
            .iter()
            .filter(|f| f.extension().is_some_and(|e| e == "out"))
        {
            s += &format!(
                "--- {}\n{}\n",
                f.display(),
                std::fs::read_to_string(f).unwrap_or_default()
            );
        }
    }
    s
}

#[test]
fn a_sweep_through_sbatch_merges_to_the_local_runs_report() {
    if let Some(why) = slurm_unavailable() {
        if required() {
            panic!(
                "Slurm is required here (CI or CUEBENCH_REQUIRE_SLURM is set) but unavailable: \
                 {why}; start it with .ci/slurm-up"
            );
        }
        // Straight to the stderr handle: the harness captures eprintln! of a passing test.
        let _ = writeln!(
            std::io::stderr(),
            "sweep_slurm: SKIPPED, no Slurm ({why}); .ci/slurm-up starts a one-node cluster"
        );
        return;
    }
    let dir = std::env::temp_dir().join(format!("cuebench-sweep-slurm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("spec.toml");
    std::fs::write(&spec, SPEC).unwrap();
    let cluster = dir.join("cluster");
    let local = dir.join("local");
    for d in [&cluster, &local] {
        let out = run(
            &[
                "sweep",
                "plan",
                spec.to_str().unwrap(),
                "--out",
                d.to_str().unwrap(),
            ],
            None,
        );
        assert!(out.contains("4 point(s)"), "{out}");
    }

    let submitted = run(
        &["sweep", "slurm", "--submit", "--limit", "2", "--time", "10"],
        Some(&cluster),
    );
    let jobs: toml::Table =
        toml::from_str(&std::fs::read_to_string(cluster.join("slurm/jobs.toml")).unwrap()).unwrap();
    let array = jobs["array"].as_str().unwrap().to_string();
    let merge = jobs["merge"].as_str().unwrap().to_string();
    assert!(
        submitted.contains(&array) && submitted.contains(&merge),
        "{submitted}"
    );
    let script = std::fs::read_to_string(cluster.join("slurm/run.sbatch")).unwrap();
    assert!(script.contains("#SBATCH --array=0-3%2"), "{script}");

    // The local run meanwhile (the same per-point code, on threads).
    run(&["sweep", "run", "--all", "--jobs", "1"], Some(&local));
    run(&["sweep", "merge"], Some(&local));

    let start = Instant::now();
    while queued(&array) || queued(&merge) {
        if start.elapsed() > JOB_TIMEOUT {
            let _ = Command::new("scancel").args([&array, &merge]).status();
            panic!(
                "Slurm jobs {array} and {merge} not done after {} s (cancelled)\n{}",
                JOB_TIMEOUT.as_secs(),
                logs(&cluster)
            );
        }
        std::thread::sleep(Duration::from_millis(500));
    }
    let read = |d: &Path, f: &str| {
        std::fs::read_to_string(d.join("report").join(f))
            .unwrap_or_else(|e| panic!("{}/report/{f}: {e}\n{}", d.display(), logs(&cluster)))
    };
    assert_eq!(read(&cluster, "missing.txt"), "", "{}", logs(&cluster));
    // Experiment III's report carries no wall time: the same bytes, to the last bit.
    assert_eq!(read(&cluster, "cwa.json"), read(&local, "cwa.json"));
    assert_eq!(read(&cluster, "cwa.csv"), read(&local, "cwa.csv"));
    let report: serde_json::Value = serde_json::from_str(&read(&cluster, "cwa.json")).unwrap();
    assert_eq!(report["pilots"].as_array().unwrap().len(), 2);
    assert!(report["mean_j_y_mpmca"].as_f64().unwrap().is_finite());
    // Every array task ran its own point (its log names it).
    for i in 0..4 {
        let log = std::fs::read_to_string(cluster.join(format!("slurm/run-{array}_{i}.out")))
            .unwrap_or_default();
        assert!(log.contains(&format!("point {i}: J_y")), "task {i}: {log}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
