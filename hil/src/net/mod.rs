//! Sockets (outside the protocol machines).

pub mod udp_transport;

pub use udp_transport::{UdpTransport, DEFAULT_BIND};
