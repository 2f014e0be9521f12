//! Stage-wise Riccati factorisation and solve of the equality-constrained (dynamics only) LQ
//! problem behind a [`StageQp`], with per-stage Hessian shifts (diagonal on x and u, rank-one on
//! the braking rows). It exploits the dynamics' structure: A_k is the identity/double-integrator
//! pattern plus six dense OM rows, B_k likewise, so products with P cost O(NX²·N_OM), not O(NX³).
//!
//! Backward pass (value function ½x'P_k x + p_k'x):
//! H_uu = R + B'PB, H_ux = S' + B'PA, H_xx = Q + A'PA, K = −H_uu⁻¹H_ux, P_k = H_xx + H_ux'K,
//! and with pc = P_{k+1}c_k + p_{k+1}: h_u = r + B'pc, h_x = q + A'pc, d = −H_uu⁻¹h_u,
//! p_k = h_x + K'h_u. Forward: u_k = K_k x_k + d_k, x_{k+1} = A_k x_k + B_k u_k + c_k.
//!
//! The factorisation computes each stage with the kernels of `riccati_kernels.rs` as G = PB,
//! H_uu, H_uu = L L', H_ux' = S + A'G, F = PA, X = L⁻¹, M = X H_ux, K = −X'M and
//! P_k = Q + A'F − M'M; the work that does not depend on L runs between the columns of the
//! factor, hiding its serial square roots and divisions. The sweeps keep X and apply
//! H_uu⁻¹ = X'X (no substitution chains).

// Index loops here mirror the matrix formulas and the row layout's index arithmetic.
#![allow(clippy::needless_range_loop)]

use nalgebra::SVector;

use crate::dims::*;
use crate::mat_vec;
use crate::qp::{BrakeRow, StageQp};
use crate::riccati_kernels::{self as kernels, Cols, InputCols, Lanes};

/// Per-stage Hessian shifts added to the QP's own Hessian before factorising.
#[derive(Clone, Debug, PartialEq)]
pub struct HessianShift {
    /// Added to diag(Q_k), k = 0..N (index N: terminal).
    pub x_diag: Vec<StateVector>,
    /// Added to diag(R_k), k = 0..N−1.
    pub u_diag: Vec<InputVector>,
    /// Weight w of the rank-one term w·g g' of each braking row g of state k, k = 0..N.
    pub brake_weight: Vec<SVector<f64, NB>>,
}

impl HessianShift {
    /// All-zero shifts for `n` stages.
    pub fn zeros(n: usize) -> Self {
        Self {
            x_diag: vec![StateVector::zeros(); n + 1],
            u_diag: vec![InputVector::zeros(); n],
            brake_weight: vec![SVector::zeros(); n + 1],
        }
    }
}

/// The factorisation failed: H_uu of `stage` was not positive definite (or not finite).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("Riccati factorisation: H_uu of stage {stage} is not positive definite")]
pub struct FactorError {
    /// Stage index.
    pub stage: usize,
}

/// Cholesky factor L (lower, column-major: `l[c][r]` = L_rc) of an NU×NU H_uu, with 1/L_ii.
#[derive(Clone, Copy, Debug, PartialEq)]
struct InputCholesky {
    l: [[f64; NU]; NU],
    inv_diag: [f64; NU],
}

impl InputCholesky {
    const ZERO: Self = Self {
        l: [[0.0; NU]; NU],
        inv_diag: [0.0; NU],
    };
}

/// X = L⁻¹ of a stage's H_uu = L L' by rows (`rows[i][j]` = X_ij; lower triangular, exact
/// zeros above its diagonal), so H_uu⁻¹d = X'(X d) is independent dot products and axpys
/// instead of two chains of substitutions.
#[derive(Clone, Copy, Debug, PartialEq)]
struct InverseFactor {
    rows: [[f64; NU]; NU],
}

impl InverseFactor {
    const ZERO: Self = Self {
        rows: [[0.0; NU]; NU],
    };

