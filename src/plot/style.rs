//! Shared look: colours, sizes, ranges, error mapping.

use plotters::style::RGBColor;

/// Image size, pixels.
pub const SIZE: (u32, u32) = (1200, 800);

/// Series colours in order (cycled): the Okabe–Ito palette (Okabe & Ito 2008, "Color
/// Universal Design"), told apart with every common form of colour blindness; yellow last, as
/// it is faint on white.
pub const COLOURS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(230, 159, 0),   // orange
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
    RGBColor(240, 228, 66),  // yellow
];

/// The i-th series colour.
pub fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

/// (min, max) of finite values, widened by 5 % (or ±1 when flat); (0, 1) if none.
pub fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// plotters errors carry backend types; turn them into anyhow with context.
pub fn plot_error<E: std::fmt::Debug>(what: &str) -> impl FnOnce(E) -> anyhow::Error + '_ {
    move |e| anyhow::anyhow!("plot {what}: {e:?}")
}

/// Draws the legend of `chart`'s labelled series in the upper right corner, on a translucent
/// white box with a black border, in `font_size` pixels (every plot's one legend style).
pub fn draw_legend<'a, DB, CT>(
    chart: &mut plotters::chart::ChartContext<'a, DB, CT>,
    font_size: u32,
) -> anyhow::Result<()>
where
    DB: plotters::prelude::DrawingBackend + 'a,
    CT: plotters::coord::CoordTranslate,
{
    use plotters::prelude::{Color, SeriesLabelPosition, BLACK, WHITE};
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((super::font::FAMILY, font_size))
        .draw()
        .map_err(plot_error("legend"))
}
