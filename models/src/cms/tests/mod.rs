//! Tests of the CMS kinematics; every expected value says where it comes from.

mod calibration;
mod clearance;
mod errors;
mod forward_kinematics;
mod jacobians;
mod limits;
mod output;
mod point_kinematics;
mod support;
