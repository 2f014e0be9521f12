//! Linear time-invariant toolkit on nalgebra: polynomial transfer functions, state space,
//! interconnection, exact zero-order-hold and Tustin discretisation, frequency response,
//! crossover and margins (with exact pure delays), Nyquist stability, and delay lines.
//!
//! Conventions: continuous time in seconds, frequencies in rad/s, phases in degrees where a
//! name says `_deg`, otherwise radians. Polynomials list coefficients highest power first (as
//! numpy and the oracle files do).
//!
//! Files: `polynomial.rs`, `transfer_function.rs` (`N/D·e^{−sτ}`), `state_space.rs`
//! (controllable canonical form, SS→TF), `matrix_exponential.rs`, `discrete_state_space.rs`
//! (exact ZOH, Tustin, allocation-free `step`), `delay_line.rs`, `delayed_siso.rs` (exact ZOH of
//! `G(s)e^{−sτ}`, fractional delays too), `frequency_response.rs`, `margins.rs`, `nyquist.rs`
//! (closed-loop RHP poles with exact delays), `error.rs`.

mod delay_line;
mod delayed_siso;
mod discrete_state_space;
mod error;
mod frequency_response;
mod margins;
mod matrix_exponential;
mod nyquist;
mod polynomial;
mod state_space;
mod transfer_function;

pub use delay_line::DelayLine;
pub use delayed_siso::{DelayedSiso, DelayedSisoState};
pub use discrete_state_space::{tustin, zoh, DiscreteState, DiscreteStateSpace};
pub use error::LtiError;
pub use frequency_response::{bode, log_space, BodePoint};
pub use margins::{margins, LoopMargins, MarginSettings};
pub use matrix_exponential::expm;
pub use nyquist::{nyquist_closed_loop_rhp_poles, NyquistSettings};
pub use polynomial::{eigenvalues, Polynomial};
pub use state_space::{canonical_output_row, StateSpace};
pub use transfer_function::TransferFunction;

/// Complex numbers as used throughout (re-exported from nalgebra / num-complex).
pub type Complex = nalgebra::Complex<f64>;
