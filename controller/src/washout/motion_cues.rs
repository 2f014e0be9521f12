//! The CWA's cue generator: scaling, the washout filters (30)–(32) and tilt coordination,
//! turning the reference ŷ into a desired head motion about the neutral head frame H₀.

use super::cwa_settings::CwaSettings;
use super::tilt_coordination::{TiltCoordination, GRAVITY};
use super::washout_filters::{RotationalWashout, TranslationalWashout};

/// Desired head motion relative to the neutral head frame H₀ (x forward, y right, z down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadMotion {
    /// Head-point displacement in H₀, m.
    pub position: [f64; 3],
    /// Its velocity, m/s.
    pub velocity: [f64; 3],
    /// Its acceleration, m/s².
    pub acceleration: [f64; 3],
    /// Attitude [roll φ, pitch θ, yaw ψ] about H₀ (ZYX), rad: washed-out rates plus tilt.
    pub angles: [f64; 3],
    /// Attitude rates (small-angle body rates), rad/s.
    pub rates: [f64; 3],
}

/// Scaling, washout filters and tilt coordination of appendix A.
#[derive(Debug, Clone)]
pub struct MotionCues {
    force_scale: f64,
    rate_scale: f64,
    translational: TranslationalWashout,
    rotational: RotationalWashout,
    tilt: TiltCoordination,
}

impl MotionCues {
    /// At rest, stepping every `dt` s.
    pub fn new(settings: &CwaSettings, dt: f64) -> Self {
        Self {
            force_scale: settings.force_scale,
            rate_scale: settings.rate_scale,
            translational: TranslationalWashout::new(dt),
            rotational: RotationalWashout::new(dt),
            tilt: TiltCoordination::new(dt, settings.tilt_rate_max, settings.tilt_angle_max),
        }
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.translational.reset();
        self.rotational.reset();
        self.tilt.reset();
    }

    /// One step with the reference ŷ = [fx, fy, fz, ωx, ωy, ωz] (H; m/s², rad/s). The
    /// specific force enters as its deviation from rest [0, 0, g], scaled; the rates scaled.
    pub fn step(&mut self, reference: &[f64; 6]) -> HeadMotion {
        let k = self.force_scale;
        let u = [
            k * reference[0],
            k * reference[1],
            k * (reference[2] - GRAVITY),
        ];
        let t = self.translational.step(&u);
        let kw = self.rate_scale;
        let r = self
            .rotational
            .step(&[kw * reference[3], kw * reference[4], kw * reference[5]]);
        let tilt = self
            .tilt
            .step([t[0].specific_force_low_pass, t[1].specific_force_low_pass]);
        HeadMotion {
            position: std::array::from_fn(|i| t[i].position),
            velocity: std::array::from_fn(|i| t[i].velocity),
            acceleration: std::array::from_fn(|i| t[i].acceleration),
            angles: [
                r[0].angle + tilt.angles[0],
                r[1].angle + tilt.angles[1],
                r[2].angle,
            ],
            rates: [
                r[0].rate + tilt.rates[0],
                r[1].rate + tilt.rates[1],
                r[2].rate,
            ],
        }
    }
}
