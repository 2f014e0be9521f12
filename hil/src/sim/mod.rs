//! The virtual-clock test bed: seeded network impairments and the motion-channel pair, and
//! the ROS RSI drivers' rules for a robot's datagram.

pub mod driver_rules;
pub mod dummy_nodes;
pub mod impairments;
pub mod motion_pair;
pub mod receiver_check;
pub mod seeded_rng;
pub mod virtual_network;

pub use dummy_nodes::{DummyController, DummyPlant, DummyVehicle};
pub use impairments::Impairments;
pub use motion_pair::{
    Intruder, MotionPair, PairReport, PairSettings, CONTROLLER_ADDR, INTRUDER_ADDR, PLANT_ADDR,
};
pub use seeded_rng::SeededRng;
pub use virtual_network::{Delivery, NetworkStats, VirtualNetwork};
