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
    /// Two keys that state the same fact disagree; both are named with the file that set them.
    #[error("{0}")]
    Inconsistent(Box<KeyConflict>),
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

/// Two keys that state one fact and disagree ([`ScenarioError::Inconsistent`]).
#[derive(Debug, thiserror::Error)]
#[error("{file_a}: `{key_a}` = {value_a} and {file_b}: `{key_b}` = {value_b} must agree: {rule}")]
pub struct KeyConflict {
    /// File that set the first key.
    pub file_a: String,
    /// Dotted path of the first key.
    pub key_a: String,
    /// Its value, as text.
    pub value_a: String,
    /// File that set the second key.
    pub file_b: String,
    /// Dotted path of the second key.
    pub key_b: String,
    /// Its value, as text.
    pub value_b: String,
    /// The rule that ties them.
    pub rule: String,
}
