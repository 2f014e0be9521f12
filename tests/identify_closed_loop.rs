//! End-to-end: `cuebench identify` without `--from-csv` excites the lateral axis closed loop
//! (vehicle sum of sines → MPMCA without OM → emulated plant over loopback UDP) and identifies
//! the OM. A short experiment (1.5 s period, 8 lines, one lead-in + two analysed periods, 4.5 s
//! simulated) keeps it within the test budget.

use std::process::Command;

#[test]
fn short_lateral_identification_finds_the_emulator_mount_mode() {
    let dir = std::env::temp_dir().join(format!("cuebench-idcl-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_cuebench"))
        .args([
            "identify",
            "--axis",
            "y",
            "--period-s",
            "1.5",
            "--line-count",
            "8",
            "--json",
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .expect("run cuebench");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON report");
    let a = &v["axes"][0];
    assert_eq!(a["axis"], "y");
    // 8 lines averaged over 2 periods of 125 cycles (the settings above).
    assert_eq!(a["lines"].as_array().unwrap().len(), 8);
    assert_eq!(a["periods"], 2);
    assert_eq!(v["samples_per_period"], 125);
    // Truth: the default mount's lateral mode, 21.1 rad/s, ζ 0.06 (plant MountConfig default,
    // DESIGN.md §4). Loose bounds for the short record: ω within 5 %, ζ within 0.03.
    let w = a["poles"]["omega"].as_f64().unwrap();
    let z = a["poles"]["zeta"].as_f64().unwrap();
    assert!((w / 21.1 - 1.0).abs() < 0.05, "ω = {w}");
    assert!((z - 0.06).abs() < 0.03, "ζ = {z}");
    assert_eq!(a["mount"]["configured"]["frequency_rad_s"], 21.1);
    // The run folder holds the JSON and the Bode plot.
    let plots: Vec<String> = v["plots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_str().unwrap().to_string())
        .collect();
    assert!(plots.iter().any(|p| p.ends_with("bode_y.png")));
    for p in &plots {
        assert!(std::path::Path::new(p).is_file(), "{p} missing");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
