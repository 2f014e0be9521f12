//! Line plots with several named series.

use super::font::{ensure_registered, FAMILY};
use super::style::{colour, draw_legend, padded_range, plot_error, SIZE};
use super::Series;
use plotters::prelude::*;
use std::path::Path;

/// Writes a PNG line plot of `series` (linear axes, legend top-right) to `path`.
pub fn lines(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> anyhow::Result<()> {
    ensure_registered();
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error("fill"))?;
    draw_lines(&root, title, x_label, y_label, series, 28)?;
    root.present()
        .map_err(|err| anyhow::anyhow!("writing {}: {err:?}", path.display()))
}

/// One panel of [`lines_grid`]: title, y label and its series.
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
}

/// Writes one PNG of `panels` laid out `rows` × `columns` (row-major), sharing `x_label`, under
/// an overall `title`: an overview of several channels at a glance.
pub fn lines_grid(
    path: &Path,
    title: &str,
    x_label: &str,
    (rows, columns): (usize, usize),
    panels: &[Panel],
) -> anyhow::Result<()> {
    ensure_registered();
    let root = BitMapBackend::new(path, (SIZE.0 * 3 / 2, SIZE.1 * 3 / 2)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error("fill"))?;
    let root = root
        .titled(title, (FAMILY, 30))
        .map_err(plot_error("title"))?;
    for (area, panel) in root.split_evenly((rows, columns)).iter().zip(panels) {
        draw_lines(
            area,
            &panel.title,
            x_label,
            &panel.y_label,
            &panel.series,
            20,
        )?;
    }
    root.present()
        .map_err(|err| anyhow::anyhow!("writing {}: {err:?}", path.display()))
}

/// Draws `series` into `area` with a caption of `caption_size` pixels.
fn draw_lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    caption_size: u32,
) -> anyhow::Result<()> {
    let e = |w| plot_error(w);
    let (x0, x1) = padded_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (y0, y1) = padded_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FAMILY, caption_size))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e("axes"))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style((FAMILY, 16))
        .axis_desc_style((FAMILY, 18))
        .draw()
        .map_err(e("mesh"))?;
    for (i, s) in series.iter().enumerate() {
        let c = colour(i);
        chart
            .draw_series(LineSeries::new(
                s.points
                    .iter()
                    .copied()
                    .filter(|p| p.0.is_finite() && p.1.is_finite()),
                c.stroke_width(2),
            ))
            .map_err(e("series"))?
            .label(s.name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(2)));
    }
    if !series.is_empty() {
        draw_legend(&mut chart, 16)?;
    }
    Ok(())
}
