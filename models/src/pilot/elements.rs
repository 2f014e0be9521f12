//! The continuous-time pilot elements, eq. (18)–(26).

use super::{AttitudeLoopParameters, NeuromuscularParameters, PositionLoopParameters};
use crate::lti::{LtiError, Polynomial, TransferFunction};

/// Eq. (19): `Ynms = ω² / (s² + 2ζωs + ω²)`.
pub fn neuromuscular(p: &NeuromuscularParameters) -> Result<TransferFunction, LtiError> {
    TransferFunction::new(
        Polynomial::constant(p.omega * p.omega),
        Polynomial::second_order(p.zeta, p.omega),
    )
}

/// Eq. (18)/(21): `K (T s + 1) e^{−τ s} Ynms(s)` (height or heading; input target − value).
pub fn position_feedback(
    p: &PositionLoopParameters,
    nms: &NeuromuscularParameters,
) -> Result<TransferFunction, LtiError> {
    let lead = TransferFunction::new(
        Polynomial::lead(p.lead).scale(p.gain),
        Polynomial::constant(1.0),
    )?;
    lead.series(&neuromuscular(nms)?).with_delay(p.delay)
}

/// Eq. (23): `K_v (T_v1 s + 1) / (T_v2 s + 1)²` (input 0 − velocity, output attitude target, rad).
pub fn velocity_feedback(p: &AttitudeLoopParameters) -> Result<TransferFunction, LtiError> {
    TransferFunction::new(
        Polynomial::lead(p.velocity_lead).scale(p.velocity_gain),
        Polynomial::lead(p.velocity_lag) * Polynomial::lead(p.velocity_lag),
    )
}

/// Eq. (25): `K_a (T_a1 s + 1)(T_a2 s + 1)/s · e^{−τ_a s} Ynms` (input target − attitude).
pub fn attitude_feedback(
    p: &AttitudeLoopParameters,
    nms: &NeuromuscularParameters,
) -> Result<TransferFunction, LtiError> {
    let lead = TransferFunction::new(
        (Polynomial::lead(p.attitude_lead_1) * Polynomial::lead(p.attitude_lead_2))
            .scale(p.attitude_gain),
        Polynomial::new(vec![1.0, 0.0]),
    )?;
    lead.series(&neuromuscular(nms)?)
        .with_delay(p.attitude_delay)
}

/// Eq. (26): `K_t / H(s) · 1/(T_t s + 1)² · e^{−τ_t s}` with `H` the cyclic → attitude transfer
/// function. Improper (H has relative degree 3): evaluate it, or realise
/// [`feedforward_with_outer_loop`].
pub fn feedforward(
    p: &AttitudeLoopParameters,
    attitude_plant: &TransferFunction,
) -> Result<TransferFunction, LtiError> {
    let lag = Polynomial::lead(p.feedforward_lag) * Polynomial::lead(p.feedforward_lag);
    TransferFunction::new(
        attitude_plant.den().scale(p.feedforward_gain),
        attitude_plant.num() * &lag,
    )?
    .with_delay(p.feedforward_delay)
}

/// The feedforward path from the velocity error: (23)·(26), proper (numerator degree
/// 1 + 4 = denominator degree 2 + 1 + 2 for the default plant), delay τ_t. Input `0 − velocity`,
/// output the feedforward control.
pub fn feedforward_with_outer_loop(
    p: &AttitudeLoopParameters,
    attitude_plant: &TransferFunction,
) -> Result<TransferFunction, LtiError> {
    Ok(velocity_feedback(p)?.series(&feedforward(p, attitude_plant)?))
}
