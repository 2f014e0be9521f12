//! The classic washout algorithm as a controller: cue generator, Cartesian task-priority law,
//! velocity-vector saturation, and integration into axis set-points.

use models::cms::{AxisVector, Cms, OutputVector, N_AXES};
use nalgebra::{Isometry3, Rotation3, Vector3};

use super::cartesian_control_law::{task_priority_velocity, HeadDemand, TaskGains};
use super::cwa_settings::CwaSettings;
use super::motion_cues::{HeadMotion, MotionCues};
use super::velocity_saturation::saturate_velocity;

/// Axis set-points of one cycle: [rail (m), A1 … A6 (rad), cabin (rad)] and derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisSetpoint {
    /// Position, m / rad.
    pub position: AxisVector,
    /// Velocity, m/s / rad/s.
    pub velocity: AxisVector,
    /// Acceleration over the cycle, m/s² / rad/s².
    pub acceleration: AxisVector,
}

/// Everything one CWA cycle produces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CwaStep {
    /// Set-points at the end of the cycle (within every axis limit).
    pub setpoint: AxisSetpoint,
    /// Expected output y^cwa = y(q, q̇, q̈) of the set-points (eq. 6, H; m/s², rad/s).
    pub expected: OutputVector,
    /// The cue generator's desired head motion about H₀.
    pub demand: HeadMotion,
    /// Velocity-vector scale σ of the saturation (1 = unsaturated).
    pub saturation_scale: f64,
    /// Norm of the head orientation error before this cycle's command, rad.
    pub orientation_error: f64,
    /// Norm of the head position error before this cycle's command, m.
    pub position_error: f64,
}

/// Invalid CWA construction.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CwaError {
    /// A settings field is out of range.
    #[error("CWA setting `{field}`: {message}")]
    Setting {
        /// Field name in `CwaSettings`.
        field: &'static str,
        /// Why.
        message: String,
    },
    /// The cycle time is not finite and positive.
    #[error("CWA cycle time must be finite and > 0 s, got {0}")]
    CycleTime(f64),
}

/// The classic washout algorithm of appendix A, stepping at the control cycle.
#[derive(Debug, Clone)]
pub struct Cwa {
    cms: Cms,
    dt: f64,
    gains: TaskGains,
    cues: MotionCues,
    neutral: AxisVector,
    head_neutral: Isometry3<f64>,
    q: AxisVector,
    qd: AxisVector,
    fallbacks: u64,
}

impl Cwa {
    /// A CWA at the neutral pose x̂ at rest, stepping every `dt` s (the control cycle, 0.012).
    pub fn new(cms: Cms, settings: &CwaSettings, dt: f64) -> Result<Cwa, CwaError> {
        settings
            .validate()
            .map_err(|(field, message)| CwaError::Setting { field, message })?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CwaError::CycleTime(dt));
        }
        let neutral = cms.neutral();
        let head_neutral = cms.head_pose(&neutral);
        Ok(Cwa {
            gains: TaskGains {
                orientation: settings.orientation_gain,
                position: settings.position_gain,
                damping: settings.damping,
                null_space: settings.null_space_gain,
            },
            cues: MotionCues::new(settings, dt),
            cms,
            dt,
            neutral,
            head_neutral,
            q: neutral,
            qd: AxisVector::zeros(),
            fallbacks: 0,
        })
    }

    /// Back to the neutral pose at rest, filters at rest.
    pub fn reset(&mut self) {
        self.cues.reset();
        self.q = self.neutral;
        self.qd = AxisVector::zeros();
        self.fallbacks = 0;
    }

    /// Commanded axis position and velocity now.
    pub fn state(&self) -> (AxisVector, AxisVector) {
        (self.q, self.qd)
    }

    /// Cycles so far in which no single velocity scale fitted the limits.
    pub fn saturation_fallbacks(&self) -> u64 {
        self.fallbacks
    }

    /// The desired head pose in W for a head motion about H₀.
    fn head_demand(&self, m: &HeadMotion) -> HeadDemand {
        let r0 = self.head_neutral.rotation.to_rotation_matrix();
        let rel = Rotation3::from_euler_angles(m.angles[0], m.angles[1], m.angles[2]);
        let rotation = r0 * rel;
        HeadDemand {
            position: self.head_neutral.translation.vector + r0 * Vector3::from(m.position),
            velocity: r0 * Vector3::from(m.velocity),
            rotation,
            angular_velocity: rotation * Vector3::from(m.rates),
        }
    }

    /// One control cycle on the reference ŷ = [fx, fy, fz, ωx, ωy, ωz] (H; m/s², rad/s).
    pub fn step(&mut self, reference: &[f64; 6]) -> CwaStep {
        let demand = self.cues.step(reference);
        let head = self.head_demand(&demand);
        let (desired, e_o, e_p) =
            task_priority_velocity(&self.cms, &self.q, &self.neutral, &head, &self.gains);
        let limits = self.cms.limits();
        let sat = saturate_velocity(&desired, &self.q, &self.qd, limits, self.dt);
        if sat.per_axis_fallback {
            self.fallbacks += 1;
        }
        let qd_new = sat.velocity;
        let mut qdd = (qd_new - self.qd) / self.dt;
        let mut q_new = self.q + (self.qd + qd_new) * (0.5 * self.dt);
        // Position safety net (the braking bound keeps this inactive in normal operation).
        let mut qd_out = qd_new;
        for i in 0..N_AXES {
            let (lo, hi) = (limits.position_min[i], limits.position_max[i]);
            if q_new[i] > hi || q_new[i] < lo {
                q_new[i] = q_new[i].clamp(lo, hi);
                qd_out[i] = 0.0;
                qdd[i] = qdd[i].clamp(-limits.acceleration_max[i], limits.acceleration_max[i]);
            }
        }
        self.q = q_new;
        self.qd = qd_out;
        let expected = self.cms.output(&self.q, &self.qd, &qdd);
        CwaStep {
            setpoint: AxisSetpoint {
                position: self.q,
                velocity: self.qd,
                acceleration: qdd,
            },
            expected,
            demand,
            saturation_scale: sat.scale,
            orientation_error: e_o.norm(),
            position_error: e_p.norm(),
        }
    }
}
