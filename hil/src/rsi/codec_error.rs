//! Typed errors of the RSI XML encoder and decoder.

/// Why an RSI datagram was rejected. Every variant names the offending part; none carries
/// owned data, so recording an error never allocates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum RsiDecodeError {
    /// The datagram holds no bytes.
    #[error("empty datagram")]
    Empty,
    /// The datagram is longer than the configured limit.
    #[error("datagram of {len} bytes exceeds the {max}-byte limit")]
    TooLarge {
        /// Received length, bytes.
        len: usize,
        /// Limit, bytes.
        max: usize,
    },
    /// The bytes are not UTF-8.
    #[error("not UTF-8 at byte {at}")]
    NotUtf8 {
        /// Offset of the first invalid byte.
        at: usize,
    },
    /// The document ends inside a tag, a quoted value or before the root element closes.
    #[error("truncated: {what} not closed")]
    Truncated {
        /// What was left open.
        what: &'static str,
    },
    /// The bytes are not the XML subset RSI uses.
    #[error("malformed XML at byte {at}: {reason}")]
    Malformed {
        /// Byte offset.
        at: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// A legal XML construct we do not accept (DOCTYPE, CDATA, entity references).
    #[error("unsupported XML at byte {at}: {what}")]
    Unsupported {
        /// Byte offset.
        at: usize,
        /// The construct.
        what: &'static str,
    },
    /// More elements than the configured limit.
    #[error("more than {max} elements")]
    TooManyElements {
        /// Limit.
        max: usize,
    },
    /// More attributes on one element than the limit.
    #[error("more than {max} attributes on one element")]
    TooManyAttributes {
        /// Limit.
        max: usize,
    },
    /// Elements nested deeper than the limit.
    #[error("elements nested deeper than {max}")]
    TooDeep {
        /// Limit.
        max: usize,
    },
    /// The root element is not the expected one.
    #[error("root element is not <{expected}>")]
    WrongRoot {
        /// Expected root name.
        expected: &'static str,
    },
    /// A required element or attribute is absent.
    #[error("missing field {field}")]
    MissingField {
        /// `Element.Attribute` name.
        field: &'static str,
    },
    /// An element or attribute appears twice.
    #[error("duplicate field {field}")]
    DuplicateField {
        /// `Element.Attribute` name.
        field: &'static str,
    },
    /// A value does not parse as a number.
    #[error("field {field} is not a number")]
    BadNumber {
        /// `Element.Attribute` name.
        field: &'static str,
    },
    /// A value is NaN or infinite.
    #[error("field {field} is not finite")]
    NonFinite {
        /// `Element.Attribute` name.
        field: &'static str,
    },
    /// A value is outside the wire range (|x| ≤ 1e9 in wire units, known codes for enums).
    #[error("field {field} is out of range")]
    OutOfRange {
        /// `Element.Attribute` name.
        field: &'static str,
    },
}

/// Why a message could not be encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum RsiEncodeError {
    /// A value is NaN or infinite.
    #[error("field {field} is not finite")]
    NonFinite {
        /// `Element.Attribute` name.
        field: &'static str,
    },
    /// A value exceeds the wire range |x| ≤ 1e9 (wire units).
    #[error("field {field} is out of range")]
    OutOfRange {
        /// `Element.Attribute` name.
        field: &'static str,
    },
    /// The output buffer is too small.
    #[error("encoded message exceeds the {max}-byte buffer")]
    BufferFull {
        /// Buffer size, bytes.
        max: usize,
    },
}
