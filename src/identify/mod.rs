//! Closed-loop identification of the oscillation model on the bench (paper section 4.1, eq.
//! (9)–(11), Table 2, Fig. 3): the per-axis multisine experiment and the analysis of its record
//! (`experiment.rs`), the run against the in-process emulator with its configured mount modes
//! for comparison (`closed_loop.rs`), the run against a remote RSI endpoint, our plant or the
//! real machine (`remote_session.rs`), and recordings read from CSV (`recording_csv.rs`); the
//! whole subcommand as two calls, `closed_loop_run.rs` (a session per axis, then a run folder)
//! and `csv_identification.rs` (a recording), both giving the report of `identify_report.rs`
//! with the plots of `bode_figure.rs`. The estimation itself is `models::identification`; the
//! CLI (`src/cli/identify.rs`) parses and prints.

pub mod bode_figure;
pub mod closed_loop;
pub mod closed_loop_run;
pub mod csv_identification;
pub mod experiment;
pub mod identify_report;
pub mod recording_csv;
pub mod remote_session;

pub use closed_loop::{identify_closed_loop, ClosedLoopAxis, MeasuredAlignment};
pub use closed_loop_run::{identify_closed_loop_run, ClosedLoopRun};
pub use csv_identification::{identify_from_csv, CsvIdentification};
pub use experiment::{channel_index, AxisExperiment, ClosedLoopSettings};
pub use identify_report::IdentifyReport;
pub use recording_csv::{read_recording, AxisRecord, AxisRequest, Recording};
pub use remote_session::{
    identify_remote, planned_cycles, EndpointClock, Handshake, RemoteSettings,
};