    /// From X by rows (as [`kernels::inverse_factor_row`] writes it).
    #[inline(always)]
    fn of(x: &InputCols<NU>) -> Self {
        Self { rows: x.0 }
    }

    /// d ← H_uu⁻¹d = X'(X d): y_i = X[i, :]·d, then d = Σ_j y_j X[j, :]'.
    #[inline(always)]
    fn solve(&self, d: &mut InputVector) {
        let d_in = &d.data.0[0];
        let y: [f64; NU] = std::array::from_fn(|i| {
            let row = &self.rows[i];
            let mut s = 0.0;
            for (a, b) in row.iter().zip(d_in) {
                s += a * b;
            }
            s
        });
        let mut out = [0.0; NU];
        for (row, &yj) in self.rows.iter().zip(&y) {
            axpy(&mut out, yj, row);
        }
        *d = InputVector::from(out);
    }
}

/// Cholesky factor of the symmetric `a` (column-major, lower triangle read); None unless
/// positive definite with finite entries. `between(j, f)` runs after column j with the factor
/// so far (columns 0..=j): work placed there executes while the next column's serial square
/// root and division are in flight.
#[inline(always)]
fn cholesky(
    a: &[[f64; NU]; NU],
    mut between: impl FnMut(usize, &InputCholesky),
) -> Option<InputCholesky> {
    let mut f = InputCholesky::ZERO;
    for j in 0..NU {
        let mut d = a[j][j];
        for k in 0..j {
            d -= f.l[k][j] * f.l[k][j];
        }
        // `!(d > 0)` also rejects NaN.
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        // 1/√d = √d·(1/d): the square root and the division run side by side.
        let ljj = d.sqrt();
        f.l[j][j] = ljj;
        f.inv_diag[j] = ljj * (1.0 / d);
        for i in (j + 1)..NU {
            let mut v = a[j][i];
            for k in 0..j {
                v -= f.l[k][i] * f.l[k][j];
            }
            f.l[j][i] = v * f.inv_diag[j];
        }
        between(j, &f);
    }
    Some(f)
}

/// Floating-point operations (a multiply-add counts 2) of one stage of [`Riccati::factor`],
/// counted from the loops of the kernels (`riccati_kernels.rs`) over the NX useful rows (the
/// padding rows are not counted): the work a GFLOP/s figure of the factorisation divides by.
/// Per term (N_OM = 6 dense OM rows, block starts 0, IV, IO):
/// - F = PA: NX columns of N_OM axpys of length NX, plus the dt·P[:, j − IV] multiply-add of
///   the IV velocity columns;
/// - G = PB: NU columns of h·P[:, i] + dt·P[:, IV + i] (a multiply and a multiply-add per row)
///   and N_OM axpys, each of length NX;
/// - H_uu = R + B'G: NU columns of NU (two multiply-adds) and N_OM axpys of NU, then the
///   symmetrisation (an add and a multiply per pair) and the input shift;
/// - H_ux' = S + A'G: NU columns of the double-integrator sums (an add on each position row,
///   an add and a multiply-add on each velocity row) and N_OM axpys of NX;
/// - the NU×NU Cholesky factor: Σ_j (j multiply-adds for the diagonal, (NU − 1 − j)(j
///   multiply-adds + one multiply) below it);
/// - H_xx = Q + A'F from each column's block start: N_OM axpys of NX − start rows, plus the
///   double-integrator sums (one add on each position row and a multiply-add and an add on each
///   velocity row that lie at or below the block start);
/// - X = L⁻¹ row by row (row i: Σ_{k<i} (k + 1) multiply-adds on the nonzero lanes of the
///   rows above, then i + 1 multiplies);
/// - M = X H_ux and K = −X'M: per column of H_ux two triangular products of NU(NU − 1)/2
///   multiply-adds and NU multiplies;
/// - P's affine term P_{k+1}c_om: N_OM axpys of NX;
/// - P = H_xx − M'M from each column's block start: NU axpys of NX − start rows, plus the
///   NX diagonal shifts.
///
/// The finiteness check, the transposes and mirroring copies and the brake-row terms (at most
/// 4 entries per braking row with a weight) are not counted. Stage 0 skips H_xx and P, so N
/// times this count over-counts a factorisation by (4336 + 5206)/(N·25 278), 0.09 % at N = 409.
pub const fn factor_flops_per_stage() -> usize {
    let axpy = 2;
    // Rows from each column's block start, summed over the NX columns.
    let block_rows = IV * NX + (IO - IV) * (NX - IV) + (NX - IO) * (NX - IO);
    let f = NX * N_OM * NX * axpy + (IO - IV) * NX * axpy;
    let g = NU * NX * (3 + N_OM * axpy);
    let huu = NU * (NU * 2 * axpy + N_OM * NU * axpy) + NU * (NU - 1) + NU;
    let hux = NU * (N_AXES + 3 * N_AXES + N_OM * NX * axpy);
    let mut chol = 0;
    let mut j = 0;
    while j < NU {
        chol += j * axpy + (NU - 1 - j) * (j * axpy + 1);
        j += 1;
    }
    // Position-block columns see both double-integrator row groups, velocity-block columns
    // only the velocity rows, OM columns neither.
    let hxx = N_OM * block_rows * axpy + IV * (N_AXES + 3 * N_AXES) + (IO - IV) * 3 * N_AXES;
    let mut l_inv = 0;
    let mut i = 0;
    while i < NU {
        l_inv += i * (i + 1) / 2 * axpy + i + 1;
        i += 1;
    }
    let m_and_k = NX * 2 * (NU * (NU - 1) / 2 * axpy + NU);
    let p_c = N_OM * NX * axpy;
    let p = NU * block_rows * axpy + NX;
    f + g + huu + hux + chol + hxx + l_inv + m_and_k + p_c + p
}

