//! Errors of the LTI toolkit.

/// What can go wrong when building or combining LTI systems.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LtiError {
    /// A transfer function's denominator is the zero polynomial.
    #[error("transfer function denominator is zero")]
    ZeroDenominator,
    /// The numerator degree exceeds the denominator degree: no state-space realisation exists.
    #[error("transfer function is improper (numerator degree {numerator} > denominator degree {denominator})")]
    Improper {
        /// Numerator degree.
        numerator: usize,
        /// Denominator degree.
        denominator: usize,
    },
    /// Matrix dimensions do not fit together.
    #[error("dimension mismatch in {what}: expected {expected}, found {found}")]
    DimensionMismatch {
        /// Which matrix or operation.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Size found.
        found: usize,
    },
    /// A pure delay cannot be represented in the requested rational operation.
    #[error("pure delay not representable in {0} (use the frequency response or a delay line)")]
    DelayNotRational(&'static str),
    /// A matrix that must be inverted is singular.
    #[error("singular matrix in {0}")]
    Singular(&'static str),
    /// A value is NaN or infinite.
    #[error("non-finite value in {0}")]
    NonFinite(&'static str),
    /// A parameter is out of its valid range.
    #[error("invalid parameter {name}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Why it is invalid.
        reason: String,
    },
    /// An eigenvalue computation did not converge.
    #[error("eigenvalue computation did not converge in {0}")]
    NoConvergence(&'static str),
}
