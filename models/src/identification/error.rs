//! Errors of the identification: each names the setting, signal or sample at fault and why.

/// Why a design, an estimate or a fit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentificationError {
    /// A setting is out of its valid range.
    #[error("setting `{name}`: {reason}")]
    InvalidSetting {
        /// Field name, as in the settings struct.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// Fewer samples than the lead-in plus the minimum number of whole periods.
    #[error(
        "record too short: {samples} samples, need at least {needed} (lead-in {lead_in_samples} \
         + {min_periods} periods of {samples_per_period} samples)"
    )]
    TooShortRecord {
        /// Samples in the record.
        samples: usize,
        /// Samples needed.
        needed: usize,
        /// Lead-in skipped before the first analysed period.
        lead_in_samples: usize,
        /// Samples per period of the excitation.
        samples_per_period: usize,
        /// Whole periods needed after the lead-in.
        min_periods: usize,
    },
    /// The three signals differ in length.
    #[error(
        "signal lengths differ: reference {reference}, expected {expected}, measured {measured}"
    )]
    LengthMismatch {
        /// Samples of f̂.
        reference: usize,
        /// Samples of f^e.
        expected: usize,
        /// Samples of f^m.
        measured: usize,
    },
    /// A sample is NaN or infinite.
    #[error("signal `{signal}`: sample {index} is not finite")]
    NonFinite {
        /// `reference`, `expected` or `measured`.
        signal: &'static str,
        /// Sample index (0-based) in the record.
        index: usize,
    },
    /// A signal carries no excitation where it must.
    #[error("no excitation: {reason}")]
    NoExcitation {
        /// Which signal and at which frequency.
        reason: String,
    },
    /// A requested line is not a usable FFT bin.
    #[error("line bin {bin}: {reason}")]
    InvalidLine {
        /// FFT bin index.
        bin: usize,
        /// Why it cannot be used.
        reason: String,
    },
    /// Fewer frequency lines than the fit needs.
    #[error("{found} frequency lines, the fit of eq. (10) needs at least {needed}")]
    TooFewLines {
        /// Lines available.
        found: usize,
        /// Lines needed.
        needed: usize,
    },
    /// The fit produced no finite model.
    #[error("fit of eq. (10) failed: {reason}")]
    FitFailed {
        /// What went wrong.
        reason: String,
    },
    /// A system given to the synthetic record is unusable.
    #[error("system `{name}`: {reason}")]
    InvalidSystem {
        /// `input_path` or `oscillation`.
        name: &'static str,
        /// Why.
        reason: String,
    },
}
