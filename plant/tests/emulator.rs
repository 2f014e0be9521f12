//! Behaviour of the CMS emulator against independent references: the rigid kinematic model
//! (`Cms::output`), the configured mount modes, the axis limits of DESIGN.md section 4, and the
//! collision geometry of fixtures/cms.urdf.

#![allow(clippy::needless_range_loop)] // index loops over axes, as in the library

use models::cms::{AxisVector, Cms, N_AXES};
use plant::{
    AxisCommand, CollisionConfig, ImuConfig, MountConfig, Plant, PlantConfig, PlantStatus,
    StopReason,
};
use rand::{RngExt, SeedableRng};

const CYCLE: f64 = 0.012;
const DELAY: f64 = 0.048;

/// A smooth motion that starts at rest at x̂: q_i(t) = x̂_i + s_i A_i (1 − cos ω_i t), with
/// amplitudes and frequencies well inside the limits (A ω² ≤ 0.5 a_max).
fn smooth(cms: &Cms, t: f64) -> (AxisVector, AxisVector, AxisVector) {
    let amp = [0.15, 0.12, 0.06, -0.08, 0.1, 0.08, -0.1, 0.08];
    let w = [1.9, 2.3, 2.9, 2.1, 1.7, 2.7, 2.5, 1.6];
    let q0 = cms.neutral();
    let mut q = q0;
    let mut qd = AxisVector::zeros();
    let mut qdd = AxisVector::zeros();
    for i in 0..N_AXES {
        q[i] += amp[i] * (1.0 - (w[i] * t).cos());
        qd[i] = amp[i] * w[i] * (w[i] * t).sin();
        qdd[i] = amp[i] * w[i] * w[i] * (w[i] * t).cos();
    }
    (q, qd, qdd)
}

fn rms(xs: &[f64]) -> f64 {
    (xs.iter().map(|x| x * x).sum::<f64>() / xs.len() as f64).sqrt()
}

#[test]
fn stiff_mount_specific_force_follows_the_kinematic_model() {
    // Expected: with a stiff mount and the IMU at the head point, f^m equals the rigid-body
    // eq. (6) output of the commanded motion delayed by the transport delay, up to servo
    // tracking error. Tolerance from the issue: 0.02 m/s² rms per axis.
    let cms = Cms::default_fixture();
    let config = PlantConfig {
        mount: MountConfig::stiff(),
        imu: ImuConfig {
            offset_h: [0.0; 3],
            ..ImuConfig::default()
        },
        ..PlantConfig::default()
    };
    let mut plant = Plant::new(&cms, config).unwrap();
    let mut err_delay = [Vec::new(), Vec::new(), Vec::new()];
    let mut err_same = [Vec::new(), Vec::new(), Vec::new()];
    let mut err_rate = Vec::new();
    for k in 0..300 {
        let (q, qd, _) = smooth(&cms, k as f64 * CYCLE);
        let r = plant.cycle(Some(&AxisCommand {
            position: q,
            velocity: qd,
        }));
        assert_eq!(r.status, PlantStatus::Running, "stopped: {:?}", r.stop);
        if r.time_s < 0.3 {
            continue;
        }
        let (qe, qde, qdde) = smooth(&cms, r.time_s - DELAY);
        let ye = cms.output(&qe, &qde, &qdde);
        for a in 0..3 {
            err_delay[a].push(r.output_measured[a] - ye[a]);
            err_same[a].push(r.output_measured[a] - r.output_expected[a]);
        }
        err_rate.push((r.output_measured.fixed_rows::<3>(3) - ye.fixed_rows::<3>(3)).norm());
    }
    for a in 0..3 {
        eprintln!(
            "f axis {a}: rms vs delayed command {:.5}, vs reported y^e {:.5} m/s²",
            rms(&err_delay[a]),
            rms(&err_same[a])
        );
    }
    eprintln!("ω rms error {:.2e} rad/s", rms(&err_rate));
    for a in 0..3 {
        let e = rms(&err_delay[a]);
        assert!(e < 0.02, "axis {a}: rms(f^m − f^e(t − delay)) = {e} m/s²");
        let e2 = rms(&err_same[a]);
        assert!(e2 < 0.02, "axis {a}: rms(f^m − y^e reported) = {e2} m/s²");
    }
    assert!(
        rms(&err_rate) < 1e-3,
        "angular rate rms error {}",
        rms(&err_rate)
    );
}

