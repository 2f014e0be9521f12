//! Errors of the node runtimes.

use crate::rsi::{ReplyError, SendStateError, SettingsError};

/// Why a node stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// Socket error.
    #[error("socket: {0}")]
    Io(#[from] std::io::Error),
    /// Invalid settings.
    #[error("settings: {0}")]
    Settings(#[from] SettingsError),
    /// No peer showed up in time.
    #[error("no peer within {0:?}")]
    NoPeer(std::time::Duration),
    /// The plant produced a state that does not encode.
    #[error("state: {0}")]
    State(#[from] SendStateError),
    /// The controller produced a correction that does not encode.
    #[error("reply: {0}")]
    Reply(#[from] ReplyError),
    /// The vehicle produced a reference that does not encode.
    #[error("reference: {0}")]
    Reference(#[from] crate::reference::ReferenceEncodeError),
}
