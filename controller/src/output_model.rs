//! The output function y(q, q̇, q̈) the MPMCA linearises (eq. (6), (8)), behind a trait so the
//! QP machinery does not depend on one kinematics implementation.

use nalgebra::SMatrix;

use crate::dims::{AxisVector, OutputVector, NY, N_AXES};

/// y = [f; ω] in the head frame H at a state and its exact partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputJacobians {
    /// y = [fx, fy, fz, ωx, ωy, ωz] in H (m/s², rad/s); f = −a_H + R_HW g_W, at rest [0, 0, 9.81].
    pub y: OutputVector,
    /// ∂y/∂q.
    pub dy_dq: SMatrix<f64, NY, N_AXES>,
    /// ∂y/∂q̇.
    pub dy_dqd: SMatrix<f64, NY, N_AXES>,
    /// ∂y/∂q̈.
    pub dy_dqdd: SMatrix<f64, NY, N_AXES>,
}

/// A kinematic model of the simulator: the map (q, q̇, q̈) → y and its Jacobians.
pub trait OutputModel {
    /// y and its exact Jacobians at (q, q̇, q̈) (SI, axis order rail, A1..A6, cabin).
    fn output_jacobians(
        &self,
        q: &AxisVector,
        qd: &AxisVector,
        qdd: &AxisVector,
    ) -> OutputJacobians;

    /// y alone at (q, q̇, q̈): what a rollout that linearises nothing needs (the fallback and
    /// braking plans). Same value as `output_jacobians(..).y`; models override it when the
    /// output is cheaper than its Jacobians.
    fn output(&self, q: &AxisVector, qd: &AxisVector, qdd: &AxisVector) -> OutputVector {
        self.output_jacobians(q, qd, qdd).y
    }
}