/// Natural frequency and damping ratio of a sampled free decay by a two-term linear predictor
/// (Prony): x[n+1] = c1 x[n] + c2 x[n−1] holds exactly for a damped sinusoid.
fn prony(x: &[f64], dt: f64) -> (f64, f64) {
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for n in 1..x.len() - 1 {
        a11 += x[n] * x[n];
        a12 += x[n] * x[n - 1];
        a22 += x[n - 1] * x[n - 1];
        b1 += x[n + 1] * x[n];
        b2 += x[n + 1] * x[n - 1];
    }
    let det = a11 * a22 - a12 * a12;
    let c1 = (b1 * a22 - b2 * a12) / det;
    let c2 = (a11 * b2 - a12 * b1) / det;
    let r = (-c2).sqrt();
    let theta = (c1 / (2.0 * r)).acos();
    let sigma = -r.ln() / dt;
    let wd = theta / dt;
    let wn = (sigma * sigma + wd * wd).sqrt();
    (wn, sigma / wn)
}

#[test]
fn free_decay_of_each_mount_axis_has_the_configured_mode() {
    // Expected: the configured (ω, ζ) of each mount axis (MountConfig::default, Table 2 poles
    // for x, y, z), within 2 % and 0.01 (issue 4).
    let cms = Cms::default_fixture();
    let config = PlantConfig::default();
    let modes = config.mount.axes;
    let hold = AxisCommand::hold(cms.neutral());
    for axis in 0..6 {
        let mut plant = Plant::new(&cms, config.clone()).unwrap();
        for _ in 0..5 {
            plant.cycle(Some(&hold));
        }
        // 5 mm or 5 mrad.
        plant.displace_mount(axis, 0.005).unwrap();
        let w = modes[axis].frequency_rad_s;
        let zeta = modes[axis].damping_ratio;
        // Record until the amplitude has decayed to ~5 % (or 2 s).
        let duration = (3.0 / (zeta * w)).min(2.0);
        let cycles = (duration / CYCLE) as usize;
        let mut x = vec![plant.mount_deflection()[axis]];
        for _ in 0..cycles {
            let r = plant.cycle(Some(&hold));
            assert_eq!(r.status, PlantStatus::Running, "{:?}", r.stop);
            x.push(r.mount_deflection[axis]);
        }
        let (wn, z) = prony(&x, CYCLE);
        eprintln!("mount axis {axis}: measured ω {wn:.3} ζ {z:.4}, configured {w} / {zeta}");
        assert!(
            (wn - w).abs() < 0.02 * w,
            "mount axis {axis}: ω = {wn:.3} rad/s, configured {w}"
        );
        assert!(
            (z - zeta).abs() < 0.01,
            "mount axis {axis}: ζ = {z:.4}, configured {zeta}"
        );
    }
}

/// Checks the run's limit usage against the axis limits (DESIGN.md section 4 table).
fn assert_within_limits(plant: &Plant, label: &str) {
    let s = plant.summary();
    for i in 0..N_AXES {
        assert_eq!(
            s.position_excess_max[i], 0.0,
            "{label}: axis {i} left its position range"
        );
        assert!(
            s.velocity_usage_max[i] <= 1.0,
            "{label}: axis {i} velocity at {:.4} of its limit",
            s.velocity_usage_max[i]
        );
        assert!(
            s.acceleration_usage_max[i] <= 1.0,
            "{label}: axis {i} acceleration at {:.4} of its limit",
            s.acceleration_usage_max[i]
        );
    }
}

