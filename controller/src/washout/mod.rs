//! The classic washout algorithm (CWA) of the paper's appendix A: a second controller behind the
//! same motion channel as the MPMCA, for side-by-side comparison.

mod cartesian_control_law;
#[allow(clippy::module_inception)]
mod cwa;
mod cwa_settings;
mod motion_cues;
mod tilt_coordination;
mod velocity_saturation;
mod washout_filters;

pub use cartesian_control_law::{head_jacobians, task_priority_velocity, HeadDemand, TaskGains};
pub use cwa::{AxisSetpoint, Cwa, CwaError, CwaStep};
pub use cwa_settings::CwaSettings;
pub use motion_cues::{HeadMotion, MotionCues};
pub use tilt_coordination::{Tilt, TiltCoordination, GRAVITY};
pub use velocity_saturation::{admissible_velocity, saturate_velocity, SaturatedVelocity};
pub use washout_filters::{
    RotationalCue, RotationalWashout, TranslationalCue, TranslationalWashout,
};

#[cfg(test)]
mod tests;
