//! One row of `recording.csv`: every signal of one control cycle.

/// Every signal of one control cycle (12 ms), as the run writes it to `recording.csv`.
///
/// Signals are [fx, fy, fz, ωx, ωy, ωz] in the head frame H (m/s², rad/s); axis vectors are
/// [rail (m), A1 … A6 (rad), cabin (rad)] and their derivatives. A signal a run does not have
/// (e.g. `washout_expected` when no CWA runs beside) is NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleRecord {
    /// Time of the cycle, s from the start of the session.
    pub time: f64,
    /// Reference ŷ(t) from the vehicle.
    pub reference: [f64; 6],
    /// First sample of the prediction ŷp sent with it.
    pub prediction_first: [f64; 6],
    /// Expected output y^e of the controller's model for the command of this cycle: the
    /// specific force after the oscillation model when the MPMCA includes it (eq. (13)–(15)),
    /// what the IMU should measure; the kinematic output otherwise.
    pub expected: [f64; 6],
    /// Measured output y^m from the plant's IMU.
    pub measured: [f64; 6],
    /// Expected output of the classic washout algorithm on the same reference (Fig. 14/15's
    /// y^cwa).
    pub washout_expected: [f64; 6],
    /// Commanded axis positions sent to the plant.
    pub position_setpoint: [f64; 8],
    /// Commanded axis velocities (m/s, rad/s).
    pub velocity_setpoint: [f64; 8],
    /// Commanded axis accelerations (m/s², rad/s²).
    pub acceleration_setpoint: [f64; 8],
    /// Axis positions reported by the plant.
    pub position_measured: [f64; 8],
    /// Helicopter body velocity [u, v, w], m/s (for the hover score, eq. (29)); NaN without a
    /// helicopter.
    pub vehicle_velocity: [f64; 3],
    /// Solver status of this cycle's solve (e.g. "converged", "out_of_time").
    pub solver_status: &'static str,
    /// Solver wall time of this cycle, s.
    pub solver_time: f64,
    /// Late-packet count reported by the plant (RSI `Delay`), cumulative.
    pub late_count: u64,
    /// Cycles so far whose command missed the deadline, cumulative.
    pub deadline_misses: u64,
}

impl CycleRecord {
    /// A record with every signal NaN, counts zero and status "none" (fill what you have).
    pub fn empty(time: f64) -> Self {
        Self {
            time,
            reference: [f64::NAN; 6],
            prediction_first: [f64::NAN; 6],
            expected: [f64::NAN; 6],
            measured: [f64::NAN; 6],
            washout_expected: [f64::NAN; 6],
            position_setpoint: [f64::NAN; 8],
            velocity_setpoint: [f64::NAN; 8],
            acceleration_setpoint: [f64::NAN; 8],
            position_measured: [f64::NAN; 8],
            vehicle_velocity: [f64::NAN; 3],
            solver_status: "none",
            solver_time: f64::NAN,
            late_count: 0,
            deadline_misses: 0,
        }
    }
}
