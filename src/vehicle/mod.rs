//! The vehicle node's simulation: the helicopter driven by a pilot source, or a direct
//! excitation reference.

mod vehicle_settings;

pub use vehicle_settings::{
    Channel, DoubletSettings, RecordedPilotSettings, SumOfSinesSettings, SyntheticPilotSettings,
    VehicleSettings, VehicleSource,
};
