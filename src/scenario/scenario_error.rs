//! Errors of scenario loading: every one names the file and, where there is one, the key path.

/// A scenario could not be loaded or is invalid.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file is not valid TOML.
    #[error("{file}: not valid TOML: {message}")]
    Syntax {
        /// File (or embedded fixture) name.
        file: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A key is unknown, missing, of the wrong type or has a wrong value.
    #[error("{file}: `{path}`: {message}")]
    Key {
        /// File that supplied the offending key (the user's file or the embedded default).
        file: String,
        /// Dotted key path, e.g. `vehicle.synthetic.remnant_rms`.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// The file could not be read.
    #[error("cannot read scenario file {file}: {source}")]
    Read {
        /// Path as given.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Neither a registered scenario name nor an existing file.
    #[error("`{name}` is neither a registered scenario ({known}) nor a readable .toml file")]
    UnknownName {
        /// What was asked for.
        name: String,
        /// Comma-separated registered names.
        known: String,
    },
}
