//! A complete run folder from a short real session: the vehicle (synthetic pilot, PMP) with the
//! CWA as the controller (no plant: y^m = y^e), through the writer, summary and plots.

use super::*;
use crate::scenario::from_overlay_str;
use crate::vehicle::Vehicle;
use controller::washout::Cwa;
use models::cms::Cms;

#[test]
fn vehicle_and_cwa_session_writes_a_complete_run_folder() {
    let s = from_overlay_str(
        "duration = 6.0\n[controller]\nkind = \"cwa\"\n",
        "short.toml",
    )
    .unwrap();
    let mut vehicle = Vehicle::from_scenario(&s).unwrap();
    let mut cwa = Cwa::new(Cms::default_fixture(), &s.controller.cwa, s.prediction.dt).unwrap();
    let parent = std::env::temp_dir().join(format!("cuebench-run-{}", std::process::id()));
    let folder = RunFolder::create(&parent, &s.name, "20260101T000000Z").unwrap();
    folder.write_scenario(&s.merged_toml()).unwrap();
    let mut writer = folder.recording().unwrap();
    let mut records = Vec::new();
    let cycles = (s.duration / s.prediction.dt).round() as usize;
    for j in 0..cycles {
        let f = vehicle.next_cycle();
        let step = cwa.step(&f.reference);
        let mut r = CycleRecord::offline_cwa(f, &step);
        r.solver_time = 1e-4 * (1 + j % 7) as f64;
        writer.write(&r).unwrap();
        records.push(r);
    }
    writer.finish().unwrap();
    let info = RunInfo {
        scenario: s.name.clone(),
        controller: "cwa".into(),
        prediction: "pmp".into(),
        cycle_dt: s.prediction.dt,
        wall_time: 0.0,
        hover_score_start: 5.0,
    };
    let summary = Summary::from_records(&records, &info);
    folder.write_summary(&summary).unwrap();
    // Six channels, the overview and the histogram (with a 9.6 ms budget marked).
    let plots = write_run_plots(folder.path(), &records, Some(0.0096)).unwrap();
    assert_eq!(plots.len(), 8);
    for p in &plots {
        assert!(
            std::fs::metadata(p).unwrap().len() > 5_000,
            "{}",
            p.display()
        );
    }
    // recording.csv: header + one row per cycle.
    let csv = std::fs::read_to_string(folder.file(RECORDING_FILE)).unwrap();
    assert_eq!(csv.lines().count(), cycles + 1);
    // The merged scenario reloads to the same run.
    let again = crate::scenario::from_overlay_str(
        &std::fs::read_to_string(folder.file(SCENARIO_FILE)).unwrap(),
        "scenario.toml",
    )
    .unwrap();
    assert_eq!(again.duration, 6.0);
    // Summary: the CWA scales forces by 0.1, so it reproduces little of ŷ: J_y is positive,
    // the normalised error of fz (ŷ ≈ 9.81) is small, the hover score exists (> 5 s), the RMS
    // f^e − f^m is 0 (measured = expected here), solver p50 = 0.4 ms (1…7 × 0.1 ms uniform).
    assert!(summary.cueing_cost_j_y > 0.0);
    assert!(
        summary.normalized_error.fz < 0.01,
        "{:?}",
        summary.normalized_error
    );
    assert!(summary.hover_score_d.unwrap() > 0.0);
    assert_eq!(summary.rms_expected_minus_measured.x, 0.0);
    assert!((summary.solver_time_s.unwrap().p50 - 4e-4).abs() < 1e-12);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(folder.file(SUMMARY_FILE)).unwrap()).unwrap();
    assert_eq!(json["cycles"], cycles);
    std::fs::remove_dir_all(&parent).unwrap();
}
