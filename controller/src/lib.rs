//! The MPMCA controller (DESIGN.md section 5): the linearised MPC problem of eq. (7)–(8) with the
//! oscillation-model augmentation (13)–(15), its QP solvers (the structure-exploiting augmented
//! Lagrangian on the Riccati recursion for the real-time path, ADMM beside it, Clarabel as the
//! reference), and the real-time iteration.
//! Never touches a socket or reads a clock: time comes in through [`clock::Clock`].

pub mod admm_solver;
mod alm_rows;
pub mod alm_solver;
pub mod clarabel_solver;
pub mod clock;
pub mod cms_output_model;
pub mod config;
pub mod dims;
pub mod grid;
mod mat_vec;
pub mod oscillation_model;
pub mod output_model;
pub mod qp;
pub mod qp_builder;
pub mod riccati;
mod riccati_kernels;
pub mod rti;
pub mod safety_filter;
pub mod solver;
pub mod solver_choice;
pub mod stand_in_model;
pub mod wall_time;
pub mod washout;

pub use admm_solver::{AdmmSettings, AdmmSolver};
pub use alm_solver::{AlmSettings, AlmSolver};
pub use clarabel_solver::{ClarabelSettings, ClarabelSolver};
pub use clock::{Clock, ManualClock};
pub use config::{ConfigError, MpcConfig};
pub use output_model::{OutputJacobians, OutputModel};
pub use rti::{CycleInput, CycleOutput, InputError, Mpmca, PlanSource};
pub use safety_filter::{AxisSetpoint, SafetyFilter};
pub use solver::{QpSolver, SolveReport, SolveStatus, SolveTimer, TimedQpSolver};
pub use solver_choice::{SolverKind, SolverSettings};
pub use stand_in_model::StandInModel;
