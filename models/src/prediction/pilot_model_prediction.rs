//! Pilot-model prediction (PMP), paper section 5.2.2 and Fig. 7.

use crate::helicopter::{
    head_reference, ControlInputs, HelicopterModel, HelicopterOutputs, HelicopterState,
    HelicopterStepper, HelicopterStepperSettings,
};
use crate::lti::LtiError;
use crate::pilot::{PilotModel, PilotParameters, PilotSettings, PilotState};

use super::prediction_settings::{InputOffset, PmpSettings};
use super::sparse_stepper::SparseStepper;

/// A PMP could not be built.
#[derive(Debug, thiserror::Error)]
pub enum PredictionError {
    /// The helicopter or pilot model could not be discretised.
    #[error("cannot discretise the prediction model: {0}")]
    Model(#[from] LtiError),
    /// The prediction step or horizon is unusable.
    #[error("prediction: {0}")]
    Invalid(String),
}

/// Pilot-model prediction (Fig. 7). Two parts, both at the prediction step `dt` (12 ms):
///
/// - the **estimator** Y^s: a pilot model in the main simulation that observes the
///   helicopter every `dt` ([`observe`](Self::observe)) and so holds an estimate x̃_Y of the
///   human pilot's state and the model's input δm;
/// - the **prediction simulation** H^p + Y^p ([`predict`](Self::predict)): copies the
///   helicopter state of the main simulation and the estimator's state, and runs N steps of
///   `dt` ahead with the pilot model flying, adding the constant offset δd = δ − δm to its
///   output, so ŷp[0] equals the current reference ŷ (continuity).
///
/// The helicopter state is the continuous-time state of the model, so a state from a main
/// simulation at another step (6 ms) copies exactly. The prediction steps a sparse copy of the
/// discrete model ([`SparseStepper`]). Allocation-free after construction except for the copy
/// of the pilot state (the models crate's derived `Clone`).
#[derive(Debug, Clone)]
pub struct PilotModelPrediction {
    helicopter: SparseStepper,
    pilot: PilotModel,
    offset: InputOffset,
    estimate: PilotState,
    model_input: ControlInputs,
    prediction_helicopter: Vec<f64>,
    prediction_pilot: PilotState,
    dt: f64,
}

impl PilotModelPrediction {
    /// A PMP for `model` with the pilot model `pilot` (the prediction's belief about the human;
    /// Table 4 by default), stepping `dt` s (the MPMCA cycle, 0.012). The estimator starts at
    /// rest (as the human at trim).
    pub fn new(
        model: &HelicopterModel,
        pilot: &PilotParameters,
        settings: &PmpSettings,
        dt: f64,
    ) -> Result<Self, PredictionError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PredictionError::Invalid(format!(
                "step must be finite and > 0 s, got {dt}"
            )));
        }
        let helicopter = HelicopterStepper::new(model, &HelicopterStepperSettings { dt })?;
        let pilot = PilotModel::new(pilot, &PilotSettings { dt })?;
        let estimate = pilot.rest_state();
        let helicopter = SparseStepper::new(&helicopter);
        Ok(Self {
            prediction_helicopter: vec![0.0; helicopter.n_states()],
            prediction_pilot: estimate.clone(),
            helicopter,
            pilot,
            offset: settings.input_offset,
            estimate,
            model_input: ControlInputs::default(),
            dt,
        })
    }

    /// Prediction step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Estimator step (call once per prediction step `dt`): the pilot model Y^s observes the
    /// main simulation's helicopter outputs (h, ψ, u, θ, v, φ as the human sees them at this
    /// step) and advances; returns its input δm.
    pub fn observe(&mut self, observed: &HelicopterOutputs) -> ControlInputs {
        self.model_input = self.pilot.step(&mut self.estimate, observed);
        self.model_input
    }

    /// The estimator's latest input δm.
    pub fn model_input(&self) -> ControlInputs {
        self.model_input
    }

    /// Runs the prediction simulation from the main simulation's helicopter state `state`
    /// (before it is stepped with `applied`) and the input `applied` the helicopter receives
    /// now (the human's δ, plus any input-equivalent disturbance). Writes
    /// ŷp[i] = [fx, fy, fz, ωx, ωy, ωz] (head frame; m/s², rad/s) at t + i·dt into `out`
    /// (N = `out.len()`, 409 in Table 1); `out[0]` equals the current reference.
    pub fn predict(
        &mut self,
        state: &HelicopterState,
        applied: &ControlInputs,
        out: &mut [[f64; 6]],
    ) {
        self.prediction_helicopter.copy_from_slice(state.vector());
        self.prediction_pilot.clone_from(&self.estimate);
        let offset = match self.offset {
            InputOffset::Constant => sub(applied, &self.model_input),
            InputOffset::None => ControlInputs::default(),
        };
        let x = &mut self.prediction_helicopter;
        let mut input = match self.offset {
            InputOffset::Constant => *applied,
            InputOffset::None => self.model_input,
        };
        for (i, row) in out.iter_mut().enumerate() {
            if i > 0 {
                let observed = self.helicopter.outputs(x, &input);
                let model = self.pilot.step(&mut self.prediction_pilot, &observed);
                input = add(&model, &offset);
            }
            *row = head_reference(&self.helicopter.step(x, &input));
        }
    }
}

fn add(a: &ControlInputs, b: &ControlInputs) -> ControlInputs {
    ControlInputs {
        roll_cyclic: a.roll_cyclic + b.roll_cyclic,
        pitch_cyclic: a.pitch_cyclic + b.pitch_cyclic,
        pedals: a.pedals + b.pedals,
        collective: a.collective + b.collective,
    }
}

fn sub(a: &ControlInputs, b: &ControlInputs) -> ControlInputs {
    ControlInputs {
        roll_cyclic: a.roll_cyclic - b.roll_cyclic,
        pitch_cyclic: a.pitch_cyclic - b.pitch_cyclic,
        pedals: a.pedals - b.pedals,
        collective: a.collective - b.collective,
    }
}
