//! Which structured QP solver the real-time path uses (a configuration choice), and the one
//! place that builds it.

use serde::{Deserialize, Serialize};

use crate::admm_solver::{AdmmSettings, AdmmSolver};
use crate::alm_solver::{AlmSettings, AlmSolver};
use crate::solver::QpSolver;

/// The real-time QP solver.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverKind {
    /// Augmented Lagrangian with semismooth Newton on the Riccati recursion (the default:
    /// converges in one factorisation and a few solves from a warm start).
    #[default]
    Alm,
    /// ADMM with one Riccati factorisation per penalty (kept for comparison).
    Admm,
}

impl SolverKind {
    /// The solver with its default (real-time) settings and storage for `stages` stages.
    pub fn build(self, stages: usize) -> Box<dyn QpSolver + Send> {
        match self {
            SolverKind::Alm => Box::new(AlmSolver::new(AlmSettings::default(), stages)),
            SolverKind::Admm => Box::new(AdmmSolver::new(AdmmSettings::default(), stages)),
        }
    }
}
