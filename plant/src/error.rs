//! Errors of the plant: bad configuration or a model the emulator cannot be built from.

/// Why a [`crate::Plant`] (or a clearance query) could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantError {
    /// A configuration field is out of range.
    #[error("plant configuration field `{field}`: {message}")]
    Config {
        /// Dotted path of the field, e.g. `mount.axes[1].damping_ratio`.
        field: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// The CMS model lacks something the emulator needs.
    #[error("CMS model `{file}`: {message}")]
    Model {
        /// The model's source file name.
        file: String,
        /// What is missing or inconsistent.
        message: String,
    },
}
