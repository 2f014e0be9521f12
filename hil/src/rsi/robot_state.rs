//! The plant's state as sent every cycle in the `<Rob>` message (SI units).

use super::axis_map::AXIS_COUNT;

/// One inertial measurement at the simulator's IMU (DESIGN.md section 6), head frame H
/// (x forward, y right, z down).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImuSample {
    /// Specific force f^m = −a + R_HW g_W (paper eq. (6)), m/s², head frame; at rest ≈ [0, 0, +9.81].
    pub specific_force: [f64; 3],
    /// Angular rate ω^m of the cabin, rad/s, head frame, right-handed.
    pub angular_rate: [f64; 3],
}

/// What the plant's safety layer is doing, sent in the `<Stat S="..">` extension element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlantStatus {
    /// Following corrections (`S="0"`).
    #[default]
    Running,
    /// A controlled stop is in progress; corrections are ignored (`S="1"`).
    Stopping,
    /// The session is over; this is the last message (`S="2"`).
    Ended,
}

impl PlantStatus {
    /// Wire code of the status.
    pub fn code(self) -> u8 {
        match self {
            PlantStatus::Running => 0,
            PlantStatus::Stopping => 1,
            PlantStatus::Ended => 2,
        }
    }

    /// Status from its wire code, `None` for an unknown code.
    pub fn from_code(code: u64) -> Option<Self> {
        match code {
            0 => Some(PlantStatus::Running),
            1 => Some(PlantStatus::Stopping),
            2 => Some(PlantStatus::Ended),
            _ => None,
        }
    }
}

/// The plant state of one cycle, SI units, axis order [rail, A1..A6, cabin].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobotState {
    /// Measured axis positions (`AIPos`, `EIPos`): rail in m, the others in rad.
    pub position_actual: [f64; AXIS_COUNT],
    /// Commanded axis positions (`ASPos`, `ESPos`): rail in m, the others in rad.
    pub position_setpoint: [f64; AXIS_COUNT],
    /// Measured flange pose (`RIst`) as the robot controller reports it with `$TOOL` = flange
    /// and `$BASE` = robot base: X, Y, Z in m in the robot base frame (z up), then A, B, C in
    /// rad, KUKA's Z-Y-X Euler angles (R = Rz(A)·Ry(B)·Rx(C)). Sent in mm and deg with four
    /// decimals (0.1 µm, 1e-4 deg), as a KRC does. Zero if the plant has none.
    pub cartesian_actual: [f64; 6],
    /// Commanded flange pose (`RSol`): the pose at `position_setpoint`, same frames and units
    /// as `cartesian_actual`. Zero if the plant has none.
    pub cartesian_setpoint: [f64; 6],
    /// IMU sample (`IMU` extension element); `None` if the plant sends none (real KUKA).
    pub imu: Option<ImuSample>,
}
