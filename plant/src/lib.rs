//! The CMS emulator (DESIGN.md section 6): a rapier multibody of the rail, the six-axis arm and
//! the cabin axis, a compliant six-axis cabin mount, stiff servo loops behind a transport delay,
//! an IMU on the cabin, and a safety supervisor (limits, controlled stop, clearance). The plant
//! takes per-cycle axis commands and returns measurements; it never knows its controller.

// Index loops over the eight axes (several arrays per index) read clearer in the dynamics code,
// as in rapier's own multibody code.
#![allow(clippy::needless_range_loop)]

mod body_layout;
mod clearance;
mod command;
mod convert;
mod delay_line;
mod error;
mod hermite;
mod imu;
mod low_pass;
mod mount;
mod multibody;
mod noise;
mod plant;
mod plant_config;
mod report;
mod servo;
mod status;
mod supervisor;

pub use clearance::{clearance_at_pose, Clearance, ClearanceReport, CollisionConfig};
pub use command::AxisCommand;
pub use error::PlantError;
pub use imu::ImuConfig;
pub use mount::{MountConfig, MountMode, MOUNT_AXIS_NAMES};
pub use plant::Plant;
pub use plant_config::PlantConfig;
pub use report::{CycleReport, MountReport, RunSummary};
pub use servo::ServoConfig;
pub use status::{PlantStatus, StopEvent, StopReason};
pub use supervisor::SafetyConfig;
