//! The reference the vehicle node sends the MPMCA each vehicle cycle.

/// Most prediction steps one datagram can carry: (65507 − 92) / 48, the UDP/IPv4 payload limit.
pub const MAX_HORIZON: usize = 1362;

/// Largest vehicle time a frame or pull may carry, s (`time` in `[0, this]`): 10^6 s, well
/// past the longest session (24 h).
pub const REFERENCE_TIME_MAX_S: f64 = 1e6;
/// Prediction step range, s (`dt` in `[min, max]`; 12 ms in the paper configuration).
pub const REFERENCE_DT_MIN_S: f64 = 1e-4;
/// See [`REFERENCE_DT_MIN_S`].
pub const REFERENCE_DT_MAX_S: f64 = 1.0;
/// Largest magnitude of any ŷ or ŷp entry (m/s² for specific force, rad/s for rates): 1000,
/// a hundred g, far beyond any vehicle a simulator cues.
pub const REFERENCE_VALUE_MAX: f64 = 1e3;

/// Current reference ŷ(t) and its prediction ŷp (DESIGN.md section 5, paper eq. (7)); each row
/// is [fx, fy, fz, ωx, ωy, ωz]: specific force in m/s² (paper eq. (6), at rest [0, 0, +9.81])
/// and angular rate in rad/s, both in the head frame H.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Sequence number the sender stamped (strictly increasing per session). Ignored by the
    /// encoder, which stamps its own.
    pub sequence: u64,
    /// Vehicle simulation time of `current`, s.
    pub time: f64,
    /// Prediction step, s (> 0); row k of `prediction` is ŷ at `time + (k + 1) × dt`.
    pub dt: f64,
    /// ŷ(t).
    pub current: [f64; 6],
    /// ŷp, at most [`MAX_HORIZON`] rows (N = 409 in the paper configuration).
    pub prediction: Vec<[f64; 6]>,
}

impl Reference {
    /// An empty reference with room for `horizon` prediction rows (capped at
    /// [`MAX_HORIZON`]); decoding into it never reallocates up to that size.
    pub fn with_capacity(horizon: usize) -> Self {
        Self {
            sequence: 0,
            time: 0.0,
            dt: 0.012,
            current: [0.0, 0.0, 9.81, 0.0, 0.0, 0.0],
            prediction: Vec::with_capacity(horizon.min(MAX_HORIZON)),
        }
    }
}
