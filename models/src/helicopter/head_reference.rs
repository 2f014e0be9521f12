//! The inertial reference at the pilot head, eq. (6).

use super::HelicopterOutputs;

/// Standard gravity used throughout, m/s² (the rest value of fz).
pub const GRAVITY: f64 = 9.81;

/// Reference `ŷ = [fx, fy, fz, ωx, ωy, ωz]` at the pilot head from the helicopter outputs,
/// eq. (6): `f = −a + R_HW g` with `a = [ax, ay, az]` (the model's kinematic acceleration, taken
/// at the head reference point), `g = [0, 0, 9.81]` in the world frame (z down) and `R_HW` the
/// world-to-head rotation of the attitude (φ, θ; heading does not rotate g), so
/// `R_HW g = g·[−sin θ, sin φ cos θ, cos φ cos θ]`; `ω = [p, q, r]`. Head frame: x forward,
/// y right, z down; f in m/s² (at rest `[0, 0, 9.81]`), ω in rad/s.
pub fn head_reference(o: &HelicopterOutputs) -> [f64; 6] {
    let (sp, cp) = o.phi.sin_cos();
    let (st, ct) = o.theta.sin_cos();
    [
        -o.ax - GRAVITY * st,
        -o.ay + GRAVITY * sp * ct,
        -o.az + GRAVITY * cp * ct,
        o.p,
        o.q,
        o.r,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rest_and_coordinated_tilt() {
        // At rest f = [0, 0, g] (DESIGN.md §3).
        assert_eq!(
            head_reference(&HelicopterOutputs::default()),
            [0.0, 0.0, GRAVITY, 0.0, 0.0, 0.0]
        );
        // Nose up θ with the matching deceleration ax = −g sin θ: no felt fore-aft force.
        let theta = 0.1f64;
        let o = HelicopterOutputs {
            theta,
            ax: -GRAVITY * theta.sin(),
            q: 0.2,
            ..Default::default()
        };
        let y = head_reference(&o);
        assert!(y[0].abs() < 1e-15);
        assert!((y[2] - GRAVITY * theta.cos()).abs() < 1e-15);
        assert_eq!(y[4], 0.2);
        // Roll right φ: gravity appears along +y (head frame), climb (az < 0) increases fz.
        let o = HelicopterOutputs {
            phi: 0.2,
            az: -1.0,
            ..Default::default()
        };
        let y = head_reference(&o);
        assert!((y[1] - GRAVITY * 0.2f64.sin()).abs() < 1e-15);
        assert!((y[2] - (1.0 + GRAVITY * 0.2f64.cos())).abs() < 1e-15);
    }
}