#[test]
fn adversarial_commands_never_break_a_limit_and_end_in_a_controlled_stop() {
    // Expected: whatever arrives, every measured axis state stays inside the limits and the
    // plant ends at rest after a controlled stop with a reason.
    let cms = Cms::default_fixture();
    let limits = *cms.limits();
    let q0 = cms.neutral();
    for seed in 0..4u64 {
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let mut plant = Plant::new(&cms, PlantConfig::default()).unwrap();
        // Phase 1: a valid, fast motion (each axis a (1 − cos) swing at 0.8 of its
        // acceleration limit, velocity ≤ 0.8 of its limit, kept inside the position range).
        let mut amp = [0.0; N_AXES];
        let mut w = [0.0; N_AXES];
        for i in 0..N_AXES {
            w[i] = rng.random_range(1.0..4.0);
            let a_cap = 0.8 * limits.acceleration_max[i] / (w[i] * w[i]);
            let v_cap = 0.8 * limits.velocity_max[i] / w[i];
            let room = (limits.position_max[i] - q0[i]).min(q0[i] - limits.position_min[i]);
            let p_cap = 0.25 * room;
            amp[i] = a_cap.min(v_cap).min(p_cap) * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        }
        let valid_cycles = rng.random_range(40..120);
        let mut last = AxisCommand::hold(q0);
        for k in 0..valid_cycles {
            let t = k as f64 * CYCLE;
            let mut c = AxisCommand::hold(q0);
            for i in 0..N_AXES {
                c.position[i] += amp[i] * (1.0 - (w[i] * t).cos());
                c.velocity[i] = amp[i] * w[i] * (w[i] * t).sin();
            }
            let r = plant.cycle(Some(&c));
            last = c;
            if r.status != PlantStatus::Running {
                // A clearance stop during the valid motion is allowed (it is a stop too).
                break;
            }
        }
        // Phase 2: garbage until the end.
        let mut stop_seen = None;
        for _ in 0..350 {
            let mut c = last;
            let kind = rng.random_range(0..5);
            let axis = rng.random_range(0..N_AXES);
            match kind {
                0 => c.position[axis] += rng.random_range(-0.5..0.5),
                1 => c.position[axis] = f64::NAN,
                2 => c.position[axis] = 1e6 * if rng.random_bool(0.5) { 1.0 } else { -1.0 },
                3 => c.velocity[axis] = rng.random_range(-20.0..20.0),
                _ => {}
            }
            let r = if kind == 4 {
                plant.cycle(None)
            } else {
                plant.cycle(Some(&c))
            };
            if stop_seen.is_none() {
                stop_seen = r.stop.clone();
            }
        }
        let stop = stop_seen.unwrap_or_else(|| panic!("seed {seed}: no stop"));
        assert_eq!(
            plant.status(),
            PlantStatus::Stopped,
            "seed {seed}: {stop:?}"
        );
        assert_within_limits(&plant, &format!("seed {seed} ({:?})", stop.reason));
        // At rest: velocities ~0 (servo settles on a fixed reference).
        let r = plant.cycle(None);
        assert!(
            r.velocity_measured.amax() < 1e-6,
            "seed {seed}: not at rest"
        );
    }
}

