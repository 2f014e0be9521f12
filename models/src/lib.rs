//! models crate: see ARCHITECTURE.md.
pub mod cms;
