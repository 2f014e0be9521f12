//! Conversions between nalgebra (the project's and `models`' math types) and glam (rapier's and
//! parry's public math types in rapier 0.36). The only file of the plant that converts; no frame
//! changes happen here, only type changes.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::math::{Matrix, Pose, Rotation, Vector};

/// nalgebra vector → glam vector (same frame, same unit).
pub(crate) fn vec_to_glam(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// glam vector → nalgebra vector (same frame, same unit).
pub(crate) fn vec_to_na(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// nalgebra isometry → glam pose.
pub(crate) fn iso_to_pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    let rot = Rotation::from_xyzw(q.i, q.j, q.k, q.w).normalize();
    Pose::from_parts(vec_to_glam(&iso.translation.vector), rot)
}

/// glam pose → nalgebra isometry.
pub(crate) fn pose_to_iso(pose: &Pose) -> Isometry3<f64> {
    let r = pose.rotation;
    let q = nalgebra::Quaternion::new(r.w, r.x, r.y, r.z);
    Isometry3::from_parts(
        Translation3::from(vec_to_na(pose.translation)),
        UnitQuaternion::from_quaternion(q),
    )
}

/// nalgebra 3×3 matrix → glam matrix (column-major both).
pub(crate) fn mat_to_glam(m: &Matrix3<f64>) -> Matrix {
    Matrix::from_cols(
        Vector::new(m[(0, 0)], m[(1, 0)], m[(2, 0)]),
        Vector::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]),
        Vector::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_round_trip_is_exact_to_rounding() {
        // Independent check: a pose converted there and back maps a point identically.
        let iso = Isometry3::new(Vector3::new(1.0, -2.0, 0.5), Vector3::new(0.3, -0.2, 1.1));
        let back = pose_to_iso(&iso_to_pose(&iso));
        let p = Vector3::new(0.7, 0.1, -0.4);
        let d = (iso.transform_vector(&p) + iso.translation.vector)
            - (back.transform_vector(&p) + back.translation.vector);
        assert!(d.norm() < 1e-14, "round trip error {}", d.norm());
        let g = iso_to_pose(&iso).transform_point(vec_to_glam(&p));
        let n = iso.transform_point(&nalgebra::Point3::from(p));
        assert!((vec_to_na(g) - n.coords).norm() < 1e-14);
    }
}
