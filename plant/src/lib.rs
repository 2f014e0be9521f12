//! plant crate: see ARCHITECTURE.md.
