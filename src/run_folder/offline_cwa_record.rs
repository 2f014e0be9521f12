//! The record of a CWA cycle run without plant or network (the `cwa_session` example, the run
//! folder's tests): nothing is measured, so y^m = y^e and the measured position is the
//! set-point.

use controller::washout::CwaStep;

use super::CycleRecord;
use crate::vehicle::ReferenceFrame;

impl CycleRecord {
    /// The row of the vehicle's `frame` answered by the CWA's `step`: ŷ and ŷp[0] (NaN without
    /// a prediction) from the frame, y^e = y^m = y^cwa (H; m/s², rad/s), the set-points as commanded and measured,
    /// the helicopter's velocity and status `converged`; the solver time is left NaN for the
    /// caller.
    pub fn offline_cwa(frame: &ReferenceFrame, step: &CwaStep) -> Self {
        let mut r = CycleRecord::empty(frame.time);
        r.reference = frame.reference;
        if let Some(first) = frame.prediction.first() {
            r.prediction_first = *first;
        }
        r.expected = step.expected.into();
        r.measured = step.expected.into();
        r.washout_expected = step.expected.into();
        r.position_setpoint = step.setpoint.position.into();
        r.velocity_setpoint = step.setpoint.velocity.into();
        r.acceleration_setpoint = step.setpoint.acceleration.into();
        r.position_measured = step.setpoint.position.into();
        r.vehicle_velocity = frame.helicopter_velocity;
        r.solver_status = "converged";
        r
    }
}
