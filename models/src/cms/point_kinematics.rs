//! Velocity and acceleration of a point fixed in the head frame, from (q, q̇, q̈), by a
//! forward recursion over the links (angular velocity and acceleration) and a backward
//! recursion over the subchains (the point's motion relative to each link). The per-joint
//! intermediate terms are kept because the exact Jacobians (`jacobians.rs`) are built from them.

use nalgebra::{Rotation3, Vector3};

use super::forward_kinematics::ChainState;
use super::model::N_AXES;
use super::AxisVector;

/// Kinematics of a point P fixed in the head frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointKinematics {
    /// Position of P in W (m).
    pub position_w: Vector3<f64>,
    /// Velocity of P in W, resolved in W (m/s).
    pub velocity_w: Vector3<f64>,
    /// Kinematic acceleration of P in W, resolved in W (m/s²; no gravity).
    pub acceleration_w: Vector3<f64>,
    /// Orientation of the head frame: R_WH maps H coordinates to W coordinates.
    pub rotation_wh: Rotation3<f64>,
    /// Angular velocity of the head frame relative to W, resolved in H (rad/s).
    pub angular_velocity_h: Vector3<f64>,
}

/// Motion terms of the point, all resolved in W. Index k refers to joint k / link k (the link
/// after joint k).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PointMotion {
    /// Linear Jacobian column s_k = ∂v/∂q̇_k: w_k × (p − p_k) (revolute) or z_k (prismatic).
    pub s: [Vector3<f64>; N_AXES],
    /// r_k = p − p_k (m).
    pub r: [Vector3<f64>; N_AXES],
    /// Absolute angular velocity of link k: ω_k = Σ_{j≤k} w_j q̇_j (rad/s).
    pub omega_link: [Vector3<f64>; N_AXES],
    /// Absolute angular acceleration of link k: α_k = α_{k−1} + w_k q̈_k + ω_{k−1} × w_k q̇_k.
    pub alpha_link: [Vector3<f64>; N_AXES],
    /// Velocity of P relative to link k (joints k+1.. only): Σ_{j>k} s_j q̇_j (m/s).
    pub v_rel: [Vector3<f64>; N_AXES],
    /// Acceleration of P relative to link k (joints k+1.. only), m/s².
    pub a_rel: [Vector3<f64>; N_AXES],
    /// Absolute velocity of P (m/s).
    pub v: Vector3<f64>,
    /// Absolute acceleration of P (m/s²).
    pub a: Vector3<f64>,
    /// Absolute angular velocity of the head (rad/s) = ω_7.
    pub omega: Vector3<f64>,
}

/// Computes the motion terms of point `p` (in W, fixed to the last link) for the chain state.
#[inline(always)]
pub(crate) fn point_motion(
    state: &ChainState,
    p: &Vector3<f64>,
    qd: &AxisVector,
    qdd: &AxisVector,
) -> PointMotion {
    let zero = [Vector3::zeros(); N_AXES];
    let mut m = PointMotion {
        s: zero,
        r: zero,
        omega_link: zero,
        alpha_link: zero,
        v_rel: zero,
        a_rel: zero,
        v: Vector3::zeros(),
        a: Vector3::zeros(),
        omega: Vector3::zeros(),
    };
    // Forward: angular velocity and acceleration of every link.
    let mut omega = Vector3::zeros();
    let mut alpha = Vector3::zeros();
    for k in 0..N_AXES {
        let wk = state.w[k];
        m.r[k] = p - state.p[k];
        // For a prismatic joint w_k = 0 and the column is the axis itself.
        m.s[k] = if wk == Vector3::zeros() {
            state.z[k]
        } else {
            wk.cross(&m.r[k])
        };
        alpha += wk * qdd[k] + omega.cross(&wk) * qd[k];
        omega += wk * qd[k];
        m.omega_link[k] = omega;
        m.alpha_link[k] = alpha;
    }
    // Backward: motion of P relative to link k, composing one joint at a time. Relative to link
    // k−1, link k turns with Ω = w_k q̇_k and Ω̇ = w_k q̈_k about the fixed point p_k (revolute),
    // or slides along the fixed axis z_k (prismatic), so
    //   v_rel[k−1] = Ω × r_k + v_rel[k]                (revolute)   z_k q̇_k + v_rel[k] (prismatic)
    //   a_rel[k−1] = Ω̇ × r_k + Ω × (Ω × r_k) + 2 Ω × v_rel[k] + a_rel[k]
    //                                                   (prismatic:  z_k q̈_k + a_rel[k])
    let mut v_rel = Vector3::zeros();
    let mut a_rel = Vector3::zeros();
    for k in (0..N_AXES).rev() {
        m.v_rel[k] = v_rel;
        m.a_rel[k] = a_rel;
        let wk = state.w[k];
        let big_omega = wk * qd[k];
        a_rel += m.s[k] * qdd[k]
            + big_omega.cross(&(big_omega.cross(&m.r[k])))
            + 2.0 * big_omega.cross(&v_rel);
        v_rel += m.s[k] * qd[k];
    }
    m.v = v_rel;
    m.a = a_rel;
    m.omega = omega;
    m
}

/// Public wrapper: kinematics of the point at `offset_h` (H coordinates, m) from the head point.
pub(crate) fn point_kinematics(
    state: &ChainState,
    qd: &AxisVector,
    qdd: &AxisVector,
    offset_h: &Vector3<f64>,
) -> PointKinematics {
    let r_wh = state.head.r;
    let p = state.head.t + r_wh * offset_h;
    let m = point_motion(state, &p, qd, qdd);
    PointKinematics {
        position_w: p,
        velocity_w: m.v,
        acceleration_w: m.a,
        rotation_wh: Rotation3::from_matrix_unchecked(r_wh),
        angular_velocity_h: r_wh.transpose() * m.omega,
    }
}
