//! hil crate: see ARCHITECTURE.md.
