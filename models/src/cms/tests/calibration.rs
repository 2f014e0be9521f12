use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use super::support::link_index;
use crate::cms::{AxisVector, Cms, CABIN_MOUNT_JOINT};

/// The cabin pose the calibration asks for at x̂, in the URDF world (z up), given the cabin-axis
/// frame there: axes as H (x forward = URDF +y, y right = URDF +x = W +x, z down = URDF −z;
/// DESIGN.md section 3), centre 1.2 m in front of and 0.45 m below the cabin-axis centre
/// (the rule documented at `joint_cabin_mount` in fixtures/cms.urdf).
fn wanted_cabin_pose(cabin_axis_u: &Isometry3<f64>) -> Isometry3<f64> {
    let r = Matrix3::from_columns(&[Vector3::y(), Vector3::x(), -Vector3::z()]);
    let t = cabin_axis_u.translation.vector + Vector3::new(0.0, 1.2, -0.45);
    Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_matrix(&r))
}

/// Recomputes the mount calibration from the chain up to the cabin axis and checks the numbers
/// written into the URDF. Run with `--nocapture` to print them (this is how they were made).
#[test]
fn calibration_matches_fixture() {
    let cms = Cms::default_fixture();
    let mut poses = Vec::new();
    cms.link_poses_urdf(&cms.neutral(), &mut poses);
    let ca = poses[link_index(&cms, "cabin_axis")];
    let mount = ca.inverse() * wanted_cabin_pose(&ca);
    let (r, p, y) = mount.rotation.euler_angles();
    let t = mount.translation.vector;
    println!(
        "joint_cabin_mount: xyz=\"{:.12} {:.12} {:.12}\" rpy=\"{:.12} {:.12} {:.12}\"",
        t.x, t.y, t.z, r, p, y
    );
    let fixture = cms
        .model()
        .joint(CABIN_MOUNT_JOINT)
        .expect("mount joint")
        .origin;
    assert!(
        (fixture.translation.vector - t).norm() < 1e-9,
        "mount translation drifted"
    );
    assert!(
        fixture.rotation.angle_to(&mount.rotation) < 1e-9,
        "mount rotation drifted"
    );
}

/// At x̂ the head is level and faces across the rail: H's y axis along W's +x, z down, so the
/// specific force at rest is [0, 0, 9.81] (DESIGN.md section 3, eq. 6) within 1e-6; the head is
/// at least 1 m above the floor (W z is down, floor at z = 0).
#[test]
fn neutral_head_is_level_across_the_rail_and_above_the_floor() {
    let cms = Cms::default_fixture();
    let q = cms.neutral();
    let zero = AxisVector::zeros();
    let y = cms.output(&q, &zero, &zero);
    let expected = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];
    for (i, e) in expected.iter().enumerate() {
        assert!(
            (y[i] - e).abs() < 1e-6,
            "y[{i}] = {} at rest, expected {e}",
            y[i]
        );
    }
    let head = cms.head_pose(&q);
    let r = head.rotation.to_rotation_matrix();
    assert!(
        (r.matrix().column(1) - Vector3::x()).norm() < 1e-9,
        "H y must be W +x"
    );
    assert!(
        (r.matrix().column(2) - Vector3::z()).norm() < 1e-9,
        "H z must be W +z (down)"
    );
    let height = -head.translation.z;
    assert!(height >= 1.0, "head {height} m above the floor");
    // The fixture comment states 2.90 m; keep it honest.
    assert!(
        (height - 2.90).abs() < 0.005,
        "head height {height} m, fixture says 2.90 m"
    );
}
