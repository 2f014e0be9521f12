//! The linearised MPC problem of one cycle as plain data: a stage-wise QP (the linearisation of
//! eq. (7)–(8) with the OM augmentation (13)–(15)), and its solution. Solvers read a [`StageQp`]
//! and write a [`QpSolution`]; nothing here allocates after construction.
//!
//! Variables: u_0..u_{N−1} and x_1..x_N (x_0 is the fixed initial state).
//! minimise Σ_k [½x_k'Q_k x_k + x_k'S_k u_k + ½u_k'R_k u_k + q_k'x_k + r_k'u_k] + ½x_N'Q_N x_N + q_N'x_N
//! subject to x_{k+1} = A_k x_k + B_k u_k + c_k, u_lo ≤ u_k ≤ u_hi, x_lo ≤ x_k ≤ x_hi and the
//! braking rows of x_k (k ≥ 1).

use nalgebra::{SMatrix, SVector};

use crate::dims::*;
use crate::mat_vec;

/// Whether every number passed to [`FiniteCheck::add`] is finite, in vectorisable passes: it
/// accumulates v·0, which is 0 for a finite v and NaN for ±∞ or NaN (no overflow, no branch per
/// entry), in eight independent lanes.
#[derive(Default)]
struct FiniteCheck([f64; 8]);

impl FiniteCheck {
    #[inline]
    fn add(&mut self, s: &[f64]) {
        let mut chunks = s.chunks_exact(8);
        for c in &mut chunks {
            for (a, v) in self.0.iter_mut().zip(c) {
                *a += v * 0.0;
            }
        }
        for (a, v) in self.0.iter_mut().zip(chunks.remainder()) {
            *a += v * 0.0;
        }
    }

    fn is_finite(&self) -> bool {
        self.0.iter().all(|a| *a == 0.0)
    }
}

/// Quadratic cost of stage k on (x_k, u_k).
#[derive(Clone, Debug, PartialEq)]
pub struct StageCost {
    /// Q_k (symmetric PSD).
    pub q: StateMatrix,
    /// S_k (cross term x'S u).
    pub s: StateInputMatrix,
    /// R_k (symmetric PD).
    pub r: InputMatrix,
    /// Linear term on x_k.
    pub qv: StateVector,
    /// Linear term on u_k.
    pub rv: InputVector,
    /// The same Hessian in factored form, where its builder knows one (see [`CostFactor`]);
    /// `None` for a cost given by its matrices only. When present it describes q, s and r
    /// exactly (up to rounding), so solvers may use it for products with the Hessian.
    pub factor: Option<CostFactor>,
}

/// A stage Hessian as a low-rank part plus diagonals: Q = Z'Z + diag(q_diag), S = Z'V,
/// R = V'V + diag(r_diag), with Z (NY×NX) and V (NY×NU) stored by rows (the weighted output
/// rows of eq. (8) with the OM output (14)). d'Hd for d = (dx, du) is then
/// ‖Z dx + V du‖² + Σ q_diag dx² + Σ r_diag du²: NY dot products instead of dense products.
#[derive(Clone, Debug, PartialEq)]
pub struct CostFactor {
    /// Rows of Z.
    pub z: [[f64; NX]; NY],
    /// Rows of V.
    pub v: [[f64; NU]; NY],
    /// Diagonal added to Z'Z.
    pub q_diag: StateVector,
    /// Diagonal added to V'V.
    pub r_diag: InputVector,
}

impl CostFactor {
    /// d'Hd for d = (dx, du), from the factors (see the type's docs).
    #[inline(always)]
    pub fn curvature(&self, dx: &StateVector, du: &InputVector) -> f64 {
        let (dx, du) = (&dx.data.0[0], &du.data.0[0]);
        let mut c = 0.0;
        for (z, v) in self.z.iter().zip(&self.v) {
            let y = mat_vec::dot(z, dx) + mat_vec::dot(v, du);
            c += y * y;
        }
        for (&w, &d) in self.q_diag.iter().zip(dx) {
            c += w * d * d;
        }
        for (&w, &d) in self.r_diag.iter().zip(du) {
            c += w * d * d;
        }
        c
    }
}

/// Dynamics of stage k: the exact double integrator of step `dt` for [q, q̇] (q⁺ = q + dt q̇ +
/// dt²/2 u, q̇⁺ = q̇ + dt u) and dense rows for the OM states: o⁺ = a_om x + b_om u + c_om.
/// Only the OM rows carry an affine term (the double integrator is exact).
#[derive(Clone, Debug, PartialEq)]
pub struct StageDynamics {
    /// Step length (s).
    pub dt: f64,
    /// OM rows of A_k (6×22).
    pub a_om: SMatrix<f64, N_OM, NX>,
    /// OM rows of B_k (6×8).
    pub b_om: SMatrix<f64, N_OM, NU>,
    /// Affine term of the OM rows.
    pub c_om: OmVector,
}

