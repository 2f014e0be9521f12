//! A sparse copy of a discrete helicopter model for the prediction simulation's hot loop.

use crate::helicopter::{ControlInputs, HelicopterOutputs, HelicopterStepper};
use crate::lti::DiscreteStateSpace;

/// One non-zero matrix entry.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    row: u16,
    col: u16,
    value: f64,
}

fn entries(m: &nalgebra::DMatrix<f64>) -> Vec<Entry> {
    let mut out = Vec::new();
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            let v = m[(r, c)];
            if v != 0.0 {
                out.push(Entry {
                    row: r as u16,
                    col: c as u16,
                    value: v,
                });
            }
        }
    }
    out
}

/// The same Φ, Γ, C, D as a [`HelicopterStepper`], stored as their exactly non-zero entries
/// (the on-axis model is block diagonal: about a quarter of the dense products). Each sum runs
/// over ascending column index like the dense products, and skipped terms are exact zeros, so
/// for finite values the results are bit-identical to the dense stepper. Allocation-free.
#[derive(Debug, Clone)]
pub struct SparseStepper {
    phi: Vec<Entry>,
    gamma: Vec<Entry>,
    c: Vec<Entry>,
    d: Vec<Entry>,
    n_states: usize,
    scratch: Vec<f64>,
}

impl SparseStepper {
    /// Copies the matrices of `stepper`.
    pub fn new(stepper: &HelicopterStepper) -> Self {
        let s: &DiscreteStateSpace = stepper.discrete();
        let sys = s.system();
        Self {
            phi: entries(sys.a()),
            gamma: entries(sys.b()),
            c: entries(sys.c()),
            d: entries(sys.d()),
            n_states: sys.n_states(),
            scratch: vec![0.0; sys.n_states()],
        }
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.n_states
    }

    /// y = C x + D δ.
    pub fn outputs(&self, x: &[f64], u: &ControlInputs) -> HelicopterOutputs {
        let u = u.to_array();
        let mut y = [0.0; 15];
        for e in &self.c {
            y[e.row as usize] += e.value * x[e.col as usize];
        }
        for e in &self.d {
            y[e.row as usize] += e.value * u[e.col as usize];
        }
        HelicopterOutputs::from_array(&y)
    }

    /// Returns y[k] for δ[k] and advances x to k + 1.
    pub fn step(&mut self, x: &mut [f64], u: &ControlInputs) -> HelicopterOutputs {
        let y = self.outputs(x, u);
        let ua = u.to_array();
        self.scratch.iter_mut().for_each(|v| *v = 0.0);
        for e in &self.phi {
            self.scratch[e.row as usize] += e.value * x[e.col as usize];
        }
        for e in &self.gamma {
            self.scratch[e.row as usize] += e.value * ua[e.col as usize];
        }
        x.copy_from_slice(&self.scratch);
        y
    }
}
