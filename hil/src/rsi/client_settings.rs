//! Settings of the controller side of the motion channel.

use super::rsi_limits::RsiLimits;
use std::net::SocketAddr;
use std::time::Duration;

/// Settings of [`super::RsiClient`] (the MPMCA side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClientSettings {
    /// The plant's address. `Some`: only datagrams from it are accepted and
    /// [`super::RsiClient::connect`] sends hellos to it. `None` (real-RSI style, the robot
    /// sends first): the first valid `<Rob>` binds the session. Default `None`.
    pub peer: Option<SocketAddr>,
    /// Interval between hellos until the first state arrives. Default 100 ms.
    pub hello_interval: Duration,
    /// No state for this long after the last one → [`super::ClientEvent::SessionLost`].
    /// Default 1 s.
    pub idle_timeout: Duration,
    /// Decoder limits.
    pub limits: RsiLimits,
}

impl Default for ClientSettings {
    fn default() -> Self {
        Self {
            peer: None,
            hello_interval: Duration::from_millis(100),
            idle_timeout: Duration::from_secs(1),
            limits: RsiLimits::default(),
        }
    }
}
