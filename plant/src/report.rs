//! What the plant reports every control cycle and over a run.

use models::cms::{AxisVector, OutputVector, N_AXES};
use serde::Serialize;

use crate::mount::MountMode;
use crate::status::{PlantStatus, StopEvent};

/// Measurements at the end of one control cycle. Frames: H = head frame (x forward, y right,
/// z down); units SI (rail m, other axes rad).
#[derive(Debug, Clone, PartialEq)]
pub struct CycleReport {
    /// Cycle index (0-based): the cycle whose command was just consumed.
    pub cycle: u64,
    /// Simulated time at the end of the cycle (s).
    pub time_s: f64,
    /// Measured axis positions q.
    pub position_measured: AxisVector,
    /// Measured axis velocities q̇: rapier's (symplectic Euler) step velocity, i.e. the mean
    /// over the last physics step, which lags the instantaneous value by Δt/2 (≈ 2.5e-4 rad/s
    /// at 0.5 rad/s², 1 ms).
    pub velocity_measured: AxisVector,
    /// Measured axis accelerations q̈ (backward difference over the last physics step).
    pub acceleration_measured: AxisVector,
    /// Servo reference position at the end of the cycle (after delay and supervisor).
    pub position_reference: AxisVector,
    /// y^m = [f^m (m/s²), ω^m (rad/s)] from the IMU, H axes, at the IMU's location.
    pub output_measured: OutputVector,
    /// y^e: eq. (6) output of the kinematic model (`Cms::output`) at the head point for the
    /// measured axis motion (q, q̇, q̈ above), i.e. what a rigid cabin would feel.
    pub output_expected: OutputVector,
    /// The same rigid-body output at the IMU's location (for comparisons free of the lever
    /// arm between head and IMU).
    pub output_expected_imu: OutputVector,
    /// Mount deflection [x, y, z (m), roll, pitch, yaw (rad)] from its equilibrium at the
    /// initial pose, H axes at the cabin centre of mass.
    pub mount_deflection: [f64; 6],
    /// Minimum clearance during this cycle (m).
    pub clearance_min_m: f64,
    /// Operating state after this cycle.
    pub status: PlantStatus,
    /// The controlled stop, if one has started (in this or an earlier cycle).
    pub stop: Option<StopEvent>,
    /// Consecutive cycles without a command so far.
    pub missing_cycles: u32,
}

/// Extremes over a run, for the run summary and the safety tests.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// Cycles run.
    pub cycles: u64,
    /// Minimum clearance over every physics step (m).
    pub clearance_min_m: f64,
    /// Per axis, the largest measured |q̇| / velocity limit.
    pub velocity_usage_max: [f64; N_AXES],
    /// Per axis, the largest measured |q̈| / acceleration limit.
    pub acceleration_usage_max: [f64; N_AXES],
    /// Per axis, the largest excursion beyond the position range (m or rad; 0 if none).
    pub position_excess_max: [f64; N_AXES],
    /// The controlled stop, if any.
    pub stop: Option<StopEvent>,
}

/// The realised mount modes (what the plant was built with), reported with the configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MountReport {
    /// Modes [x, y, z, roll, pitch, yaw] with the arm held still.
    pub modes: [MountMode; 6],
    /// Generalised mass of each mount coordinate (kg, kg·m²).
    pub generalized_mass: [f64; 6],
    /// Spring stiffness per coordinate (N/m, N·m/rad).
    pub stiffness: [f64; 6],
    /// Damper per coordinate (N·s/m, N·m·s/rad), after the integrator compensation.
    pub damping: [f64; 6],
    /// Largest product of inertia relative to the diagonal in mount axes: the rotational modes
    /// couple (and differ from the configured values) in proportion to it; 0 for the fixture.
    pub rotational_coupling: f64,
}
