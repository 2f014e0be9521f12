//! controller crate: see ARCHITECTURE.md.
