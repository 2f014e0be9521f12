//! Histograms.

use super::font::{ensure_registered, FAMILY};
use super::style::{colour, draw_legend, padded_range, plot_error, SIZE};
use plotters::prelude::*;
use std::path::Path;

/// Counts of finite `values` in `bins` equal-width bins over their range: (left edge, right
/// edge, count).
pub fn bin(values: &[f64], bins: usize) -> Vec<(f64, f64, usize)> {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let bins = bins.max(1);
    if finite.is_empty() {
        return Vec::new();
    }
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let width = if hi > lo {
        (hi - lo) / bins as f64
    } else {
        1.0
    };
    let mut counts = vec![0usize; bins];
    for v in finite {
        let i = (((v - lo) / width) as usize).min(bins - 1);
        counts[i] += 1;
    }
    counts
        .into_iter()
        .enumerate()
        .map(|(i, c)| (lo + i as f64 * width, lo + (i + 1) as f64 * width, c))
        .collect()
}

/// A vertical line drawn across a histogram (a limit, a budget), with its legend label.
pub struct Marker {
    /// Where, in the x unit.
    pub x: f64,
    /// Legend text, e.g. "budget 9.6 ms".
    pub label: String,
}

/// Writes a PNG histogram of `values` with `bins` equal-width bins to `path` (y: count, whole
/// numbers), with optional vertical `markers` (each in the legend).
pub fn histogram(
    path: &Path,
    title: &str,
    x_label: &str,
    values: &[f64],
    bins: usize,
    markers: &[Marker],
) -> anyhow::Result<()> {
    ensure_registered();
    let e = |w| plot_error(w);
    let counts = bin(values, bins);
    let (x0, x1) = padded_range(
        counts
            .iter()
            .flat_map(|b| [b.0, b.1])
            .chain(markers.iter().map(|m| m.x)),
    );
    let top = counts.iter().map(|b| b.2).max().unwrap_or(1).max(1) as f64 * 1.05;
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(e("fill"))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FAMILY, 28))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, 0.0..top)
        .map_err(e("axes"))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc("count")
        .y_label_formatter(&|v| {
            // Counts are whole numbers: label only the integer ticks.
            if (v - v.round()).abs() < 1e-9 {
                format!("{}", v.round() as i64)
            } else {
                String::new()
            }
        })
        .label_style((FAMILY, 16))
        .axis_desc_style((FAMILY, 18))
        .draw()
        .map_err(e("mesh"))?;
    let c = colour(0);
    chart
        .draw_series(
            counts
                .iter()
                .map(|&(a, b, n)| Rectangle::new([(a, 0.0), (b, n as f64)], c.mix(0.7).filled())),
        )
        .map_err(e("bars"))?;
    for (i, m) in markers.iter().enumerate() {
        let c = colour(i + 1);
        chart
            .draw_series(LineSeries::new([(m.x, 0.0), (m.x, top)], c.stroke_width(3)))
            .map_err(e("marker"))?
            .label(m.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3)));
    }
    if !markers.is_empty() {
        draw_legend(&mut chart, 16)?;
    }
    root.present()
        .map_err(|err| anyhow::anyhow!("writing {}: {err:?}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_count_every_finite_value_once() {
        // 0..99 in 10 bins: 10 per bin; NaN ignored; max lands in the last bin.
        let mut v: Vec<f64> = (0..100).map(f64::from).collect();
        v.push(f64::NAN);
        let b = bin(&v, 10);
        assert_eq!(b.len(), 10);
        assert!(b.iter().all(|x| x.2 == 10), "{b:?}");
        assert!((b[9].1 - 99.0).abs() < 1e-12);
    }
}
