//! The last guard before a set-point leaves the controller: axis limits, the braking
//! ("stoppability") condition q̇² ≤ 2·a_max·(distance to the limit), and the braking plan.

use serde::Serialize;

use crate::config::AxisLimits;
use crate::dims::*;
use crate::qp::BrakeRow;

/// The set-point of one cycle: the state reached after one step and the acceleration applied
/// during it (SI, axis order rail, A1..A6, cabin).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AxisSetpoint {
    /// Axis positions at the end of the step (m, rad).
    pub position: [f64; N_AXES],
    /// Axis velocities at the end of the step (m/s, rad/s).
    pub velocity: [f64; N_AXES],
    /// Axis accelerations during the step (m/s², rad/s²).
    pub acceleration: [f64; N_AXES],
}

/// Limits used by the filter, in the units of [`AxisLimits`].
#[derive(Clone, Debug, PartialEq)]
pub struct SafetyFilter {
    position_min: AxisVector,
    position_max: AxisVector,
    velocity_max: AxisVector,
    acceleration_max: AxisVector,
    /// Preferred braking deceleration as a fraction of the limit (headroom for the servo).
    braking_fraction: f64,
}

impl SafetyFilter {
    /// The filter for `limits` (braking plans decelerate at the full limit).
    pub fn new(limits: &AxisLimits) -> Self {
        Self {
            position_min: AxisVector::from_column_slice(&limits.position_min),
            position_max: AxisVector::from_column_slice(&limits.position_max),
            velocity_max: AxisVector::from_column_slice(&limits.velocity_max),
            acceleration_max: AxisVector::from_column_slice(&limits.acceleration_max),
            braking_fraction: 1.0,
        }
    }

    /// Braking plans decelerate at `fraction`·a_max (the braking constraint's a_b, e.g. 0.9)
    /// whenever that still stops the axis before its limit, and at up to a_max otherwise, so a
    /// braking plan leaves the servo headroom below the plant's acceleration supervision.
    pub fn with_braking_fraction(mut self, fraction: f64) -> Self {
        self.braking_fraction = fraction.clamp(f64::MIN_POSITIVE, 1.0);
        self
    }

    /// Braking acceleration: each axis decelerates towards rest at the braking fraction of its
    /// limit, or more (up to the limit) when that is needed to stop before the position limit
    /// it moves to (v²/(2d)), reaching rest exactly within a step when it can (exact for the
    /// double integrator).
    pub fn braking_acceleration(&self, q: &AxisVector, v: &AxisVector, dt: f64) -> AxisVector {
        self.braking_at(q, v, dt, self.braking_fraction)
    }

    /// [`Self::braking_acceleration`] with the preferred fraction given.
    fn braking_at(&self, q: &AxisVector, v: &AxisVector, dt: f64, fraction: f64) -> AxisVector {
        AxisVector::from_fn(|i, _| {
            let amax = self.acceleration_max[i];
            let needed = self.needed_deceleration(i, q[i], v[i], dt);
            let a = (fraction * amax).max(needed).min(amax).min(v[i].abs() / dt);
            -v[i].signum() * a
        })
    }

    /// The deceleration axis `i` at (q, v) needs to stop before the limit it moves to (a_max
    /// when it cannot; 0 without a position limit).
    fn needed_deceleration(&self, i: usize, q: f64, v: f64, dt: f64) -> f64 {
        let distance = if v > 0.0 {
            self.position_max[i] - q
        } else {
            q - self.position_min[i]
        };
        // The discrete double integrator at constant deceleration travels about half a
        // step's distance more than the continuous stop.
        let room = distance - 0.5 * v.abs() * dt;
        if room.is_finite() && room > 0.0 {
            v * v / (2.0 * room)
        } else if room.is_finite() {
            self.acceleration_max[i]
        } else {
            0.0
        }
    }

