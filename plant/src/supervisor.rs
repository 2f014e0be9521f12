//! The safety supervisor and reference generator: turns the stream of per-cycle set-points into
//! the per-step servo reference, and guarantees that the reference never leaves the axis limits.
//!
//! - Every arriving set-point is checked *before* it enters the delay line: the whole Hermite
//!   segment it completes is sampled at every physics step and must be finite, inside the
//!   position range, within the velocity and acceleration limits, and **stoppable**: at every
//!   sample, braking at the braking deceleration a_b must end before the position limit it moves
//!   toward (v² ≤ 2 a_b d). A violation starts a controlled stop at once (a transport delay
//!   before the offending motion would have been executed).
//! - A missing set-point is replaced by constant-velocity extrapolation of the previous one (and
//!   checked the same way); more than `missing_cycles_max` in a row start a controlled stop.
//! - A controlled stop brakes each axis independently at a_b toward rest. Since every reference
//!   sample was stoppable, no position limit is crossed; speeds only fall, accelerations are
//!   ±a_b ≤ a_max.

use models::cms::{AxisLimits, N_AXES};
use serde::{Deserialize, Serialize};

use crate::command::AxisCommand;
use crate::delay_line::{DelayLine, Knot};
use crate::error::PlantError;
use crate::hermite::{hermite, AxisState};
use crate::status::StopReason;

/// Safety settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SafetyConfig {
    /// Deceleration of a controlled stop as a fraction of each axis' acceleration limit, in
    /// (0, 1]. Default 0.9 (leaves room for servo tracking error at the limit).
    pub braking_fraction: f64,
    /// Consecutive cycles without a command tolerated before a controlled stop. Default 3.
    pub missing_cycles_max: u32,
    /// Relative slack on the velocity and acceleration limits when checking commands (absorbs
    /// rounding in a planner that plans exactly at the limit). Default 1e-6.
    pub limit_tolerance: f64,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        SafetyConfig {
            braking_fraction: 0.9,
            missing_cycles_max: 3,
            limit_tolerance: 1e-6,
        }
    }
}

impl SafetyConfig {
    pub(crate) fn validate(&self) -> Result<(), PlantError> {
        if !(self.braking_fraction > 0.0 && self.braking_fraction <= 1.0) {
            return Err(PlantError::Config {
                field: "safety.braking_fraction".into(),
                message: format!("must be in (0, 1], got {}", self.braking_fraction),
            });
        }
        if !(self.limit_tolerance >= 0.0 && self.limit_tolerance < 0.01) {
            return Err(PlantError::Config {
                field: "safety.limit_tolerance".into(),
                message: format!("must be in [0, 0.01), got {}", self.limit_tolerance),
            });
        }
        Ok(())
    }
}

/// What the reference generator is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mode {
    Following,
    Braking,
    AtRest,
}

/// The reference generator with its checks.
#[derive(Debug, Clone)]
pub(crate) struct Supervisor {
    limits: AxisLimits,
    config: SafetyConfig,
    dt: f64,
    steps_per_cycle: usize,
    line: DelayLine,
    /// Steps done so far (the reference last produced is for step `step`).
    step: i64,
    reference: [AxisState; N_AXES],
    mode: Mode,
    missing_in_a_row: u32,
    braking: [f64; N_AXES],
}

impl Supervisor {
    /// Starts at rest at `initial` (checked by the caller to be inside the position limits).
    pub(crate) fn new(
        limits: AxisLimits,
        config: SafetyConfig,
        dt: f64,
        steps_per_cycle: usize,
        delay_steps: usize,
        initial: [f64; N_AXES],
    ) -> Supervisor {
        let knot = Knot {
            position: initial,
            velocity: [0.0; N_AXES],
        };
        let braking = std::array::from_fn(|i| config.braking_fraction * limits.acceleration_max[i]);
        Supervisor {
            limits,
            config,
            dt,
            steps_per_cycle,
            line: DelayLine::new(knot, steps_per_cycle, delay_steps),
            step: 0,
            reference: std::array::from_fn(|i| AxisState {
                position: initial[i],
                velocity: 0.0,
                acceleration: 0.0,
            }),
            mode: Mode::Following,
            missing_in_a_row: 0,
            braking,
        }
    }

    pub(crate) fn mode(&self) -> Mode {
        self.mode
    }

    /// The reference for the current step (after [`Self::advance`]).
    pub(crate) fn reference(&self) -> &[AxisState; N_AXES] {
        &self.reference
    }

