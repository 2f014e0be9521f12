//! Experiment I of the paper (section 4.1, Table 3, Fig. 2, 4 and 5): for each specific-force
//! axis the registered doublet scenario runs closed loop twice, with the oscillation model (OM)
//! in the MPMCA (`doublet-f<axis>`) and without it (`doublet-f<axis>-no-om`); the figure of
//! merit is RMS(f^e − f^m) on the excited axis (m/s², head frame H), f^m aligned to the cycle
//! whose command produced it. Writes `oscillation.json` and one PNG per axis and variant
//! (f̂, f^e, f^m over time) into a run folder. With `closed_loop` it then flies the hover with
//! the pilot who feels the motion (`lateral_oscillation.rs`, section 7.1, Fig. 17).

use anyhow::{bail, Context};

use super::lateral_oscillation::{
    run_lateral_oscillation, LateralOscillationReport, LateralOscillationSettings,
};
use crate::plot::{lines, Series};
use crate::run_folder::{CycleRecord, RunFolder};
use crate::session::run_session;

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct OscillationSettings {
    /// Axes, each 'x', 'y' or 'z'.
    pub axes: Vec<char>,
    /// Session length per run, s (`None`: the scenarios' own, 30 s = three doublets).
    pub duration: Option<f64>,
    /// Also fly the hover closed loop with the pilot who feels the motion (`--closed-loop`).
    pub closed_loop: Option<LateralOscillationSettings>,
}

impl OscillationSettings {
    /// Checks the axes and the session length; the axes with their force channels.
    pub fn validate(&self) -> anyhow::Result<Vec<(char, usize)>> {
        if let Some(d) = self.duration {
            crate::scenario::limits::check_duration(d)
                .map_err(|m| anyhow::anyhow!("the session length {m}"))?;
        }
        self.axes
            .iter()
            .map(|a| Ok((*a, channel_index(*a)?)))
            .collect()
    }
}

/// Experiment I's report (`oscillation.json`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct OscillationReport {
    /// Session length of the runs, s.
    pub duration_s: f64,
    /// One Table 3 row per axis.
    pub rows: Vec<AxisRow>,
    /// The acceptance check.
    pub verdict: Verdict,
    /// The PNGs written.
    pub plots: Vec<String>,
    /// The closed-loop hover runs (`--closed-loop`).
    pub closed_loop: Option<LateralOscillationReport>,
}

/// RMS(f^e − f^m) of one axis with and without the OM (a row of Table 3), m/s².
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AxisRow {
    /// 'x', 'y' or 'z'.
    pub axis: char,
    /// MPMCA with the OM.
    pub rms_with_om: f64,
    /// MPMCA without the OM.
    pub rms_without_om: f64,
    /// rms_without_om / rms_with_om (> 1: the OM helps).
    pub improvement: f64,
    /// Samples averaged (finite rows of each run, the shorter of the two).
    pub samples: usize,
}

/// Issue 8's acceptance: lateral (fy) improvement ≥ 2 and no axis worse by more than 10 %.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Verdict {
    /// fy improvement ≥ 2 (None if fy was not run).
    pub lateral_halved: Option<bool>,
    /// Every axis has rms_with_om ≤ 1.1 · rms_without_om.
    pub none_worse_than_10_percent: bool,
}

/// RMS of `expected − measured` on component `c` over the rows where both are finite (the last
/// rows carry NaN after the measurement alignment), with the sample count.
pub fn rms_error(records: &[CycleRecord], c: usize) -> (f64, usize) {
    let mut acc = 0.0;
    let mut n = 0usize;
    for r in records {
        let d = r.expected[c] - r.measured[c];
        if d.is_finite() {
            acc += d * d;
            n += 1;
        }
    }
    if n == 0 {
        (f64::NAN, 0)
    } else {
        ((acc / n as f64).sqrt(), n)
    }
}

/// A Table 3 row from the two runs' RMS values.
pub fn axis_row(axis: char, with: (f64, usize), without: (f64, usize)) -> AxisRow {
    AxisRow {
        axis,
        rms_with_om: with.0,
        rms_without_om: without.0,
        improvement: without.0 / with.0,
        samples: with.1.min(without.1),
    }
}

/// The acceptance check over the rows.
pub fn verdict(rows: &[AxisRow]) -> Verdict {
    Verdict {
        lateral_halved: rows
            .iter()
            .find(|r| r.axis == 'y')
            .map(|r| r.improvement >= 2.0),
        none_worse_than_10_percent: rows.iter().all(|r| r.rms_with_om <= 1.1 * r.rms_without_om),
    }
}