impl StageDynamics {
    /// x⁺ = A x + B u + c.
    #[inline(always)]
    pub fn apply(&self, x: &StateVector, u: &InputVector) -> StateVector {
        let mut out = self.apply_linear(x, u);
        let mut o = out.fixed_rows_mut::<N_OM>(IO);
        o += self.c_om;
        out
    }

    /// A x + B u (the affine term left out).
    #[inline(always)]
    pub fn apply_linear(&self, x: &StateVector, u: &InputVector) -> StateVector {
        let dt = self.dt;
        let mut out = StateVector::zeros();
        for i in 0..N_AXES {
            out[i] = x[i] + dt * x[IV + i] + 0.5 * dt * dt * u[i];
            out[IV + i] = x[IV + i] + dt * u[i];
        }
        let o = mat_vec::mul(&self.a_om, x) + mat_vec::mul(&self.b_om, u);
        out.fixed_rows_mut::<N_OM>(IO).copy_from(&o);
        out
    }

    /// A'v.
    #[inline(always)]
    pub fn at_mul(&self, v: &StateVector) -> StateVector {
        let mut vo = OmVector::zeros();
        vo.copy_from_slice(&v.as_slice()[IO..]);
        let mut out = mat_vec::tr_mul(&self.a_om, &vo);
        for i in 0..N_AXES {
            out[i] += v[i];
            out[IV + i] += self.dt * v[i] + v[IV + i];
        }
        out
    }

    /// B'v.
    #[inline(always)]
    pub fn bt_mul(&self, v: &StateVector) -> InputVector {
        let mut vo = OmVector::zeros();
        vo.copy_from_slice(&v.as_slice()[IO..]);
        let mut out = mat_vec::tr_mul(&self.b_om, &vo);
        let (h, dt) = (0.5 * self.dt * self.dt, self.dt);
        for i in 0..N_AXES {
            out[i] += h * v[i] + dt * v[IV + i];
        }
        out
    }

    /// Dense A_k (for the reference solver and tests).
    pub fn a_dense(&self) -> StateMatrix {
        let mut a = StateMatrix::zeros();
        for i in 0..N_AXES {
            a[(i, i)] = 1.0;
            a[(i, IV + i)] = self.dt;
            a[(IV + i, IV + i)] = 1.0;
        }
        a.fixed_rows_mut::<N_OM>(IO).copy_from(&self.a_om);
        a
    }

    /// Dense B_k.
    pub fn b_dense(&self) -> StateInputMatrix {
        let mut b = StateInputMatrix::zeros();
        for i in 0..N_AXES {
            b[(i, i)] = 0.5 * self.dt * self.dt;
            b[(IV + i, i)] = self.dt;
        }
        b.fixed_rows_mut::<N_OM>(IO).copy_from(&self.b_om);
        b
    }

    /// Dense affine term c_k.
    pub fn c_dense(&self) -> StateVector {
        let mut c = StateVector::zeros();
        c.fixed_rows_mut::<N_OM>(IO).copy_from(&self.c_om);
        c
    }
}

/// One braking row: `coef_q · q_i + coef_v · q̇_i ≤ upper` for axis i = `axis`.
/// `upper = +∞` marks an unused row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrakeRow {
    /// Axis index i.
    pub axis: usize,
    /// Coefficient of the axis position.
    pub coef_q: f64,
    /// Coefficient of the axis velocity.
    pub coef_v: f64,
    /// Right-hand side.
    pub upper: f64,
}

impl BrakeRow {
    /// An unused row.
    pub const INACTIVE: BrakeRow = BrakeRow {
        axis: 0,
        coef_q: 0.0,
        coef_v: 0.0,
        upper: f64::INFINITY,
    };

    /// The row's value at state x.
    #[inline]
    pub fn eval(&self, x: &StateVector) -> f64 {
        let i = self.axis;
        self.coef_q * x[i] + self.coef_v * x[IV + i]
    }
}

/// Constraints on one state x_k: a box (±∞ where unbounded) and the braking rows.
#[derive(Clone, Debug, PartialEq)]
pub struct StateConstraints {
    /// Lower bounds.
    pub lo: StateVector,
    /// Upper bounds.
    pub hi: StateVector,
    /// Braking rows (see [`BrakeRow`]).
    pub brake: [BrakeRow; NB],
}