/// Factorisation storage, allocated once for `n` stages.
#[derive(Clone, Debug)]
pub struct Riccati {
    gain: Vec<GainMatrix>,
    /// X_k = L_k⁻¹ of each stage's H_uu (the sweeps' H_uu⁻¹ products).
    inv_factor: Vec<InverseFactor>,
    p_c: Vec<StateVector>,
    /// Per stage, for the backward sweep's products (rows as contiguous arrays, so each
    /// product is a few axpys): the rows of K_k, and the OM rows of A_k and B_k.
    sweep_rows: Vec<SweepRows>,
}

/// The rows of K_k, of A_k's and of B_k's OM blocks (see [`Riccati`]).
#[derive(Clone, Copy, Debug)]
struct SweepRows {
    gain: [[f64; NX]; NU],
    a_om: [[f64; NX]; N_OM],
    b_om: [[f64; NU]; N_OM],
}

impl SweepRows {
    const ZERO: Self = Self {
        gain: [[0.0; NX]; NU],
        a_om: [[0.0; NX]; N_OM],
        b_om: [[0.0; NU]; N_OM],
    };

    /// B_k'v (the double integrator's part, then the OM rows').
    #[inline(always)]
    fn bt_mul(&self, dt: f64, v: &[f64; NX]) -> [f64; NU] {
        let h = 0.5 * dt * dt;
        let mut out = [0.0; NU];
        for i in 0..NU {
            out[i] = h * v[i] + dt * v[IV + i];
        }
        for l in 0..N_OM {
            axpy(&mut out, v[IO + l], &self.b_om[l]);
        }
        out
    }

    /// A_k'v (the double integrator's part, then the OM rows').
    #[inline(always)]
    fn at_mul(&self, dt: f64, v: &[f64; NX]) -> [f64; NX] {
        let mut out = [0.0; NX];
        for i in 0..N_AXES {
            out[i] = v[i];
            out[IV + i] = dt * v[i] + v[IV + i];
        }
        for l in 0..N_OM {
            axpy(&mut out, v[IO + l], &self.a_om[l]);
        }
        out
    }

