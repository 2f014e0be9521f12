//! Predictors of the reference ŷp (paper section 5.2): exponential decay (EDP, eq. (16)) and
//! pilot-model prediction (PMP, Fig. 7). Pure: no I/O, no clock.

mod prediction_settings;

pub use prediction_settings::{EdpSettings, InputOffset, PmpSettings};
