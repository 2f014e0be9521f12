//! Node runtimes: the traits the root package implements, and the loops that drive them.

pub mod mpmca_node;
pub mod node_error;
pub mod node_traits;
pub mod pacing;
pub mod plant_node;
pub mod reference_mode;
pub mod vehicle_node;

pub use mpmca_node::{
    MpmcaEnd, MpmcaNode, MpmcaNodeSettings, MpmcaReport, ReferenceLink, ReferenceMode, VehicleDeath,
};
pub use node_error::NodeError;
pub use node_traits::{MotionClient, MotionServer, ReferenceSource, ServerControl};
pub use pacing::Pacing;
pub use plant_node::{
    PlantNode, PlantNodeSettings, PlantReport, PLANT_RECORD_COLUMNS, STOP_LATE_REPLIES, STOP_PLANT,
    STOP_SENSOR,
};
pub use vehicle_node::{VehicleNode, VehicleNodeSettings, VehicleReport};
