//! The paper's on-axis transfer functions of the R44 in hover (section 5.2.2) and the lateral
//! stand-in of DESIGN.md section 4.

use crate::lti::{Polynomial, TransferFunction};

/// On-axis transfer functions the default model realises and the pilot model equalises.
/// Polynomials in s; inputs in the model's control units; outputs in rad, m, m/s.
#[derive(Debug, Clone, PartialEq)]
pub struct OnAxisTransferFunctions {
    /// Eq. (17): collective → height h (up), `0.75(s+6.7) / (s(s+0.34)(s+9.5))`.
    pub height_from_collective: TransferFunction,
    /// Eq. (20): pedals → heading ψ, `0.31 / (s(s+1.1))`.
    pub heading_from_pedals: TransferFunction,
    /// Eq. (24): cyclic pitch → pitch θ,
    /// `3.4(s+0.25) / ((s+38)(s−0.5)(s²+1.1s+0.64))`.
    pub pitch_from_cyclic: TransferFunction,
    /// Eq. (22): pitch θ → forward velocity u, `0.72(s−3.7)(s+3.7)/(s+0.25)` (improper alone).
    pub forward_velocity_from_pitch: TransferFunction,
    /// Lateral stand-in (DESIGN.md §4): cyclic roll → roll φ,
    /// `13(s+0.25) / ((s+38)(s−0.5)(s²+2.5s+3.2))`.
    pub roll_from_cyclic: TransferFunction,
    /// Lateral stand-in: roll φ → lateral velocity v, `−0.885(s−3.33)(s+3.33)/(s+0.25)`.
    pub lateral_velocity_from_roll: TransferFunction,
}

fn tf(num: Polynomial, den: Polynomial) -> TransferFunction {
    // The constants below are finite with non-zero denominators: construction cannot fail.
    TransferFunction::new(num, den).expect("on-axis transfer function constants are valid")
}

impl Default for OnAxisTransferFunctions {
    fn default() -> Self {
        let r = Polynomial::from_real_roots;
        let pitch_den = r(&[-38.0, 0.5]) * Polynomial::new(vec![1.0, 1.1, 0.64]);
        let roll_den = r(&[-38.0, 0.5]) * Polynomial::new(vec![1.0, 2.5, 3.2]);
        Self {
            height_from_collective: tf(r(&[-6.7]).scale(0.75), r(&[0.0, -0.34, -9.5])),
            heading_from_pedals: tf(Polynomial::constant(0.31), r(&[0.0, -1.1])),
            pitch_from_cyclic: tf(r(&[-0.25]).scale(3.4), pitch_den),
            forward_velocity_from_pitch: tf(r(&[3.7, -3.7]).scale(0.72), r(&[-0.25])),
            roll_from_cyclic: tf(r(&[-0.25]).scale(13.0), roll_den),
            lateral_velocity_from_roll: tf(r(&[3.33, -3.33]).scale(-0.885), r(&[-0.25])),
        }
    }
}

impl OnAxisTransferFunctions {
    /// Cyclic pitch → u: (22)·(24), with the factor (s+0.25) cancelled exactly, so
    /// `2.448(s²−13.69) / ((s+38)(s−0.5)(s²+1.1s+0.64))` (proper).
    pub fn forward_velocity_from_cyclic(&self) -> TransferFunction {
        cancel_common_first_order(&self.forward_velocity_from_pitch, &self.pitch_from_cyclic)
    }

    /// Cyclic roll → v: stand-in roll → v times roll, (s+0.25) cancelled:
    /// `−11.505(s²−11.0889) / ((s+38)(s−0.5)(s²+2.5s+3.2))`.
    pub fn lateral_velocity_from_cyclic(&self) -> TransferFunction {
        cancel_common_first_order(&self.lateral_velocity_from_roll, &self.roll_from_cyclic)
    }
}

/// `outer · inner`; when outer's denominator is proportional to inner's numerator (the (s+0.25)
/// of (22)/(24)) that common factor is cancelled exactly, giving a minimal realisation.
fn cancel_common_first_order(
    outer: &TransferFunction,
    inner: &TransferFunction,
) -> TransferFunction {
    let (d, n) = (outer.den(), inner.num());
    let proportional = d.degree() == n.degree()
        && (0..=d.degree()).all(|p| {
            let (a, b) = (
                d.coefficient(p) / d.leading(),
                n.coefficient(p) / n.leading(),
            );
            (a - b).abs() <= 1e-12 * (1.0 + a.abs())
        });
    if proportional {
        // outer = N_o/(k_d F), inner = k_n F/D_i  →  (k_n/k_d) N_o / D_i.
        let gain = n.leading() / d.leading();
        tf(outer.num().scale(gain), inner.den().clone())
    } else {
        outer.series(inner)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::Complex;

    #[test]
    fn cancelled_products_equal_the_plain_products() {
        // The minimal forms must equal (22)·(24) and the lateral product at any s; and the
        // cancellation must leave a 4th-order denominator.
        let t = OnAxisTransferFunctions::default();
        let pairs = [
            (
                t.forward_velocity_from_cyclic(),
                t.forward_velocity_from_pitch.series(&t.pitch_from_cyclic),
            ),
            (
                t.lateral_velocity_from_cyclic(),
                t.lateral_velocity_from_roll.series(&t.roll_from_cyclic),
            ),
        ];
        for (minimal, product) in pairs {
            assert_eq!(minimal.den().degree(), 4);
            for s in [Complex::new(0.3, 0.2), Complex::new(-1.0, 4.0)] {
                let (a, b) = (minimal.eval(s), product.eval(s));
                assert!((a - b).norm() < 1e-12 * b.norm());
            }
        }
        // 2.448 = 0.72 · 3.4 (text of the doc comment).
        assert!((t.forward_velocity_from_cyclic().num().leading() - 2.448).abs() < 1e-12);
    }
}
