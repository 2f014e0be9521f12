//! Bode plots: magnitude (dB) and phase (deg) over log frequency, curves and measured points.

use super::font::{ensure_registered, FAMILY};
use super::style::{colour, draw_legend, padded_range, plot_error, SIZE};
use models::lti::BodePoint;
use plotters::prelude::*;
use std::path::Path;

/// A named frequency response for [`bode`].
#[derive(Debug, Clone, PartialEq)]
pub struct BodeCurve {
    /// Legend name.
    pub name: String,
    /// Points (ω rad/s, magnitude absolute, phase deg).
    pub points: Vec<BodePoint>,
}

impl BodeCurve {
    /// A curve from a name and points.
    pub fn new(name: impl Into<String>, points: Vec<BodePoint>) -> Self {
        Self {
            name: name.into(),
            points,
        }
    }
}

/// Writes a two-panel Bode plot to `path`: magnitude in dB (top) and phase in degrees (bottom)
/// against ω (rad/s, log axis). `curves` are drawn as lines (fitted or model responses),
/// `measured` as markers (e.g. an estimated frequency response), in continuing colours.
pub fn bode(
    path: &Path,
    title: &str,
    curves: &[BodeCurve],
    measured: &[BodeCurve],
) -> anyhow::Result<()> {
    ensure_registered();
    let e = |w| plot_error(w);
    let all = || curves.iter().chain(measured).flat_map(|c| c.points.iter());
    let (w0, w1) = all()
        .map(|p| p.omega)
        .filter(|w| *w > 0.0 && w.is_finite())
        .fold((f64::INFINITY, 0.0f64), |(a, b), w| (a.min(w), b.max(w)));
    let (w0, w1) = if w0.is_finite() && w1 > w0 {
        (w0, w1)
    } else {
        (0.1, 10.0)
    };
    let db = |p: &BodePoint| 20.0 * p.magnitude.log10();
    let (m0, m1) = padded_range(all().map(db));
    let (p0, p1) = padded_range(all().map(|p| p.phase_deg));

    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(e("fill"))?;
    let root = root.titled(title, (FAMILY, 28)).map_err(e("title"))?;
    let panels = root.split_evenly((2, 1));
    for (panel_index, panel) in panels.iter().enumerate() {
        let magnitude = panel_index == 0;
        let (y0, y1, y_label) = if magnitude {
            (m0, m1, "magnitude [dB]")
        } else {
            (p0, p1, "phase [deg]")
        };
        let mut chart = ChartBuilder::on(panel)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d((w0..w1).log_scale(), y0..y1)
            .map_err(e("axes"))?;
        chart
            .configure_mesh()
            .x_desc("ω [rad/s]")
            .y_desc(y_label)
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 17))
            .draw()
            .map_err(e("mesh"))?;
        let value = |p: &BodePoint| if magnitude { db(p) } else { p.phase_deg };
        for (i, c) in curves.iter().enumerate() {
            let col = colour(i);
            chart
                .draw_series(LineSeries::new(
                    c.points
                        .iter()
                        .map(|p| (p.omega, value(p)))
                        .filter(|q| q.0 > 0.0 && q.1.is_finite()),
                    col.stroke_width(2),
                ))
                .map_err(e("curve"))?
                .label(c.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], col.stroke_width(2))
                });
        }
        for (j, c) in measured.iter().enumerate() {
            let col = colour(curves.len() + j);
            chart
                .draw_series(
                    c.points
                        .iter()
                        .map(|p| (p.omega, value(p)))
                        .filter(|q| q.0 > 0.0 && q.1.is_finite())
                        .map(|q| Circle::new(q, 4, col.filled())),
                )
                .map_err(e("points"))?
                .label(c.name.clone())
                .legend(move |(x, y)| Circle::new((x + 12, y), 4, col.filled()));
        }
        if magnitude && !(curves.is_empty() && measured.is_empty()) {
            draw_legend(&mut chart, 15)?;
        }
    }
    root.present()
        .map_err(|err| anyhow::anyhow!("writing {}: {err:?}", path.display()))
}
