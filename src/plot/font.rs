//! Registers the embedded font with plotters once per process.

use std::sync::Once;

/// Font family name every plot uses.
pub const FAMILY: &str = "sans-serif";

static FONT: &[u8] = include_bytes!("../../fixtures/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Registers DejaVu Sans as [`FAMILY`] (idempotent; a font that fails to parse is reported by
/// the first text draw, not here).
pub fn ensure_registered() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font(FAMILY, plotters::style::FontStyle::Normal, FONT);
    });
}