/// The QP of one cycle (see the module docs). All vectors are sized at construction.
#[derive(Clone, Debug, PartialEq)]
pub struct StageQp {
    /// Fixed initial state x_0.
    pub x0: StateVector,
    /// Stage costs, k = 0..N−1 (Q_0 and q_0 do not matter since x_0 is fixed).
    pub cost: Vec<StageCost>,
    /// Terminal Q_N.
    pub terminal_q: StateMatrix,
    /// Terminal q_N.
    pub terminal_qv: StateVector,
    /// Dynamics, k = 0..N−1.
    pub dynamics: Vec<StageDynamics>,
    /// Input lower bounds, k = 0..N−1.
    pub u_lo: Vec<InputVector>,
    /// Input upper bounds, k = 0..N−1.
    pub u_hi: Vec<InputVector>,
    /// State constraints, k = 0..N (entry 0 is ignored).
    pub state: Vec<StateConstraints>,
}

impl StageQp {
    /// A zero problem with `n` stages (unit step, no constraints), ready to be filled in place.
    pub fn zeros(n: usize) -> Self {
        let cost = StageCost {
            q: StateMatrix::zeros(),
            s: StateInputMatrix::zeros(),
            r: InputMatrix::identity(),
            qv: StateVector::zeros(),
            rv: InputVector::zeros(),
            factor: None,
        };
        let dynamics = StageDynamics {
            dt: 1.0,
            a_om: SMatrix::zeros(),
            b_om: SMatrix::zeros(),
            c_om: OmVector::zeros(),
        };
        let state = StateConstraints {
            lo: StateVector::repeat(f64::NEG_INFINITY),
            hi: StateVector::repeat(f64::INFINITY),
            brake: [BrakeRow::INACTIVE; NB],
        };
        Self {
            x0: StateVector::zeros(),
            cost: vec![cost; n],
            terminal_q: StateMatrix::zeros(),
            terminal_qv: StateVector::zeros(),
            dynamics: vec![dynamics; n],
            u_lo: vec![InputVector::repeat(f64::NEG_INFINITY); n],
            u_hi: vec![InputVector::repeat(f64::INFINITY); n],
            state: vec![state; n + 1],
        }
    }

    /// Number of stages N.
    pub fn stages(&self) -> usize {
        self.cost.len()
    }

    /// The objective value at a solution (without constant terms).
    pub fn objective(&self, sol: &QpSolution) -> f64 {
        let mut j = 0.0;
        for k in 0..self.stages() {
            let c = &self.cost[k];
            let (x, u) = (&sol.x[k], &sol.u[k]);
            j += 0.5 * x.dot(&(c.q * x)) + x.dot(&(c.s * u)) + 0.5 * u.dot(&(c.r * u));
            j += c.qv.dot(x) + c.rv.dot(u);
        }
        let xn = &sol.x[self.stages()];
        j + 0.5 * xn.dot(&(self.terminal_q * xn)) + self.terminal_qv.dot(xn)
    }

    /// Whether every number of the problem data that enters a solve is finite (bounds may be
    /// infinite).
    pub fn is_finite(&self) -> bool {
        let mut acc = FiniteCheck::default();
        acc.add(self.x0.as_slice());
        acc.add(self.terminal_q.as_slice());
        acc.add(self.terminal_qv.as_slice());
        for c in &self.cost {
            acc.add(c.q.as_slice());
            acc.add(c.s.as_slice());
            acc.add(c.r.as_slice());
            acc.add(c.qv.as_slice());
            acc.add(c.rv.as_slice());
        }
        for d in &self.dynamics {
            acc.add(&[d.dt]);
            acc.add(d.a_om.as_slice());
            acc.add(d.b_om.as_slice());
            acc.add(d.c_om.as_slice());
        }
        acc.is_finite()
    }

    /// C_x'y of state k: the state-box and braking-row multipliers of `sol` mapped to x_k.
    #[inline(always)]
    pub fn state_constraint_transpose(&self, sol: &QpSolution, k: usize) -> StateVector {
        let mut v = sol.dual_x[k];
        for (row, &y) in self.state[k].brake.iter().zip(sol.dual_brake[k].iter()) {
            if y != 0.0 {
                v[row.axis] += row.coef_q * y;
                v[IV + row.axis] += row.coef_v * y;
            }
        }
        v
    }

