//! The output of a sans-IO state machine: one datagram to send.

use std::net::SocketAddr;

/// A datagram a protocol machine wants sent. The payload borrows the machine's buffer; send it
/// before calling the machine again.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Transmit<'a> {
    /// Where to send it.
    pub destination: SocketAddr,
    /// The datagram bytes.
    pub payload: &'a [u8],
}
