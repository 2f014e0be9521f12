//! The peer of a session: the one address a node accepts datagrams from.

use std::net::SocketAddr;

/// Which remote address a protocol machine talks to. Before the session is bound, any sender
/// may open it (the machine decides what opens a session); afterwards only that address is
/// accepted and everything else is counted and dropped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SessionPeer {
    bound: Option<SocketAddr>,
}

impl SessionPeer {
    /// A peer bound from the start (`Some`) or to be learnt from the first valid datagram.
    pub fn new(bound: Option<SocketAddr>) -> Self {
        Self { bound }
    }

    /// The bound address, if any.
    pub fn address(&self) -> Option<SocketAddr> {
        self.bound
    }

    /// Whether a datagram from `from` belongs to this session (always true while unbound).
    pub fn accepts(&self, from: SocketAddr) -> bool {
        self.bound.is_none_or(|p| p == from)
    }

    /// Bind the session to `from`.
    pub fn bind(&mut self, from: SocketAddr) {
        self.bound = Some(from);
    }
}
