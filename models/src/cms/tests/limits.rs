use crate::cms::{Cms, AXIS_JOINT_NAMES};

/// Limits come out as the DESIGN.md section 4 table (position/velocity from the URDF,
/// acceleration from the sidecar); axis 1 is unlimited.
#[test]
fn limits_match_design_table() {
    let cms = Cms::default_fixture();
    let l = cms.limits();
    let inf = f64::INFINITY;
    // DESIGN.md section 4, "axis | position | velocity | acceleration".
    let pos_min = [0.2, -inf, -2.1447, -0.7540, -3.0159, -0.8727, -3.0159, 1.0];
    let pos_max = [9.3, inf, -0.8727, 1.5415, 3.0159, 0.8727, 3.0159, 2.1];
    let vel = [1.47, 1.1802, 0.9749, 1.1802, 1.2999, 1.2999, 2.0525, 0.245];
    let acc = [1.078, 1.6762, 1.1973, 2.1893, 0.5644, 1.6249, 1.3170, 0.98];
    assert_eq!(l.position_min, pos_min);
    assert_eq!(l.position_max, pos_max);
    assert_eq!(l.velocity_max, vel);
    assert_eq!(l.acceleration_max, acc);
    assert_eq!(cms.model().axis_joints.len(), AXIS_JOINT_NAMES.len());
}

/// x̂ of Table 1 lies inside the limits; a pose past a bound is reported with its axis.
#[test]
fn position_violation_names_the_axis() {
    let cms = Cms::default_fixture();
    let l = cms.limits();
    assert_eq!(l.position_violation(&cms.neutral()), None);
    let mut q = cms.neutral();
    q[3] = 1.6; // A3 upper bound 1.5415 (DESIGN.md table)
    let v = l.position_violation(&q).expect("A3 beyond 1.5415");
    assert_eq!((v.axis, v.value, v.max), (3, 1.6, 1.5415));
    q[3] = f64::NAN;
    assert_eq!(l.position_violation(&q).map(|v| v.axis), Some(3));
    let mut q = cms.neutral();
    q[1] = 1e6; // axis 1 unlimited
    assert_eq!(l.position_violation(&q), None);
}
