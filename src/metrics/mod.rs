//! Metrics of a session (paper section 7): eq. (27) J_y, eq. (28) normalised error, eq. (29)
//! hover score, per-axis RMS differences (Table 3) and percentiles of timings.

mod cueing_cost;
mod hover_score;
mod normalized_error;
mod percentiles;
mod rms;

pub use cueing_cost::{cueing_cost, wy_diagonal};
pub use hover_score::{hover_score, HOVER_SCORE_START_S};
pub use normalized_error::normalized_error;
pub use percentiles::{percentile_of_sorted, percentiles, Percentiles};
pub use rms::rms_difference;
