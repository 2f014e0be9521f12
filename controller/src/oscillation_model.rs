//! Zero-order-hold discretisation of the oscillation model (section 4, eq. (12), Table 2 as
//! corrected in DESIGN.md section 4), stacked for the three specific-force axes as the block
//! (Ao, Bo, Co, Do) of eq. (13)–(14). One file so a shared implementation can replace it.

use nalgebra::{Matrix2, SMatrix, Vector2};

use crate::config::{OmAxis, OscillationModelConfig};
use crate::dims::{OmVector, N_OM};

/// Discrete OM of the three force axes: o⁺ = a·o + b·f, y_o = c·o + d·f, with f = [fx, fy, fz]
/// the expected specific force in H (m/s²). States 2i, 2i+1 belong to axis i.
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteOm {
    /// State matrix Ao (block diagonal, 2×2 per axis).
    pub a: SMatrix<f64, N_OM, N_OM>,
    /// Input matrix Bo.
    pub b: SMatrix<f64, N_OM, 3>,
    /// Output matrix Co.
    pub c: SMatrix<f64, 3, N_OM>,
    /// Feedthrough Do (diagonal).
    pub d: SMatrix<f64, 3, 3>,
}

/// Continuous realisation (controllable canonical form) of one axis: returns (A, B, C, D) with
/// H(s) = k(s² + b1 s + b0)/(s² + a1 s + a0), k = ω²/ω̄² (unit DC gain).
pub fn continuous_axis(p: &OmAxis) -> (Matrix2<f64>, Vector2<f64>, [f64; 2], f64) {
    let k = (p.pole_frequency / p.zero_frequency).powi(2);
    let b1 = 2.0 * p.zero_damping * p.zero_frequency;
    let b0 = p.zero_frequency.powi(2);
    let a1 = 2.0 * p.pole_damping * p.pole_frequency;
    let a0 = p.pole_frequency.powi(2);
    let a = Matrix2::new(0.0, 1.0, -a0, -a1);
    let b = Vector2::new(0.0, 1.0);
    // H = k + k((b1 - a1)s + (b0 - a0))/(s² + a1 s + a0)
    let c = [k * (b0 - a0), k * (b1 - a1)];
    (a, b, c, k)
}

/// ZOH discretisation of one axis at step `dt` (s): exp([[A, B], [0, 0]]·dt).
pub fn discretise_axis(p: &OmAxis, dt: f64) -> (Matrix2<f64>, Vector2<f64>, [f64; 2], f64) {
    let (a, b, c, d) = continuous_axis(p);
    let mut m = SMatrix::<f64, 3, 3>::zeros();
    m.fixed_view_mut::<2, 2>(0, 0).copy_from(&(a * dt));
    m.fixed_view_mut::<2, 1>(0, 2).copy_from(&(b * dt));
    let e = m.exp();
    let ad = e.fixed_view::<2, 2>(0, 0).into_owned();
    let bd = e.fixed_view::<2, 1>(0, 2).into_owned();
    (ad, bd, c, d)
}

impl DiscreteOm {
    /// The stacked OM at step `dt`, or the identity pass-through (a = 0, b = 0, c = 0, d = I)
    /// when the OM is excluded, so the problem keeps its dimensions.
    pub fn new(config: &OscillationModelConfig, dt: f64) -> Self {
        let mut om = Self {
            a: SMatrix::zeros(),
            b: SMatrix::zeros(),
            c: SMatrix::zeros(),
            d: SMatrix::identity(),
        };
        if let OscillationModelConfig::Included(p) = config {
            for (i, axis) in p.axes.iter().enumerate() {
                let (ad, bd, c, d) = discretise_axis(axis, dt);
                om.a.fixed_view_mut::<2, 2>(2 * i, 2 * i).copy_from(&ad);
                om.b.fixed_view_mut::<2, 1>(2 * i, i).copy_from(&bd);
                om.c[(i, 2 * i)] = c[0];
                om.c[(i, 2 * i + 1)] = c[1];
                om.d[(i, i)] = d;
            }
        }
        om
    }

    /// Steady state reached under a constant force `f` (m/s²): o = (I − a)⁻¹ b f. At this state
    /// the OM output equals f (unit DC gain).
    pub fn steady_state(&self, f: &nalgebra::Vector3<f64>) -> OmVector {
        let i_minus_a = SMatrix::<f64, N_OM, N_OM>::identity() - self.a;
        i_minus_a
            .lu()
            .solve(&(self.b * f))
            .unwrap_or_else(OmVector::zeros)
    }

    /// Discrete transfer function of axis `i` as (numerator, denominator) in z, highest power
    /// first (for comparison with the oracle's ZOH figures).
    pub fn axis_transfer_function(&self, i: usize) -> ([f64; 3], [f64; 3]) {
        let a = self.a.fixed_view::<2, 2>(2 * i, 2 * i);
        let b = [self.b[(2 * i, i)], self.b[(2 * i + 1, i)]];
        let c = [self.c[(i, 2 * i)], self.c[(i, 2 * i + 1)]];
        let d = self.d[(i, i)];
        let tr = a[(0, 0)] + a[(1, 1)];
        let det = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)];
        // C adj(zI − A) B = z(c·b) + c0(−a11 b0 + a01 b1) + c1(a10 b0 − a00 b1)
        let cb = c[0] * b[0] + c[1] * b[1];
        let c0 = c[0] * (-a[(1, 1)] * b[0] + a[(0, 1)] * b[1])
            + c[1] * (a[(1, 0)] * b[0] - a[(0, 0)] * b[1]);
        ([d, -d * tr + cb, d * det + c0], [1.0, -tr, det])
    }
}