    /// The axis positions the reference generator follows now (m, rad; absolute, axis order
    /// [rail, A1..A6, cabin]): while following, the newest knot (the set-point accepted this
    /// cycle, or its constant-velocity extrapolation when the command was missing), i.e. the
    /// position the servo reaches one transport delay later; during a stop, the braking
    /// reference of the current step.
    pub(crate) fn setpoint_position(&self) -> [f64; N_AXES] {
        match self.mode {
            Mode::Following => self.line.last().position,
            Mode::Braking | Mode::AtRest => std::array::from_fn(|i| self.reference[i].position),
        }
    }

    /// Braking deceleration of every axis (a_b, > 0).
    pub(crate) fn braking_deceleration(&self) -> &[f64; N_AXES] {
        &self.braking
    }

    /// Accepts this cycle's set-point (or its absence). On success the knot is queued and
    /// returned; on a violation nothing is queued and the reason is returned (the caller starts
    /// the stop).
    pub(crate) fn accept(&mut self, command: Option<&AxisCommand>) -> Result<Knot, StopReason> {
        let last = *self.line.last();
        let knot = match command {
            Some(c) => {
                self.missing_in_a_row = 0;
                for i in 0..N_AXES {
                    if !(c.position[i].is_finite() && c.velocity[i].is_finite()) {
                        return Err(StopReason::NonFiniteCommand { axis: i });
                    }
                }
                Knot {
                    position: std::array::from_fn(|i| c.position[i]),
                    velocity: std::array::from_fn(|i| c.velocity[i]),
                }
            }
            None => {
                self.missing_in_a_row += 1;
                if self.missing_in_a_row > self.config.missing_cycles_max {
                    return Err(StopReason::MissingCommands {
                        count: self.missing_in_a_row,
                    });
                }
                let t = self.steps_per_cycle as f64 * self.dt;
                Knot {
                    position: std::array::from_fn(|i| last.position[i] + t * last.velocity[i]),
                    velocity: last.velocity,
                }
            }
        };
        self.check_segment(&last, &knot)?;
        self.line.push(knot);
        Ok(knot)
    }

    /// Checks every physics-step sample of the segment from `a` to `b`.
    fn check_segment(&self, a: &Knot, b: &Knot) -> Result<(), StopReason> {
        let duration = self.steps_per_cycle as f64 * self.dt;
        let tol = 1.0 + self.config.limit_tolerance;
        for i in 0..N_AXES {
            let (pmin, pmax) = (self.limits.position_min[i], self.limits.position_max[i]);
            let vmax = self.limits.velocity_max[i];
            let amax = self.limits.acceleration_max[i];
            for k in 1..=self.steps_per_cycle {
                let s = hermite(
                    a.position[i],
                    a.velocity[i],
                    b.position[i],
                    b.velocity[i],
                    duration,
                    k as f64 * self.dt,
                );
                if !(s.position >= pmin && s.position <= pmax) {
                    return Err(StopReason::PositionLimit {
                        axis: i,
                        value: s.position,
                        min: pmin,
                        max: pmax,
                    });
                }
                if s.velocity.abs() > vmax * tol {
                    return Err(StopReason::VelocityLimit {
                        axis: i,
                        value: s.velocity,
                        limit: vmax,
                    });
                }
                if s.acceleration.abs() > amax * tol {
                    return Err(StopReason::AccelerationLimit {
                        axis: i,
                        value: s.acceleration,
                        limit: amax,
                    });
                }
                let distance = if s.velocity > 0.0 {
                    pmax - s.position
                } else {
                    s.position - pmin
                };
                if s.velocity * s.velocity > 2.0 * self.braking[i] * distance * tol {
                    return Err(StopReason::NotStoppable {
                        axis: i,
                        velocity: s.velocity,
                        distance,
                    });
                }
            }
        }
        Ok(())
    }

    /// Switches to braking (idempotent).
    pub(crate) fn start_stop(&mut self) {
        if self.mode == Mode::Following {
            self.mode = Mode::Braking;
        }
    }

