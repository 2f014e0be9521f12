//! Discrete-time simulation of a helicopter model (exact zero-order hold).

use super::{ControlInputs, HelicopterModel, HelicopterOutputs};
use crate::lti::{zoh, DiscreteState, DiscreteStateSpace, LtiError};

/// Settings of [`HelicopterStepper`].
#[derive(Debug, Clone, PartialEq)]
pub struct HelicopterStepperSettings {
    /// Step, s. Default 0.006 (the vehicle node's 6 ms, paper section 5.2.2).
    pub dt: f64,
}

impl Default for HelicopterStepperSettings {
    fn default() -> Self {
        Self { dt: 0.006 }
    }
}

/// The model discretised exactly by zero-order hold at `dt`: inputs are held over each step.
#[derive(Debug, Clone, PartialEq)]
pub struct HelicopterStepper {
    discrete: DiscreteStateSpace,
}

/// The helicopter state (deviation from hover trim); `Clone` copies it for predictions.
#[derive(Debug, Clone, PartialEq)]
pub struct HelicopterState {
    inner: DiscreteState,
}

impl HelicopterState {
    /// State vector, in the order of [`HelicopterModel::state_names`].
    pub fn vector(&self) -> &[f64] {
        self.inner.x.as_slice()
    }

    /// Mutable state vector (to set an initial condition).
    pub fn vector_mut(&mut self) -> &mut [f64] {
        self.inner.x.as_mut_slice()
    }
}

impl HelicopterStepper {
    /// Discretise `model` with `settings`.
    pub fn new(
        model: &HelicopterModel,
        settings: &HelicopterStepperSettings,
    ) -> Result<Self, LtiError> {
        Ok(Self {
            discrete: zoh(model.system(), settings.dt)?,
        })
    }

    /// Step, s.
    pub fn dt(&self) -> f64 {
        self.discrete.dt()
    }

    /// The discrete matrices (Φ, Γ, C, D).
    pub fn discrete(&self) -> &DiscreteStateSpace {
        &self.discrete
    }

    /// Hover trim (all deviations zero).
    pub fn trim_state(&self) -> HelicopterState {
        HelicopterState {
            inner: self.discrete.zero_state(),
        }
    }

    /// Outputs `y[k] = C x[k] + D δ[k]` without advancing.
    pub fn outputs(&self, state: &HelicopterState, inputs: &ControlInputs) -> HelicopterOutputs {
        let mut y = [0.0; 15];
        self.discrete
            .output(&state.inner, &inputs.to_array(), &mut y);
        HelicopterOutputs::from_array(&y)
    }

    /// Returns `y[k]` for input `δ[k]` and advances the state to k+1. Allocation-free.
    pub fn step(&self, state: &mut HelicopterState, inputs: &ControlInputs) -> HelicopterOutputs {
        let mut y = [0.0; 15];
        self.discrete
            .step(&mut state.inner, &inputs.to_array(), &mut y);
        HelicopterOutputs::from_array(&y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helicopter::default_model;

    #[test]
    fn yaw_rate_step_is_exact_at_samples() {
        // r/δψ = 0.31/(s+1.1): for a held unit step, r(t) = (0.31/1.1)(1 − e^{−1.1 t}) exactly at
        // every sample (ZOH is exact for piecewise-constant input).
        let st = HelicopterStepper::new(&default_model().unwrap(), &Default::default()).unwrap();
        let mut x = st.trim_state();
        let input = ControlInputs {
            pedals: 1.0,
            ..Default::default()
        };
        for k in 0..1000 {
            let y = st.step(&mut x, &input);
            let t = k as f64 * 0.006;
            let want = 0.31 / 1.1 * (1.0 - (-1.1 * t).exp());
            assert!((y.r - want).abs() < 1e-12, "k = {k}: {} vs {want}", y.r);
            assert_eq!(y.theta, 0.0); // no cross-coupling in the on-axis model
        }
        // The clone continues identically (prediction copies the state).
        let mut copy = x.clone();
        assert_eq!(st.step(&mut copy, &input), st.step(&mut x, &input));
    }
}
