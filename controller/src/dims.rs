//! Fixed dimensions of the MPMCA problem (DESIGN.md section 5) and the vector types built on them.

use nalgebra::{SMatrix, SVector};

/// Number of simulator axes: rail (m) + A1..A6 (rad) + cabin axis (rad).
pub const N_AXES: usize = 8;
/// Oscillation-model states: two per specific-force axis fx, fy, fz (Table 2, eq. (13)).
pub const N_OM: usize = 6;
/// State dimension: x = [q (8), q̇ (8), OM states (6)].
pub const NX: usize = 2 * N_AXES + N_OM;
/// Input dimension: u = q̈ (8), axis accelerations (m/s² for the rail, rad/s² otherwise).
pub const NU: usize = N_AXES;
/// Output dimension: y = [fx, fy, fz, ωx, ωy, ωz] in the head frame H (m/s², rad/s).
pub const NY: usize = 6;
/// Chords per axis and direction in the piecewise-linear braking constraint.
pub const BRAKE_CHORDS: usize = 4;
/// Braking-constraint rows per state: `BRAKE_CHORDS` rows towards each limit of each axis.
pub const NB: usize = 2 * N_AXES * BRAKE_CHORDS;
/// Index of the first velocity component in x.
pub const IV: usize = N_AXES;
/// Index of the first oscillation-model state in x.
pub const IO: usize = 2 * N_AXES;

/// Axis vector (position, velocity or acceleration of the 8 axes), SI units.
pub type AxisVector = SVector<f64, N_AXES>;
/// Output vector y = [f; ω] in H (m/s², rad/s).
pub type OutputVector = SVector<f64, NY>;
/// Full MPC state vector x (see [`NX`]).
pub type StateVector = SVector<f64, NX>;
/// Input vector u = q̈.
pub type InputVector = SVector<f64, NU>;
/// Oscillation-model state vector (two states per force axis).
pub type OmVector = SVector<f64, N_OM>;
/// NX×NX matrix.
pub type StateMatrix = SMatrix<f64, NX, NX>;
/// NX×NU matrix.
pub type StateInputMatrix = SMatrix<f64, NX, NU>;
/// NU×NU matrix.
pub type InputMatrix = SMatrix<f64, NU, NU>;
/// NU×NX matrix (feedback gains).
pub type GainMatrix = SMatrix<f64, NU, NX>;
