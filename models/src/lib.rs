//! models crate: pure-math models of cuebench (LTI toolkit, R44 hover helicopter, pilot model,
//! oscillation model, the vehicle's predictors PMP and EDP, CMS kinematics). No I/O, no
//! clocks: see
//! ARCHITECTURE.md.

#![warn(missing_docs)]

pub mod cms;
pub mod helicopter;
pub mod lti;

pub mod edp;
pub mod identification;
pub mod oscillation;
pub mod pilot;
pub mod prediction;
