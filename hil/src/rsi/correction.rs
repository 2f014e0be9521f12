//! The controller's command of one cycle as sent in the `<Sen>` message (SI units).

use super::axis_map::AXIS_COUNT;

/// Axis corrections relative to the start position of the session (RSI `AK`/`EK`), SI units,
/// axis order [rail, A1..A6, cabin]: the commanded position of axis i is
/// `start_position[i] + position[i]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Correction {
    /// Position correction: rail in m, the others in rad.
    pub position: [f64; AXIS_COUNT],
    /// Optional commanded axis velocity (extension element `Vel`): m/s for the rail, rad/s
    /// otherwise. Absolute axis velocity (the start position does not move).
    pub velocity: Option<[f64; AXIS_COUNT]>,
    /// Optional commanded axis acceleration (extension element `Acc`): m/s², rad/s².
    pub acceleration: Option<[f64; AXIS_COUNT]>,
}
