//! `cuebench identify --from-csv`: the OM of every requested axis of a recording (format in
//! `recording_csv.rs`), eq. (9)–(11), reported and optionally written with its Bode plots.

use std::path::PathBuf;

use anyhow::Context;
use models::identification::{identify_axis, FitSettings, IdentificationInput, LineSelection};

use super::bode_figure::write_bode;
use super::identify_report::{axis_of, axis_report, layout_of, load_truth, IdentifyReport};
use super::recording_csv::{read_recording, AxisRequest};

/// What to identify from a recording.
#[derive(Clone, Debug)]
pub struct CsvIdentification {
    /// The recording.
    pub path: PathBuf,
    /// Which axes.
    pub axes: AxisRequest,
    /// Configured OM to compare with (`default` or a file, see [`load_truth`]).
    pub truth: Option<String>,
    /// Lines are the bins of the reference above this power ratio to the strongest bin, in
    /// (0, 1).
    pub line_threshold: f64,
    /// Known delay of f^m behind f^e in the recording, s, removed before the fit.
    pub measured_delay_s: f64,
    /// Samples per period (None: detected from the reference).
    pub period_samples: Option<usize>,
    /// Samples before the first analysed period (None: one period).
    pub lead_in_samples: Option<usize>,
    /// Write `identify.json` and `bode_<axis>.png` into this folder.
    pub out: Option<PathBuf>,
}

/// Identifies `request`; errors name the file and the axis.
pub fn identify_from_csv(request: &CsvIdentification) -> anyhow::Result<IdentifyReport> {
    if !(request.line_threshold > 0.0 && request.line_threshold < 1.0) {
        anyhow::bail!(
            "--line-threshold must lie in (0, 1), got {}",
            request.line_threshold
        );
    }
    let path = request.path.as_path();
    let truth = request.truth.as_deref().map(load_truth).transpose()?;
    let recording = read_recording(path, request.axes)?;
    let layout = layout_of(
        &recording,
        path,
        request.period_samples,
        request.lead_in_samples,
    )?;
    let mut axes = Vec::new();
    let mut identified = Vec::new();
    for rec in &recording.axes {
        let input = IdentificationInput {
            sample_time_s: recording.sample_time_s,
            reference: &rec.reference,
            expected: &rec.expected,
            measured: &rec.measured,
            layout,
            lines: LineSelection::Detect {
                relative_threshold: request.line_threshold,
            },
            measured_delay_s: request.measured_delay_s,
            fit: FitSettings::default(),
        };
        let om = identify_axis(&input)
            .with_context(|| format!("{}: axis {}", path.display(), rec.axis))?;
        let configured = truth.as_ref().map(|t| *axis_of(t, rec.axis));
        axes.push(axis_report(rec, &om, configured));
        identified.push((rec.axis, om, configured));
    }
    let mut report = IdentifyReport {
        file: path.display().to_string(),
        sample_time_s: recording.sample_time_s,
        samples: recording.samples,
        samples_per_period: layout.samples_per_period,
        lead_in_samples: layout.lead_in_samples,
        axes,
        plots: Vec::new(),
        endpoint: None,
    };
    if let Some(dir) = &request.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        for (axis, om, configured) in &identified {
            let p = dir.join(format!("bode_{axis}.png"));
            write_bode(&p, *axis, om, configured.as_ref(), None)?;
            report.plots.push(p.display().to_string());
        }
        let json_path = dir.join("identify.json");
        std::fs::write(&json_path, serde_json::to_string_pretty(&report)?)
            .with_context(|| format!("writing {}", json_path.display()))?;
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request() -> CsvIdentification {
        CsvIdentification {
            path: PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("fixtures/identification/synthetic_y.csv"),
            axes: AxisRequest::Only('y'),
            truth: Some("default".to_string()),
            line_threshold: 1e-4,
            measured_delay_s: 0.0,
            period_samples: None,
            lead_in_samples: None,
            out: None,
        }
    }

    #[test]
    fn the_fixture_gives_its_design_and_table_2_within_the_criterion() {
        // tests/identify_fixture.rs made the recording from Table 2's lateral OM (as
        // corrected): 12 ms, a detected 1745-sample period, 15 sines, two analysed periods.
        let r = identify_from_csv(&request()).unwrap();
        assert_eq!((r.samples_per_period, r.lead_in_samples), (1745, 1745));
        assert_eq!(r.axes.len(), 1);
        let y = &r.axes[0];
        assert_eq!((y.axis.as_str(), y.periods, y.lines.len()), ("y", 2, 15));
        let e = y.errors.as_ref().expect("compared with --truth default");
        assert!(e.within_criterion, "{:?}", e.pole_omega_relative);
        assert!(r.plots.is_empty(), "no --out, no files");
    }

    #[test]
    fn a_line_threshold_outside_0_1_is_refused_before_reading() {
        let mut req = request();
        req.line_threshold = 1.0;
        req.path = PathBuf::from("/nonexistent.csv");
        let e = identify_from_csv(&req).unwrap_err().to_string();
        assert!(e.contains("--line-threshold"), "{e}");
    }
}
