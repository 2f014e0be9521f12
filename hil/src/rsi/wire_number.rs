//! Number formatting and parsing on the RSI wire, into and out of fixed buffers.

use super::codec_error::{RsiDecodeError, RsiEncodeError};
use std::fmt::Write as _;

/// Largest magnitude of a value on the wire (wire units: mm, deg, m/s², ...). Bounds the text
/// length of every number; real axis values are many orders of magnitude smaller.
pub const WIRE_MAX_ABS: f64 = 1.0e9;

/// Values smaller in magnitude than this (wire units) are sent as `0`, which bounds the text
/// length of a number to 32 bytes (far below any physical resolution: 1e-12 deg or mm).
pub const WIRE_FLUSH_ABS: f64 = 1.0e-12;

/// Longest number text the decoder accepts, bytes.
const MAX_NUMBER_TEXT: usize = 64;

/// A writer into a fixed byte buffer; fails instead of growing.
pub(crate) struct ByteWriter<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl<'a> ByteWriter<'a> {
    pub fn new(buf: &'a mut [u8]) -> Self {
        Self { buf, len: 0 }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn full(&self) -> RsiEncodeError {
        RsiEncodeError::BufferFull {
            max: self.buf.len(),
        }
    }

    pub fn put(&mut self, s: &str) -> Result<(), RsiEncodeError> {
        let end = self.len + s.len();
        if end > self.buf.len() {
            return Err(self.full());
        }
        self.buf[self.len..end].copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }

    /// Write ` name="value"` with `value` in canonical number form (shortest text that parses
    /// back to the same f64; no exponent; `0` for |x| < [`WIRE_FLUSH_ABS`]).
    pub fn attribute(
        &mut self,
        name: &str,
        value: f64,
        field: &'static str,
    ) -> Result<(), RsiEncodeError> {
        if !value.is_finite() {
            return Err(RsiEncodeError::NonFinite { field });
        }
        if value.abs() > WIRE_MAX_ABS {
            return Err(RsiEncodeError::OutOfRange { field });
        }
        let v = if value.abs() < WIRE_FLUSH_ABS {
            0.0
        } else {
            value
        };
        self.put(" ")?;
        self.put(name)?;
        self.put("=\"")?;
        write!(self, "{v}").map_err(|_| self.full())?;
        self.put("\"")
    }

    /// Write an unsigned integer.
    pub fn integer(&mut self, value: u64) -> Result<(), RsiEncodeError> {
        write!(self, "{value}").map_err(|_| self.full())
    }
}

impl std::fmt::Write for ByteWriter<'_> {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.put(s).map_err(|_| std::fmt::Error)
    }
}

/// `value` rounded to `digits` (1..=17) significant decimal digits, as the nearest f64; its
/// canonical text then has at most `digits` digits. Non-finite values and 0 pass unchanged.
/// Allocation-free.
pub(crate) fn round_significant(value: f64, digits: usize) -> f64 {
    if !value.is_finite() || value == 0.0 {
        return value;
    }
    let mut buf = [0u8; 40];
    let mut w = ByteWriter::new(&mut buf);
    if write!(w, "{:.*e}", digits.clamp(1, 17) - 1, value).is_err() {
        return value;
    }
    let n = w.len();
    std::str::from_utf8(&buf[..n])
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(value)
}

/// Parse a wire number: decimal or exponent notation, finite, |x| ≤ [`WIRE_MAX_ABS`].
pub(crate) fn parse_wire_f64(text: &str, field: &'static str) -> Result<f64, RsiDecodeError> {
    let t = text.trim_matches(|c: char| c.is_ascii_whitespace());
    if t.is_empty() || t.len() > MAX_NUMBER_TEXT {
        return Err(RsiDecodeError::BadNumber { field });
    }
    let v: f64 = t.parse().map_err(|_| RsiDecodeError::BadNumber { field })?;
    if !v.is_finite() {
        return Err(RsiDecodeError::NonFinite { field });
    }
    if v.abs() > WIRE_MAX_ABS {
        return Err(RsiDecodeError::OutOfRange { field });
    }
    Ok(v)
}

/// Parse an unsigned decimal integer (digits only, at most 20).
pub(crate) fn parse_wire_u64(text: &str, field: &'static str) -> Result<u64, RsiDecodeError> {
    let t = text.trim_matches(|c: char| c.is_ascii_whitespace());
    if t.is_empty() || t.len() > 20 || !t.bytes().all(|b| b.is_ascii_digit()) {
        return Err(RsiDecodeError::BadNumber { field });
    }
    t.parse().map_err(|_| RsiDecodeError::OutOfRange { field })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn canonical_numbers_round_trip_bit_exactly() {
        // Shortest round-trip formatting: parse(format(x)) == x by construction of Display.
        let mut buf = [0u8; 4096];
        for &x in &[
            0.0,
            -0.0,
            1.5,
            -90.0,
            1.0e9,
            123.456789012345,
            -1.0e-11,
            3.0e-13,
        ] {
            let mut w = ByteWriter::new(&mut buf);
            w.attribute("A", x, "t").unwrap();
            let n = w.len();
            let s = std::str::from_utf8(&buf[..n]).unwrap();
            let v = s.trim_start_matches(" A=\"").trim_end_matches('"');
            let back = parse_wire_f64(v, "t").unwrap();
            let expect = if x.abs() < WIRE_FLUSH_ABS { 0.0 } else { x };
            assert_eq!(back.to_bits(), expect.to_bits(), "{x} -> {s}");
            assert!(n <= 40, "{s} is {n} bytes");
        }
    }

    #[test]
    fn rejects_non_finite_and_out_of_range() {
        assert_eq!(
            parse_wire_f64("NaN", "f"),
            Err(RsiDecodeError::NonFinite { field: "f" })
        );
        assert_eq!(
            parse_wire_f64("-inf", "f"),
            Err(RsiDecodeError::NonFinite { field: "f" })
        );
        assert_eq!(
            parse_wire_f64("1e400", "f"),
            Err(RsiDecodeError::NonFinite { field: "f" })
        );
        assert_eq!(
            parse_wire_f64("2e9", "f"),
            Err(RsiDecodeError::OutOfRange { field: "f" })
        );
        assert_eq!(
            parse_wire_f64("1,5", "f"),
            Err(RsiDecodeError::BadNumber { field: "f" })
        );
        assert_eq!(parse_wire_f64("1e-3", "f"), Ok(0.001));
        assert_eq!(
            parse_wire_u64("99999999999999999999", "i"),
            Err(RsiDecodeError::OutOfRange { field: "i" })
        );
        assert_eq!(
            parse_wire_u64("-1", "i"),
            Err(RsiDecodeError::BadNumber { field: "i" })
        );
        let mut buf = [0u8; 8];
        let mut w = ByteWriter::new(&mut buf);
        assert_eq!(
            w.attribute("A", f64::NAN, "x"),
            Err(RsiEncodeError::NonFinite { field: "x" })
        );
        assert_eq!(
            w.attribute("A", 123456.0, "x"),
            Err(RsiEncodeError::BufferFull { max: 8 })
        );
    }
}
