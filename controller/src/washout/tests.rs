//! CWA behaviour on the default CMS: limits, washout of a step, Jacobians.

use super::*;
use models::cms::{AxisVector, Cms, N_AXES};
use rand::{RngExt, SeedableRng};

const DT: f64 = 0.012;

fn cwa() -> Cwa {
    Cwa::new(Cms::default_fixture(), &CwaSettings::default(), DT).unwrap()
}

#[test]
fn head_jacobians_match_finite_differences_of_the_head_pose() {
    // Independent check: central differences of head_pose (position and rotation) along each
    // axis at a pose away from neutral.
    let cms = Cms::default_fixture();
    let q = cms.neutral() + AxisVector::from_fn(|i, _| 0.05 * (i as f64 + 1.0).sin());
    let (jp, jw, _) = head_jacobians(&cms, &q);
    let h = 1e-6;
    for k in 0..N_AXES {
        let mut qp = q;
        let mut qm = q;
        qp[k] += h;
        qm[k] -= h;
        let (a, b) = (cms.head_pose(&qp), cms.head_pose(&qm));
        let dp = (a.translation.vector - b.translation.vector) / (2.0 * h);
        let dr = (a.rotation * b.rotation.inverse()).scaled_axis() / (2.0 * h);
        for r in 0..3 {
            assert!(
                (jp[(r, k)] - dp[r]).abs() < 1e-6,
                "J_p[{r},{k}] {} vs {}",
                jp[(r, k)],
                dp[r]
            );
            assert!(
                (jw[(r, k)] - dr[r]).abs() < 1e-6,
                "J_w[{r},{k}] {} vs {}",
                jw[(r, k)],
                dr[r]
            );
        }
    }
}

#[test]
fn rest_reference_keeps_the_neutral_pose() {
    // ŷ at rest ([0, 0, g, 0, 0, 0]) gives no motion: set-points stay x̂, y^cwa = rest.
    let mut c = cwa();
    let neutral = Cms::default_fixture().neutral();
    let mut s = None;
    for _ in 0..100 {
        s = Some(c.step(&[0.0, 0.0, GRAVITY, 0.0, 0.0, 0.0]));
    }
    let s = s.unwrap();
    assert!((s.setpoint.position - neutral).norm() < 1e-9);
    assert!((s.expected[2] - GRAVITY).abs() < 1e-6 && s.expected[0].abs() < 1e-6);
}

#[test]
fn step_in_fy_is_cued_then_washed_out_and_held_by_tilt() {
    // A 2 m/s² step in fy: scaled by 0.1 (appendix A) → u = 0.2 m/s².
    // Expected (linear cue generator): f_y = −a_y + g sin φ cos θ with a_y = −0.2 h(t),
    // h(t) = 2.25e^{−0.3t} − 1.25e^{−0.5t} − 1.25te^{−0.5t} (eq. (30)'s step response), and φ
    // the rate-limited tilt toward asin(0.2 L(t)/g) (eq. (31)). The translational DC washes
    // out (head back at H₀), while the tilt keeps f_y at 0.2.
    let mut c = cwa();
    let cms = Cms::default_fixture();
    let head0 = cms.head_pose(&cms.neutral()).translation.vector;
    let reference = [0.0, 2.0, GRAVITY, 0.0, 0.0, 0.0];
    let mut worst: f64 = 0.0;
    let mut peak_displacement: f64 = 0.0;
    let mut last = None;
    for k in 1..=(60.0 / DT) as usize {
        let s = c.step(&reference);
        let t = k as f64 * DT;
        let h = 2.25 * (-0.3 * t).exp() - 1.25 * (-0.5 * t).exp() - 1.25 * t * (-0.5 * t).exp();
        let predicted = 0.2 * h + GRAVITY * s.demand.angles[0].sin() * s.demand.angles[1].cos();
        let head = cms.head_pose(&s.setpoint.position).translation.vector;
        peak_displacement = peak_displacement.max((head - head0).norm());
        if t > 0.5 {
            worst = worst.max((s.expected[1] - predicted).abs());
        }
        last = Some((s, head));
    }
    let (s, head) = last.unwrap();
    assert!(
        worst < 0.02,
        "y^cwa_y departs from the linear cue by {worst} m/s²"
    );
    // The displacement of a 0.2 m/s² step is 0.2·L⁻¹{1/D(s)}: peak ≈ 0.2·max(…) ≈ 0.5 m.
    assert!(
        peak_displacement > 0.2 && peak_displacement < 1.0,
        "{peak_displacement}"
    );
    assert!(
        (head - head0).norm() < 0.01,
        "washout: head {:?} from H0",
        head - head0
    );
    assert!(
        (s.expected[1] - 0.2).abs() < 0.01,
        "sustained fy {}",
        s.expected[1]
    );
    assert!(s.setpoint.velocity.norm() < 0.01);
    // A moderate step never needs the per-axis last resort: the direction is always kept.
    assert_eq!(c.saturation_fallbacks(), 0);
}

#[test]
fn large_random_reference_stays_within_every_axis_limit() {
    // Steps of ±30 m/s² and ±3 rad/s every 0.5 s for 60 s: far beyond what the CMS can cue.
    let mut c = cwa();
    let limits = *Cms::default_fixture().limits();
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let mut reference = [0.0, 0.0, GRAVITY, 0.0, 0.0, 0.0];
    let mut prev_v = AxisVector::zeros();
    let mut scaled = 0;
    let mut closest = f64::INFINITY;
    for k in 0..(60.0 / DT) as usize {
        if k % 42 == 0 {
            for (i, r) in reference.iter_mut().enumerate() {
                let scale = if i < 3 { 30.0 } else { 3.0 };
                *r = rng.random_range(-scale..scale) + if i == 2 { GRAVITY } else { 0.0 };
            }
        }
        let s = c.step(&reference);
        let sp = s.setpoint;
        for i in 0..N_AXES {
            let tol = 1e-9;
            assert!(
                sp.position[i] >= limits.position_min[i] - tol
                    && sp.position[i] <= limits.position_max[i] + tol,
                "axis {i} position {} at cycle {k}",
                sp.position[i]
            );
            assert!(
                sp.velocity[i].abs() <= limits.velocity_max[i] + tol,
                "axis {i} velocity {}",
                sp.velocity[i]
            );
            assert!(
                sp.acceleration[i].abs() <= limits.acceleration_max[i] + 1e-6,
                "axis {i} acceleration {} at cycle {k}",
                sp.acceleration[i]
            );
            assert!(((sp.velocity[i] - prev_v[i]) / DT - sp.acceleration[i]).abs() < 1e-6);
        }
        assert!(s.expected.iter().all(|v| v.is_finite()));
        if s.saturation_scale < 1.0 {
            scaled += 1;
        }
        for i in 0..N_AXES {
            closest = closest
                .min(limits.position_max[i] - sp.position[i])
                .min(sp.position[i] - limits.position_min[i]);
        }
        prev_v = sp.velocity;
    }
    // The test is only meaningful if the reference drove the saturation and reached a limit.
    assert!(scaled > 2500, "saturated in {scaled} of 5000 cycles");
    assert!(
        closest < 1e-3,
        "closest approach to a position limit {closest}"
    );
}
