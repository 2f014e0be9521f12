//! PNG plots for run folders and analyses (plotters, bitmap backend, DejaVu Sans registered at
//! runtime so no system font library is needed).
//!
//! ```ignore
//! plot::lines(path, "title", "t [s]", "f [m/s²]", &[Series::new("fx", points)])?;
//! plot::bode(path, "Height loop", &[BodeCurve::new("Y·H", bode_points)], &[])?;
//! plot::histogram(path, "title", "error [m/s²]", &values, 40, &[])?;
//! ```

// Shared by several subcommands; not every one uses every function yet.
#![allow(dead_code, unused_imports)]

mod bode;
mod font;
mod histogram;
mod lines;
mod series;
mod style;

pub use bode::{bode, BodeCurve};
pub use histogram::{histogram, Marker};
pub use lines::{lines, lines_grid, Panel};
pub use series::Series;

#[cfg(test)]
mod tests;