    /// y + K_k'h.
    #[inline(always)]
    fn add_gain_t_mul(&self, y: &mut [f64; NX], h: &[f64; NU]) {
        for (row, &hi) in self.gain.iter().zip(h) {
            axpy(y, hi, row);
        }
    }
}

/// y += a·x on fixed-length arrays (vectorised by the compiler).
#[inline(always)]
pub(crate) fn axpy<const L: usize>(y: &mut [f64; L], a: f64, x: &[f64; L]) {
    for (yi, xi) in y.iter_mut().zip(x.iter()) {
        *yi += a * xi;
    }
}

/// The rank-one terms w·g g' of the weighted braking rows g of one state, added to the
/// symmetric `q` (column-major columns of at least NX rows).
#[inline(always)]
fn add_brake_rows<const R: usize>(
    q: &mut [[f64; R]; NX],
    rows: &[BrakeRow; NB],
    w: &SVector<f64, NB>,
) {
    // Most states have no weighted row: one branch-free pass over the bits finds out (−0.0
    // passes it and is skipped below).
    if w.data.0[0].iter().fold(0, |bits, wj| bits | wj.to_bits()) == 0 {
        return;
    }
    for (j, row) in rows.iter().enumerate() {
        let wj = w[j];
        if wj == 0.0 {
            continue;
        }
        let i = row.axis;
        q[i][i] += wj * row.coef_q * row.coef_q;
        q[IV + i][i] += wj * row.coef_q * row.coef_v;
        q[i][IV + i] += wj * row.coef_q * row.coef_v;
        q[IV + i][IV + i] += wj * row.coef_v * row.coef_v;
    }
}

impl Riccati {
    /// Storage for `n` stages.
    pub fn new(n: usize) -> Self {
        Self {
            gain: vec![GainMatrix::zeros(); n],
            inv_factor: vec![InverseFactor::ZERO; n],
            p_c: vec![StateVector::zeros(); n],
            sweep_rows: vec![SweepRows::ZERO; n],
        }
    }

    /// Number of stages this storage was made for.
    pub fn stages(&self) -> usize {
        self.gain.len()
    }