/// The force channel of `axis` ('x' → 0, 'y' → 1, 'z' → 2).
fn channel_index(axis: char) -> anyhow::Result<usize> {
    match axis {
        'x' => Ok(0),
        'y' => Ok(1),
        'z' => Ok(2),
        other => bail!("axis `{other}` is not one of x, y, z"),
    }
}

/// Runs Experiment I into `folder` (plots and `oscillation.json`); progress on stderr.
pub fn run_oscillation_experiment(
    settings: &OscillationSettings,
    folder: &RunFolder,
) -> anyhow::Result<OscillationReport> {
    let axes = settings.validate()?;
    let mut rows = Vec::new();
    let mut plots = Vec::new();
    let mut duration = 0.0;
    for (axis, c) in axes {
        let mut rms = Vec::new();
        for (suffix, label) in [("", "with OM"), ("-no-om", "without OM")] {
            let name = format!("doublet-f{axis}{suffix}");
            let mut scenario = crate::scenario::by_name(&name)?;
            if let Some(d) = settings.duration {
                scenario.duration = d;
            }
            duration = scenario.duration;
            eprintln!("oscillation: {name} ({} s)", scenario.duration);
            let result = run_session(&scenario, None).with_context(|| format!("session {name}"))?;
            let r = rms_error(&result.records, c);
            let planned = scenario.timing().cycles;
            let needed = planned.saturating_sub(result.measurement_lag_cycles as u64 + 2);
            if (r.1 as u64) < needed {
                bail!(
                    "session {name} ended after {} of {planned} cycles (plant stop: {:?}); \
                     Table 3 needs whole runs",
                    r.1,
                    result.plant_summary.stop
                );
            }
            eprintln!(
                "  {name}: RMS(f^e − f^m) = {:.4} m/s² ({:.1} s wall)",
                r.0, result.wall_time_s
            );
            rms.push(r);
            let series = |label: &str, f: &dyn Fn(&CycleRecord) -> f64| {
                Series::new(
                    label,
                    result
                        .records
                        .iter()
                        .filter(|r| f(r).is_finite())
                        .map(|r| (r.time, f(r)))
                        .collect(),
                )
            };
            let p = folder.file(&format!("doublet_f{axis}{suffix}.png"));
            lines(
                &p,
                &format!("Doublet in f{axis}, MPMCA {label}"),
                "t [s]",
                &format!("f{axis} [m/s²]"),
                &[
                    series("reference f̂", &|r| r.reference[c]),
                    series("expected f^e", &|r| r.expected[c]),
                    series("measured f^m", &|r| r.measured[c]),
                ],
            )?;
            plots.push(p.display().to_string());
        }
        rows.push(axis_row(axis, rms[0], rms[1]));
    }
    let closed_loop = match &settings.closed_loop {
        Some(c) => Some(run_lateral_oscillation(c, folder)?),
        None => None,
    };
    let report = OscillationReport {
        duration_s: duration,
        verdict: verdict(&rows),
        rows,
        plots,
        closed_loop,
    };
    let json_path = folder.file("oscillation.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&report)?)
        .with_context(|| format!("writing {}", json_path.display()))?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(e: f64, m: f64) -> CycleRecord {
        let mut r = CycleRecord::empty(0.0);
        r.expected[1] = e;
        r.measured[1] = m;
        r
    }

    #[test]
    fn rms_skips_the_nan_tail() {
        // Differences 3, −4 and a NaN (lag tail): √((9 + 16)/2) = √12.5 over 2 samples.
        let rs = [record(3.0, 0.0), record(0.0, 4.0), record(1.0, f64::NAN)];
        let (v, n) = rms_error(&rs, 1);
        assert_eq!(n, 2);
        assert!((v - 12.5f64.sqrt()).abs() < 1e-12);
        assert!(rms_error(&rs[2..], 1).0.is_nan());
    }

    #[test]
    fn verdict_applies_issue_8s_thresholds() {
        // fy 0.2 → 0.08 is 2.5× better; fx 0.10 vs 0.095 is 5.3 % worse (allowed); fz 12 %
        // worse fails the second criterion.
        let y = axis_row('y', (0.08, 10), (0.2, 12));
        assert_eq!(y.samples, 10);
        assert!((y.improvement - 2.5).abs() < 1e-12);
        let x = axis_row('x', (0.10, 10), (0.095, 10));
        let v = verdict(&[x, y]);
        assert_eq!(v.lateral_halved, Some(true));
        assert!(v.none_worse_than_10_percent);
        let z = axis_row('z', (0.112, 10), (0.1, 10));
        assert!(!verdict(&[x, y, z]).none_worse_than_10_percent);
        let y_weak = axis_row('y', (0.11, 10), (0.2, 10));
        assert_eq!(verdict(&[y_weak]).lateral_halved, Some(false));
        assert_eq!(verdict(&[x]).lateral_halved, None);
    }
}
