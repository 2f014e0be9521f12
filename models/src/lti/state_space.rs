//! Continuous-time state-space systems `ẋ = A x + B u`, `y = C x + D u`.

use super::polynomial::eigenvalues;
use super::{Complex, LtiError, Polynomial, TransferFunction};
use nalgebra::DMatrix;

/// A state-space system `ẋ = A x + B u`, `y = C x + D u` (continuous time, or the matrices of a
/// discrete system when wrapped in [`super::DiscreteStateSpace`]). Dimensions are checked on
/// construction: A n×n, B n×m, C p×n, D p×m.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
}

impl StateSpace {
    /// Build from matrices; errors on inconsistent dimensions or non-finite entries.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
    ) -> Result<Self, LtiError> {
        let n = a.nrows();
        let check = |what, expected: usize, found: usize| {
            if expected == found {
                Ok(())
            } else {
                Err(LtiError::DimensionMismatch {
                    what,
                    expected,
                    found,
                })
            }
        };
        check("A columns", n, a.ncols())?;
        check("B rows", n, b.nrows())?;
        check("C columns", n, c.ncols())?;
        check("D rows", c.nrows(), d.nrows())?;
        check("D columns", b.ncols(), d.ncols())?;
        for (name, m) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            if m.iter().any(|v| !v.is_finite()) {
                return Err(LtiError::NonFinite(name));
            }
        }
        Ok(Self { a, b, c, d })
    }

    /// Controllable canonical realisation of a proper, delay-free SISO transfer function.
    /// States are `ξ, ξ', …, ξ^(n−1)` with `den(s) ξ = u`, so `y = num(s) ξ`.
    pub fn from_transfer_function(tf: &TransferFunction) -> Result<Self, LtiError> {
        if tf.delay() != 0.0 {
            return Err(LtiError::DelayNotRational("state-space realisation"));
        }
        if !tf.is_proper() {
            return Err(LtiError::Improper {
                numerator: tf.num().degree(),
                denominator: tf.den().degree(),
            });
        }
        let n = tf.den().degree();
        let (c, d) = canonical_output_row(tf.num(), tf.den())?;
        let lead = tf.den().leading();
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n.saturating_sub(1) {
            a[(i, i + 1)] = 1.0;
        }
        if n > 0 {
            for j in 0..n {
                a[(n - 1, j)] = -tf.den().coefficient(j) / lead;
            }
        }
        let mut b = DMatrix::zeros(n, 1);
        if n > 0 {
            b[(n - 1, 0)] = 1.0;
        }
        Self::new(
            a,
            b,
            DMatrix::from_row_slice(1, n, &c),
            DMatrix::from_element(1, 1, d),
        )
    }

    /// A n×n.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// B n×m.
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }
    /// C p×n.
    pub fn c(&self) -> &DMatrix<f64> {
        &self.c
    }
    /// D p×m.
    pub fn d(&self) -> &DMatrix<f64> {
        &self.d
    }
    /// Number of states n.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs m.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs p.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Eigenvalues of A (the poles of a minimal realisation).
    pub fn poles(&self) -> Result<Vec<Complex>, LtiError> {
        eigenvalues(&self.a, "state-space poles")
    }

    /// Transfer matrix `C (sI − A)⁻¹ B + D` at complex `s` (p×m).
    pub fn eval(&self, s: Complex) -> Result<DMatrix<Complex>, LtiError> {
        let n = self.n_states();
        let to_c = |m: &DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
        let d = to_c(&self.d);
        if n == 0 {
            return Ok(d);
        }
        let si_a = DMatrix::<Complex>::identity(n, n) * s - to_c(&self.a);
        let x = si_a
            .lu()
            .solve(&to_c(&self.b))
            .ok_or(LtiError::Singular("sI − A (s is a pole)"))?;
        Ok(to_c(&self.c) * x + d)
    }

    /// Frequency response matrix at `omega` rad/s (`s = jω`).
    pub fn frequency_response(&self, omega: f64) -> Result<DMatrix<Complex>, LtiError> {
        self.eval(Complex::new(0.0, omega))
    }

    /// Steady-state gain `D − C A⁻¹ B`; errors when A is singular (a pole at the origin).
    pub fn dc_gain(&self) -> Result<DMatrix<f64>, LtiError> {
        if self.n_states() == 0 {
            return Ok(self.d.clone());
        }
        let x = self
            .a
            .clone()
            .lu()
            .solve(&self.b)
            .ok_or(LtiError::Singular("A (pole at the origin)"))?;
        Ok(&self.d - &self.c * x)
    }

    /// The SISO transfer function from input `input` to output `output`:
    /// `den = det(xI − A)`, `num = det(xI − A + b c) − det(xI − A) + d·den` (the matrix
    /// determinant lemma), from eigenvalues. Not minimal: shared poles are not cancelled.
    pub fn to_transfer_function(
        &self,
        input: usize,
        output: usize,
    ) -> Result<TransferFunction, LtiError> {
        if input >= self.n_inputs() {
            return Err(LtiError::DimensionMismatch {
                what: "input index",
                expected: self.n_inputs(),
                found: input,
            });
        }
        if output >= self.n_outputs() {
            return Err(LtiError::DimensionMismatch {
                what: "output index",
                expected: self.n_outputs(),
                found: output,
            });
        }
        let den = Polynomial::from_roots(&self.poles()?);
        let bc = self.b.column(input) * self.c.row(output);
        let perturbed = Polynomial::from_roots(&eigenvalues(&(&self.a - bc), "ss→tf")?);
        let d = self.d[(output, input)];
        let num = &(&perturbed - &den) + &den.scale(d);
        TransferFunction::new(num, den)
    }

    /// `self` followed by `next` (`y = next(self(u))`).
    pub fn series(&self, next: &Self) -> Result<Self, LtiError> {
        if self.n_outputs() != next.n_inputs() {
            return Err(LtiError::DimensionMismatch {
                what: "series: outputs of the first vs inputs of the second",
                expected: self.n_outputs(),
                found: next.n_inputs(),
            });
        }
        let (n1, n2) = (self.n_states(), next.n_states());
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(&self.a);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&next.a);
        a.view_mut((n1, 0), (n2, n1))
            .copy_from(&(&next.b * &self.c));
        let mut b = DMatrix::zeros(n1 + n2, self.n_inputs());
        b.view_mut((0, 0), (n1, self.n_inputs())).copy_from(&self.b);
        b.view_mut((n1, 0), (n2, self.n_inputs()))
            .copy_from(&(&next.b * &self.d));
        let mut c = DMatrix::zeros(next.n_outputs(), n1 + n2);
        c.view_mut((0, 0), (next.n_outputs(), n1))
            .copy_from(&(&next.d * &self.c));
        c.view_mut((0, n1), (next.n_outputs(), n2))
            .copy_from(&next.c);
        Self::new(a, b, c, &next.d * &self.d)
    }

    /// `self + other` (same input and output dimensions).
    pub fn parallel(&self, other: &Self) -> Result<Self, LtiError> {
        check_equal("parallel: inputs", self.n_inputs(), other.n_inputs())?;
        check_equal("parallel: outputs", self.n_outputs(), other.n_outputs())?;
        let (n1, n2) = (self.n_states(), other.n_states());
        let a = block_diagonal(&self.a, &other.a);
        let mut b = DMatrix::zeros(n1 + n2, self.n_inputs());
        b.view_mut((0, 0), (n1, self.n_inputs())).copy_from(&self.b);
        b.view_mut((n1, 0), (n2, self.n_inputs()))
            .copy_from(&other.b);
        let mut c = DMatrix::zeros(self.n_outputs(), n1 + n2);
        c.view_mut((0, 0), (self.n_outputs(), n1))
            .copy_from(&self.c);
        c.view_mut((0, n1), (self.n_outputs(), n2))
            .copy_from(&other.c);
        Self::new(a, b, c, &self.d + &other.d)
    }

    /// Negative feedback: `y = self·e`, `e = u − feedback·y`. Errors on an algebraic loop that
    /// cannot be solved (`I + D₁D₂` singular).
    pub fn feedback(&self, feedback: &Self) -> Result<Self, LtiError> {
        let (p, m) = (self.n_outputs(), self.n_inputs());
        check_equal(
            "feedback: feedback-path inputs vs forward outputs",
            p,
            feedback.n_inputs(),
        )?;
        check_equal(
            "feedback: feedback-path outputs vs forward inputs",
            m,
            feedback.n_outputs(),
        )?;
        let (n1, n2) = (self.n_states(), feedback.n_states());
        let q = (DMatrix::identity(p, p) + &self.d * &feedback.d)
            .try_inverse()
            .ok_or(LtiError::Singular("feedback: I + D1 D2"))?;
        // y = Cy x + Dy u
        let mut c_open = DMatrix::zeros(p, n1 + n2);
        c_open.view_mut((0, 0), (p, n1)).copy_from(&self.c);
        c_open
            .view_mut((0, n1), (p, n2))
            .copy_from(&(-(&self.d * &feedback.c)));
        let cy = &q * c_open;
        let dy = &q * &self.d;
        // e = Ce x + De u
        let mut ce = DMatrix::zeros(m, n1 + n2);
        ce.view_mut((0, n1), (m, n2)).copy_from(&(-&feedback.c));
        let ce = ce - &feedback.d * &cy;
        let de = DMatrix::identity(m, m) - &feedback.d * &dy;
        let mut a = block_diagonal(&self.a, &feedback.a);
        let mut b = DMatrix::zeros(n1 + n2, m);
        {
            let mut top = a.view_mut((0, 0), (n1, n1 + n2));
            top += &self.b * &ce;
        }
        {
            let mut bottom = a.view_mut((n1, 0), (n2, n1 + n2));
            bottom += &feedback.b * &cy;
        }
        b.view_mut((0, 0), (n1, m)).copy_from(&(&self.b * &de));
        b.view_mut((n1, 0), (n2, m)).copy_from(&(&feedback.b * &dy));
        Self::new(a, b, cy, dy)
    }

    /// True when every eigenvalue of A has a negative real part.
    pub fn is_stable(&self) -> Result<bool, LtiError> {
        Ok(self.poles()?.iter().all(|p| p.re < 0.0))
    }
}

