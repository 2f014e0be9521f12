//! `cuebench regress --fast` against the committed goldens (`fixtures/golden/*.json`, written
//! by `cuebench regress --update` and reviewed): what CI runs. Also: a missing or broken
//! golden is a clear error naming the file, and the command's exit status says fail.

mod regress_common;

use std::process::Command;
use std::sync::Arc;

use cuebench::regress::{
    regress_registry, run_regress, select, table, RegressContext, RegressOptions,
};
use regress_common::{context, fixtures};

#[test]
fn fast_subset_matches_the_committed_goldens() {
    let options = RegressOptions {
        fast: true,
        ..RegressOptions::default()
    };
    let scenarios = select(regress_registry(&fixtures()), &options);
    assert!(
        scenarios.len() >= 15,
        "the fast subset holds every fault scenario"
    );
    let ctx = context("fast_subset");
    let results = run_regress(&scenarios, &ctx, &options, Arc::new(|_| {}), &|_| {});
    let failed: Vec<&str> = results
        .iter()
        .filter(|r| !r.passed())
        .map(|r| r.name.as_str())
        .collect();
    assert!(
        failed.is_empty(),
        "failed: {failed:?}\n{}",
        table(&results, false)
    );
    // Every figure was compared with a golden value (none missing on either side).
    for r in &results {
        assert!(!r.comparisons.is_empty(), "{}: no figures compared", r.name);
        assert!(r.comparisons.iter().all(|c| c.in_golden && c.in_run));
    }
    // A closed-loop scenario's folder holds the session for Foxglove beside its CSV, one
    // `/cueing` message per CSV row (header excluded).
    let mut with_mcap = 0;
    for r in &results {
        let dir = ctx.out_dir.join(&r.name);
        let Ok(csv) = std::fs::read_to_string(dir.join("recording.csv")) else {
            continue;
        };
        let bytes = std::fs::read(dir.join("recording.mcap"))
            .unwrap_or_else(|e| panic!("{}: recording.mcap beside recording.csv: {e}", r.name));
        let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
        let cueing = summary
            .channels
            .values()
            .find(|c| c.topic == "/cueing")
            .expect("a /cueing channel");
        let stats = summary.stats.expect("statistics");
        assert_eq!(
            stats.channel_message_counts[&cueing.id] as usize,
            csv.lines().count() - 1,
            "{}",
            r.name
        );
        with_mcap += 1;
    }
    assert!(with_mcap > 0, "no closed-loop scenario in the fast subset");
}

#[test]
fn a_missing_golden_is_an_error_naming_the_file() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("regress-no-goldens");
    std::fs::create_dir_all(&dir).unwrap();
    let options = RegressOptions {
        filter: Some("fault-jitter-10ms".into()),
        ..RegressOptions::default()
    };
    let scenarios = select(regress_registry(&fixtures()), &options);
    assert_eq!(scenarios.len(), 1);
    let ctx = RegressContext {
        golden_dir: dir.clone(),
        ..context("missing_golden")
    };
    let results = run_regress(&scenarios, &ctx, &options, Arc::new(|_| {}), &|_| {});
    let error = results[0].error.as_deref().unwrap_or("");
    assert!(!results[0].passed());
    assert!(
        error.contains(&dir.join("fault-jitter-10ms.json").display().to_string())
            && error.contains("--update"),
        "{error}"
    );
}

#[test]
fn regress_command_exits_nonzero_on_a_figure_outside_its_tolerance() {
    // A golden whose `cycles_run` is off by one (exact tolerance): the run must fail, print
    // the difference and exit with status 1.
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("regress-bad-golden");
    let golden = dir.join("golden");
    std::fs::create_dir_all(&golden).unwrap();
    let name = "fault-jitter-10ms";
    let text = std::fs::read_to_string(fixtures().join(format!("golden/{name}.json"))).unwrap();
    let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cycles = value["figures"]["cycles_run"]["value"].as_f64().unwrap();
    value["figures"]["cycles_run"]["value"] = serde_json::json!(cycles + 1.0);
    std::fs::write(golden.join(format!("{name}.json")), value.to_string()).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_cuebench"))
        .args(["regress", "--quiet", "--filter", name, "--fixtures"])
        .arg(&dir)
        .arg("--out")
        .arg(dir.join("runs"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("figure cycles_run [1]") && stdout.contains("diff -1.000e0"),
        "{stdout}"
    );

    // A golden that is not JSON of the right shape names the file and the field.
    std::fs::write(
        golden.join(format!("{name}.json")),
        format!(r#"{{"scenario":"{name}","figures":{{"cycles_run":{{"value":1}}}}}}"#),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_cuebench"))
        .args(["regress", "--quiet", "--filter", name, "--fixtures"])
        .arg(&dir)
        .arg("--out")
        .arg(dir.join("runs"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stdout.contains(&format!("{name}.json")) && stdout.contains("figures.cycles_run"),
        "{stdout}"
    );
}
