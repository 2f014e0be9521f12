//! The kinematic chain compiled from the model: the eight axes with the fixed transforms
//! between them collapsed, expressed from W (the URDF world conversion is applied here, once,
//! through `frames.rs`). Fixed-size data, no allocation when evaluated.

use nalgebra::{Matrix3, Vector3};

use super::frames::rotation_w_from_urdf;
use super::model::{CmsModel, JointKind, N_AXES};

/// A rigid transform as a rotation matrix and a translation: x_parent = r · x_child + t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    pub r: Matrix3<f64>,
    pub t: Vector3<f64>,
}

impl Frame {
    pub(crate) fn identity() -> Frame {
        Frame {
            r: Matrix3::identity(),
            t: Vector3::zeros(),
        }
    }

    pub(crate) fn from_isometry(iso: &nalgebra::Isometry3<f64>) -> Frame {
        Frame {
            r: *iso.rotation.to_rotation_matrix().matrix(),
            t: iso.translation.vector,
        }
    }

    /// self ∘ other.
    #[inline(always)]
    pub(crate) fn compose(&self, other: &Frame) -> Frame {
        Frame {
            r: self.r * other.r,
            t: self.r * other.t + self.t,
        }
    }
}

/// Whether an axis rotates or translates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum AxisMotion {
    Revolute,
    Prismatic,
}

/// The chain: for axis i, `offsets[i]` is the joint frame of axis i in the child frame of axis
/// i − 1 (for i = 0: in W), `axes[i]` the unit axis in that joint frame; `head` is the head frame
/// H in the child frame of the last axis.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct KinematicChain {
    pub offsets: [Frame; N_AXES],
    pub axes: [Vector3<f64>; N_AXES],
    pub motions: [AxisMotion; N_AXES],
    pub head: Frame,
}

impl KinematicChain {
    /// Collapses the validated model's root-to-head path into the eight-axis chain.
    pub(crate) fn from_model(model: &CmsModel) -> KinematicChain {
        let w_from_urdf = Frame {
            r: *rotation_w_from_urdf().matrix(),
            t: Vector3::zeros(),
        };
        let mut offsets = [Frame::identity(); N_AXES];
        let mut axes = [Vector3::x(); N_AXES];
        let mut motions = [AxisMotion::Revolute; N_AXES];
        let mut acc = w_from_urdf;
        let mut axis = 0;
        for &k in &model.chain_joints {
            let joint = &model.joints[k];
            acc = acc.compose(&Frame::from_isometry(&joint.origin));
            if joint.kind != JointKind::Fixed {
                // Validated: the movable joints on the chain are exactly the eight axes in order.
                offsets[axis] = acc;
                axes[axis] = joint.axis.into_inner();
                motions[axis] = if joint.kind == JointKind::Prismatic {
                    AxisMotion::Prismatic
                } else {
                    AxisMotion::Revolute
                };
                axis += 1;
                acc = Frame::identity();
            }
        }
        KinematicChain {
            offsets,
            axes,
            motions,
            head: acc,
        }
    }
}
