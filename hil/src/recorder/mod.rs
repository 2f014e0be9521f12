//! Per-cycle recordings.

pub mod csv_recorder;

pub use csv_recorder::{Column, CsvRecorder, RecorderSettings};