    /// Jerk-limited braking: each axis's acceleration moves from `a_prev` (the step before)
    /// by at most a_max·dt/`ramp` per step towards the braking curve −sign(v)·√(2·j·|v|),
    /// j = a_max/`ramp` (the deceleration from which easing off at j ends exactly at rest),
    /// capped at the braking fraction of a_max. An axis that needs at least that fraction to
    /// stop before its position limit gets what it needs at once (as in
    /// [`Self::braking_acceleration`]); short of that the ramp may plan past the limit, and
    /// [`Self::filter`] brakes the applied step at the full limit when the next state could
    /// not stop otherwise. Otherwise the jerk limit holds even where it carries an axis a
    /// little past rest (the curve then brings it back), and an axis that can reach rest
    /// within one jerk step is brought there exactly.
    pub fn braking_ramped(
        &self,
        q: &AxisVector,
        v: &AxisVector,
        a_prev: &AxisVector,
        dt: f64,
        ramp: f64,
    ) -> AxisVector {
        AxisVector::from_fn(|i, _| {
            let amax = self.acceleration_max[i];
            let jerk = amax / ramp;
            let change = jerk * dt;
            let (vi, ap) = (v[i], a_prev[i]);
            // Rest within one step at no more than one jerk step from a_prev.
            let to_rest = -vi / dt;
            if (to_rest - ap).abs() <= change {
                return to_rest;
            }
            let curve = -vi.signum()
                * (2.0 * jerk * vi.abs())
                    .sqrt()
                    .min(self.braking_fraction * amax);
            let mut a = curve.clamp(ap - change, ap + change).clamp(-amax, amax);
            // Emergency: the unramped plan would brake harder than its fraction of a_max.
            let needed = self.needed_deceleration(i, q[i], vi, dt);
            let emergency = needed >= self.braking_fraction * amax;
            if emergency {
                let needed = needed.min(amax);
                if vi > 0.0 {
                    a = a.min(-needed).max(to_rest);
                } else if vi < 0.0 {
                    a = a.max(needed).min(to_rest);
                }
            }
            a
        })
    }

    /// `a` changed as little as needed for the next state of the exact double integrator,
    /// (q + v·dt + ½a·dt², v + a·dt), to satisfy every braking row `rows` (the QP's chords of
    /// the braking set at a_b, `QpBuilder::brake_rows`), within ±a_max. A ramped braking plan
    /// passes through this so the state it reaches stays where the next QP is feasible; where
    /// no acceleration within the limit satisfies a row the limit towards it is kept.
    pub fn inside_brake_rows(
        &self,
        rows: &[BrakeRow],
        q: &AxisVector,
        v: &AxisVector,
        a: &AxisVector,
        dt: f64,
    ) -> AxisVector {
        let mut out = *a;
        for row in rows {
            let i = row.axis;
            // row·(q', v') ≤ upper, linear in a: gain·a ≤ room.
            let gain = row.coef_q * 0.5 * dt * dt + row.coef_v * dt;
            let room = row.upper - row.coef_q * (q[i] + v[i] * dt) - row.coef_v * v[i];
            if gain > 0.0 {
                out[i] = out[i].min(room / gain);
            } else if gain < 0.0 {
                out[i] = out[i].max(room / gain);
            }
        }
        AxisVector::from_fn(|i, _| {
            let amax = self.acceleration_max[i];
            out[i].clamp(-amax, amax)
        })
    }

    /// Worst violation over axes of the position, velocity and braking conditions at (q, v):
    /// ≤ 0 when every axis is inside its limits and can stop inside them at a_max.
    /// Braking term: v² − 2·a_max·(limit − q), in m²/s² (rad²/s²), for the limit v points to.
    pub fn violation(&self, q: &AxisVector, v: &AxisVector) -> f64 {
        let mut worst = f64::NEG_INFINITY;
        for i in 0..N_AXES {
            worst = worst.max(v[i].abs() - self.velocity_max[i]);
            if self.position_max[i].is_finite() {
                worst = worst
                    .max(q[i] - self.position_max[i])
                    .max(self.position_min[i] - q[i]);
                let a2 = 2.0 * self.acceleration_max[i];
                let brake = if v[i] > 0.0 {
                    v[i] * v[i] - a2 * (self.position_max[i] - q[i])
                } else {
                    v[i] * v[i] - a2 * (q[i] - self.position_min[i])
                };
                worst = worst.max(brake);
            }
        }
        if worst.is_nan() {
            f64::INFINITY
        } else {
            worst
        }
    }

