//! Exact Jacobians of the output y(q, q̇, q̈) of eq. (6) with respect to q, q̇ and q̈, built
//! analytically from the recursion terms of `point_kinematics.rs` (no finite differences).
//!
//! Notation (all in W): w_k angular axis of joint k (0 if prismatic), s_k = ∂v/∂q̇_k,
//! ω_k, α_k angular velocity/acceleration of link k, r_k = p − p_k, v_rel[k], a_rel[k] the
//! head point's velocity/acceleration relative to link k, a, ω absolute; R = R_WH.
//!
//! - ∂a/∂q̈_k = s_k, ∂ω/∂q̈_k = 0.
//! - ∂a/∂q̇_k = 2 (ω_k × s_k + w_k × v_rel[k]) (from ∂s_i/∂q_j = w_min(i,j) × s_max(i,j)),
//!   ∂ω/∂q̇_k = w_k.
//! - ∂/∂q_k turns everything beyond joint k about w_k (or shifts it along z_k) while link k's
//!   own ω_k, α_k and the point p_k stay put; with a = a(p_k) + α_k × r_k + ω_k × (ω_k × r_k)
//!   \+ 2 ω_k × v_rel\[k\] + a_rel\[k\]: ∂a/∂q_k = α_k × s_k + ω_k × (ω_k × s_k)
//!   \+ 2 ω_k × (w_k × v_rel\[k\]) + w_k × a_rel\[k\], ∂ω/∂q_k = w_k × (ω − ω_k) and
//!   ∂R/∂q_k = \[w_k\]× R.
//! - With f = Rᵀ(g − a): ∂f/∂q_k = −Rᵀ(w_k × (g − a)) − Rᵀ ∂a/∂q_k, and
//!   ∂(Rᵀω)/∂q_k = −Rᵀ(w_k × ω_k).

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::frames::gravity_w;
use super::model::N_AXES;
use super::output::output_from_motion;
use super::point_kinematics::PointMotion;
use super::OutputVector;

/// The output y = [f; ω] (eq. 6, H frame) and its exact Jacobians at one (q, q̇, q̈).
/// Rows: fx, fy, fz (m/s²), ωx, ωy, ωz (rad/s); columns: axes in q order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputJacobians {
    /// y itself.
    pub y: OutputVector,
    /// ∂y/∂q (per m for the rail, per rad otherwise).
    pub dy_dq: SMatrix<f64, 6, N_AXES>,
    /// ∂y/∂q̇.
    pub dy_dqd: SMatrix<f64, 6, N_AXES>,
    /// ∂y/∂q̈ (the ω rows are zero).
    pub dy_dqdd: SMatrix<f64, 6, N_AXES>,
}

#[inline(always)]
fn set_column(m: &mut SMatrix<f64, 6, N_AXES>, k: usize, f: &Vector3<f64>, w: &Vector3<f64>) {
    m[(0, k)] = f.x;
    m[(1, k)] = f.y;
    m[(2, k)] = f.z;
    m[(3, k)] = w.x;
    m[(4, k)] = w.y;
    m[(5, k)] = w.z;
}

/// y and its Jacobians from the head point's motion terms, the joint axes and R_WH.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // k indexes five parallel arrays
pub(crate) fn jacobians_from_motion(
    m: &PointMotion,
    w_axes: &[Vector3<f64>; N_AXES],
    r_wh: &Matrix3<f64>,
) -> OutputJacobians {
    let r_hw = r_wh.transpose();
    let y: OutputVector = output_from_motion(m, r_wh);
    let g_minus_a = gravity_w() - m.a;
    let mut out = OutputJacobians {
        y,
        dy_dq: SMatrix::zeros(),
        dy_dqd: SMatrix::zeros(),
        dy_dqdd: SMatrix::zeros(),
    };
    let zero = Vector3::zeros();
    for k in 0..N_AXES {
        let wk = &w_axes[k];
        let sk = &m.s[k];
        let omk = &m.omega_link[k];
        let alk = &m.alpha_link[k];
        // q̈
        set_column(&mut out.dy_dqdd, k, &(-(r_hw * sk)), &zero);
        // q̇
        let da_dqd = 2.0 * (omk.cross(sk) + wk.cross(&m.v_rel[k]));
        set_column(&mut out.dy_dqd, k, &(-(r_hw * da_dqd)), &(r_hw * wk));
        // q
        let da_dq = alk.cross(sk)
            + omk.cross(&omk.cross(sk))
            + 2.0 * omk.cross(&wk.cross(&m.v_rel[k]))
            + wk.cross(&m.a_rel[k]);
        let df = -(r_hw * (wk.cross(&g_minus_a) + da_dq));
        let dw = -(r_hw * wk.cross(omk));
        set_column(&mut out.dy_dq, k, &df, &dw);
    }
    out
}
