use std::f64::consts::FRAC_PI_2;

use nalgebra::{Rotation3, Vector3};

use super::support::{link_index, random_state, rng};
use crate::cms::frames::{isometry_w_from_urdf, vector_w_from_urdf};
use crate::cms::{AxisVector, Cms};

/// Hand-computed pose: A1 cancels the base yaw (0.420796326795 rad in the URDF), A2 = −π/2
/// (lower arm vertical), A3 = +π/2 (forearm horizontal), A4 = A5 = A6 = 0, so the arm lies in
/// the URDF x–z plane: A2 at (q0 + 0.5, 0, 0.4 + 0.3 + 1.045), A3 1.3 m above it, the forearm
/// axis 0.055 m lower, wrist centre 1.025 m and flange 0.29 m further along x, the cabin axis
/// 0.35 m beyond the flange (DESIGN.md section 4 lengths; rail beam 0.4 m, carriage 0.3 m).
#[test]
fn forward_kinematics_matches_hand_computed_pose() {
    let cms = Cms::default_fixture();
    let q0 = 2.0;
    let q7 = 1.5;
    let q = AxisVector::from([q0, 0.420796326795, -FRAC_PI_2, FRAC_PI_2, 0.0, 0.0, 0.0, q7]);
    let mut poses = Vec::new();
    cms.link_poses_urdf(&q, &mut poses);
    let a2 = Vector3::new(q0 + 0.5, 0.0, 1.745);
    let cabin_axis = Vector3::new(q0 + 0.5 + 1.025 + 0.29 + 0.35, 0.0, 1.745 + 1.3 - 0.055);
    let got_a2 = poses[link_index(&cms, "link_2")].translation.vector;
    let got_ca = poses[link_index(&cms, "cabin_axis")].translation.vector;
    assert!(
        (got_a2 - a2).norm() < 1e-12,
        "A2 at {got_a2:?}, hand {a2:?}"
    );
    assert!(
        (got_ca - cabin_axis).norm() < 1e-12,
        "cabin axis at {got_ca:?}, hand {cabin_axis:?}"
    );
    // Head: the cabin-axis frame is Rz(q7) here; then the mount (literal URDF numbers) and the
    // head offset (−0.2, 0, −0.35) in the cabin frame.
    let r_ca = Rotation3::from_axis_angle(&Vector3::z_axis(), q7);
    let r_mount = Rotation3::from_euler_angles(3.138883953314, 0.002043484543, -1.250575859437);
    let t_mount = Vector3::new(0.376283797443, -1.138507739490, -0.452449589350);
    let head_u = cabin_axis + r_ca * (t_mount + r_mount * Vector3::new(-0.2, 0.0, -0.35));
    let head_w = vector_w_from_urdf(&head_u);
    let r_wh = Rotation3::from_matrix_unchecked(
        isometry_w_from_urdf()
            .rotation
            .to_rotation_matrix()
            .into_inner(),
    ) * r_ca
        * r_mount;
    let got = cms.head_pose(&q);
    assert!(
        (got.translation.vector - head_w).norm() < 1e-9,
        "head {got:?} vs hand {head_w:?}"
    );
    assert!(got.rotation.to_rotation_matrix().angle_to(&r_wh) < 1e-9);
}

/// The chain evaluator (`head_pose`) and the per-link tree walk (`link_poses_urdf`, separate
/// code over the URDF joints) agree at random poses, after the single URDF → W conversion.
#[test]
fn head_pose_agrees_with_link_tree_walk() {
    let cms = Cms::default_fixture();
    let mut r = rng(11);
    let mut poses = Vec::new();
    let head = link_index(&cms, "head");
    for _ in 0..50 {
        let (q, _, _) = random_state(&cms, &mut r);
        cms.link_poses_urdf(&q, &mut poses);
        let via_tree = isometry_w_from_urdf() * poses[head];
        let via_chain = cms.head_pose(&q);
        assert!((via_tree.translation.vector - via_chain.translation.vector).norm() < 1e-12);
        assert!(via_tree.rotation.angle_to(&via_chain.rotation) < 1e-12);
    }
}

/// The rail translates the head 1:1 along W x without turning it; axis 1 turns it about a
/// vertical axis through the carriage, keeping its height and its distance from that axis.
#[test]
fn rail_translates_and_axis1_turns_about_the_vertical() {
    let cms = Cms::default_fixture();
    let q = cms.neutral();
    let base = cms.head_pose(&q);
    let mut q_rail = q;
    q_rail[0] += 1.25;
    let moved = cms.head_pose(&q_rail);
    let d = moved.translation.vector - base.translation.vector;
    assert!((d - Vector3::new(1.25, 0.0, 0.0)).norm() < 1e-12);
    assert!(moved.rotation.angle_to(&base.rotation) < 1e-12);
    let horizontal = |p: &Vector3<f64>, rail: f64| ((p.x - rail).powi(2) + p.y.powi(2)).sqrt();
    let rho = horizontal(&base.translation.vector, q[0]);
    let mut q_a1 = q;
    q_a1[1] += 0.7;
    let turned = cms.head_pose(&q_a1);
    assert!((turned.translation.z - base.translation.z).abs() < 1e-12);
    assert!((horizontal(&turned.translation.vector, q[0]) - rho).abs() < 1e-12);
}
