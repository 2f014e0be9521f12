//! The coefficients p = [a1, a2, b1, b2] of eq. (10), `Ho(s, p) = (a2 s² + a1 s + 1) /
//! (b2 s² + b1 s + 1)`, and their conversion to Table 2's form eq. (12) [ζ̄, ω̄]/[ζ, ω].

use crate::lti::Complex;
use crate::oscillation::{OscillationAxis, SecondOrder};

/// Eq. (10) coefficients: a1, b1 in s, a2, b2 in s² (Table 2 prints them ×10³).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OmCoefficients {
    /// Numerator s¹ coefficient, s (= 2ζ̄/ω̄).
    pub a1: f64,
    /// Numerator s² coefficient, s² (= 1/ω̄²).
    pub a2: f64,
    /// Denominator s¹ coefficient, s (= 2ζ/ω).
    pub b1: f64,
    /// Denominator s² coefficient, s² (= 1/ω²).
    pub b2: f64,
}

impl OmCoefficients {
    /// Ho(s) of eq. (10) at complex `s` (rad/s).
    pub fn eval(&self, s: Complex) -> Complex {
        let one = Complex::new(1.0, 0.0);
        (s * s * self.a2 + s * self.a1 + one) / (s * s * self.b2 + s * self.b1 + one)
    }

    /// Ho(jω), ω in rad/s.
    pub fn frequency_response(&self, omega_rad_s: f64) -> Complex {
        self.eval(Complex::new(0.0, omega_rad_s))
    }

    /// Coefficients of eq. (12) pairs: a2 = 1/ω̄², a1 = 2ζ̄/ω̄, b2 = 1/ω², b1 = 2ζ/ω.
    pub fn from_axis(axis: &OscillationAxis) -> Self {
        Self {
            a1: 2.0 * axis.zeros.zeta / axis.zeros.omega,
            a2: axis.zeros.omega.powi(-2),
            b1: 2.0 * axis.poles.zeta / axis.poles.omega,
            b2: axis.poles.omega.powi(-2),
        }
    }

    /// Table 2's form (eq. 12): ω̄ = 1/√a2, ζ̄ = a1 ω̄/2, ω = 1/√b2, ζ = b1 ω/2. Needs a2, b2 > 0
    /// (the fit guarantees it); otherwise the frequencies are NaN.
    pub fn to_axis(&self) -> OscillationAxis {
        let pair = |c1: f64, c2: f64| {
            let omega = if c2 > 0.0 {
                c2.sqrt().recip()
            } else {
                f64::NAN
            };
            SecondOrder {
                zeta: c1 * omega / 2.0,
                omega,
            }
        };
        OscillationAxis {
            zeros: pair(self.a1, self.a2),
            poles: pair(self.b1, self.b2),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oscillation::OscillationModel;

    #[test]
    fn table2_round_trip_and_response_matches_eq12() {
        // DESIGN.md §4 y axis [0.46, 58.6]/[0.06, 21.1]: a2 = 1/58.6² = 2.912e-4 s²,
        // b2 = 1/21.1² = 2.246e-3 s², b1 = 0.12/21.1 = 5.687e-3 s (hand computation).
        let axis = OscillationModel::default().y;
        let c = OmCoefficients::from_axis(&axis);
        assert!((c.a2 - 2.912e-4).abs() < 1e-7, "a2 {}", c.a2);
        assert!((c.b2 - 2.246e-3).abs() < 1e-6, "b2 {}", c.b2);
        assert!((c.b1 - 5.687e-3).abs() < 1e-6, "b1 {}", c.b1);
        let back = c.to_axis();
        assert!((back.zeros.omega - 58.6).abs() < 1e-12 && (back.zeros.zeta - 0.46).abs() < 1e-14);
        assert!((back.poles.omega - 21.1).abs() < 1e-12 && (back.poles.zeta - 0.06).abs() < 1e-14);
        // Eq. (10) with these coefficients equals eq. (12) (the OM's own transfer function).
        let tf = axis.transfer_function().unwrap();
        for w in [0.3, 5.0, 21.1, 45.0] {
            let s = Complex::new(0.0, w);
            let d = c.eval(s) - tf.eval(s);
            assert!(d.norm() < 1e-12, "ω {w}: {d}");
        }
    }
}
