//! A small analytic stand-in for the CMS kinematics, used by tests and the benchmark while (or
//! where) the full URDF kinematics are not wanted. It is NOT the simulator: it keeps only the
//! mechanisms the MPMCA trades off (lateral acceleration from the rail, surge and heave through a
//! lever, tilt coordination through gravity, rates from three axes).

use crate::dims::{AxisVector, OutputVector};
use crate::output_model::{OutputJacobians, OutputModel};
use nalgebra::SMatrix;

/// Gravity (m/s²), W z down.
pub const GRAVITY: f64 = 9.81;

/// The stand-in: roll φ = q5 − q̂5, pitch θ = q4 − q̂4, yaw ψ = q1 − q̂1; head acceleration in H
/// a = [L·q̈3, q̈0, L·q̈2]; f = −a + g·[−sin θ, sin φ cos θ, cos φ cos θ]; ω = [φ̇, θ̇, ψ̇].
/// Axes 6 and 7 do not affect y.
#[derive(Clone, Debug, PartialEq)]
pub struct StandInModel {
    /// Neutral pose q̂ (the angles are measured from it).
    pub neutral: AxisVector,
    /// Lever arm L (m) turning axis 2 and 3 accelerations into heave and surge.
    pub lever: f64,
}

impl StandInModel {
    /// The stand-in around the neutral pose `neutral` with a 1.5 m lever.
    pub fn new(neutral: AxisVector) -> Self {
        Self {
            neutral,
            lever: 1.5,
        }
    }
}

impl OutputModel for StandInModel {
    fn output_jacobians(
        &self,
        q: &AxisVector,
        qd: &AxisVector,
        qdd: &AxisVector,
    ) -> OutputJacobians {
        let g = GRAVITY;
        let l = self.lever;
        let phi = q[5] - self.neutral[5];
        let theta = q[4] - self.neutral[4];
        let (sp, cp) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let y = OutputVector::new(
            -l * qdd[3] - g * st,
            -qdd[0] + g * sp * ct,
            -l * qdd[2] + g * cp * ct,
            qd[5],
            qd[4],
            qd[1],
        );
        let mut dy_dq = SMatrix::zeros();
        dy_dq[(0, 4)] = -g * ct;
        dy_dq[(1, 4)] = -g * sp * st;
        dy_dq[(2, 4)] = -g * cp * st;
        dy_dq[(1, 5)] = g * cp * ct;
        dy_dq[(2, 5)] = -g * sp * ct;
        let mut dy_dqd = SMatrix::zeros();
        dy_dqd[(3, 5)] = 1.0;
        dy_dqd[(4, 4)] = 1.0;
        dy_dqd[(5, 1)] = 1.0;
        let mut dy_dqdd = SMatrix::zeros();
        dy_dqdd[(0, 3)] = -l;
        dy_dqdd[(1, 0)] = -1.0;
        dy_dqdd[(2, 2)] = -l;
        OutputJacobians {
            y,
            dy_dq,
            dy_dqd,
            dy_dqdd,
        }
    }
}
