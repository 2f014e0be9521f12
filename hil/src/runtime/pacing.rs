//! How the plant paces its cycles.

use std::time::Duration;

use crate::rsi::ServerSettings;

/// The two clocks of the bench (DESIGN.md section 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pacing {
    /// The plant waits for each reply before stepping: as fast as the nodes go, and
    /// bit-reproducible. `reply_timeout` only guards against a dead peer (it replaces the
    /// server's `reply_deadline`).
    Lockstep {
        /// Longest wait for one reply. Typical 2 s.
        reply_timeout: Duration,
    },
    /// Cycles start every `ServerSettings::cycle` on the clock; a reply after
    /// `ServerSettings::reply_deadline` is late.
    RealTime,
}

impl Default for Pacing {
    fn default() -> Self {
        Pacing::Lockstep {
            reply_timeout: Duration::from_secs(2),
        }
    }
}

impl Pacing {
    /// The server's settings under this pacing. Lockstep replaces `reply_deadline` by
    /// `reply_timeout` and, unless set, waits one cycle after a late one
    /// (`late_reply_deadline`): after one wait that long the controller is presumed gone.
    pub fn server_settings(&self, mut settings: ServerSettings) -> ServerSettings {
        if let Pacing::Lockstep { reply_timeout } = *self {
            settings.reply_deadline = reply_timeout;
            settings.late_reply_deadline = settings.late_reply_deadline.or(Some(settings.cycle));
        }
        settings
    }
}
