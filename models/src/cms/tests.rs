use super::*;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

/// The cabin pose the calibration asks for at x̂, in the URDF world, given the cabin-axis frame:
/// axes as H (x forward = URDF +y, y right = URDF +x = W +x, z down = URDF −z), centre 1.2 m in
/// front of and 0.45 m below the cabin-axis centre.
fn desired_cabin_pose(cabin_axis_u: &Isometry3<f64>) -> Isometry3<f64> {
    let r = Matrix3::from_columns(&[Vector3::y(), Vector3::x(), -Vector3::z()]);
    let rot = UnitQuaternion::from_matrix(&r);
    let t = cabin_axis_u.translation.vector + Vector3::new(0.0, 1.2, -0.45);
    Isometry3::from_parts(Translation3::from(t), rot)
}

#[test]
fn print_calibration() {
    let cms = Cms::default_fixture();
    let q = cms.neutral();
    let mut poses = Vec::new();
    cms.link_poses_urdf(&q, &mut poses);
    let m = cms.model();
    let ca = m.links.iter().position(|l| l.name == "cabin_axis").unwrap();
    let mount = poses[ca].inverse() * desired_cabin_pose(&poses[ca]);
    let (r, p, y) = mount.rotation.euler_angles();
    println!(
        "xyz=\"{:.12} {:.12} {:.12}\" rpy=\"{:.12} {:.12} {:.12}\"",
        mount.translation.x, mount.translation.y, mount.translation.z, r, p, y
    );
    for (l, p) in cms.model().links.iter().zip(poses.iter()) {
        println!(
            "{:12} t={:?} rpy={:?}",
            l.name,
            p.translation.vector.as_slice(),
            p.rotation.euler_angles()
        );
    }
}
