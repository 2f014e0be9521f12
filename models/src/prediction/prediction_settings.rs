//! Settings of the predictors.

use serde::Deserialize;

/// Settings of the exponential decay prediction, eq. (16).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdpSettings {
    /// Decay rate α of eq. (16), 1/s (≥ 0; 0 gives the constant prediction). Default 2.5, the
    /// minimum of J_y in the paper's Fig. 18(a).
    pub alpha: f64,
}

impl Default for EdpSettings {
    fn default() -> Self {
        Self { alpha: 2.5 }
    }
}

/// How the pilot-model prediction carries the difference between the real and the modelled
/// pilot input into the prediction (Fig. 7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputOffset {
    /// Add δd = δ − δm, frozen at the start of the prediction, to the prediction pilot's output
    /// (the paper's method: the prediction starts continuous with ŷ).
    Constant,
    /// No offset: the prediction pilot flies on its own from the copied state.
    None,
}

/// Settings of the pilot-model prediction (section 5.2.2, Fig. 7).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PmpSettings {
    /// Input offset handling (default: constant, as in the paper).
    pub input_offset: InputOffset,
}

impl Default for PmpSettings {
    fn default() -> Self {
        Self {
            input_offset: InputOffset::Constant,
        }
    }
}
