//! A UDP socket with deadline-based receive, for the node runtimes.

use crate::clock::WallClock;
use crate::transmit::Transmit;
use std::io;
use std::net::{SocketAddr, UdpSocket};
use std::time::Duration;

/// Receive buffer size: the largest UDP/IPv4 payload plus one byte, so an oversized datagram
/// is seen as oversized rather than silently truncated to a plausible length.
const RECV_BUFFER: usize = 65_508;

/// Default bind address of every node: loopback, ephemeral port.
pub const DEFAULT_BIND: &str = "127.0.0.1:0";

/// A bound UDP socket and its receive buffer (allocated once).
pub struct UdpTransport {
    socket: UdpSocket,
    buf: Vec<u8>,
}

impl UdpTransport {
    /// Bind to `addr` (use 127.0.0.1 unless the peer is on another machine).
    pub fn bind(addr: SocketAddr) -> io::Result<Self> {
        let socket = UdpSocket::bind(addr)?;
        Ok(Self {
            socket,
            buf: vec![0; RECV_BUFFER],
        })
    }

    /// The bound address (with the actual port when bound to port 0).
    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    /// Send one datagram.
    pub fn send(&self, t: &Transmit<'_>) -> io::Result<()> {
        self.socket.send_to(t.payload, t.destination).map(|_| ())
    }

    /// Wait for one datagram until `deadline` on `clock` (`None`: wait up to 1 s). Returns
    /// `None` at the deadline. ICMP-induced errors (connection refused/reset when the peer's
    /// port is closed) are treated as "nothing received".
    pub fn recv_until(
        &mut self,
        clock: &WallClock,
        deadline: Option<Duration>,
    ) -> io::Result<Option<(SocketAddr, &[u8])>> {
        let wait = match deadline {
            Some(d) => d.saturating_sub(clock.now()),
            None => Duration::from_secs(1),
        };
        if wait.is_zero() {
            return self.try_recv();
        }
        self.socket.set_nonblocking(false)?;
        self.socket.set_read_timeout(Some(wait))?;
        self.recv_inner()
    }

    /// Take one datagram if one is queued, without waiting.
    pub fn try_recv(&mut self) -> io::Result<Option<(SocketAddr, &[u8])>> {
        self.socket.set_nonblocking(true)?;
        self.recv_inner()
    }

    fn recv_inner(&mut self) -> io::Result<Option<(SocketAddr, &[u8])>> {
        match self.socket.recv_from(&mut self.buf) {
            Ok((n, from)) => Ok(Some((from, &self.buf[..n]))),
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::WouldBlock
                        | io::ErrorKind::TimedOut
                        | io::ErrorKind::ConnectionRefused
                        | io::ErrorKind::ConnectionReset
                        | io::ErrorKind::Interrupted
                ) =>
            {
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }
}
