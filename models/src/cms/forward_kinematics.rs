//! Forward kinematics: joint axes, joint origins and the head frame in W for a pose q, and the
//! poses of all links in the URDF world (for collision checking).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::chain::{AxisMotion, Frame, KinematicChain};
use super::model::{CmsModel, JointKind, N_AXES};
use super::AxisVector;

/// Geometry of the chain at one pose, all in W.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ChainState {
    /// Unit axis of joint i in W.
    pub z: [Vector3<f64>; N_AXES],
    /// Angular part of joint i: z_i for revolute, 0 for prismatic.
    pub w: [Vector3<f64>; N_AXES],
    /// Origin of joint i in W (m).
    pub p: [Vector3<f64>; N_AXES],
    /// The head frame: r = R_WH, t = head point in W (m).
    pub head: Frame,
}

/// Rotation by `angle` (rad) about the unit `axis`, Rodrigues' formula.
#[inline(always)]
fn axis_rotation(axis: &Vector3<f64>, angle: f64) -> nalgebra::Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let k = axis.cross_matrix();
    nalgebra::Matrix3::identity() + k * s + (k * k) * (1.0 - c)
}

/// Forward kinematics of the chain at q (no allocation).
pub(crate) fn chain_state(chain: &KinematicChain, q: &AxisVector) -> ChainState {
    let mut z = [Vector3::zeros(); N_AXES];
    let mut w = [Vector3::zeros(); N_AXES];
    let mut p = [Vector3::zeros(); N_AXES];
    let mut frame = Frame::identity();
    for i in 0..N_AXES {
        let joint = frame.compose(&chain.offsets[i]);
        let axis_local = chain.axes[i];
        z[i] = joint.r * axis_local;
        p[i] = joint.t;
        frame = match chain.motions[i] {
            AxisMotion::Revolute => {
                w[i] = z[i];
                Frame {
                    r: joint.r * axis_rotation(&axis_local, q[i]),
                    t: joint.t,
                }
            }
            AxisMotion::Prismatic => Frame {
                r: joint.r,
                t: joint.t + z[i] * q[i],
            },
        };
    }
    ChainState {
        z,
        w,
        p,
        head: frame.compose(&chain.head),
    }
}

/// Poses of every link of `model` (same indexing as `model.links`) in the URDF world frame at
/// pose q, written into `out` (resized to the link count; allocation only on the first call).
pub(crate) fn link_poses_urdf(model: &CmsModel, q: &AxisVector, out: &mut Vec<Isometry3<f64>>) {
    out.clear();
    out.resize(model.links.len(), Isometry3::identity());
    // Joints are stored in topological order, so each parent pose is ready when needed.
    for (k, joint) in model.joints.iter().enumerate() {
        let q_k = model
            .axis_joints
            .iter()
            .position(|&a| a == k)
            .map_or(0.0, |axis| q[axis]);
        let motion = match joint.kind {
            JointKind::Fixed => Isometry3::identity(),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(joint.axis.into_inner() * q_k),
                UnitQuaternion::identity(),
            ),
            JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&joint.axis, q_k),
            ),
        };
        out[joint.child] = out[joint.parent] * joint.origin * motion;
    }
}
