//! Builds the cycle's [`StageQp`] in place from a linearisation trajectory: the linearised
//! output of eq. (8), the OM augmentation (13)–(15), the axis bounds and the linearised braking
//! constraint. No allocation per cycle.

use nalgebra::SMatrix;

use crate::config::{MpcConfig, TerminalConstraint};
use crate::dims::*;
use crate::grid::TimeGrid;
use crate::oscillation_model::DiscreteOm;
use crate::output_model::OutputJacobians;
use crate::qp::{BrakeRow, CostFactor, StageQp};
use crate::riccati::axpy;

/// Constant data derived once from the configuration.
#[derive(Clone, Debug)]
pub struct QpBuilder {
    /// Time grid.
    pub grid: TimeGrid,
    /// Discrete OM per stage (steps may differ on a non-uniform grid).
    pub om: Vec<DiscreteOm>,
    wy: OutputVector,
    wu: InputVector,
    wx: StateVector,
    wxn: StateVector,
    neutral: StateVector,
    x_lo: StateVector,
    x_hi: StateVector,
    u_max: InputVector,
    /// The braking rows of every state (see [`Self::brake_rows`]).
    brake: [BrakeRow; NB],
    terminal: TerminalConstraint,
}

/// The linearised output of one stage: y ≈ jx·x + ju·u + e (kinematic, before the OM).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearOutput {
    /// ∂y/∂x (the OM columns are zero).
    pub jx: SMatrix<f64, NY, NX>,
    /// ∂y/∂u.
    pub ju: SMatrix<f64, NY, NU>,
    /// Affine term.
    pub e: OutputVector,
}

impl LinearOutput {
    /// The linearisation of `jac` taken at (x̄, ū).
    pub fn new(jac: &OutputJacobians, x: &StateVector, u: &InputVector) -> Self {
        let mut jx = SMatrix::<f64, NY, NX>::zeros();
        jx.fixed_columns_mut::<N_AXES>(0).copy_from(&jac.dy_dq);
        jx.fixed_columns_mut::<N_AXES>(IV).copy_from(&jac.dy_dqd);
        let ju = jac.dy_dqdd;
        let e = jac.y - jx * x - ju * u;
        Self { jx, ju, e }
    }

    /// The linearised kinematic output at (x, u).
    pub fn eval(&self, x: &StateVector, u: &InputVector) -> OutputVector {
        self.jx * x + self.ju * u + self.e
    }
}

impl QpBuilder {
    /// Derives the constant data of a validated configuration.
    pub fn new(config: &MpcConfig) -> Self {
        let grid = TimeGrid::new(config);
        let om = grid
            .dt
            .iter()
            .map(|dt| DiscreteOm::new(&config.oscillation_model, *dt))
            .collect();
        let w = &config.weights;
        let sq = |v: f64| v * v;
        let mut wx = StateVector::zeros();
        let mut wxn = StateVector::zeros();
        let mut neutral = StateVector::zeros();
        for i in 0..2 * N_AXES {
            wx[i] = sq(w.state[i]);
            wxn[i] = sq(w.terminal[i]);
            neutral[i] = config.neutral[i];
        }
        let l = &config.limits;
        let mut x_lo = StateVector::repeat(f64::NEG_INFINITY);
        let mut x_hi = StateVector::repeat(f64::INFINITY);
        for i in 0..N_AXES {
            x_lo[i] = l.position_min[i];
            x_hi[i] = l.position_max[i];
            x_lo[IV + i] = -l.velocity_max[i];
            x_hi[IV + i] = l.velocity_max[i];
        }
        let brake_accel = AxisVector::from_column_slice(&l.acceleration_max)
            * config.braking.acceleration_fraction;
        let chord_speeds = config
            .braking
            .chord_speed_fractions
            .map(|f| AxisVector::from_column_slice(&l.velocity_max) * f);
        Self {
            brake: brake_rows(&x_lo, &x_hi, &brake_accel, &chord_speeds),
            grid,
            om,
            wy: OutputVector::from_iterator(w.output.iter().map(|v| sq(*v))),
            wu: InputVector::from_iterator(w.input.iter().map(|v| sq(*v))),
            wx,
            wxn,
            neutral,
            x_lo,
            x_hi,
            u_max: InputVector::from_column_slice(&l.acceleration_max),
            terminal: config.terminal_constraint,
        }
    }

    /// Number of stages.
    pub fn stages(&self) -> usize {
        self.grid.stages()
    }

