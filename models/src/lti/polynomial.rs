//! Real polynomials in one variable (s or z), coefficients highest power first.

use super::{Complex, LtiError};
use nalgebra::{DMatrix, Schur};
use std::ops::{Add, Mul, Neg, Sub};

/// A real polynomial `c[0] x^n + c[1] x^(n-1) + … + c[n]`, coefficients highest power first
/// (numpy's convention). Leading zeros are trimmed; the zero polynomial is `[0.0]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Polynomial {
    coefficients: Vec<f64>,
}

impl Polynomial {
    /// A polynomial from coefficients, highest power first. Leading zeros are dropped.
    pub fn new(coefficients: impl Into<Vec<f64>>) -> Self {
        let mut c: Vec<f64> = coefficients.into();
        let first = c.iter().position(|&v| v != 0.0).unwrap_or(c.len());
        c.drain(..first);
        if c.is_empty() {
            c.push(0.0);
        }
        Self { coefficients: c }
    }

    /// The constant polynomial `value`.
    pub fn constant(value: f64) -> Self {
        Self::new(vec![value])
    }

    /// The monic polynomial `∏ (x − r)` over real roots `r`.
    pub fn from_real_roots(roots: &[f64]) -> Self {
        roots
            .iter()
            .fold(Self::constant(1.0), |p, &r| p * Self::new(vec![1.0, -r]))
    }

    /// The monic polynomial `∏ (x − r)` over complex roots; complex roots must come in conjugate
    /// pairs (the imaginary parts of the product are discarded).
    pub fn from_roots(roots: &[Complex]) -> Self {
        let mut c = vec![Complex::new(1.0, 0.0)];
        for &r in roots {
            let mut next = vec![Complex::new(0.0, 0.0); c.len() + 1];
            for (i, &ci) in c.iter().enumerate() {
                next[i] += ci;
                next[i + 1] -= ci * r;
            }
            c = next;
        }
        Self::new(c.iter().map(|v| v.re).collect::<Vec<_>>())
    }

    /// The second-order factor `x² + 2ζωx + ω²` (ζ damping ratio, ω natural frequency, rad/s).
    pub fn second_order(zeta: f64, omega: f64) -> Self {
        Self::new(vec![1.0, 2.0 * zeta * omega, omega * omega])
    }

    /// The first-order factor `T x + 1` (T time constant, s).
    pub fn lead(time_constant: f64) -> Self {
        Self::new(vec![time_constant, 1.0])
    }

    /// Coefficients, highest power first.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// Degree (0 for constants, including the zero polynomial).
    pub fn degree(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// Coefficient of `x^power` (0 beyond the degree).
    pub fn coefficient(&self, power: usize) -> f64 {
        let n = self.degree();
        if power > n {
            0.0
        } else {
            self.coefficients[n - power]
        }
    }

    /// Highest-power coefficient.
    pub fn leading(&self) -> f64 {
        self.coefficients[0]
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coefficients.iter().all(|&c| c == 0.0)
    }

    /// Value at a real point (Horner).
    pub fn eval(&self, x: f64) -> f64 {
        self.coefficients.iter().fold(0.0, |acc, &c| acc * x + c)
    }

    /// Value at a complex point (Horner).
    pub fn eval_complex(&self, x: Complex) -> Complex {
        self.coefficients
            .iter()
            .fold(Complex::new(0.0, 0.0), |acc, &c| acc * x + c)
    }

    /// The polynomial times a scalar.
    pub fn scale(&self, k: f64) -> Self {
        Self::new(self.coefficients.iter().map(|c| c * k).collect::<Vec<_>>())
    }

    /// All complex roots (eigenvalues of the companion matrix); empty for constants.
    pub fn roots(&self) -> Result<Vec<Complex>, LtiError> {
        if self.coefficients.iter().any(|c| !c.is_finite()) {
            return Err(LtiError::NonFinite("polynomial coefficients"));
        }
        let n = self.degree();
        if n == 0 {
            return Ok(Vec::new());
        }
        let lead = self.leading();
        let mut companion = DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            companion[(0, j)] = -self.coefficients[j + 1] / lead;
        }
        for i in 1..n {
            companion[(i, i - 1)] = 1.0;
        }
        eigenvalues(&companion, "polynomial roots")
    }
}