    /// Turns a proposed acceleration `u` from state (q0, v0) into a safe set-point: clamps each
    /// axis into the interval keeping acceleration, velocity and position limits after one step
    /// of `dt`; an axis whose interval is empty, whose value is not finite, or whose next state
    /// could not stop at a_max gets the braking acceleration. Returns the set-point and the
    /// number of axes changed by more than 1e-9·a_max.
    pub fn filter(
        &self,
        q0: &AxisVector,
        v0: &AxisVector,
        u: &AxisVector,
        dt: f64,
    ) -> (AxisSetpoint, usize) {
        // The last guard brakes at the full limit.
        let brake = self.braking_at(q0, v0, dt, 1.0);
        let mut out = AxisSetpoint {
            position: [0.0; N_AXES],
            velocity: [0.0; N_AXES],
            acceleration: [0.0; N_AXES],
        };
        let mut changed = 0;
        for i in 0..N_AXES {
            let amax = self.acceleration_max[i];
            let vmax = self.velocity_max[i];
            let mut lo = (-amax).max((-vmax - v0[i]) / dt);
            let mut hi = amax.min((vmax - v0[i]) / dt);
            let (pmin, pmax) = (self.position_min[i], self.position_max[i]);
            if pmax.is_finite() {
                let drift = q0[i] + v0[i] * dt;
                hi = hi.min(2.0 * (pmax - drift) / (dt * dt));
                lo = lo.max(2.0 * (pmin - drift) / (dt * dt));
                // When the end-of-step bound forces the axis to turn back within the step, the
                // turning point q0 + v0²/(2|a|) lies between the two set-points and must stay
                // inside too (the plant checks the whole segment, not only the knots):
                // |a| ≥ v0²/(2·distance). Without a reversal the extreme is the end point.
                let reverse = -v0[i] / dt;
                if v0[i] > 0.0 && hi < reverse {
                    hi = hi.min(-v0[i] * v0[i] / (2.0 * (pmax - q0[i])));
                } else if v0[i] < 0.0 && lo > reverse {
                    lo = lo.max(v0[i] * v0[i] / (2.0 * (q0[i] - pmin)));
                }
            }
            let mut a = if u[i].is_finite() && lo <= hi {
                u[i].clamp(lo, hi)
            } else {
                brake[i]
            };
            let step = |a: f64| (q0[i] + v0[i] * dt + 0.5 * a * dt * dt, v0[i] + a * dt);
            let (mut q1, mut v1) = step(a);
            if pmax.is_finite() {
                let d = if v1 > 0.0 { pmax - q1 } else { q1 - pmin };
                if v1 * v1 > 2.0 * amax * d {
                    a = brake[i];
                    (q1, v1) = step(a);
                }
            }
            if (a - u[i]).abs() > 1e-9 * amax || !u[i].is_finite() {
                changed += 1;
            }
            if pmax.is_finite() {
                // A set-point on its limit may round a few ulps past it.
                q1 = q1.clamp(pmin, pmax);
            }
            out.position[i] = q1;
            out.velocity[i] = v1;
            out.acceleration[i] = a;
        }
        (out, changed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The highest and lowest position of the constant-acceleration step from (q0, v0),
    /// sampled at 1001 instants (independent of the filter's closed form).
    fn step_extremes(q0: f64, v0: f64, a: f64, dt: f64) -> (f64, f64) {
        (0..=1000)
            .map(|k| {
                let t = dt * k as f64 / 1000.0;
                q0 + v0 * t + 0.5 * a * t * t
            })
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
                (lo.min(q), hi.max(q))
            })
    }

    #[test]
    fn a_set_point_that_turns_back_at_a_limit_stays_inside_within_the_step() {
        // Axis 3 moving at 0.01 rad/s towards its upper limit 50 µrad away: stoppable (needs
        // 1 rad/s² of the 2 allowed), but ending the step exactly on the limit means turning
        // back within it, and the turning point lay 1.4 µrad past the limit (the plant stopped
        // on `PositionLimit` in Experiment II). Same towards the lower limit.
        let dt = 0.012;
        let mut limits = AxisLimits::default();
        limits.position_min[3] = -0.754;
        limits.position_max[3] = 1.5415;
        limits.velocity_max[3] = 1.0;
        limits.acceleration_max[3] = 2.0;
        let filter = SafetyFilter::new(&limits);
        // The other axes rest mid-range.
        let middle = AxisVector::from_fn(|i, _| {
            let (lo, hi) = (limits.position_min[i], limits.position_max[i]);
            if lo.is_finite() {
                0.5 * (lo + hi)
            } else {
                0.0
            }
        });
        for (q, v) in [(1.5415 - 5e-5, 0.01), (-0.754 + 5e-5, -0.01)] {
            let mut q0 = middle;
            let mut v0 = AxisVector::zeros();
            q0[3] = q;
            v0[3] = v;
            assert!(filter.violation(&q0, &v0) <= 0.0);
            // The plan coasts on; the filter must turn the axis back.
            let (sp, changed) = filter.filter(&q0, &v0, &AxisVector::zeros(), dt);
            assert_eq!(changed, 1);
            let a = sp.acceleration[3];
            let (lowest, highest) = step_extremes(q, v, a, dt);
            assert!(
                highest <= 1.5415 && lowest >= -0.754,
                "a = {a}: {lowest}..{highest}"
            );
            assert!(sp.position[3] <= 1.5415 && sp.position[3] >= -0.754);
            // And no harder than needed: |a| = v²/(2·distance) = 1 rad/s².
            assert!((a.abs() - 1.0).abs() < 1e-9, "a = {a}");
        }
    }
}
