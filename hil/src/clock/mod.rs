//! Clocks outside the protocol machines.

pub mod cycle_jitter;
pub mod wall_clock;

pub use cycle_jitter::{CycleJitter, JitterSummary};
pub use wall_clock::WallClock;
