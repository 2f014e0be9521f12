//! Predictors of the reference ŷp (paper section 5.2): pilot-model prediction (PMP, Fig. 7)
//! here, exponential decay (EDP, eq. (16)) from `models::edp`. Pure: no I/O, no clock.

mod pilot_model_prediction;
mod prediction_settings;
mod sparse_stepper;

pub use models::edp::{ExponentialDecayPrediction, REST_REFERENCE};
pub use pilot_model_prediction::{PilotModelPrediction, PredictionError};
pub use prediction_settings::{EdpSettings, InputOffset, PmpSettings};
pub use sparse_stepper::SparseStepper;

#[cfg(test)]
mod tests;
