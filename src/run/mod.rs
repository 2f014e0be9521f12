//! The `cuebench run` job: one closed-loop session of a scenario (with the command line's
//! overrides as one more layer) into a new run folder, and what it writes there
//! (`recording.csv`, `summary.json`, `recording.mcap`, plots); the live view's wiring; why a
//! session that ran is still a failure.

mod command_line_layer;
mod live_view_start;
mod session_end;
mod session_in_folder;
mod session_outputs;

pub use command_line_layer::{resolve_with_realtime_flag, with_command_line, CommandLineOverrides};
pub use live_view_start::start_live_view;
pub use session_end::session_end_error;
pub use session_in_folder::{new_run_folder, run_session_in_folder};
pub use session_outputs::{write_outputs, SUMMARY_FORMAT_VERSION};
