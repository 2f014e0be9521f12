//! The mapping between our eight axes (SI units) and the RSI wire fields (degrees, millimetres).
//!
//! Axis order everywhere in cuebench: 0 rail (m), 1..=6 robot axes A1..A6 (rad), 7 cabin (rad).
//! On the RSI wire the robot axes are `A1..A6` in degrees, the rail is the external axis `E1` in
//! millimetres and the cabin axis is `E2` in degrees (DESIGN.md section 7).

/// Number of motion axes: rail, A1..A6, cabin.
pub const AXIS_COUNT: usize = 8;

/// Index of the rail (prismatic, metres) in an axis vector.
pub const RAIL_AXIS: usize = 0;

/// Index of the cabin axis (revolute, radians) in an axis vector.
pub const CABIN_AXIS: usize = 7;

/// Wire scale of an axis: wire value = SI value × scale (mm per m for the rail, deg per rad
/// otherwise).
pub fn wire_scale(axis: usize) -> f64 {
    if axis == RAIL_AXIS {
        1000.0
    } else {
        180.0 / std::f64::consts::PI
    }
}

/// SI → wire units for axis `axis` (m → mm, rad → deg). Rates and accelerations scale alike.
pub fn to_wire(axis: usize, si: f64) -> f64 {
    if axis == RAIL_AXIS {
        si * 1000.0
    } else {
        si.to_degrees()
    }
}

/// Wire → SI units for axis `axis` (mm → m, deg → rad).
pub fn from_wire(axis: usize, wire: f64) -> f64 {
    if axis == RAIL_AXIS {
        wire / 1000.0
    } else {
        wire.to_radians()
    }
}

/// Robot axes A1..A6 as (axis index, wire attribute name).
pub(crate) const ROBOT_AXES: [(usize, &str); 6] = [
    (1, "A1"),
    (2, "A2"),
    (3, "A3"),
    (4, "A4"),
    (5, "A5"),
    (6, "A6"),
];

/// External axes as (axis index, wire attribute name): E1 rail, E2 cabin.
pub(crate) const EXTERNAL_AXES: [(usize, &str); 2] = [(RAIL_AXIS, "E1"), (CABIN_AXIS, "E2")];
