//! Errors of the CMS model loader. Every variant names the file and the URDF element (or sidecar
//! key) at fault, so a user can find the line to fix.

/// Why a CMS description (URDF + acceleration sidecar) was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CmsError {
    /// The URDF text is not valid URDF XML (urdf-rs refused it).
    #[error("{file}: not a valid URDF: {message}")]
    UrdfParse { file: String, message: String },
    /// A joint the CMS chain needs is not in the URDF.
    #[error("{file}: joint `{joint}` is missing (the CMS chain needs it as axis {axis})")]
    MissingJoint {
        file: String,
        joint: String,
        axis: usize,
    },
    /// A link the chain needs (the head reference link, or a joint's parent/child) is missing.
    #[error("{file}: link `{link}` is missing ({context})")]
    MissingLink {
        file: String,
        link: String,
        context: String,
    },
    /// A joint has the wrong `type` attribute.
    #[error("{file}: joint `{joint}` has type `{found}`, expected {expected}")]
    WrongJointType {
        file: String,
        joint: String,
        found: String,
        expected: String,
    },
    /// `lower` is not below `upper` in a joint's `<limit>`.
    #[error("{file}: joint `{joint}`: limit lower {lower} is not below upper {upper}")]
    LimitsReversed {
        file: String,
        joint: String,
        lower: f64,
        upper: f64,
    },
    /// A number is NaN or infinite.
    #[error("{file}: {element}: `{field}` is not a finite number ({value})")]
    NonFinite {
        file: String,
        element: String,
        field: String,
        value: f64,
    },
    /// A number that must be positive (mass, velocity limit, box size, axis length) is not.
    #[error("{file}: {element}: `{field}` must be positive, got {value}")]
    NotPositive {
        file: String,
        element: String,
        field: String,
        value: f64,
    },
    /// The kinematic tree does not form the expected chain from the root to the head link.
    #[error("{file}: {message}")]
    Chain { file: String, message: String },
    /// The acceleration-limit sidecar is malformed or incomplete.
    #[error("{file}: {message}")]
    Sidecar { file: String, message: String },
}
