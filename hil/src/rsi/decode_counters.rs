//! Per-kind counters of rejected RSI datagrams.

use super::codec_error::RsiDecodeError;

/// How many datagrams each kind of decode error rejected. Plain counters; never reset by the
/// protocol machines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RsiDecodeCounters {
    /// Empty, oversized or non-UTF-8 datagrams.
    pub framing: u64,
    /// Truncated, malformed, unsupported or over-limit XML.
    pub syntax: u64,
    /// Wrong root, missing or duplicate fields.
    pub schema: u64,
    /// Unparsable numbers.
    pub bad_number: u64,
    /// NaN or infinite values.
    pub non_finite: u64,
    /// Values outside the wire range.
    pub out_of_range: u64,
}

impl RsiDecodeCounters {
    /// Count one rejected datagram.
    pub fn record(&mut self, error: &RsiDecodeError) {
        use RsiDecodeError as E;
        let slot = match error {
            E::Empty | E::TooLarge { .. } | E::NotUtf8 { .. } => &mut self.framing,
            E::Truncated { .. }
            | E::Malformed { .. }
            | E::Unsupported { .. }
            | E::TooManyElements { .. }
            | E::TooManyAttributes { .. }
            | E::TooDeep { .. } => &mut self.syntax,
            E::WrongRoot { .. } | E::MissingField { .. } | E::DuplicateField { .. } => {
                &mut self.schema
            }
            E::BadNumber { .. } => &mut self.bad_number,
            E::NonFinite { .. } => &mut self.non_finite,
            E::OutOfRange { .. } => &mut self.out_of_range,
        };
        *slot += 1;
    }

    /// Total rejected datagrams.
    pub fn total(&self) -> u64 {
        self.framing
            + self.syntax
            + self.schema
            + self.bad_number
            + self.non_finite
            + self.out_of_range
    }
}
