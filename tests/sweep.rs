//! Sweeps (issue 22): the committed experiment sweeps plan the experiments' sessions, the sweep
//! path gives the in-process experiments' figures to the bit, points run in any order and
//! atomically, a rerun skips complete points, and merge lists what is missing.

use std::path::{Path, PathBuf};
use std::process::Command;

use cuebench::closed_loop_experiments::{
    run_cwa_experiment, run_prediction_experiment, CwaExperimentSettings,
    PredictionExperimentSettings, Predictor,
};
use cuebench::sweep::{
    cwa_sweep, merge, prediction_sweep, run_all, run_point, write_plan, Plan, PointOutcome,
    SweepSpec, MANIFEST_FILE,
};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh temporary folder for one test.
fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cuebench-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn read(p: impl AsRef<Path>) -> String {
    std::fs::read_to_string(p.as_ref()).unwrap_or_else(|e| panic!("{}: {e}", p.as_ref().display()))
}

/// Every file of a plan (manifest and point scenarios), by name.
fn plan_files(dir: &Path) -> Vec<(String, String)> {
    let mut v = vec![(MANIFEST_FILE.to_string(), read(dir.join(MANIFEST_FILE)))];
    let mut names: Vec<_> = std::fs::read_dir(dir.join("points"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    for n in names {
        let text = read(dir.join("points").join(&n));
        v.push((n, text));
    }
    v
}

#[test]
fn committed_sweeps_plan_the_experiment_commands_sessions() {
    // The experiment commands build their sweeps in code; with the defaults they must plan the
    // very files fixtures/sweeps/*.toml plan (70 = 5 trials × 14 predictors, issue 8; 10 = 5
    // pilots × 2 algorithms).
    let dir = temp("fixtures");
    let file_spec =
        SweepSpec::from_file(&root().join("fixtures/sweeps/experiment-prediction.toml")).unwrap();
    let code_spec = prediction_sweep(
        &[1, 2, 3, 4, 5],
        Path::new("fixtures/pilot"),
        60.0,
        &Predictor::experiment_set(),
    );
    let a = write_plan(&file_spec, &dir.join("a")).unwrap();
    let b = write_plan(&code_spec, &dir.join("b")).unwrap();
    assert_eq!(a.len(), 70);
    assert_eq!(plan_files(&a.dir), plan_files(&b.dir));
    // Point 13 is trial 1 with the PMP (the 14th predictor); point 14 trial 2, α = 0.1.
    let s13 = a.scenario(&a.manifest.point[13]).unwrap();
    assert_eq!(Predictor::of_scenario(&s13), Some(Predictor::Pmp));
    let s14 = a.scenario(&a.manifest.point[14]).unwrap();
    assert_eq!(
        Predictor::of_scenario(&s14),
        Some(Predictor::Edp { alpha: 0.1 })
    );
    assert!(s14
        .vehicle
        .recorded
        .file
        .ends_with("fixtures/pilot/hover_trial_2.csv"));
    assert!(Path::new(&s14.vehicle.recorded.file).is_absolute());

    let file_spec =
        SweepSpec::from_file(&root().join("fixtures/sweeps/experiment-cwa.toml")).unwrap();
    let code_spec = cwa_sweep(&[1, 2, 3, 4, 5], 60.0, 5.0);
    let a = write_plan(&file_spec, &dir.join("c")).unwrap();
    let b = write_plan(&code_spec, &dir.join("d")).unwrap();
    assert_eq!(a.len(), 10);
    assert_eq!(plan_files(&a.dir), plan_files(&b.dir));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn planning_again_is_a_no_op_and_a_different_plan_is_refused() {
    let dir = temp("replan");
    let spec = cwa_sweep(&[1, 2], 0.6, 0.1);
    write_plan(&spec, &dir).unwrap();
    let before = plan_files(&dir);
    write_plan(&spec, &dir).unwrap();
    assert_eq!(plan_files(&dir), before);
    let e = write_plan(&cwa_sweep(&[1, 3], 0.6, 0.1), &dir)
        .unwrap_err()
        .to_string();
    assert!(e.contains("different sweep plan"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Session figures without the wall time (the one figure that is not reproducible).
fn sessions_without_wall_time(json: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(json).unwrap();
    for s in v["sessions"].as_array_mut().unwrap() {
        s["wall_time_s"] = serde_json::Value::Null;
    }
    v
}

#[test]
fn prediction_sweep_in_any_order_with_a_killed_point_equals_the_in_process_experiment() {
    // 2 trials × (EDP α = 2.5, PMP) × 0.6 s. Expected: the in-process experiment
    // (run_prediction_experiment, the code the experiment command ran before issue 22).
    let predictors = [Predictor::Edp { alpha: 2.5 }, Predictor::Pmp];
    let trials_dir = root().join("fixtures/pilot");
    let settings = PredictionExperimentSettings {
        trials: vec![1, 2],
        trials_dir: trials_dir.clone(),
        duration: 0.6,
        predictors: predictors.to_vec(),
        jobs: 2,
    };
    let want = run_prediction_experiment(&settings, None).unwrap();

    let dir = temp("prediction");
    let plan = write_plan(
        &prediction_sweep(&[1, 2], &trials_dir, 0.6, &predictors),
        &dir,
    )
    .unwrap();
    assert_eq!(plan.len(), 4);
    // Jobs finish in any order: run the points last first.
    for i in (0..4).rev() {
        assert!(matches!(
            run_point(&plan, i, None).unwrap(),
            PointOutcome::Ran(_)
        ));
    }
    let out = merge(&plan, &dir.join("report")).unwrap();
    assert_eq!(out.complete, 4);
    assert!(out.missing.is_empty());
    let got = read(dir.join("report/prediction.json"));
    assert_eq!(
        sessions_without_wall_time(&got),
        sessions_without_wall_time(&want.to_json())
    );
    // The means CSV has no wall time: equal byte for byte.
    let means = read(dir.join("report/prediction_means.csv"));
    assert_eq!(means, want.means_csv());
    assert!(
        std::fs::metadata(dir.join("report/fig18_jy_vs_alpha.png"))
            .unwrap()
            .len()
            > 1000
    );

    // A point killed mid-run leaves only its temporary folder: it is missing, not complete.
    let p1 = &plan.manifest.point[1];
    std::fs::remove_dir_all(plan.result_dir(p1)).unwrap();
    let stale = dir.join("results").join(format!(".{}.tmp-99999-1", p1.id));
    std::fs::create_dir_all(&stale).unwrap();
    std::fs::write(stale.join("summary.json"), "{").unwrap();
    let partial = merge(&plan, &dir.join("partial")).unwrap();
    assert_eq!(partial.complete, 3);
    assert_eq!(partial.missing.len(), 1);
    assert_eq!(partial.missing[0].0, 1);
    assert!(read(dir.join("partial/missing.txt")).starts_with("1 0001 (trial=1, predictor=pmp)"));
    // Trial 1's PMP mean now covers trial 2 only.
    let v: serde_json::Value = serde_json::from_str(&partial.json).unwrap();
    assert_eq!(v["means"][1]["trials"], 1);
    // The rerun runs only the missing point and the report is whole again.
    let s = run_all(&plan, 2, None);
    assert_eq!((s.ran, s.skipped, s.failed.len()), (1, 3, 0));
    merge(&plan, &dir.join("report")).unwrap();
    assert_eq!(
        read(dir.join("report/prediction_means.csv")),
        want.means_csv()
    );
    // A complete point is skipped.
    assert_eq!(
        run_point(&plan, 0, None).unwrap(),
        PointOutcome::AlreadyComplete
    );
    assert!(run_point(&plan, 4, None)
        .unwrap_err()
        .to_string()
        .contains("0..=3"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cwa_sweep_equals_the_in_process_experiment_to_the_byte() {
    // Experiment III's report has no wall time: cwa.json and cwa.csv must be the same bytes as
    // the in-process experiment's (1 pilot, 0.6 s, D from 0.1 s).
    let settings = CwaExperimentSettings {
        seeds: vec![2],
        duration: 0.6,
        hover_score_start: 0.1,
        jobs: 2,
    };
    let want = run_cwa_experiment(&settings, None).unwrap();
    let dir = temp("cwa");
    let plan = write_plan(&cwa_sweep(&[2], 0.6, 0.1), &dir).unwrap();
    let s = run_all(&plan, 2, None);
    assert_eq!((s.ran, s.failed.len()), (2, 0));
    let out = merge(&Plan::load(&dir).unwrap(), &dir.join("report")).unwrap();
    assert_eq!(read(dir.join("report/cwa.json")), want.to_json());
    assert_eq!(read(dir.join("report/cwa.csv")), want.csv());
    assert!(want.pilots[0].d_mpmca.is_some());
    assert_eq!(out.complete, 2);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_runs_the_array_task_of_slurm_array_task_id_and_merges_a_points_report() {
    // A generic sweep (report "points") of two seeds through the binary, the index taken from
    // SLURM_ARRAY_TASK_ID as in an array job.
    let dir = temp("cli");
    let spec = dir.join("spec.toml");
    std::fs::write(
        &spec,
        "[sweep]\nname = \"seeds\"\n[set]\nduration = 0.6\n[[axis]]\nname = \"seed\"\n\
         key = \"vehicle.seed\"\nvalues = [4, 7]\n",
    )
    .unwrap();
    let bin = env!("CARGO_BIN_EXE_cuebench");
    let sweep_dir = dir.join("s");
    let ok = |c: &mut Command| {
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let planned = ok(Command::new(bin)
        .args(["sweep", "plan"])
        .arg(&spec)
        .arg("--out")
        .arg(&sweep_dir));
    assert!(planned.contains("2 point(s)"), "{planned}");
    ok(Command::new(bin)
        .args(["sweep", "run"])
        .arg(&sweep_dir)
        .env("SLURM_ARRAY_TASK_ID", "1"));
    assert!(sweep_dir.join("results/0001/result.toml").is_file());
    assert!(!sweep_dir.join("results/0000").exists());
    // Without an index or an array task id the command says what to give.
    let o = Command::new(bin)
        .args(["sweep", "run"])
        .arg(&sweep_dir)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--index"));
    // Merge with a point missing: --require-complete fails, the report lists the point.
    let o = Command::new(bin)
        .args(["sweep", "merge", "--require-complete"])
        .arg(&sweep_dir)
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert_eq!(
        read(sweep_dir.join("report/missing.txt")),
        "0 0000 (seed=4)\n"
    );
    let csv = read(sweep_dir.join("report/points.csv"));
    assert_eq!(csv.lines().count(), 2, "{csv}");
    assert!(
        csv.lines()
            .nth(1)
            .unwrap()
            .starts_with("1,7,seeds-0001,mpmca,pmp,"),
        "{csv}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_sweep_files_are_errors_naming_the_file() {
    let dir = temp("bad");
    let spec = dir.join("bad.toml");
    std::fs::write(
        &spec,
        "[sweep]\nname = \"b\"\n[[axis]]\nname = \"a\"\nkey = \"vehicle.sed\"\nvalues = [1]\n",
    )
    .unwrap();
    let e = format!(
        "{:#}",
        write_plan(&SweepSpec::from_file(&spec).unwrap(), &dir.join("s")).unwrap_err()
    );
    // The unknown scenario key is named, with the point that set it.
    assert!(e.contains("vehicle.sed") && e.contains("point 0"), "{e}");
    assert!(SweepSpec::from_file(&dir.join("none.toml"))
        .unwrap_err()
        .to_string()
        .contains("none.toml"));
    let _ = std::fs::remove_dir_all(&dir);
}