fn check_equal(what: &'static str, expected: usize, found: usize) -> Result<(), LtiError> {
    if expected == found {
        Ok(())
    } else {
        Err(LtiError::DimensionMismatch {
            what,
            expected,
            found,
        })
    }
}

/// `[[a, 0], [0, b]]`.
pub(crate) fn block_diagonal(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(a.nrows() + b.nrows(), a.ncols() + b.ncols());
    m.view_mut((0, 0), a.shape()).copy_from(a);
    m.view_mut(a.shape(), b.shape()).copy_from(b);
    m
}

/// Output row `(c, d)` of `num(s)/den(s)` in the controllable canonical coordinates of `den`
/// (states `ξ … ξ^(n−1)`, `den(s) ξ = u`): requires deg num ≤ deg den. Used to realise several
/// outputs that share one denominator (e.g. θ, q, u, ax from cyclic pitch).
pub fn canonical_output_row(
    num: &Polynomial,
    den: &Polynomial,
) -> Result<(Vec<f64>, f64), LtiError> {
    let n = den.degree();
    if num.degree() > n && !num.is_zero() {
        return Err(LtiError::Improper {
            numerator: num.degree(),
            denominator: n,
        });
    }
    let lead = den.leading();
    let d = num.coefficient(n) / lead;
    // num − d·den has degree < n; its coefficients in ascending powers are the C row.
    let rest = num - &den.scale(d);
    let c = (0..n).map(|i| rest.coefficient(i) / lead).collect();
    Ok((c, d))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tf(num: &[f64], den: &[f64]) -> TransferFunction {
        TransferFunction::new(Polynomial::new(num.to_vec()), Polynomial::new(den.to_vec())).unwrap()
    }

    #[test]
    fn realisation_round_trip_matches_frequency_response() {
        // Biproper 3rd-order TF: the SS frequency response must equal the TF's pointwise.
        let g = tf(&[2.0, 1.0, 3.0, 4.0], &[1.0, 3.0, 5.0, 7.0]);
        let ss = StateSpace::from_transfer_function(&g).unwrap();
        for w in [0.1, 1.0, 3.0, 40.0] {
            let a = ss.frequency_response(w).unwrap()[(0, 0)];
            let b = g.frequency_response(w);
            assert!((a - b).norm() < 1e-12 * b.norm(), "{w}: {a} vs {b}");
        }
        let back = ss.to_transfer_function(0, 0).unwrap();
        let scale = back.den().leading();
        for (x, y) in back.num().coefficients().iter().zip(g.num().coefficients()) {
            assert!((x / scale - y).abs() < 1e-9, "{x} vs {y}");
        }
    }

    #[test]
    fn interconnections_match_transfer_function_algebra() {
        // Compare SS series/parallel/feedback with the polynomial algebra at a test point.
        let g1 = tf(&[1.0, 2.0], &[1.0, 3.0, 2.0]);
        let g2 = tf(&[3.0], &[1.0, 5.0]);
        let (s1, s2) = (
            StateSpace::from_transfer_function(&g1).unwrap(),
            StateSpace::from_transfer_function(&g2).unwrap(),
        );
        let s = Complex::new(0.3, 1.7);
        let cases = [
            (s1.series(&s2).unwrap(), g1.series(&g2)),
            (s1.parallel(&s2).unwrap(), g1.parallel(&g2).unwrap()),
            (s1.feedback(&s2).unwrap(), g1.feedback(&g2).unwrap()),
        ];
        for (ss, tf) in cases {
            let a = ss.eval(s).unwrap()[(0, 0)];
            let b = tf.eval(s);
            assert!((a - b).norm() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn improper_and_bad_dimensions_are_errors() {
        let improper = tf(&[1.0, 0.0, 0.0], &[1.0, 1.0]);
        assert!(matches!(
            StateSpace::from_transfer_function(&improper),
            Err(LtiError::Improper {
                numerator: 2,
                denominator: 1
            })
        ));
        let e = StateSpace::new(
            DMatrix::zeros(2, 2),
            DMatrix::zeros(3, 1),
            DMatrix::zeros(1, 2),
            DMatrix::zeros(1, 1),
        );
        assert!(matches!(
            e,
            Err(LtiError::DimensionMismatch { what: "B rows", .. })
        ));
    }
}
