//! A pass criterion of a regression scenario, checked on every run whatever the goldens say.

use serde::Serialize;

/// One criterion and whether the run met it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// What is required, as a sentence fragment (`inside limits`).
    pub name: String,
    /// Whether the run met it.
    pub passed: bool,
    /// The evidence (values that decided it).
    pub detail: String,
}

impl Check {
    /// A criterion `name` that `passed`, with its evidence.
    pub fn new(name: &str, passed: bool, detail: impl Into<String>) -> Check {
        Check {
            name: name.to_string(),
            passed,
            detail: detail.into(),
        }
    }
}
