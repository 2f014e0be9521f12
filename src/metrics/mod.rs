//! Metrics of a session (paper section 7): eq. (27) J_y, eq. (28) normalised error, eq. (29)
//! hover score, per-axis RMS differences (Table 3) and percentiles of timings; eq. (27)/(28)
//! also at the paper's 6 ms step with eq. (28) as printed (`paper_time_step.rs`).

mod cueing_cost;
mod hover_score;
mod normalized_error;
mod paper_time_step;
mod percentiles;
mod rms;

pub use cueing_cost::{cueing_cost, wy_diagonal};
pub use hover_score::{hover_score, HOVER_SCORE_START_S};
pub use normalized_error::{normalized_error, normalized_error_per_sample};
pub use paper_time_step::{paper_time_step_metrics, PaperTimeStepMetrics};
pub use percentiles::{percentile_of_sorted, percentiles, Percentiles};
pub use rms::rms_difference;
