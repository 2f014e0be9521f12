//! The one place where the URDF world (ROS convention, z up) is converted to the simulator world
//! frame W of DESIGN.md section 3 (x along the rail, z down). W is the URDF world turned by π
//! about its x axis: x_W = x_U, y_W = −y_U, z_W = −z_U. No other file converts between them.

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Standard gravity used for the specific force of eq. (6), m/s².
pub const GRAVITY: f64 = 9.81;

/// Gravity vector in W (z down), m/s²: g_W = [0, 0, +9.81] (DESIGN.md section 3).
pub fn gravity_w() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, GRAVITY)
}

/// Rotation R_WU taking URDF-world coordinates to W coordinates: a rotation by π about x.
/// (It is its own inverse.)
pub fn rotation_w_from_urdf() -> Rotation3<f64> {
    // Exact entries rather than from_axis_angle(π), which would leave 1e-16 residues.
    Rotation3::from_matrix_unchecked(nalgebra::Matrix3::new(
        1.0, 0.0, 0.0, //
        0.0, -1.0, 0.0, //
        0.0, 0.0, -1.0,
    ))
}

/// The pose of the URDF world in W, T_WU (pure rotation, no offset): p_W = T_WU · p_U.
pub fn isometry_w_from_urdf() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_rotation_matrix(&rotation_w_from_urdf()),
    )
}

/// Converts a vector (direction or point) from URDF-world to W coordinates.
pub fn vector_w_from_urdf(v_u: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v_u.x, -v_u.y, -v_u.z)
}

/// Converts a vector (direction or point) from W to URDF-world coordinates.
pub fn vector_urdf_from_w(v_w: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v_w.x, -v_w.y, -v_w.z)
}
