//! Continuous-time SISO transfer functions `N(s)/D(s) · e^{−sτ}`.

use super::{Complex, LtiError, Polynomial};

/// A continuous SISO transfer function `num(s)/den(s) · e^{−s·delay}`; `delay` in seconds
/// (≥ 0). The rational part need not be proper (an improper factor such as the paper's (22) can
/// be combined with others before realisation); [`TransferFunction::is_proper`] tells.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    num: Polynomial,
    den: Polynomial,
    delay: f64,
}

impl TransferFunction {
    /// `num/den` with no delay. Errors if `den` is the zero polynomial or any coefficient is
    /// not finite.
    pub fn new(num: Polynomial, den: Polynomial) -> Result<Self, LtiError> {
        if den.is_zero() {
            return Err(LtiError::ZeroDenominator);
        }
        if num
            .coefficients()
            .iter()
            .chain(den.coefficients())
            .any(|c| !c.is_finite())
        {
            return Err(LtiError::NonFinite("transfer function coefficients"));
        }
        Ok(Self {
            num,
            den,
            delay: 0.0,
        })
    }

    /// `gain · ∏(s − z) / ∏(s − p)` from real zeros and poles.
    pub fn from_real_zpk(zeros: &[f64], poles: &[f64], gain: f64) -> Result<Self, LtiError> {
        Self::new(
            Polynomial::from_real_roots(zeros).scale(gain),
            Polynomial::from_real_roots(poles),
        )
    }

    /// A pure gain `k`.
    pub fn gain(k: f64) -> Self {
        Self {
            num: Polynomial::constant(k),
            den: Polynomial::constant(1.0),
            delay: 0.0,
        }
    }

    /// The same system followed by a pure delay `e^{−s·tau}` (tau in s, added to any delay it
    /// already has). Errors on a negative or non-finite delay.
    pub fn with_delay(mut self, tau: f64) -> Result<Self, LtiError> {
        if !(tau.is_finite() && tau >= 0.0) {
            return Err(LtiError::InvalidParameter {
                name: "delay",
                reason: format!("must be finite and ≥ 0 s, got {tau}"),
            });
        }
        self.delay += tau;
        Ok(self)
    }

    /// Numerator polynomial in s.
    pub fn num(&self) -> &Polynomial {
        &self.num
    }

    /// Denominator polynomial in s.
    pub fn den(&self) -> &Polynomial {
        &self.den
    }

    /// Pure delay, s.
    pub fn delay(&self) -> f64 {
        self.delay
    }

    /// The rational part only (delay dropped).
    pub fn without_delay(&self) -> Self {
        Self {
            delay: 0.0,
            ..self.clone()
        }
    }

    /// True when deg num ≤ deg den.
    pub fn is_proper(&self) -> bool {
        self.num.degree() <= self.den.degree() || self.num.is_zero()
    }

    /// Value at complex `s`, including the delay exactly.
    pub fn eval(&self, s: Complex) -> Complex {
        let rational = self.num.eval_complex(s) / self.den.eval_complex(s);
        if self.delay == 0.0 {
            rational
        } else {
            rational * (-s * self.delay).exp()
        }
    }

    /// Frequency response at `omega` rad/s: the value at `s = jω`.
    pub fn frequency_response(&self, omega: f64) -> Complex {
        self.eval(Complex::new(0.0, omega))
    }

    /// Poles (roots of the denominator).
    pub fn poles(&self) -> Result<Vec<Complex>, LtiError> {
        self.den.roots()
    }

    /// Zeros (roots of the numerator).
    pub fn zeros(&self) -> Result<Vec<Complex>, LtiError> {
        self.num.roots()
    }

    /// Steady-state gain `N(0)/D(0)`; ±infinity for a pole at the origin.
    pub fn dc_gain(&self) -> f64 {
        self.num.eval(0.0) / self.den.eval(0.0)
    }

    /// `self` then `other` (product; delays add).
    pub fn series(&self, other: &Self) -> Self {
        Self {
            num: &self.num * &other.num,
            den: &self.den * &other.den,
            delay: self.delay + other.delay,
        }
    }

    /// `self + other`; both must carry the same delay.
    pub fn parallel(&self, other: &Self) -> Result<Self, LtiError> {
        if self.delay != other.delay {
            return Err(LtiError::DelayNotRational("parallel connection"));
        }
        Ok(Self {
            num: &(&self.num * &other.den) + &(&other.num * &self.den),
            den: &self.den * &other.den,
            delay: self.delay,
        })
    }

    /// Negative feedback `self / (1 + self·feedback)`; neither may carry a delay (a delay inside
    /// a loop is not rational: analyse it with the frequency response and Nyquist instead).
    pub fn feedback(&self, feedback: &Self) -> Result<Self, LtiError> {
        if self.delay != 0.0 || feedback.delay != 0.0 {
            return Err(LtiError::DelayNotRational("feedback connection"));
        }
        Ok(Self {
            num: &self.num * &feedback.den,
            den: &(&self.den * &feedback.den) + &(&self.num * &feedback.num),
            delay: 0.0,
        })
    }

    /// The reciprocal `den/num` (delay must be zero: `e^{+sτ}` is not causal).
    pub fn inverse(&self) -> Result<Self, LtiError> {
        if self.delay != 0.0 {
            return Err(LtiError::DelayNotRational("inverse"));
        }
        Self::new(self.den.clone(), self.num.clone())
    }

    /// True when every pole has a negative real part (delay-free systems only; a delay does not
    /// move the poles of an open system).
    pub fn is_stable(&self) -> Result<bool, LtiError> {
        Ok(self.poles()?.iter().all(|p| p.re < 0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feedback_of_integrator_is_first_order_lag() {
        // k/s with unity negative feedback = k/(s + k): analytic.
        let g = TransferFunction::new(Polynomial::constant(2.0), Polynomial::new(vec![1.0, 0.0]))
            .unwrap();
        let cl = g.feedback(&TransferFunction::gain(1.0)).unwrap();
        assert_eq!(cl.den().coefficients(), &[1.0, 2.0]);
        assert!((cl.dc_gain() - 1.0).abs() < 1e-15);
        assert!(cl.is_stable().unwrap());
    }

    #[test]
    fn delay_is_exact_phase_lag() {
        // |e^{−jωτ}| = 1, ∠ = −ωτ exactly.
        let d = TransferFunction::gain(1.0).with_delay(0.25).unwrap();
        let h = d.frequency_response(2.0);
        assert!((h.norm() - 1.0).abs() < 1e-15);
        assert!((h.arg() + 0.5).abs() < 1e-15);
        assert!(d.feedback(&TransferFunction::gain(1.0)).is_err());
    }
}
