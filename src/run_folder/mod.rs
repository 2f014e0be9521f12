//! Run folders: `recording.csv` (every signal per control cycle), `summary.json` (metrics),
//! `scenario.toml` (what ran) and PNG plots.

mod cycle_record;
mod offline_cwa_record;
mod recording_csv;
#[allow(clippy::module_inception)]
mod run_folder;
mod run_plots;
mod summary;

pub use cycle_record::CycleRecord;
pub use recording_csv::{recording_header, RecordingWriter};
pub use run_folder::{utc_timestamp, RunFolder, RECORDING_FILE, SCENARIO_FILE, SUMMARY_FILE};
pub use run_plots::{write_run_plots, OVERVIEW_PLOT};
pub use summary::{AxisValues, ChannelValues, RunInfo, Summary};

#[cfg(test)]
mod tests;
