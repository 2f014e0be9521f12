//! A loaded, validated helicopter model.

use super::format::{parse_json, parse_toml, to_file, to_toml_text, validate};
use super::ModelFormatError;
use crate::lti::StateSpace;

/// A linear hover model `ẋ = A x + B δ`, `y = C x + D δ` (eq. (1)–(2)) with named states.
/// Inputs are ordered as [`super::INPUT_NAMES`] (eq. (3)) and outputs as
/// [`super::OUTPUT_NAMES`] (eq. (4) plus x, y, h, ψ), whatever the order in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct HelicopterModel {
    name: String,
    description: String,
    state_names: Vec<String>,
    system: StateSpace,
}

impl HelicopterModel {
    pub(crate) fn from_parts(
        name: String,
        description: String,
        state_names: Vec<String>,
        system: StateSpace,
    ) -> Self {
        Self {
            name,
            description,
            state_names,
            system,
        }
    }

    /// Parse TOML text; `source` (e.g. the file name) is quoted in every error.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self, ModelFormatError> {
        validate(parse_toml(text, source)?, source)
    }

    /// Parse JSON text (same fields as TOML); `source` is quoted in every error.
    pub fn from_json_str(text: &str, source: &str) -> Result<Self, ModelFormatError> {
        validate(parse_json(text, source)?, source)
    }

    /// Parse by the extension of `source`: `.json` as JSON, anything else as TOML.
    pub fn from_str_by_extension(text: &str, source: &str) -> Result<Self, ModelFormatError> {
        if source.to_ascii_lowercase().ends_with(".json") {
            Self::from_json_str(text, source)
        } else {
            Self::from_toml_str(text, source)
        }
    }

    /// The model as TOML text in the file format (round-trips through [`Self::from_toml_str`]).
    pub fn to_toml_string(&self) -> String {
        to_toml_text(&to_file(self))
    }

    /// Model name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Free-text description.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// State names, in the order of the rows of A.
    pub fn state_names(&self) -> &[String] {
        &self.state_names
    }

    /// The matrices (inputs and outputs in canonical order).
    pub fn system(&self) -> &StateSpace {
        &self.system
    }
}