#[test]
fn non_finite_missing_and_requested_stops_report_reason_and_cycle() {
    let cms = Cms::default_fixture();
    let hold = AxisCommand::hold(cms.neutral());
    let mut plant = Plant::new(&cms, PlantConfig::default()).unwrap();
    plant.cycle(Some(&hold));
    let mut bad = hold;
    bad.velocity[3] = f64::INFINITY;
    let r = plant.cycle(Some(&bad));
    let stop = r.stop.expect("stop");
    assert_eq!(stop.reason, StopReason::NonFiniteCommand { axis: 3 });
    assert_eq!(stop.cycle, 1);

    // Default: 3 missing cycles tolerated, the 4th stops.
    let mut plant = Plant::new(&cms, PlantConfig::default()).unwrap();
    for k in 0..3 {
        let r = plant.cycle(None);
        assert!(r.stop.is_none(), "cycle {k}");
    }
    let r = plant.cycle(None);
    assert_eq!(
        r.stop.unwrap().reason,
        StopReason::MissingCommands { count: 4 }
    );

    let mut plant = Plant::new(&cms, PlantConfig::default()).unwrap();
    plant.cycle(Some(&hold));
    plant.request_stop();
    let r = plant.cycle(Some(&hold));
    assert_eq!(
        r.stop.unwrap(),
        plant::StopEvent {
            reason: StopReason::Requested,
            cycle: 1
        }
    );
    assert_eq!(r.status, PlantStatus::Stopped);
}

/// Drives axis `axis` from x̂ toward `target` with a trapezoidal velocity profile (acceleration
/// `acc`, cruise `vel`), other axes held; returns the plant after `cycles`.
fn drive(
    cms: &Cms,
    config: PlantConfig,
    moves: &[(usize, f64)],
    acc: f64,
    vel: f64,
    cycles: usize,
) -> Plant {
    let mut plant = Plant::new(cms, config).unwrap();
    let q0 = cms.neutral();
    let mut q = q0;
    let mut v = AxisVector::zeros();
    for _ in 0..cycles {
        for &(axis, target) in moves {
            let dir = (target - q0[axis]).signum();
            let remaining = (target - q[axis]) * dir;
            // Accelerate to cruise; brake to arrive at the target (no overshoot).
            let v_allowed = (2.0 * acc * remaining.max(0.0)).sqrt().min(vel);
            let v_now = v[axis] * dir;
            let a = if v_now < v_allowed {
                acc.min((v_allowed - v_now) / CYCLE)
            } else {
                -acc.min((v_now - v_allowed) / CYCLE)
            };
            q[axis] += dir * (v_now * CYCLE + 0.5 * a * CYCLE * CYCLE);
            v[axis] = dir * (v_now + a * CYCLE);
        }
        plant.cycle(Some(&AxisCommand {
            position: q,
            velocity: v,
        }));
    }
    plant
}

#[test]
fn a_path_into_the_floor_stops_before_contact() {
    // fixtures/cms.urdf: with every other axis at x̂, A2 = −1.0 puts the cabin on the floor
    // (clearance_at_pose gives 0), so this path would hit it.
    let cms = Cms::default_fixture();
    let mut q = cms.neutral();
    q[2] = -1.0;
    let at_end = plant::clearance_at_pose(&cms, &q, &CollisionConfig::default()).unwrap();
    assert_eq!(at_end.minimum.distance_m, 0.0, "{:?}", at_end.minimum);
    let plant = drive(&cms, PlantConfig::default(), &[(2, -0.95)], 0.8, 0.4, 250);
    let stop = plant.stop_event().expect("a stop").clone();
    match &stop.reason {
        StopReason::Clearance { other_shape, .. }
        | StopReason::ClearancePredicted { other_shape, .. } => {
            assert!(other_shape.starts_with("floor"), "{stop:?}")
        }
        other => panic!("unexpected stop {other:?}"),
    }
    assert_eq!(plant.status(), PlantStatus::Stopped);
    let min = plant.summary().clearance_min_m;
    assert!(min > 0.05, "clearance fell to {min} m");
    assert_within_limits(&plant, "floor path");
}

