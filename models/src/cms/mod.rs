//! CMS kinematics (DESIGN.md section 4): the URDF model of rail + six-axis arm + cabin axis +
//! cabin, forward kinematics of the head frame, the output function y = [f; ω] of eq. (6) and
//! its exact Jacobians, and the axis limits.
//!
//! Files: `frames.rs` (URDF→W, a rotation by π about x; `gravity_w()`), `model.rs` (`CmsModel`,
//! joint, link and axis names `AXIS_KEYS`), `urdf_loader.rs` + `error.rs`, `limits.rs`,
//! `chain.rs`, `forward_kinematics.rs`, `point_kinematics.rs`, `output.rs` (y), `jacobians.rs`
//! (exact ∂y/∂q, ∂y/∂q̇, ∂y/∂q̈ in O(n)), `cms_kinematics.rs` (`Cms`, `DEFAULT_URDF`,
//! `DEFAULT_LIMITS`, `NEUTRAL_POSE`); tests in `tests/`.

#![warn(missing_docs)]

mod chain;
mod cms_kinematics;
mod error;
mod forward_kinematics;
pub mod frames;
mod jacobians;
mod limits;
mod model;
mod output;
mod point_kinematics;
mod urdf_loader;

#[cfg(test)]
mod tests;

pub use cms_kinematics::{Cms, DEFAULT_LIMITS, DEFAULT_URDF, NEUTRAL_POSE};
pub use error::CmsError;
pub use jacobians::OutputJacobians;
pub use limits::{AxisLimits, PositionViolation};
pub use model::{
    CmsModel, CollisionGeometry, CollisionShape, JointKind, JointLimit, ModelJoint, ModelLink,
    VisualShape, AXIS_JOINT_NAMES, AXIS_KEYS, CABIN_LINK, CABIN_MOUNT_JOINT, HEAD_LINK, N_AXES,
};
pub use point_kinematics::PointKinematics;

/// Axis vector q (or q̇, q̈): [rail (m), A1..A6 (rad), cabin (rad)].
pub type AxisVector = nalgebra::SVector<f64, N_AXES>;
/// Output vector y = [fx, fy, fz (m/s²), ωx, ωy, ωz (rad/s)] in H.
pub type OutputVector = nalgebra::SVector<f64, 6>;