    /// Backward factorisation of the QP's Hessian plus `shift`. On x86-64 with AVX2 and FMA
    /// it runs on those registers with fused multiply-adds, elsewhere on the portable path:
    /// the two agree to rounding, so results are bit-reproducible per CPU kind, not across.
    pub fn factor(&mut self, qp: &StageQp, shift: &HessianShift) -> Result<(), FactorError> {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                // SAFETY: the CPU supports the features the function is compiled for.
                return unsafe { self.factor_avx2_fma(qp, shift) };
            }
        }
        self.factor_portable(qp, shift)
    }

    /// [`Self::factor`] on AVX2/FMA registers (chosen at run time when the CPU has them).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn factor_avx2_fma(
        &mut self,
        qp: &StageQp,
        shift: &HessianShift,
    ) -> Result<(), FactorError> {
        // SAFETY: the CPU has AVX2 and FMA (the caller's promise).
        unsafe { self.factor_lanes::<kernels::Avx2>(qp, shift) }
    }

    /// [`Self::factor`] compiled for the baseline target only (no run-time CPU dispatch): the
    /// same kernels on plain four-lane arrays, with separate multiplies and adds (so its
    /// results agree with the dispatched path's to rounding, not bit for bit). Public so
    /// benchmarks can compare the two code paths.
    pub fn factor_portable(
        &mut self,
        qp: &StageQp,
        shift: &HessianShift,
    ) -> Result<(), FactorError> {
        // SAFETY: `Portable` needs no CPU feature; the kernels' pointers stay in their arrays.
        unsafe { self.factor_lanes::<kernels::Portable>(qp, shift) }
    }

    /// The backward recursion of the module docs, stage by stage on padded column-major
    /// scratch (see [`crate::riccati_kernels`]); P is kept full and exactly symmetric (the
    /// rows above each column's block are mirrored).
    ///
    /// # Safety
    /// The CPU must support what `V`'s operations are compiled for.
    #[inline(always)]
    unsafe fn factor_lanes<V: Lanes>(
        &mut self,
        qp: &StageQp,
        shift: &HessianShift,
    ) -> Result<(), FactorError> {
        let n = qp.stages();
        let mut p = Cols::<NX>::ZERO;
        for (col, q) in p.0.iter_mut().zip(&qp.terminal_q.data.0) {
            col[..NX].copy_from_slice(q);
        }
        for i in 0..NX {
            p.0[i][i] += shift.x_diag[n][i];
        }
        add_brake_rows(&mut p.0, &qp.state[n].brake, &shift.brake_weight[n]);
        let mut f = Cols::<NX>::ZERO;
        let mut g = Cols::<NU>::ZERO;
        let mut hut = Cols::<NU>::ZERO;
        let mut m = Cols::<NU>::ZERO;
        let mut l_inv = InputCols::<NU>::ZERO;
        let mut a_om_t = Cols::<N_OM>::ZERO;
        let mut b_om_t = InputCols::<N_OM>::ZERO;
        for k in (0..n).rev() {
            // The next stage's inputs, asked for before this stage's work: where the caller's
            // loop has evicted them (the `riccati_factor_409_cold` bench) their loads then
            // overlap this stage's arithmetic; cached, it changes nothing. Not the braking rows
            // (2 KiB a state): most states have no weighted row, so the factorisation never
            // reads them, and fetching them anyway cost 14 % of a factorisation in
            // `cuebench run`.
            if k > 0 {
                let j = k - 1;
                let c = &qp.cost[j];
                prefetch(&c.q);
                prefetch(&c.s);
                prefetch(&c.r);
                prefetch(&qp.dynamics[j]);
                prefetch(&shift.x_diag[j]);
                prefetch(&shift.u_diag[j]);
                prefetch(&shift.brake_weight[j]);
            }
            let dynamics = &qp.dynamics[k];
            let cost = &qp.cost[k];
            let dt = dynamics.dt;
            // SAFETY: the kernels' pointers stay in their arrays; the CPU supports `V`.
            unsafe {
                kernels::transpose_om::<V>(&dynamics.a_om, &dynamics.b_om, &mut a_om_t, &mut b_om_t)
            };
            // SAFETY (all kernels): every pointer they form lies in the arrays passed in; the
            // CPU supports `V` (the caller's promise).
            let mut huu = unsafe {
                kernels::pb::<V>(&p, &dynamics.b_om, dt, &mut g);
                kernels::huu::<V>(&g, &cost.r, &b_om_t, dt)
            };
            for i in 0..NU {
                for r in (i + 1)..NU {
                    let m = 0.5 * (huu[i][r] + huu[r][i]);
                    huu[i][r] = m;
                    huu[r][i] = m;
                }
                huu[i][i] += shift.u_diag[k][i];
            }
            // H_uu = L L' (column-major L). H_ux' = S + A'G and F = P A (needed for H_xx only,
            // so not at stage 0) do not depend on the factor: they run between its columns.
            let mut unit = 0;
            cholesky(&huu, |j, partial| {
                for _ in 0..2 {
                    // SAFETY: as above.
                    unsafe {
                        if unit < kernels::HUX_UNITS {
                            kernels::hux_t_unit::<V>(&g, &cost.s, &a_om_t, dt, unit, &mut hut);
                        } else if k > 0 && unit < kernels::HUX_UNITS + kernels::PA_UNITS {
                            let u = unit - kernels::HUX_UNITS;
                            kernels::pa_unit::<V>(&p, &dynamics.a_om, dt, u, &mut f);
                        }
                    }
                    unit += 1;
                }
                // Row j of X = L⁻¹ and of M = X H_ux (H_ux rows 2u, 2u + 1 come from unit u,
                // run after column u/2 ≤ j, so rows 0..=j are done).
                // SAFETY: as above.
                unsafe {
                    kernels::inverse_factor_row::<V>(&partial.l, &partial.inv_diag, j, &mut l_inv);
                    kernels::m_row::<V>(&hut, &l_inv, j, &mut m);
                }
            })
            .ok_or(FactorError { stage: k })?;
            const { assert!(2 * NU >= kernels::HUX_UNITS + kernels::PA_UNITS) };
            // K = −X'M = −H_uu⁻¹H_ux and P_k = H_xx − M'M = H_xx + H_ux'K.
            // SAFETY: as above.
            let finite = unsafe {
                kernels::p_times_c::<V>(&p, &dynamics.c_om.data.0[0], &mut self.p_c[k].data.0[0]);
                kernels::gain::<V>(&m, &l_inv, &mut self.gain[k], &mut self.sweep_rows[k].gain)
            };
            if !finite {
                return Err(FactorError { stage: k });
            }
            if k > 0 {
                // SAFETY: as above.
                unsafe {
                    kernels::p_lower::<V>(&f, &cost.q, &a_om_t, &m, dt, &mut p);
                    kernels::mirror_upper::<V>(&mut p);
                }
                let pm = &mut p.0;
                for i in 0..NX {
                    pm[i][i] += shift.x_diag[k][i];
                }
                // Symmetric terms: P stays exactly symmetric.
                add_brake_rows(pm, &qp.state[k].brake, &shift.brake_weight[k]);
            }
            self.inv_factor[k] = InverseFactor::of(&l_inv);
            let rows = &mut self.sweep_rows[k];
            for (row, col) in rows.a_om.iter_mut().zip(&a_om_t.0) {
                row.copy_from_slice(&col[..NX]);
            }
            rows.b_om = b_om_t.0;
        }
        Ok(())
    }

    /// Solves the factorised problem with extra linear terms `lin_x` (k = 0..N) and `lin_u`
    /// (k = 0..N−1) added to the QP's own, from the QP's x_0; writes x (N+1) and u (N).
    #[inline(always)]
    pub fn solve(
        &self,
        qp: &StageQp,
        lin_x: &[StateVector],
        lin_u: &[InputVector],
        x: &mut [StateVector],
        u: &mut [InputVector],
    ) {
        let (none_x, none_u): (&mut [Vec<StateVector>], &mut [Vec<InputVector>]) =
            (&mut [], &mut []);
        self.sweep(qp, Some((lin_x, lin_u)), x, u, &[], none_x, none_u);
    }

    /// Solves the homogeneous part of the factorised problem for one constraint row: x_0 = 0,
    /// no affine dynamics term and none of the QP's own linear terms, only `row.lin_x` on
    /// x_`row.stage` and `row.lin_u` on u_`row.stage` (zero for stage N). Writes the minimiser
    /// −G·c, with G the dynamics-constrained inverse of the factorised Hessian (a low-rank
    /// correction's column).
    #[inline(always)]
    pub fn solve_homogeneous(
        &self,
        qp: &StageQp,
        row: &RowTerms,
        x: &mut [StateVector],
        u: &mut [InputVector],
    ) {
        let rows = std::slice::from_ref(row);
        self.sweep(qp, None, &mut [], &mut [], rows, &mut [x], &mut [u]);
    }

    /// [`Self::solve`] and, in the same two sweeps over the stages, the homogeneous solves of
    /// `rows` (each as [`Self::solve_homogeneous`], into `col_x[j]`, `col_u[j]`): each stage's
    /// factor and dynamics are read from memory once for all of them. Every solve's arithmetic
    /// is exactly the one it has alone. At most [`MAX_COLUMNS`] rows, with a state and an input
    /// column each.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn solve_with_columns<X, U>(
        &self,
        qp: &StageQp,
        lin_x: &[StateVector],
        lin_u: &[InputVector],
        x: &mut [StateVector],
        u: &mut [InputVector],
        rows: &[RowTerms],
        col_x: &mut [X],
        col_u: &mut [U],
    ) where
        X: AsMut<[StateVector]>,
        U: AsMut<[InputVector]>,
    {
        self.sweep(qp, Some((lin_x, lin_u)), x, u, rows, col_x, col_u);
    }

    /// The backward and forward sweeps of [`Self::solve_with_columns`]; without linear terms
    /// the main solve is skipped (x and u untouched). The feedforward terms d_k are kept in u_k
    /// between the sweeps (u_k = K_k x_k + d_k then overwrites them).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn sweep<X, U>(
        &self,
        qp: &StageQp,
        main: Option<(&[StateVector], &[InputVector])>,
        x: &mut [StateVector],
        u: &mut [InputVector],
        rows: &[RowTerms],
        col_x: &mut [X],
        col_u: &mut [U],
    ) where
        X: AsMut<[StateVector]>,
        U: AsMut<[InputVector]>,
    {
        let n = qp.stages();
        let m = rows.len();
        assert!(m <= MAX_COLUMNS, "at most {MAX_COLUMNS} columns per sweep");
        assert!(
            col_x.len() >= m && col_u.len() >= m,
            "a state and an input column per row"
        );
        let (col_x, col_u) = (&mut col_x[..m], &mut col_u[..m]);
        let mut p = main.map_or(StateVector::zeros(), |(lin_x, _)| qp.terminal_qv + lin_x[n]);
        // Each column's value-function gradient; its backward pass starts at its stage, since
        // nothing above it carries a linear term.
        let mut col_p = [StateVector::zeros(); MAX_COLUMNS];
        for (row, cp) in rows.iter().zip(col_p.iter_mut()) {
            if row.stage >= n {
                *cp = row.lin_x;
            }
        }
        for k in (0..n).rev() {
            let dynamics = &qp.dynamics[k];
            let inv_factor = &self.inv_factor[k];
            let (rows_k, dt) = (&self.sweep_rows[k], dynamics.dt);
            if let Some((lin_x, lin_u)) = main {
                let cost = &qp.cost[k];
                let pc = (self.p_c[k] + p).data.0[0];
                let hu = cost.rv + lin_u[k] + InputVector::from(rows_k.bt_mul(dt, &pc));
                let mut d = hu;
                inv_factor.solve(&mut d);
                u[k] = -d;
                if k > 0 {
                    let mut next = (cost.qv + lin_x[k]).data.0[0];
                    axpy(&mut next, 1.0, &rows_k.at_mul(dt, &pc));
                    rows_k.add_gain_t_mul(&mut next, &hu.data.0[0]);
                    p = StateVector::from(next);
                }
            }
            for ((row, cp), cu) in rows.iter().zip(col_p.iter_mut()).zip(col_u.iter_mut()) {
                let cu = cu.as_mut();
                let top = row.stage.min(n);
                if k > top {
                    cu[k] = InputVector::zeros();
                    continue;
                }
                let mut hu = InputVector::from(rows_k.bt_mul(dt, &cp.data.0[0]));
                if k == top {
                    hu += row.lin_u;
                }
                let mut d = hu;
                inv_factor.solve(&mut d);
                cu[k] = -d;
                if k > 0 {
                    let mut next = rows_k.at_mul(dt, &cp.data.0[0]);
                    if k == top {
                        axpy(&mut next, 1.0, &row.lin_x.data.0[0]);
                    }
                    rows_k.add_gain_t_mul(&mut next, &hu.data.0[0]);
                    *cp = StateVector::from(next);
                }
            }
        }
        if main.is_some() {
            x[0] = qp.x0;
        }
        for c in col_x.iter_mut() {
            c.as_mut()[0] = StateVector::zeros();
        }
        for k in 0..n {
            let (dynamics, gain) = (&qp.dynamics[k], &self.gain[k]);
            if main.is_some() {
                let uk = mat_vec::mul(gain, &x[k]) + u[k];
                u[k] = uk;
                x[k + 1] = dynamics.apply(&x[k], &uk);
            }
            for (cx, cu) in col_x.iter_mut().zip(col_u.iter_mut()) {
                let (cx, cu) = (cx.as_mut(), cu.as_mut());
                let uk = mat_vec::mul(gain, &cx[k]) + cu[k];
                cu[k] = uk;
                cx[k + 1] = dynamics.apply_linear(&cx[k], &uk);
            }
        }
    }
}

