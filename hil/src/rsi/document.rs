//! Framing checks shared by the RSI decoders: size, UTF-8, root element.

use super::codec_error::RsiDecodeError;
use super::rsi_limits::RsiLimits;
use super::xml_scanner::{XmlEvent, XmlScanner};

/// Check size and encoding, then return a scanner positioned after the root start tag named
/// `root`.
pub(crate) fn open<'a>(
    bytes: &'a [u8],
    limits: &RsiLimits,
    root: &'static str,
) -> Result<XmlScanner<'a>, RsiDecodeError> {
    if bytes.is_empty() {
        return Err(RsiDecodeError::Empty);
    }
    if bytes.len() > limits.max_datagram {
        return Err(RsiDecodeError::TooLarge {
            len: bytes.len(),
            max: limits.max_datagram,
        });
    }
    let text = std::str::from_utf8(bytes).map_err(|e| RsiDecodeError::NotUtf8 {
        at: e.valid_up_to(),
    })?;
    let mut scanner = XmlScanner::new(text, limits.max_elements);
    match scanner.next_event()? {
        Some(XmlEvent::Start(tag)) if tag.name == root => Ok(scanner),
        Some(_) => Err(RsiDecodeError::WrongRoot { expected: root }),
        None => Err(RsiDecodeError::Truncated {
            what: "root element",
        }),
    }
}
