//! Cubic Hermite interpolation of one axis between two set-points (position and velocity at
//! both ends of a segment of duration T). A constant-acceleration motion (the MPMCA's double
//! integrator) is reproduced exactly, since it is a polynomial of degree ≤ 3.

/// Position, velocity and acceleration of one axis at one instant (SI units of the axis).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct AxisState {
    pub position: f64,
    pub velocity: f64,
    pub acceleration: f64,
}

/// Evaluates the Hermite segment from (p0, v0) at t = 0 to (p1, v1) at t = `duration` at time t.
pub(crate) fn hermite(p0: f64, v0: f64, p1: f64, v1: f64, duration: f64, t: f64) -> AxisState {
    let s = t / duration;
    let s2 = s * s;
    let s3 = s2 * s;
    let m0 = duration * v0;
    let m1 = duration * v1;
    let position = (2.0 * s3 - 3.0 * s2 + 1.0) * p0
        + (s3 - 2.0 * s2 + s) * m0
        + (-2.0 * s3 + 3.0 * s2) * p1
        + (s3 - s2) * m1;
    let velocity = ((6.0 * s2 - 6.0 * s) * p0
        + (3.0 * s2 - 4.0 * s + 1.0) * m0
        + (-6.0 * s2 + 6.0 * s) * p1
        + (3.0 * s2 - 2.0 * s) * m1)
        / duration;
    let acceleration = ((12.0 * s - 6.0) * p0
        + (6.0 * s - 4.0) * m0
        + (-12.0 * s + 6.0) * p1
        + (6.0 * s - 2.0) * m1)
        / (duration * duration);
    AxisState {
        position,
        velocity,
        acceleration,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_acceleration_segment_is_reproduced_exactly() {
        // p(t) = p0 + v0 t + a t²/2 is a cubic, so the Hermite spline through its end states
        // equals it everywhere (analytic).
        let (p0, v0, a, t_end) = (0.3, -0.4, 1.1, 0.012);
        let p1 = p0 + v0 * t_end + 0.5 * a * t_end * t_end;
        let v1 = v0 + a * t_end;
        for k in 0..=12 {
            let t = k as f64 * 0.001;
            let s = hermite(p0, v0, p1, v1, t_end, t);
            assert!((s.position - (p0 + v0 * t + 0.5 * a * t * t)).abs() < 1e-15);
            assert!((s.velocity - (v0 + a * t)).abs() < 1e-12);
            assert!((s.acceleration - a).abs() < 1e-9);
        }
    }
}
