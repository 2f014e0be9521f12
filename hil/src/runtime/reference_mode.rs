//! How references flow from the vehicle to the MPMCA.

/// Push (real time) or pull (lockstep) on the reference channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReferenceMode {
    /// The vehicle sends every vehicle step on its own wall clock; the MPMCA uses the newest.
    Push,
    /// The MPMCA asks for the reference at each plant cycle's time and waits for it: the
    /// vehicle advances only when asked, so runs are reproducible. Default.
    #[default]
    Pull,
}