/// Most homogeneous solves one sweep of [`Riccati::solve_with_columns`] carries.
pub const MAX_COLUMNS: usize = 16;

/// A constraint row c as the linear terms of a homogeneous solve: its parts on x and u of
/// its stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowTerms {
    /// The row's stage k (0..=N).
    pub stage: usize,
    /// The row's part on x_k.
    pub lin_x: StateVector,
    /// The row's part on u_k (ignored for k = N).
    pub lin_u: InputVector,
}

/// Largest stationarity residual (∞-norm over the input gradients) of (x, u) for the QP's cost
/// and dynamics, ignoring bounds: zero at the solution of the unconstrained LQ problem. The
/// dynamics multipliers come from the adjoint recursion ν_{N−1} = Q_N x_N + q_N,
/// ν_{k−1} = Q_k x_k + S_k u_k + q_k + A_k'ν_k.
pub fn lq_stationarity_residual(qp: &StageQp, x: &[StateVector], u: &[InputVector]) -> f64 {
    let n = qp.stages();
    let mut nu = qp.terminal_q * x[n] + qp.terminal_qv;
    let mut worst: f64 = 0.0;
    for k in (0..n).rev() {
        let c = &qp.cost[k];
        let ru = c.s.tr_mul(&x[k]) + c.r * u[k] + c.rv + qp.dynamics[k].bt_mul(&nu);
        worst = worst.max(ru.amax());
        nu = c.q * x[k] + c.s * u[k] + c.qv + qp.dynamics[k].at_mul(&nu);
    }
    worst
}

