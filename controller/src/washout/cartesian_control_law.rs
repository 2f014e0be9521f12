//! The Cartesian control law of appendix A: kinematic inversion as a task-priority problem
//! (1: head orientation, 2: head position, 3: joint-space return to the neutral pose in the
//! null space of both), with damped least squares near singularities.

use models::cms::{AxisVector, Cms, N_AXES};
use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3};

/// Desired head motion in the world frame W.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadDemand {
    /// Head-point position, W, m.
    pub position: Vector3<f64>,
    /// Head-point velocity, W, m/s.
    pub velocity: Vector3<f64>,
    /// Head orientation R_WH.
    pub rotation: nalgebra::Rotation3<f64>,
    /// Head angular velocity, W, rad/s.
    pub angular_velocity: Vector3<f64>,
}

/// Gains of the law (see `CwaSettings`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskGains {
    /// Orientation error gain, 1/s.
    pub orientation: f64,
    /// Position error gain, 1/s.
    pub position: f64,
    /// Damped least-squares λ².
    pub damping: f64,
    /// Null-space return-to-neutral gain, 1/s.
    pub null_space: f64,
}

type Jac3 = SMatrix<f64, 3, N_AXES>;
type Proj = SMatrix<f64, N_AXES, N_AXES>;

/// Damped pseudo-inverse Jᵀ(J Jᵀ + λ² I)⁻¹ of a 3 × 8 Jacobian.
fn damped_pinv3(j: &Jac3, damping: f64) -> SMatrix<f64, N_AXES, 3> {
    let jjt = j * j.transpose() + Matrix3::identity() * damping;
    let inv = jjt.try_inverse().unwrap_or_else(Matrix3::zeros);
    j.transpose() * inv
}

/// Head-pose Jacobians at q in W: (J_p, J_ω) with v_head = J_p q̇ and ω_W = J_ω q̇, from the
/// exact output Jacobians (∂f/∂q̈ = −R_HW J_p, ∂ω_H/∂q̇ = R_HW J_ω).
pub fn head_jacobians(cms: &Cms, q: &AxisVector) -> (Jac3, Jac3, nalgebra::Isometry3<f64>) {
    let zero = AxisVector::zeros();
    let jac = cms.output_jacobians(q, &zero, &zero);
    let pose = cms.head_pose(q);
    let r_wh = pose.rotation.to_rotation_matrix().into_inner();
    let jp = -(r_wh * jac.dy_dqdd.fixed_rows::<3>(0));
    let jw = r_wh * jac.dy_dqd.fixed_rows::<3>(3);
    (jp, jw, pose)
}

/// Orientation error as a rotation vector in W: log(R_d R_WHᵀ).
fn orientation_error(
    desired: &nalgebra::Rotation3<f64>,
    actual: &nalgebra::Rotation3<f64>,
) -> Vector3<f64> {
    (desired * actual.inverse()).scaled_axis()
}

/// The desired joint velocity q̇ (before saturation) that tracks `demand` from pose `q`:
///
/// q̇₁ = J_ω# (ω_d + K_o e_o);
/// q̇₂ = (J_p N₁)# (v_d + K_p e_p − J_p q̇₁), N₁ = I − J_ω# J_ω;
/// q̇₃ = N₁₂ K_n (x̂ − q), N₁₂ = I − J# J for J = [J_ω; J_p];
/// with # the damped pseudo-inverse. Returns q̇₁ + q̇₂ + q̇₃ and the pose errors (e_o, e_p).
pub fn task_priority_velocity(
    cms: &Cms,
    q: &AxisVector,
    neutral: &AxisVector,
    demand: &HeadDemand,
    gains: &TaskGains,
) -> (AxisVector, Vector3<f64>, Vector3<f64>) {
    let (jp, jw, pose) = head_jacobians(cms, q);
    let e_o = orientation_error(&demand.rotation, &pose.rotation.to_rotation_matrix());
    let e_p = demand.position - pose.translation.vector;
    let jw_pinv = damped_pinv3(&jw, gains.damping);
    let qd1 = jw_pinv * (demand.angular_velocity + e_o * gains.orientation);
    let n1 = Proj::identity() - jw_pinv * jw;
    let jp_tilde = jp * n1;
    let qd2 = damped_pinv3(&jp_tilde, gains.damping)
        * (demand.velocity + e_p * gains.position - jp * qd1);
    let mut j = SMatrix::<f64, 6, N_AXES>::zeros();
    j.fixed_rows_mut::<3>(0).copy_from(&jw);
    j.fixed_rows_mut::<3>(3).copy_from(&jp);
    let jjt = j * j.transpose() + Matrix6::identity() * gains.damping;
    let n12 = match jjt.try_inverse() {
        Some(inv) => Proj::identity() - j.transpose() * inv * j,
        None => Proj::zeros(),
    };
    let qd3 = n12 * ((neutral - q) * gains.null_space);
    (qd1 + qd2 + qd3, e_o, e_p)
}
