//! `hil`: the hardware-in-the-loop layer of cuebench (DESIGN.md sections 2 and 7).
//!
//! - [`rsi`]: the motion channel (plant ↔ MPMCA), KUKA RSI XML over UDP, as sans-IO machines.
//! - [`reference`]: the reference channel (vehicle → MPMCA), a checksummed binary datagram.
//!
//! Knows neither the controller nor the plant.

pub mod reference;
pub mod rsi;
pub mod session_peer;
pub mod transmit;

pub use session_peer::SessionPeer;
pub use transmit::Transmit;
