use nalgebra::Vector3;

use super::support::{random_state, rng};
use crate::cms::{AxisVector, Cms};

/// Velocity and acceleration of an offset point (the IMU place: 0.2 m behind and right of the
/// head) against central differences of its position along q(t) = q + q̇ t + q̈ t²/2:
/// v = dp/dt, a = d²p/dt² at t = 0 (independent of the recursion; only positions are used).
#[test]
fn point_velocity_and_acceleration_match_position_differences() {
    let cms = Cms::default_fixture();
    let offset = Vector3::new(-0.2, 0.2, 0.0);
    let mut r = rng(5);
    let zero = AxisVector::zeros();
    let h = 1e-4;
    for _ in 0..30 {
        let (q, qd, qdd) = random_state(&cms, &mut r);
        let at = |t: f64| {
            let qt = q + qd * t + qdd * (0.5 * t * t);
            cms.point_kinematics(&qt, &zero, &zero, &offset).position_w
        };
        let k = cms.point_kinematics(&q, &qd, &qdd, &offset);
        let v_fd = (at(h) - at(-h)) / (2.0 * h);
        let a_fd = (at(h) - 2.0 * at(0.0) + at(-h)) / (h * h);
        assert!(
            (k.velocity_w - v_fd).norm() < 1e-6,
            "v {:?} vs {:?}",
            k.velocity_w,
            v_fd
        );
        assert!(
            (k.acceleration_w - a_fd).norm() < 2e-4,
            "a {:?} vs {:?}",
            k.acceleration_w,
            a_fd
        );
        // The head's angular velocity in H, from differences of R_WH: [ω]× ≈ R_HW dR_WH/dt.
        let rot = |t: f64| {
            let qt = q + qd * t;
            cms.point_kinematics(&qt, &zero, &zero, &offset)
                .rotation_wh
                .into_inner()
        };
        let dr = (rot(h) - rot(-h)) / (2.0 * h);
        let skew = k.rotation_wh.inverse().into_inner() * dr;
        let w_fd = Vector3::new(skew[(2, 1)], skew[(0, 2)], skew[(1, 0)]);
        assert!((k.angular_velocity_h - w_fd).norm() < 1e-6);
    }
}