    /// The OM-augmented output y_o of eq. (14) at stage k from the kinematic linearisation:
    /// returns (Cy, Dy, ey) with y_o ≈ Cy x + Dy u + ey.
    pub fn om_output(
        &self,
        k: usize,
        lin: &LinearOutput,
    ) -> (SMatrix<f64, NY, NX>, SMatrix<f64, NY, NU>, OutputVector) {
        let om = &self.om[k];
        let mut cy = lin.jx;
        let mut dy = lin.ju;
        let mut ey = lin.e;
        let jf = om.d * lin.jx.fixed_rows::<3>(0);
        cy.fixed_rows_mut::<3>(0).copy_from(&jf);
        let mut co = cy.fixed_view_mut::<3, N_OM>(0, IO);
        co += om.c;
        let df = om.d * lin.ju.fixed_rows::<3>(0);
        dy.fixed_rows_mut::<3>(0).copy_from(&df);
        let ef = om.d * lin.e.fixed_rows::<3>(0);
        ey.fixed_rows_mut::<3>(0).copy_from(&ef);
        (cy, dy, ey)
    }

    /// Fills `qp` for initial state `x0`, the output linearisations `lin` (k = 0..N−1) taken
    /// along the rolled-out previous plan, and the reference on the grid `reference`
    /// (k = 0..N−1).
    pub fn build(
        &self,
        qp: &mut StageQp,
        x0: &StateVector,
        lin: &[LinearOutput],
        reference: &[OutputVector],
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                // SAFETY: the CPU supports the features the function is compiled for.
                return unsafe { self.build_avx2_fma(qp, x0, lin, reference) };
            }
        }
        self.build_portable(qp, x0, lin, reference)
    }

    /// [`Self::build`] compiled for AVX2 and FMA (chosen at run time when the CPU has them;
    /// the same arithmetic: Rust never fuses a multiply and an add on its own).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn build_avx2_fma(
        &self,
        qp: &mut StageQp,
        x0: &StateVector,
        lin: &[LinearOutput],
        reference: &[OutputVector],
    ) {
        self.build_portable(qp, x0, lin, reference)
    }

    /// [`Self::build`] for the baseline target.
    #[inline(always)]
    fn build_portable(
        &self,
        qp: &mut StageQp,
        x0: &StateVector,
        lin: &[LinearOutput],
        reference: &[OutputVector],
    ) {
        let n = self.stages();
        qp.x0 = *x0;
        for k in 0..n {
            let w2 = 2.0 * self.grid.weight[k];
            let om = &self.om[k];
            let l = &lin[k];
            // Dynamics (13): o⁺ = Ao o + Bo f, f linearised.
            let d = &mut qp.dynamics[k];
            d.dt = self.grid.dt[k];
            d.a_om = om.b * l.jx.fixed_rows::<3>(0);
            let mut ao = d.a_om.fixed_columns_mut::<N_OM>(IO);
            ao += om.a;
            d.b_om = om.b * l.ju.fixed_rows::<3>(0);
            d.c_om = om.b * l.e.fixed_rows::<3>(0);
            // Cost (8) with the OM output (14): its rank-6 part is Z'Z with Z = W^½·Cy, and
            // V = W^½·Dy, W^½·(ey − ŷ) likewise, built row by row as fixed-length axpys (Q and
            // R come out exactly symmetric).
            let (cy, dy, ey) = self.om_output(k, l);
            let err = ey - reference[k];
            let mut z = [[0.0; NX]; NY];
            let mut v = [[0.0; NU]; NY];
            let mut e = [0.0; NY];
            let cyd = &cy.data.0;
            let dyd = &dy.data.0;
            for j in 0..NY {
                let sw = (self.wy[j] * w2).sqrt();
                for col in 0..NX {
                    z[j][col] = sw * cyd[col][j];
                }
                for i in 0..NU {
                    v[j][i] = sw * dyd[i][j];
                }
                e[j] = sw * err[j];
            }
            let c = &mut qp.cost[k];
            row_products(&z, &z, &mut c.q.data.0);
            row_products(&z, &v, &mut c.s.data.0);
            row_products(&v, &v, &mut c.r.data.0);
            let (mut qv, mut rv) = ([0.0; NX], [0.0; NU]);
            for j in 0..NY {
                axpy(&mut qv, e[j], &z[j]);
                axpy(&mut rv, e[j], &v[j]);
            }
            c.qv = StateVector::from(qv);
            c.rv = InputVector::from(rv);
            for i in 0..NX {
                c.q[(i, i)] += w2 * self.wx[i];
                c.qv[i] -= w2 * self.wx[i] * self.neutral[i];
            }
            for i in 0..NU {
                c.r[(i, i)] += w2 * self.wu[i];
            }
            c.factor = Some(CostFactor {
                z,
                v,
                q_diag: self.wx * w2,
                r_diag: self.wu * w2,
            });
            qp.u_lo[k] = -self.u_max;
            qp.u_hi[k] = self.u_max;
        }
        qp.terminal_q = StateMatrix::from_diagonal(&(self.wxn * 2.0));
        qp.terminal_qv = -(self.wxn.component_mul(&self.neutral)) * 2.0;
        for s in qp.state.iter_mut().skip(1) {
            s.lo = self.x_lo;
            s.hi = self.x_hi;
            s.brake = self.brake;
        }
        if self.terminal == TerminalConstraint::Rest {
            let s = &mut qp.state[n];
            for i in 0..N_AXES {
                s.lo[IV + i] = 0.0;
                s.hi[IV + i] = 0.0;
            }
        }
    }

    /// Adds the real-time iteration's linearisation damping to a built `qp`: w_k·`weight`·
    /// ‖u_k − ū_k‖² per stage (w_k the stage weight of eq. (8), ū the inputs the QP was
    /// linearised along, m/s² and rad/s²; `weight` in the units of a squared input weight of
    /// eq. (8)). A Levenberg–Marquardt term: it vanishes where the plan is the linearisation
    /// trajectory, so a fixed point of the iteration is a fixed point without it, but it damps
    /// the Gauss–Newton step across cycles, which without it can alternate with period two
    /// (issue 16).
    pub fn damp_linearisation(&self, qp: &mut StageQp, u_lin: &[InputVector], weight: f64) {
        for ((c, u), &w) in qp.cost.iter_mut().zip(u_lin).zip(&self.grid.weight) {
            let w2 = 2.0 * w * weight;
            for i in 0..NU {
                c.r[(i, i)] += w2;
                c.rv[i] -= w2 * u[i];
            }
            if let Some(f) = c.factor.as_mut() {
                f.r_diag.add_scalar_mut(w2);
            }
        }
    }

    /// The braking rows of a state (the same for every stage): for each limited axis and each
    /// direction, the chords of the boundary q̇² = 2·a_b·(distance) between consecutive speeds
    /// 0, s_1, …, s_4.
    pub fn brake_rows(&self) -> &[BrakeRow; NB] {
        &self.brake
    }
}

