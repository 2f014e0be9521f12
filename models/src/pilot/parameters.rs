//! Pilot model parameters with the Table 4 defaults.

use crate::helicopter::OnAxisTransferFunctions;

/// A position loop, eq. (18)/(21): `K (T s + 1) e^{−τ s} Ynms(s)` on the error `target − value`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PositionLoopParameters {
    /// Gain K (control units per m or per rad).
    pub gain: f64,
    /// Lead time constant T, s.
    pub lead: f64,
    /// Time delay τ, s.
    pub delay: f64,
}

/// An attitude/velocity loop pair (Fig. 11): outer velocity loop (23)
/// `K_v (T_v1 s + 1)/(T_v2 s + 1)²` on `0 − velocity` giving the attitude target; inner
/// attitude loop (25) `K_a (T_a1 s + 1)(T_a2 s + 1)/s · e^{−τ_a s} Ynms` on `target − attitude`;
/// feedforward (26) `K_t / (H(s) (T_t s + 1)²) · e^{−τ_t s}` of the attitude target.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AttitudeLoopParameters {
    /// Outer-loop gain K_ue (longitudinal) or K_ve (lateral), rad per m/s.
    pub velocity_gain: f64,
    /// Outer-loop lead T_u1e / T_v1e, s (cancels the pole at 0.25 rad/s).
    pub velocity_lead: f64,
    /// Outer-loop double lag T_u2e / T_v2e, s.
    pub velocity_lag: f64,
    /// Inner-loop gain K_θe / K_φe, control units per rad.
    pub attitude_gain: f64,
    /// Inner-loop first lead T_θ1e / T_φ1e, s.
    pub attitude_lead_1: f64,
    /// Inner-loop second lead T_θ2e / T_φ2e, s.
    pub attitude_lead_2: f64,
    /// Inner-loop delay τ_θe / τ_φe, s.
    pub attitude_delay: f64,
    /// Feedforward gain K_θt / K_φt.
    pub feedforward_gain: f64,
    /// Feedforward double lag T_θt / T_φt, s.
    pub feedforward_lag: f64,
    /// Feedforward delay τ_θt / τ_φt, s.
    pub feedforward_delay: f64,
}

/// Neuromuscular dynamics (19): `ω² / (s² + 2ζωs + ω²)`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NeuromuscularParameters {
    /// ω_nms, rad/s.
    pub omega: f64,
    /// ζ_nms.
    pub zeta: f64,
}

/// All pilot parameters. `Default` is Table 4 with K_ue = −0.008 (the first printed "K_ve") and
/// K_ve = +0.008, targets zero (hover), and the paper's transfer functions for the feedforward
/// inverse. A synthetic pilot perturbs these.
///
/// **One deliberate deviation:** the longitudinal outer-loop lag T_u2e is 0.3 s, not the printed
/// 0.15 s. The text places this lag at "the zeros at 3.7 rad/s" of (22) (1/3.7 ≈ 0.27 s ≈ 0.3 s),
/// and with 0.15 s the longitudinal outer loop is unstable (Nyquist: 2 closed-loop RHP poles,
/// phase margin −12°, see `pilot::loop_analysis`), so the printed value cannot be the one the
/// paper's pilot model ran with.
#[derive(Debug, Clone, PartialEq)]
pub struct PilotParameters {
    /// Height loop (collective): K_ze 1.67, T_ze 3.0 s, τ_ze 0.25 s.
    pub height: PositionLoopParameters,
    /// Heading loop (pedals): K_ψe 3.3, T_ψe 0.9 s, τ_ψe 0.25 s.
    pub heading: PositionLoopParameters,
    /// Longitudinal/pitch (cyclic pitch): K_ue −0.008, T_u1e 4, T_u2e 0.3 (printed 0.15, see
    /// above); K_θe 3.3, T_θ1e 1.35,
    /// T_θ2e 5.0, τ_θe 0.25; K_θt 1.0, T_θt 0.2, τ_θt 0.1.
    pub longitudinal: AttitudeLoopParameters,
    /// Lateral/roll (cyclic roll): K_ve 0.008, T_v1e 4, T_v2e 0.3; K_φe 2.5, T_φ1e 0.55,
    /// T_φ2e 5.0, τ_φe 0.25; K_φt 1.0, T_φt 0.2, τ_φt 0.1.
    pub lateral: AttitudeLoopParameters,
    /// ω_nms 12.5 rad/s, ζ_nms 0.3.
    pub neuromuscular: NeuromuscularParameters,
    /// Height target, m (up). Default 0.
    pub height_target: f64,
    /// Heading target, rad. Default 0.
    pub heading_target: f64,
    /// Helicopter transfer functions the pilot has internalised: the feedforward (26) inverts
    /// `pitch_from_cyclic` / `roll_from_cyclic`, and the loop analysis closes the loops around
    /// them. Default: the paper's (17)–(24) and the lateral stand-in.
    pub plant: OnAxisTransferFunctions,
}

impl Default for PilotParameters {
    fn default() -> Self {
        Self {
            height: PositionLoopParameters {
                gain: 1.67,
                lead: 3.0,
                delay: 0.25,
            },
            heading: PositionLoopParameters {
                gain: 3.3,
                lead: 0.9,
                delay: 0.25,
            },
            longitudinal: AttitudeLoopParameters {
                velocity_gain: -0.008,
                velocity_lead: 4.0,
                velocity_lag: 0.3,
                attitude_gain: 3.3,
                attitude_lead_1: 1.35,
                attitude_lead_2: 5.0,
                attitude_delay: 0.25,
                feedforward_gain: 1.0,
                feedforward_lag: 0.2,
                feedforward_delay: 0.1,
            },
            lateral: AttitudeLoopParameters {
                velocity_gain: 0.008,
                velocity_lead: 4.0,
                velocity_lag: 0.3,
                attitude_gain: 2.5,
                attitude_lead_1: 0.55,
                attitude_lead_2: 5.0,
                attitude_delay: 0.25,
                feedforward_gain: 1.0,
                feedforward_lag: 0.2,
                feedforward_delay: 0.1,
            },
            neuromuscular: NeuromuscularParameters {
                omega: 12.5,
                zeta: 0.3,
            },
            height_target: 0.0,
            heading_target: 0.0,
            plant: OnAxisTransferFunctions::default(),
        }
    }
}
