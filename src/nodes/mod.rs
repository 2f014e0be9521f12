//! The three nodes' adapters: each wraps one part of the bench (plant, controller, vehicle)
//! behind the `hil` runtime traits, so the same code runs in one process (`cuebench run`) or as
//! separate processes (`cuebench plant`, `cuebench mpmca`, `cuebench vehicle`).

pub mod cueing_client;
pub mod felt_motion;
pub mod flange_pose;
pub mod mpmca_process;
pub mod plant_process;
pub mod plant_server;
pub mod plant_setpoint_tracker;
pub mod vehicle_source;

pub use cueing_client::{CueingClient, CueingController};
pub use felt_motion::FeltMotion;
pub use flange_pose::FlangePose;
pub use plant_server::PlantServer;
pub use plant_setpoint_tracker::{PlantSetpointTracker, SetpointSource, SetpointState};
pub use vehicle_source::VehicleSource;