/// A'B for A (NY×L) and B (NY×C) given by their rows, into column-major storage
/// (`out[column][row]`): column i is Σ_j B[j][i]·A[j], j ascending, as fixed-length axpys.
#[inline(always)]
fn row_products<const L: usize, const C: usize>(
    a: &[[f64; L]; NY],
    b: &[[f64; C]; NY],
    out: &mut [[f64; L]; C],
) {
    for (i, col) in out.iter_mut().enumerate() {
        let mut sum = [0.0; L];
        for (aj, bj) in a.iter().zip(b) {
            axpy(&mut sum, bj[i], aj);
        }
        *col = sum;
    }
}

/// See [`QpBuilder::brake_rows`]: braking acceleration a_b and chord speeds s_c per axis.
fn brake_rows(
    x_lo: &StateVector,
    x_hi: &StateVector,
    brake_accel: &AxisVector,
    chord_speeds: &[AxisVector; BRAKE_CHORDS],
) -> [BrakeRow; NB] {
    let mut rows = [BrakeRow::INACTIVE; NB];
    for i in 0..N_AXES {
        if !x_hi[i].is_finite() {
            continue;
        }
        let a = brake_accel[i];
        for c in 0..BRAKE_CHORDS {
            let s0 = if c == 0 { 0.0 } else { chord_speeds[c - 1][i] };
            let s1 = chord_speeds[c][i];
            let base = 2 * BRAKE_CHORDS * i;
            rows[base + c] = chord(i, a, s0, s1, x_hi[i], 1.0);
            rows[base + BRAKE_CHORDS + c] = chord(i, a, s0, s1, x_lo[i], -1.0);
        }
    }
    rows
}

/// The chord of the boundary of the convex braking set {σv ≤ √(2a·σ(limit − q))} (σ = +1
/// towards the upper limit, −1 towards the lower) between its points at speeds s0 < s1:
/// (s0 + s1)·σv + 2a·σq ≤ 2a·σ·limit + s0·s1, normalised to a unit-norm row. Between the two
/// points the chord lies inside the set (concavity), so the rows are conservative.
fn chord(axis: usize, a: f64, s0: f64, s1: f64, limit: f64, sigma: f64) -> BrakeRow {
    let coef_q = 2.0 * a * sigma;
    let coef_v = (s0 + s1) * sigma;
    let upper = 2.0 * a * sigma * limit + s0 * s1;
    let norm = (coef_q * coef_q + coef_v * coef_v).sqrt();
    BrakeRow {
        axis,
        coef_q: coef_q / norm,
        coef_v: coef_v / norm,
        upper: upper / norm,
    }
}
