//! Saturation of the joint-velocity vector as a whole (appendix A): scaling keeps the
//! direction of the command, so the head does not move off-axis.

use models::cms::{AxisLimits, AxisVector, N_AXES};

/// Result of [`saturate_velocity`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaturatedVelocity {
    /// Joint velocity to command (m/s for the rail, rad/s otherwise).
    pub velocity: AxisVector,
    /// Scale σ ∈ [0, 1] applied to the whole desired velocity vector (1 = unsaturated).
    pub scale: f64,
    /// Scale ρ ∈ [0, 1] applied to the whole velocity change (1 = within acceleration limits).
    pub acceleration_scale: f64,
    /// Whether the last per-axis clamp changed anything (direction not kept, limits kept), or
    /// the desired velocity was not finite (replaced by 0).
    pub per_axis_fallback: bool,
}

/// Velocity interval [lo, hi] of axis `i` for the next step of `dt` s: the velocity limit, the
/// acceleration limit from the previous velocity v₀, and the braking ("stoppability") bound.
/// The step moves (v₀ + v)·dt/2 (constant acceleration); braking from v at a_max then takes
/// at most v²/(2a) + v·dt/2; both must fit in the distance d to the limit:
/// v²/(2a) + v·dt ≤ d − v₀·dt/2, i.e. v ≤ a(−dt + √(dt² + 2d'/a)) with d' = d − v₀·dt/2.
pub fn admissible_velocity(
    limits: &AxisLimits,
    i: usize,
    position: f64,
    velocity_previous: f64,
    dt: f64,
) -> (f64, f64) {
    let a = limits.acceleration_max[i];
    let v = limits.velocity_max[i];
    let brake = |d: f64, v0: f64| {
        let d = d - 0.5 * v0 * dt;
        if d <= 0.0 {
            0.0
        } else {
            a * (-dt + (dt * dt + 2.0 * d / a).sqrt())
        }
    };
    let up = brake(limits.position_max[i] - position, velocity_previous);
    let down = brake(position - limits.position_min[i], -velocity_previous);
    let lo = (-v).max(velocity_previous - a * dt).max(-down);
    let hi = v.min(velocity_previous + a * dt).min(up);
    (lo, hi)
}

