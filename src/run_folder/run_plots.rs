//! The run folder's PNG plots: per channel ŷ, y^e, y^m and y^cwa against time (paper Fig. 14
//! for the specific forces, Fig. 15 for the angular rates), all six in one overview figure, and
//! a solver-time histogram with the real-time budget marked.

use std::path::{Path, PathBuf};

use super::cycle_record::CycleRecord;
use crate::plot::{self, Series};

/// (file stem, title, y label) per channel, in ŷ order.
const CHANNEL_PLOTS: [(&str, &str, &str); 6] = [
    ("fig14_fx", "Specific force fx (Fig. 14a)", "fx [m/s²]"),
    ("fig14_fy", "Specific force fy (Fig. 14b)", "fy [m/s²]"),
    ("fig14_fz", "Specific force fz (Fig. 14c)", "fz [m/s²]"),
    ("fig15_wx", "Angular rate ωx (Fig. 15a)", "ωx [rad/s]"),
    ("fig15_wy", "Angular rate ωy (Fig. 15b)", "ωy [rad/s]"),
    ("fig15_wz", "Angular rate ωz (Fig. 15c)", "ωz [rad/s]"),
];

/// Bins of the solver-time histogram.
const HISTOGRAM_BINS: usize = 40;

/// A series of one channel of one signal, or `None` if the signal never has a finite value.
fn channel_series(
    records: &[CycleRecord],
    name: &str,
    c: usize,
    signal: impl Fn(&CycleRecord) -> [f64; 6],
) -> Option<Series> {
    let points: Vec<(f64, f64)> = records.iter().map(|r| (r.time, signal(r)[c])).collect();
    points
        .iter()
        .any(|p| p.1.is_finite())
        .then(|| Series::new(name, points))
}

/// File of the six-channel overview.
pub const OVERVIEW_PLOT: &str = "overview.png";

/// Writes the six channel plots, the overview of all six (`overview.png`) and
/// `solver_time_histogram.png` (if any solver time is finite, with `budget_s`, the real-time
/// step budget, marked when there is one) into `dir`; returns the files written.
pub fn write_run_plots(
    dir: &Path,
    records: &[CycleRecord],
    budget_s: Option<f64>,
) -> anyhow::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let mut panels = Vec::new();
    for (c, (stem, title, y_label)) in CHANNEL_PLOTS.iter().enumerate() {
        let series: Vec<Series> = [
            channel_series(records, "reference ŷ", c, |r| r.reference),
            channel_series(records, "expected yᵉ", c, |r| r.expected),
            channel_series(records, "measured yᵐ", c, |r| r.measured),
            channel_series(records, "CWA expected", c, |r| r.washout_expected),
        ]
        .into_iter()
        .flatten()
        .collect();
        let path = dir.join(format!("{stem}.png"));
        plot::lines(&path, title, "time [s]", y_label, &series)?;
        written.push(path);
        panels.push(plot::Panel {
            title: title.to_string(),
            y_label: y_label.to_string(),
            series,
        });
    }
    let path = dir.join(OVERVIEW_PLOT);
    plot::lines_grid(
        &path,
        "Reference, expected and measured output (Fig. 14/15)",
        "time [s]",
        (2, 3),
        &panels,
    )?;
    written.push(path);
    let times_ms: Vec<f64> = records
        .iter()
        .map(|r| r.solver_time * 1e3)
        .filter(|v| v.is_finite())
        .collect();
    if !times_ms.is_empty() {
        let path = dir.join("solver_time_histogram.png");
        plot::histogram(
            &path,
            "Solver time per control cycle",
            "solver time [ms]",
            &times_ms,
            HISTOGRAM_BINS,
            &budget_s
                .map(|b| plot::Marker {
                    x: b * 1e3,
                    label: format!("budget {:.1} ms", b * 1e3),
                })
                .into_iter()
                .collect::<Vec<_>>(),
        )?;
        written.push(path);
    }
    Ok(written)
}
