//! Errors of the node runtimes.

use crate::rsi::{ReplyError, SendStateError, SettingsError};

impl From<std::io::Error> for NodeError {
    fn from(e: std::io::Error) -> Self {
        NodeError::Io(e)
    }
}

/// Why a node stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// Socket error (the cause is in the message, not repeated as a source).
    #[error("socket: {0}")]
    Io(std::io::Error),
    /// The recording could not be created or written.
    #[error("{operation} {}: {cause}", path.display())]
    Record {
        /// The recording's path.
        path: std::path::PathBuf,
        /// What failed: "creating the recording", "writing the recording".
        operation: &'static str,
        /// The cause (in the message, not repeated as a source).
        cause: std::io::Error,
    },
    /// Invalid settings.
    #[error("settings: {0}")]
    Settings(#[from] SettingsError),
    /// No peer showed up in time.
    #[error("no peer within {0:?}")]
    NoPeer(std::time::Duration),
    /// Robot-initiated plant: the sensor never answered a state.
    #[error(
        "no reply from the sensor at {sensor} within {waited:?} (start the sensor side first: \
         `cuebench mpmca --rsi-listen`, `identify --rsi-listen` or a ROS driver)"
    )]
    NoSensor {
        /// The sensor address the states went to.
        sensor: std::net::SocketAddr,
        /// How long the plant waited.
        waited: std::time::Duration,
    },
    /// RSI listener (MPMCA facing a robot): no `<Rob>` arrived in time.
    #[error(
        "no <Rob> from a robot at {listen} within {waited:?} (is the robot's RSI configuration \
         pointing at this address, and its RSI program started?)"
    )]
    NoRobot {
        /// The address the listener is bound to.
        listen: std::net::SocketAddr,
        /// How long it waited.
        waited: std::time::Duration,
    },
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