/// Asks the memory system for every cache line of `r` (a hint: no fault, no effect on
/// results).
#[inline(always)]
fn prefetch<T>(r: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let p = (r as *const T).cast::<i8>();
        let mut off = 0;
        while off < std::mem::size_of::<T>() {
            // SAFETY: a prefetch never faults; the address lies in `r`.
            #[allow(unused_unsafe)]
            unsafe {
                _mm_prefetch::<_MM_HINT_T0>(p.add(off))
            };
            off += 64;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_factorisation_flop_count_matches_the_hand_count() {
        // By hand from the kernels at NX = 22, NU = 8, N_OM = 6 (block rows 8·22 + 8·14 + 6·6 =
        // 324): F 5808 + 352, G 8·22·15 = 2640, H_uu 1024 + 56 + 8, H_ux' 8·(8 + 24 + 264) =
        // 2368, Cholesky 196, H_xx 3888 + 448, L⁻¹ 2·84 + 36 = 204, M and K 22·2·(56 + 8) =
        // 2816, P c 264, P 5184 + 22.
        assert_eq!(factor_flops_per_stage(), 25_278);
    }

    #[test]
    fn a_non_finite_gain_is_a_factorisation_error_of_its_stage() {
        // H_uu = R = I is positive definite at every stage; only the cross term of stage 1 is
        // not finite, so only the gain check can catch it, and at stage 1 (stage 2, factorised
        // first, is clean).
        let mut qp = StageQp::zeros(3);
        for c in qp.cost.iter_mut() {
            c.r = InputMatrix::identity();
        }
        let shift = HessianShift::zeros(3);
        let mut riccati = Riccati::new(3);
        assert_eq!(riccati.factor(&qp, &shift), Ok(()));
        for bad in [f64::NAN, f64::INFINITY] {
            let mut q = qp.clone();
            q.cost[1].s[(2, 5)] = bad;
            assert_eq!(riccati.factor(&q, &shift), Err(FactorError { stage: 1 }));
        }
    }
}
