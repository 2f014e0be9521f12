//! Errors of the CMS model loader. Every variant names the file and the URDF element (or sidecar
//! key) at fault, so a user can find the line to fix. In every variant `file` is the name the
//! caller gave for the source text (e.g. "fixtures/cms.urdf").

/// Why a CMS description (URDF + acceleration sidecar) was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CmsError {
    /// The URDF text is not valid URDF XML (urdf-rs refused it).
    #[error("{file}: not a valid URDF: {message}")]
    UrdfParse {
        /// Source file name.
        file: String,
        /// The parser's message.
        message: String,
    },
    /// A joint the CMS chain needs is not in the URDF.
    #[error("{file}: joint `{joint}` is missing (the CMS chain needs it as axis {axis})")]
    MissingJoint {
        /// Source file name.
        file: String,
        /// The missing joint's name.
        joint: String,
        /// Which axis (0 = rail .. 7 = cabin) needs it.
        axis: usize,
    },
    /// A link the chain needs (the head reference link, or a joint's parent/child) is missing.
    #[error("{file}: link `{link}` is missing ({context})")]
    MissingLink {
        /// Source file name.
        file: String,
        /// The missing link's name.
        link: String,
        /// What refers to it.
        context: String,
    },
    /// A joint has the wrong `type` attribute.
    #[error("{file}: joint `{joint}` has type `{found}`, expected {expected}")]
    WrongJointType {
        /// Source file name.
        file: String,
        /// The joint's name.
        joint: String,
        /// The type found.
        found: String,
        /// The type(s) accepted.
        expected: String,
    },
    /// `lower` is not below `upper` in a joint's `<limit>`.
    #[error("{file}: joint `{joint}`: limit lower {lower} is not below upper {upper}")]
    LimitsReversed {
        /// Source file name.
        file: String,
        /// The joint's name.
        joint: String,
        /// The `lower` attribute.
        lower: f64,
        /// The `upper` attribute.
        upper: f64,
    },
    /// A number is NaN or infinite.
    #[error("{file}: {element}: `{field}` is not a finite number ({value})")]
    NonFinite {
        /// Source file name.
        file: String,
        /// The element, e.g. "joint `joint_a5`" or "link `link_5` inertial".
        element: String,
        /// The attribute, e.g. "origin xyz[x]".
        field: String,
        /// The value read.
        value: f64,
    },
    /// A number that must be positive (mass, velocity limit, box size, axis length) is not.
    #[error("{file}: {element}: `{field}` must be positive, got {value}")]
    NotPositive {
        /// Source file name.
        file: String,
        /// The element.
        element: String,
        /// The attribute.
        field: String,
        /// The value read.
        value: f64,
    },
    /// The kinematic tree does not form the expected chain from the root to the head link (or
    /// another structural problem: duplicate names, several roots, unsupported mesh collision).
    #[error("{file}: {message}")]
    Chain {
        /// Source file name.
        file: String,
        /// What is wrong, naming the joints/links involved.
        message: String,
    },
    /// The acceleration-limit sidecar is malformed or incomplete.
    #[error("{file}: {message}")]
    Sidecar {
        /// Sidecar file name.
        file: String,
        /// What is wrong, naming the key.
        message: String,
    },
}