    /// Produces the reference for the next physics step.
    pub(crate) fn advance(&mut self) {
        self.step += 1;
        match self.mode {
            Mode::Following => {
                let duration = self.steps_per_cycle as f64 * self.dt;
                let dt = self.dt;
                match self.line.segment(self.step) {
                    Some((a, b, since)) => {
                        let t = since as f64 * dt;
                        for i in 0..N_AXES {
                            self.reference[i] = hermite(
                                a.position[i],
                                a.velocity[i],
                                b.position[i],
                                b.velocity[i],
                                duration,
                                t,
                            );
                        }
                    }
                    None => {
                        // Before the first delayed knot: hold the initial rest state.
                        for r in self.reference.iter_mut() {
                            r.velocity = 0.0;
                            r.acceleration = 0.0;
                        }
                    }
                }
            }
            Mode::Braking => {
                let dt = self.dt;
                let mut moving = false;
                for (r, &ab) in self.reference.iter_mut().zip(self.braking.iter()) {
                    let v = r.velocity;
                    if v == 0.0 {
                        r.acceleration = 0.0;
                        continue;
                    }
                    // Constant deceleration; the last step ends exactly at rest.
                    let a = if v.abs() <= ab * dt {
                        -v / dt
                    } else {
                        -ab * v.signum()
                    };
                    r.position += v * dt + 0.5 * a * dt * dt;
                    r.velocity = if v.abs() <= ab * dt { 0.0 } else { v + a * dt };
                    r.acceleration = a;
                    moving |= r.velocity != 0.0;
                }
                if !moving {
                    self.mode = Mode::AtRest;
                }
            }
            Mode::AtRest => {
                for r in self.reference.iter_mut() {
                    r.velocity = 0.0;
                    r.acceleration = 0.0;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use models::cms::{AxisVector, Cms};

    fn supervisor() -> (Supervisor, [f64; N_AXES]) {
        let cms = Cms::default_fixture();
        let q0: [f64; N_AXES] = std::array::from_fn(|i| cms.neutral()[i]);
        (
            Supervisor::new(*cms.limits(), SafetyConfig::default(), 1e-3, 12, 48, q0),
            q0,
        )
    }

    #[test]
    fn a_jump_is_rejected_as_too_fast() {
        // 0.1 m in one 12 ms cycle needs ~8 m/s: above the rail's 1.47 m/s (DESIGN.md table).
        let (mut s, q0) = supervisor();
        let mut p = AxisVector::from(q0);
        p[0] += 0.1;
        let r = s.accept(Some(&AxisCommand::hold(p))).unwrap_err();
        assert!(
            matches!(
                r,
                StopReason::VelocityLimit { axis: 0, .. }
                    | StopReason::AccelerationLimit { axis: 0, .. }
            ),
            "{r:?}"
        );
    }

    #[test]
    fn the_setpoint_is_the_newest_knot_including_its_extrapolation() {
        // Rail from rest at 0.5 m/s² for one 12 ms cycle, then a missing command: the
        // set-point is the constant-velocity extrapolation p1 + T·v1 (module doc), with
        // p1 = q0 + a·T²/2, v1 = a·T.
        let (mut s, q0) = supervisor();
        let (t, a) = (0.012, 0.5);
        assert_eq!(s.setpoint_position(), q0);
        let mut c = AxisCommand::hold(AxisVector::from(q0));
        c.position[0] = q0[0] + 0.5 * a * t * t;
        c.velocity[0] = a * t;
        s.accept(Some(&c)).unwrap();
        assert_eq!(s.setpoint_position()[0], c.position[0]);
        s.accept(None).unwrap();
        assert_eq!(s.setpoint_position()[0], c.position[0] + t * c.velocity[0]);
        assert_eq!(s.setpoint_position()[1..], q0[1..]);
    }

    #[test]
    fn braking_ends_at_rest_within_limits() {
        // Ramp the cabin axis up at 0.9 rad/s² (below its 0.98 limit), then stop: the reference
        // must reach rest with |a| ≤ a_b = 0.882 and never pass its 2.1 rad upper limit.
        let (mut s, q0) = supervisor();
        let t = 0.012;
        let a = 0.9;
        let (mut p, mut v) = (q0[7], 0.0);
        for _ in 0..15 {
            let p1 = p + v * t + 0.5 * a * t * t;
            let v1 = v + a * t;
            let mut c = AxisCommand::hold(AxisVector::from(q0));
            c.position[7] = p1;
            c.velocity[7] = v1;
            s.accept(Some(&c)).unwrap();
            for _ in 0..12 {
                s.advance();
            }
            p = p1;
            v = v1;
        }
        s.start_stop();
        let mut max_a = 0.0f64;
        for _ in 0..2000 {
            s.advance();
            max_a = max_a.max(s.reference()[7].acceleration.abs());
            assert!(s.reference()[7].position <= 2.1);
        }
        assert_eq!(s.mode(), Mode::AtRest);
        assert_eq!(s.reference()[7].velocity, 0.0);
        assert!(max_a <= 0.9 * 0.98 + 1e-12, "{max_a}");
    }
}
