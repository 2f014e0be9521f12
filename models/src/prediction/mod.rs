//! Predictors of the reference ŷp (paper section 5.2), which the vehicle sends with ŷ:
//! pilot-model prediction (PMP, Fig. 7) here, exponential decay (EDP, eq. (16)) from
//! [`crate::edp`]. Pure: no I/O, no clock. Only the vehicle (`cuebench::vehicle`) uses them.

mod pilot_model_prediction;
mod prediction_settings;
mod sparse_stepper;

pub use crate::edp::{ExponentialDecayPrediction, REST_REFERENCE};
pub use pilot_model_prediction::{PilotModelPrediction, PredictionError};
pub use prediction_settings::{EdpSettings, InputOffset, PmpSettings};
pub use sparse_stepper::SparseStepper;

#[cfg(test)]
mod tests;
