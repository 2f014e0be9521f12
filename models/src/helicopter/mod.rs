//! The hover helicopter: a linear state-space model format with named states, inputs and
//! outputs (paper eq. (1)–(5)), the default R44 fixture realising the paper's on-axis transfer
//! functions, a discrete stepper, and the inertial reference at the pilot head (eq. (6)).

mod default_fixture;
mod format;
mod head_reference;
mod model;
mod on_axis_transfer_functions;
mod realisation;
mod signals;
mod stepper;

pub use default_fixture::{default_model, DEFAULT_FIXTURE_NAME, DEFAULT_FIXTURE_TOML};
pub use format::ModelFormatError;
pub use head_reference::{head_reference, GRAVITY};
pub use model::HelicopterModel;
pub use on_axis_transfer_functions::OnAxisTransferFunctions;
pub use realisation::on_axis_realisation;
pub use signals::{ControlInputs, HelicopterOutputs, INPUT_NAMES, OUTPUT_NAMES};
pub use stepper::{HelicopterState, HelicopterStepper, HelicopterStepperSettings};
