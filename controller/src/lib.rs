//! controller crate: see ARCHITECTURE.md.

pub mod prediction;
pub mod washout;
