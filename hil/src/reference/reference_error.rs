//! Typed errors of the reference-channel codec.

/// Why a reference-channel datagram was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ReferenceDecodeError {
    /// Shorter than the smallest message (28 bytes).
    #[error("datagram of {len} bytes is shorter than a header and checksum")]
    TooShort {
        /// Received length.
        len: usize,
    },
    /// Longer than the UDP/IPv4 payload limit (65507 bytes).
    #[error("datagram of {len} bytes exceeds {max} bytes")]
    TooLarge {
        /// Received length.
        len: usize,
        /// Limit.
        max: usize,
    },
    /// Does not start with `CBRF`.
    #[error("bad magic")]
    BadMagic,
    /// The CRC-32 trailer does not match the bytes.
    #[error("checksum mismatch: trailer {trailer:#010x}, computed {computed:#010x}")]
    Checksum {
        /// CRC in the datagram.
        trailer: u32,
        /// CRC computed over the datagram.
        computed: u32,
    },
    /// Protocol version other than 1.
    #[error("unsupported version {version}")]
    UnsupportedVersion {
        /// Received version.
        version: u8,
    },
    /// Message kind other than 1 (reference) or 2 (pull).
    #[error("unknown message kind {kind}")]
    UnknownKind {
        /// Received kind.
        kind: u8,
    },
    /// A reserved field is not zero.
    #[error("reserved field is not zero")]
    Reserved,
    /// The length does not match the kind and N.
    #[error("length {len} does not match the expected {expected} bytes")]
    LengthMismatch {
        /// Received length.
        len: usize,
        /// Length implied by the header.
        expected: usize,
    },
    /// N above [`super::MAX_HORIZON`].
    #[error("horizon {n} exceeds {max}")]
    HorizonTooLong {
        /// Received N.
        n: u32,
        /// Limit.
        max: usize,
    },
    /// A NaN or infinite value.
    #[error("non-finite value in {field}")]
    NonFinite {
        /// `time`, `dt`, `current` or `prediction`.
        field: &'static str,
    },
    /// dt outside [`super::REFERENCE_DT_MIN_S`, `super::REFERENCE_DT_MAX_S`].
    #[error("prediction step dt outside [1e-4, 1] s")]
    BadStep,
    /// A finite value outside its stated range: `time` outside [0, 10^6] s, or a ŷ/ŷp entry
    /// with magnitude above 1000 ([`super::reference_frame`]).
    #[error("{field} outside its range")]
    OutOfRange {
        /// `time`, `current` or `prediction`.
        field: &'static str,
    },
}

/// Why a reference could not be encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ReferenceEncodeError {
    /// More prediction rows than [`super::MAX_HORIZON`].
    #[error("horizon {n} exceeds {max}")]
    HorizonTooLong {
        /// Rows.
        n: usize,
        /// Limit.
        max: usize,
    },
    /// A NaN or infinite value.
    #[error("non-finite value in {field}")]
    NonFinite {
        /// Field name.
        field: &'static str,
    },
    /// dt outside [`super::REFERENCE_DT_MIN_S`, `super::REFERENCE_DT_MAX_S`].
    #[error("prediction step dt outside [1e-4, 1] s")]
    BadStep,
    /// A finite value outside its stated range: `time` outside [0, 10^6] s, or a ŷ/ŷp entry
    /// with magnitude above 1000 ([`super::reference_frame`]).
    #[error("{field} outside its range")]
    OutOfRange {
        /// `time`, `current` or `prediction`.
        field: &'static str,
    },
}

/// Rejected reference-channel datagrams per kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReferenceDecodeCounters {
    /// Too short, too long, bad magic, length mismatch.
    pub framing: u64,
    /// Checksum mismatch (corruption).
    pub checksum: u64,
    /// Version, kind, reserved, horizon, dt.
    pub header: u64,
    /// NaN or infinite values.
    pub non_finite: u64,
    /// Finite values outside their range (time, ŷ, ŷp).
    pub out_of_range: u64,
}

impl ReferenceDecodeCounters {
    /// Count one rejected datagram.
    pub fn record(&mut self, e: &ReferenceDecodeError) {
        use ReferenceDecodeError as E;
        let slot = match e {
            E::TooShort { .. } | E::TooLarge { .. } | E::BadMagic | E::LengthMismatch { .. } => {
                &mut self.framing
            }
            E::Checksum { .. } => &mut self.checksum,
            E::UnsupportedVersion { .. }
            | E::UnknownKind { .. }
            | E::Reserved
            | E::HorizonTooLong { .. }
            | E::BadStep => &mut self.header,
            E::NonFinite { .. } => &mut self.non_finite,
            E::OutOfRange { .. } => &mut self.out_of_range,
        };
        *slot += 1;
    }

    /// Total rejected.
    pub fn total(&self) -> u64 {
        self.framing + self.checksum + self.header + self.non_finite + self.out_of_range
    }
}
