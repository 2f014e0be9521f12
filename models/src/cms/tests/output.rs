use nalgebra::Vector3;

use super::support::{link_index, random_state, rng};
use crate::cms::frames::{gravity_w, isometry_w_from_urdf};
use crate::cms::{AxisVector, Cms};

/// At rest (q̇ = q̈ = 0) in any pose, y = [R_HW g_W; 0] (eq. 6 with a = 0). R_WH is taken from
/// the per-link tree walk, a separate code path from the output's chain evaluator.
#[test]
fn output_at_rest_is_gravity_in_head_frame() {
    let cms = Cms::default_fixture();
    let mut r = rng(7);
    let zero = AxisVector::zeros();
    let head = link_index(&cms, "head");
    let mut poses = Vec::new();
    for _ in 0..100 {
        let (q, _, _) = random_state(&cms, &mut r);
        cms.link_poses_urdf(&q, &mut poses);
        let r_wh = (isometry_w_from_urdf() * poses[head]).rotation;
        let f_expected = r_wh.inverse() * gravity_w();
        let y = cms.output(&q, &zero, &zero);
        for i in 0..3 {
            assert!(
                (y[i] - f_expected[i]).abs() < 1e-12,
                "f[{i}] {} vs {}",
                y[i],
                f_expected[i]
            );
            assert!(y[i + 3].abs() < 1e-15, "ω must vanish at rest");
        }
        assert!((y.fixed_rows::<3>(0).norm() - 9.81).abs() < 1e-12);
    }
}

/// A pure rail acceleration of +1 m/s² at x̂: the head faces across the rail with H y along
/// W +x, so a_H = [0, 1, 0] and f = −a + g gives fy = −1 m/s² (DESIGN.md section 3).
#[test]
fn rail_acceleration_gives_lateral_specific_force() {
    let cms = Cms::default_fixture();
    let zero = AxisVector::zeros();
    let mut qdd = AxisVector::zeros();
    qdd[0] = 1.0;
    let y = cms.output(&cms.neutral(), &zero, &qdd);
    let expected = [0.0, -1.0, 9.81, 0.0, 0.0, 0.0];
    for (i, e) in expected.iter().enumerate() {
        assert!((y[i] - e).abs() < 1e-9, "y[{i}] = {}, expected {e}", y[i]);
    }
}

/// Horizontal lever arm from axis 1 (vertical through the carriage at W (q0, 0)) to the head at
/// x̂, resolved in W. The paper (section 6.2) puts axis 1 "approximately 3 m behind the cabin";
/// this geometry gives 3.31 m (3.307 m behind the head plus 0.189 m sideways).
fn axis1_lever_arm(cms: &Cms) -> Vector3<f64> {
    let q = cms.neutral();
    let p = cms.head_pose(&q).translation.vector;
    Vector3::new(p.x - q[0], p.y, 0.0)
}

#[test]
fn axis1_lever_arm_is_about_three_metres() {
    let cms = Cms::default_fixture();
    let rho = axis1_lever_arm(&cms);
    println!(
        "axis 1 to head at x̂: {:.4} m (W components {:?})",
        rho.norm(),
        rho.as_slice()
    );
    assert!(
        (rho.norm() - 3.31).abs() < 0.01,
        "lever arm {} m",
        rho.norm()
    );
}

/// Rotation about axis 1 at x̂: centripetal a = −Ω² ρ (toward the axis) and tangential
/// a = Ω̇ × ρ, with Ω along W +z for positive A1 (A1 turns about the base's −z in the z-up
/// URDF, which is W's +z); f = −R_HW a + R_HW g, ω_H = R_HW Ω.
#[test]
fn axis1_rotation_gives_centripetal_and_tangential_terms() {
    let cms = Cms::default_fixture();
    let q = cms.neutral();
    let rho = axis1_lever_arm(&cms);
    let r_hw = cms.head_pose(&q).rotation.inverse();
    let zero = AxisVector::zeros();
    let rate = 0.5;
    let mut qd = AxisVector::zeros();
    qd[1] = rate;
    let y = cms.output(&q, &qd, &zero);
    let a_w = -rate * rate * rho;
    let f = r_hw * (gravity_w() - a_w);
    let w = r_hw * Vector3::new(0.0, 0.0, rate);
    for i in 0..3 {
        assert!(
            (y[i] - f[i]).abs() < 1e-9,
            "f[{i}] {} vs centripetal {}",
            y[i],
            f[i]
        );
        assert!(
            (y[i + 3] - w[i]).abs() < 1e-12,
            "ω[{i}] {} vs {}",
            y[i + 3],
            w[i]
        );
    }
    // The head faces away from axis 1, so the centripetal pull (toward the axis = backwards)
    // shows as fx = +Ω² · 3.307 m.
    assert!((y[0] - rate * rate * 3.307).abs() < 0.01, "fx = {}", y[0]);
    let accel = 0.3;
    let mut qdd = AxisVector::zeros();
    qdd[1] = accel;
    let y = cms.output(&q, &zero, &qdd);
    let a_w = Vector3::new(0.0, 0.0, accel).cross(&rho);
    let f = r_hw * (gravity_w() - a_w);
    for i in 0..3 {
        assert!(
            (y[i] - f[i]).abs() < 1e-9,
            "f[{i}] {} vs tangential {}",
            y[i],
            f[i]
        );
    }
}