/// Saturates the desired joint velocity as a whole, in two stages that each keep a direction:
///
/// 1. the velocity vector: `desired` scaled by the largest σ ∈ [0, 1] that keeps every axis
///    within its velocity limit and braking bound (σ = 0 always fits inside the limits), so
///    the commanded direction is the desired one;
/// 2. the velocity change: Δ = σ·desired − v₀ scaled by the largest ρ ∈ [0, 1] that keeps every
///    axis within its acceleration limit, so the head accelerates along one direction.
///
/// A last per-axis clamp into [`admissible_velocity`] catches what the two stages cannot
/// guarantee together (a previous velocity already beyond a tightening braking bound); if
/// that interval is empty the axis brakes at its acceleration limit.
pub fn saturate_velocity(
    desired: &AxisVector,
    position: &AxisVector,
    velocity_previous: &AxisVector,
    limits: &AxisLimits,
    dt: f64,
) -> SaturatedVelocity {
    let finite = desired.iter().all(|v| v.is_finite());
    let target = if finite {
        *desired
    } else {
        AxisVector::zeros()
    };
    // Stage 1: velocity limit and braking bound (intervals that contain 0).
    let mut sigma = 1.0f64;
    let mut intervals = [(0.0, 0.0); N_AXES];
    for i in 0..N_AXES {
        intervals[i] = admissible_velocity(limits, i, position[i], velocity_previous[i], dt);
        let a = limits.acceleration_max[i];
        let v = limits.velocity_max[i];
        let brake = |d: f64| {
            if d <= 0.0 {
                0.0
            } else {
                a * (-dt + (dt * dt + 2.0 * d / a).sqrt())
            }
        };
        let hi = v.min(brake(limits.position_max[i] - position[i]));
        let lo = (-v).max(-brake(position[i] - limits.position_min[i]));
        let c = target[i];
        if c > hi {
            sigma = sigma.min(hi.max(0.0) / c);
        } else if c < lo {
            sigma = sigma.min(lo.min(0.0) / c);
        }
    }
    let scaled = target * sigma;
    // Stage 2: acceleration limit on the change, as a whole.
    let delta = scaled - velocity_previous;
    let mut rho = 1.0f64;
    for i in 0..N_AXES {
        let step = limits.acceleration_max[i] * dt;
        if delta[i].abs() > step {
            rho = rho.min(step / delta[i].abs());
        }
    }
    let mut velocity = velocity_previous + delta * rho;
    // Last resort, per axis.
    let mut clamped = false;
    for i in 0..N_AXES {
        let (lo, hi) = intervals[i];
        let v = if lo <= hi {
            velocity[i].clamp(lo, hi)
        } else {
            let step = limits.acceleration_max[i] * dt;
            let vp = velocity_previous[i];
            if hi < vp - step {
                vp - step
            } else {
                vp + step
            }
        };
        if (v - velocity[i]).abs() > 1e-12 {
            clamped = true;
        }
        velocity[i] = v;
    }
    SaturatedVelocity {
        velocity,
        scale: sigma,
        acceleration_scale: rho,
        per_axis_fallback: clamped || !finite,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use models::cms::Cms;

    #[test]
    fn scaling_keeps_direction_and_limits() {
        let cms = Cms::default_fixture();
        let l = cms.limits();
        let q = cms.neutral();
        let dt = 0.012;
        // From rest, a desired velocity of 10 on every axis: stage 1 scales it to the smallest
        // velocity limit (cabin: 0.245 rad/s → σ = 0.0245); stage 2 scales the change to the
        // slowest acceleration (A4: 0.5644 rad/s² → 0.0067728 per step): every axis then moves
        // at 0.0067728 (direction kept).
        let desired = AxisVector::from_element(10.0);
        let s = saturate_velocity(&desired, &q, &AxisVector::zeros(), l, dt);
        assert!(!s.per_axis_fallback);
        assert!((s.scale - 0.0245).abs() < 1e-12, "{}", s.scale);
        for i in 0..N_AXES {
            assert!(
                (s.velocity[i] - 0.5644 * dt).abs() < 1e-12,
                "{}",
                s.velocity[i]
            );
        }
        // Reversing at half speed: the change −2 v₀ is scaled as a whole; the axis with the
        // largest |Δ|/a (per-axis ratio v_max/a_max) sets ρ, the others follow proportionally.
        let prev = AxisVector::from_fn(|i, _| 0.5 * l.velocity_max[i]);
        let s = saturate_velocity(&(-prev), &q, &prev, l, dt);
        assert!(!s.per_axis_fallback);
        let rho = (0..N_AXES)
            .map(|i| l.acceleration_max[i] * dt / (2.0 * prev[i]))
            .fold(1.0, f64::min);
        assert!((s.acceleration_scale - rho).abs() < 1e-12);
        for i in 0..N_AXES {
            assert!((s.velocity[i] - prev[i] * (1.0 - 2.0 * rho)).abs() < 1e-12);
        }
    }

    #[test]
    fn braking_bound_stops_at_the_position_limit() {
        // Rail 1 mm below its upper limit (9.3 m), moving at 0.05 m/s:
        // v ≤ a(−dt + √(dt² + 2d'/a)), d' = d − 0.05·dt/2.
        let cms = Cms::default_fixture();
        let l = cms.limits();
        let (a, dt, d) = (1.078, 0.012, 0.001);
        let (_, hi) = admissible_velocity(l, 0, 9.3 - d, 0.05, dt);
        let d1 = d - 0.5 * 0.05 * dt;
        let bound = a * (-dt + (dt * dt + 2.0 * d1 / a).sqrt());
        assert!((hi - bound).abs() < 1e-12 && hi < 0.05, "{hi} {bound}");
    }
}
