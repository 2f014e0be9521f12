//! Settings of the plant side of the motion channel.

use super::rsi_limits::RsiLimits;
use std::net::SocketAddr;
use std::time::Duration;

/// Settings of [`super::RsiServer`] (the plant, master clock of the motion channel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServerSettings {
    /// RSI cycle. Default 12 ms; 4 ms is the other standard RSI cycle. Must be whole ms (the
    /// IPOC counts ms).
    pub cycle: Duration,
    /// How long after sending a state the reply may arrive and still count for that cycle.
    /// Default 12 ms (one cycle). In lockstep, set it long (e.g. 2 s): it is then only a
    /// dead-peer guard.
    pub reply_deadline: Duration,
    /// Reply deadline of a cycle that follows a late one (the peer may be gone), until a fresh
    /// reply arrives. Default `None`: `reply_deadline`. Lockstep sets it to one cycle, so a
    /// controller that left stops the plant after one long wait and `late_limit − 1` short
    /// ones, not after `late_limit` long waits.
    pub late_reply_deadline: Option<Duration>,
    /// Consecutive late cycles after which the server emits [`super::ServerEvent::Stop`].
    /// Default 5 (60 ms at 12 ms).
    pub late_limit: u32,
    /// IPOC of cycle 0, ms; cycle k carries `ipoc_origin + k × cycle`. Default 12 (IPOC 0 is
    /// reserved for the client's hello).
    pub ipoc_origin: u64,
    /// Bind the session to this client from the start (real-RSI style: the robot knows the
    /// sensor PC). Default `None`: the first hello (`<Sen>` with IPOC 0) binds it.
    pub peer: Option<SocketAddr>,
    /// Decoder limits.
    pub limits: RsiLimits,
}

impl Default for ServerSettings {
    fn default() -> Self {
        Self {
            cycle: Duration::from_millis(12),
            reply_deadline: Duration::from_millis(12),
            late_reply_deadline: None,
            late_limit: 5,
            ipoc_origin: 12,
            peer: None,
            limits: RsiLimits::default(),
        }
    }
}

/// A setting that makes no sense.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum SettingsError {
    /// The cycle is zero or not whole milliseconds.
    #[error("cycle must be a positive whole number of milliseconds")]
    Cycle,
    /// `late_limit` is zero.
    #[error("late_limit must be at least 1")]
    LateLimit,
    /// `reply_deadline` or `late_reply_deadline` is zero.
    #[error("reply_deadline and late_reply_deadline must be positive")]
    ReplyDeadline,
}

impl ServerSettings {
    /// Check the settings; the server refuses invalid ones.
    // `%` rather than `is_multiple_of` (Rust 1.87): the workspace declares rust-version 1.85.
    #[allow(clippy::manual_is_multiple_of)]
    pub fn validate(&self) -> Result<(), SettingsError> {
        let ns = self.cycle.as_nanos();
        if ns == 0 || ns % 1_000_000 != 0 {
            return Err(SettingsError::Cycle);
        }
        if self.late_limit == 0 {
            return Err(SettingsError::LateLimit);
        }
        if self.reply_deadline.is_zero() || self.late_reply_deadline.is_some_and(|d| d.is_zero()) {
            return Err(SettingsError::ReplyDeadline);
        }
        Ok(())
    }

    /// Cycle in whole ms.
    pub fn cycle_ms(&self) -> u64 {
        self.cycle.as_millis() as u64
    }
}
