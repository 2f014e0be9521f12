//! The per-cycle axis command the plant accepts (what the motion channel delivers).

use models::cms::AxisVector;

/// The axis set-point for one control cycle: the state the axes should have one transport
/// delay after the cycle in which it arrives (the plant interpolates between consecutive
/// set-points with cubic Hermite splines, which reproduce a constant-acceleration segment
/// exactly). Units: rail m and m/s, other axes rad and rad/s; q order
/// [rail, A1..A6, cabin].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisCommand {
    /// Axis positions q.
    pub position: AxisVector,
    /// Axis velocities q̇.
    pub velocity: AxisVector,
}

impl AxisCommand {
    /// A set-point at rest at `position`.
    pub fn hold(position: AxisVector) -> AxisCommand {
        AxisCommand {
            position,
            velocity: AxisVector::zeros(),
        }
    }
}
