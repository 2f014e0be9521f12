//! The motion channel: RSI over UDP (DESIGN.md section 7, docs/protocol.md).

pub mod axis_map;
pub mod client;
pub mod client_settings;
pub mod codec_error;
pub mod correction;
pub mod decode_counters;
mod document;
mod element_fields;
pub mod rob_message;
pub mod robot_state;
pub mod rsi_limits;
pub mod sen_message;
pub mod server;
pub mod server_event;
pub mod server_settings;
pub mod wire_number;
pub mod xml_scanner;

pub use axis_map::{AXIS_COUNT, CABIN_AXIS, RAIL_AXIS};
pub use client::{ClientEvent, ClientStats, ReplyError, RsiClient};
pub use client_settings::ClientSettings;
pub use codec_error::{RsiDecodeError, RsiEncodeError};
pub use correction::Correction;
pub use decode_counters::RsiDecodeCounters;
pub use rob_message::RobMessage;
pub use robot_state::{ImuSample, PlantStatus, RobotState};
pub use rsi_limits::{RsiLimits, RSI_MAX_DATAGRAM};
pub use sen_message::SenMessage;
pub use server::{RsiServer, SendStateError};
pub use server_event::{CycleOutcome, ServerEvent, ServerStats, StopReason};
pub use server_settings::{ServerSettings, SettingsError};
