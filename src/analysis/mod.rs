//! Analyses of the models the `cuebench analyze` subcommands print: the CMS kinematics at a
//! pose (`cms_pose.rs`), the OM per axis and its discretisation (`om_discretisation.rs`), the
//! pilot model's loops and the sampled closed loop (`pilot_loops.rs`).

pub mod cms_pose;
pub mod om_discretisation;
pub mod pilot_loops;