/// Complex eigenvalues of a real square matrix (real Schur form), with a convergence guard;
/// `what` names the matrix in errors.
pub fn eigenvalues(m: &DMatrix<f64>, what: &'static str) -> Result<Vec<Complex>, LtiError> {
    if m.nrows() == 0 {
        return Ok(Vec::new());
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(LtiError::NonFinite(what));
    }
    let schur =
        Schur::try_new(m.clone(), f64::EPSILON, 10_000).ok_or(LtiError::NoConvergence(what))?;
    Ok(schur.complex_eigenvalues().iter().copied().collect())
}

impl Add for &Polynomial {
    type Output = Polynomial;
    fn add(self, other: &Polynomial) -> Polynomial {
        let n = self.degree().max(other.degree());
        let c: Vec<f64> = (0..=n)
            .rev()
            .map(|p| self.coefficient(p) + other.coefficient(p))
            .collect();
        Polynomial::new(c)
    }
}

impl Add for Polynomial {
    type Output = Polynomial;
    fn add(self, other: Polynomial) -> Polynomial {
        &self + &other
    }
}

impl Neg for &Polynomial {
    type Output = Polynomial;
    fn neg(self) -> Polynomial {
        self.scale(-1.0)
    }
}

impl Sub for &Polynomial {
    type Output = Polynomial;
    fn sub(self, other: &Polynomial) -> Polynomial {
        self + &(-other)
    }
}

impl Sub for Polynomial {
    type Output = Polynomial;
    fn sub(self, other: Polynomial) -> Polynomial {
        &self - &other
    }
}

impl Mul for &Polynomial {
    type Output = Polynomial;
    fn mul(self, other: &Polynomial) -> Polynomial {
        let mut c = vec![0.0; self.coefficients.len() + other.coefficients.len() - 1];
        for (i, a) in self.coefficients.iter().enumerate() {
            for (j, b) in other.coefficients.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        Polynomial::new(c)
    }
}

impl Mul for Polynomial {
    type Output = Polynomial;
    fn mul(self, other: Polynomial) -> Polynomial {
        &self * &other
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_and_roots_of_known_factors() {
        // (s + 1)(s + 2)(s² + 1.1 s + 0.64): expanded by hand, roots known by construction.
        let p = Polynomial::from_real_roots(&[-1.0, -2.0]) * Polynomial::new(vec![1.0, 1.1, 0.64]);
        let expected = [1.0, 4.1, 5.94, 4.12, 1.28];
        for (a, b) in p.coefficients().iter().zip(expected) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        let mut roots = p.roots().unwrap();
        roots.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        assert!((roots[0].re + 2.0).abs() < 1e-9);
        assert!((roots[1].re + 1.0).abs() < 1e-9);
        // s² + 1.1 s + 0.64 = 0 → s = −0.55 ± j·sqrt(0.64 − 0.3025)
        let im = (0.64f64 - 0.3025).sqrt();
        assert!((roots[2].re + 0.55).abs() < 1e-9 && (roots[2].im.abs() - im).abs() < 1e-9);
    }

    #[test]
    fn leading_zeros_trimmed_and_eval() {
        let p = Polynomial::new(vec![0.0, 0.0, 2.0, -3.0]);
        assert_eq!(p.degree(), 1);
        assert_eq!(p.eval(2.0), 1.0); // 2·2 − 3
        let z = p.eval_complex(Complex::new(0.0, 1.0)); // 2j − 3
        assert_eq!((z.re, z.im), (-3.0, 2.0));
    }
}
