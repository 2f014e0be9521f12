//! The MPMCA output function of eq. (6): y = [f; ω] at the head point, resolved in H, with
//! f = −a + R_HW g_W (specific force; at rest f = [0, 0, +9.81]) and ω the head angular velocity.

use nalgebra::{Matrix3, Vector3};

use super::frames::gravity_w;
use super::point_kinematics::PointMotion;
use super::OutputVector;

/// y from the head point's motion terms and R_WH.
#[inline(always)]
pub(crate) fn output_from_motion(m: &PointMotion, r_wh: &Matrix3<f64>) -> OutputVector {
    let r_hw = r_wh.transpose();
    let f: Vector3<f64> = r_hw * (gravity_w() - m.a);
    let w: Vector3<f64> = r_hw * m.omega;
    OutputVector::new(f.x, f.y, f.z, w.x, w.y, w.z)
}