#[test]
fn a_path_into_the_arm_stops_before_the_clearance_is_gone() {
    // fixtures/cms.urdf: the wrist pose A5 = −0.8727, A6 = −2.513, cabin 2.1 brings the cabin
    // within 0.317 m of link_5 (clearance_at_pose). With a 0.45 m threshold, the plant must
    // stop on the arm before getting that close.
    let cms = Cms::default_fixture();
    let mut q = cms.neutral();
    q[5] = -0.8727;
    q[6] = -2.51325;
    q[7] = 2.1;
    let at_end = plant::clearance_at_pose(&cms, &q, &CollisionConfig::default()).unwrap();
    let arm_min = at_end
        .pairs
        .iter()
        .filter(|p| p.other_shape.starts_with("link_5"))
        .map(|p| p.distance_m)
        .fold(f64::INFINITY, f64::min);
    assert!((arm_min - 0.3167).abs() < 1e-3, "{arm_min}");
    let config = PlantConfig {
        collision: CollisionConfig {
            clearance_stop_m: 0.45,
            ..CollisionConfig::default()
        },
        ..PlantConfig::default()
    };
    let plant = drive(
        &cms,
        config,
        &[(5, -0.86), (6, -2.5), (7, 2.09)],
        0.5,
        0.2,
        600,
    );
    let stop = plant.stop_event().expect("a stop").clone();
    match &stop.reason {
        StopReason::Clearance { other_shape, .. }
        | StopReason::ClearancePredicted { other_shape, .. } => {
            assert!(other_shape.starts_with("link_"), "{stop:?}")
        }
        other => panic!("unexpected stop {other:?}"),
    }
    let min = plant.summary().clearance_min_m;
    assert!(
        min > 0.35,
        "clearance fell to {min} m (path minimum {arm_min})"
    );
    assert_within_limits(&plant, "arm path");
}

#[test]
fn identical_inputs_give_bit_identical_outputs() {
    let cms = Cms::default_fixture();
    let config = PlantConfig {
        imu: ImuConfig {
            specific_force_noise_std: 0.05,
            angular_rate_noise_std: 0.001,
            low_pass_cutoff_hz: Some(30.0),
            ..ImuConfig::default()
        },
        ..PlantConfig::default()
    };
    let run = || {
        let mut plant = Plant::new(&cms, config.clone()).unwrap();
        let mut out = Vec::new();
        for k in 0..80 {
            let (q, qd, _) = smooth(&cms, k as f64 * CYCLE);
            let r = plant.cycle(Some(&AxisCommand {
                position: q,
                velocity: qd,
            }));
            out.extend(r.output_measured.iter().map(|x| x.to_bits()));
            out.extend(r.position_measured.iter().map(|x| x.to_bits()));
        }
        out
    };
    assert_eq!(run(), run());
}

#[test]
fn rapier_bodies_match_the_kinematic_model_at_random_poses() {
    // Independent reference: Cms::output at rest gives the gravity direction in H from the
    // kinematic model's own forward kinematics, and clearance_at_pose the distances from its
    // link poses. The rapier build (lumped bodies, joint frames, axis signs, mount, IMU) must
    // reproduce both at any pose.
    let cms = Cms::default_fixture();
    let limits = *cms.limits();
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    for _ in 0..3 {
        let q: [f64; N_AXES] = std::array::from_fn(|i| {
            let (lo, hi) = if i == 1 {
                (-3.0, 3.0)
            } else {
                (limits.position_min[i], limits.position_max[i])
            };
            rng.random_range(lo + 0.05 * (hi - lo)..hi - 0.05 * (hi - lo))
        });
        let config = PlantConfig {
            initial_position: Some(q),
            ..PlantConfig::default()
        };
        let mut plant = Plant::new(&cms, config).unwrap();
        let qv = AxisVector::from(q);
        let r = plant.cycle(Some(&AxisCommand::hold(qv)));
        let ye = cms.output(&qv, &AxisVector::zeros(), &AxisVector::zeros());
        let d = (r.output_measured - ye).amax();
        assert!(d < 1e-6, "q {q:?}: |y^m − y^e| = {d}");
        let expected = plant::clearance_at_pose(&cms, &qv, &CollisionConfig::default()).unwrap();
        let dc = (r.clearance_min_m - expected.minimum.distance_m).abs();
        assert!(
            dc < 1e-6,
            "q {q:?}: clearance {} vs {}",
            r.clearance_min_m,
            expected.minimum.distance_m
        );
    }
}