    /// Input stationarity of (x, u, multipliers) in `sol`: the largest |∂L/∂u_k| (∞-norm), with
    /// the dynamics multipliers from the adjoint recursion (which makes the state stationarity
    /// exact), and its scale, the largest term of the residual (OSQP: max(‖Px‖, ‖A'y‖, ‖q‖)).
    #[inline(always)]
    pub fn stationarity(&self, sol: &QpSolution) -> (f64, f64) {
        let n = self.stages();
        let (mut res, mut scale) = (0.0_f64, 0.0_f64);
        let xn = &sol.x[n];
        let mut nu =
            self.terminal_q * xn + self.terminal_qv + self.state_constraint_transpose(sol, n);
        for k in (0..n).rev() {
            let c = &self.cost[k];
            let (x, u) = (&sol.x[k], &sol.u[k]);
            let grad_u = mat_vec::tr_mul(&c.s, x) + mat_vec::mul(&c.r, u) + c.rv;
            let cty = sol.dual_u[k];
            let btnu = self.dynamics[k].bt_mul(&nu);
            res = res.max((grad_u + cty + btnu).amax());
            scale = scale.max(grad_u.amax()).max(cty.amax()).max(btnu.amax());
            if k > 0 {
                nu = mat_vec::mul(&c.q, x)
                    + mat_vec::mul(&c.s, u)
                    + c.qv
                    + self.state_constraint_transpose(sol, k)
                    + self.dynamics[k].at_mul(&nu);
            }
        }
        (res, scale)
    }

    /// Largest violation of any constraint (bounds, braking rows, dynamics, x_0) at `sol`.
    pub fn max_violation(&self, sol: &QpSolution) -> f64 {
        let mut v: f64 = (sol.x[0] - self.x0).amax();
        for k in 0..self.stages() {
            let next = self.dynamics[k].apply(&sol.x[k], &sol.u[k]);
            v = v.max((next - sol.x[k + 1]).amax());
            for i in 0..NU {
                v = v.max(self.u_lo[k][i] - sol.u[k][i]);
                v = v.max(sol.u[k][i] - self.u_hi[k][i]);
            }
        }
        for k in 1..=self.stages() {
            let s = &self.state[k];
            let x = &sol.x[k];
            for i in 0..NX {
                v = v.max(s.lo[i] - x[i]).max(x[i] - s.hi[i]);
            }
            for row in s.brake.iter() {
                if row.upper.is_finite() {
                    v = v.max(row.eval(x) - row.upper);
                }
            }
        }
        v
    }
}

/// Primal and dual solution of a [`StageQp`]. Duals follow the sign convention y > 0 when an
/// upper bound is active and y < 0 when a lower bound is active; they also serve as warm start.
#[derive(Clone, Debug, PartialEq)]
pub struct QpSolution {
    /// States x_0..x_N.
    pub x: Vec<StateVector>,
    /// Inputs u_0..u_{N−1}.
    pub u: Vec<InputVector>,
    /// Multipliers of the input bounds.
    pub dual_u: Vec<InputVector>,
    /// Multipliers of the state bounds (entry 0 unused).
    pub dual_x: Vec<StateVector>,
    /// Multipliers of the braking rows (entry 0 unused).
    pub dual_brake: Vec<SVector<f64, NB>>,
}

impl QpSolution {
    /// A zero solution for `n` stages.
    pub fn zeros(n: usize) -> Self {
        Self {
            x: vec![StateVector::zeros(); n + 1],
            u: vec![InputVector::zeros(); n],
            dual_u: vec![InputVector::zeros(); n],
            dual_x: vec![StateVector::zeros(); n + 1],
            dual_brake: vec![SVector::zeros(); n + 1],
        }
    }

    /// Number of stages N.
    pub fn stages(&self) -> usize {
        self.u.len()
    }

    /// Shifts the solution one stage towards the start, in place (the last stage is repeated).
    /// The basis of the real-time iteration's warm start on the uniform grid.
    pub fn shift(&mut self) {
        let n = self.stages();
        self.x.copy_within(1..=n, 0);
        self.u.copy_within(1..n, 0);
        self.dual_u.copy_within(1..n, 0);
        self.dual_x.copy_within(1..=n, 0);
        self.dual_brake.copy_within(1..=n, 0);
    }

    /// Copies `other` into `self` without allocating (same number of stages).
    pub fn copy_from(&mut self, other: &QpSolution) {
        self.x.copy_from_slice(&other.x);
        self.u.copy_from_slice(&other.u);
        self.dual_u.copy_from_slice(&other.dual_u);
        self.dual_x.copy_from_slice(&other.dual_x);
        self.dual_brake.copy_from_slice(&other.dual_brake);
    }

    /// Whether every multiplier is finite.
    pub fn duals_finite(&self) -> bool {
        let mut acc = FiniteCheck::default();
        self.dual_u.iter().for_each(|v| acc.add(v.as_slice()));
        self.dual_x.iter().for_each(|v| acc.add(v.as_slice()));
        self.dual_brake.iter().for_each(|v| acc.add(v.as_slice()));
        acc.is_finite()
    }

    /// Whether every entry of x and u is finite.
    pub fn is_finite(&self) -> bool {
        let mut acc = FiniteCheck::default();
        self.x.iter().for_each(|v| acc.add(v.as_slice()));
        self.u.iter().for_each(|v| acc.add(v.as_slice()));
        acc.is_finite()
    }
}
