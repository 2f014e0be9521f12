//! Errors of building or feeding the vehicle.

/// The vehicle could not be built.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// A recorded-input file is malformed: names the file, line and column.
    #[error("{file}:{line}:{column}: {message}")]
    Recorded {
        /// File name.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column (field number).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read.
    #[error("cannot read {file}: {source}")]
    Read {
        /// File name.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Anything else invalid (model, settings).
    #[error("{0}")]
    Invalid(String),
}
