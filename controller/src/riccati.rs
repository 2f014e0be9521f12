//! Stage-wise Riccati factorisation and solve of the equality-constrained (dynamics only) LQ
//! problem behind a [`StageQp`], with per-stage Hessian shifts (diagonal on x and u, rank-one on
//! the braking rows). It exploits the dynamics' structure: A_k is the identity/double-integrator
//! pattern plus six dense OM rows, B_k likewise, so products with P cost O(NX²·N_OM), not O(NX³).
//!
//! Backward pass (value function ½x'P_k x + p_k'x):
//! H_uu = R + B'PB, H_ux = S' + B'PA, H_xx = Q + A'PA, K = −H_uu⁻¹H_ux, P_k = H_xx + H_ux'K,
//! and with pc = P_{k+1}c_k + p_{k+1}: h_u = r + B'pc, h_x = q + A'pc, d = −H_uu⁻¹h_u,
//! p_k = h_x + K'h_u. Forward: u_k = K_k x_k + d_k, x_{k+1} = A_k x_k + B_k u_k + c_k.

// Index loops here mirror the matrix formulas and the row layout's index arithmetic.
#![allow(clippy::needless_range_loop)]

use nalgebra::SVector;

use crate::dims::*;
use crate::mat_vec;
use crate::qp::{BrakeRow, StageQp};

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

    /// d ← H_uu⁻¹d = L'⁻¹L⁻¹d.
    #[inline(always)]
    fn solve(&self, d: &mut InputVector) {
        for i in 0..NU {
            let mut v = d[i];
            for j in 0..i {
                v -= self.l[j][i] * d[j];
            }
            d[i] = v * self.inv_diag[i];
        }
        for i in (0..NU).rev() {
            let mut v = d[i];
            for j in (i + 1)..NU {
                v -= self.l[i][j] * d[j];
            }
            d[i] = v * self.inv_diag[i];
        }
    }
}

/// Cholesky factor of the symmetric `a` (column-major); None unless positive definite with
/// finite entries.
#[inline]
fn cholesky(a: &[[f64; NU]; NU]) -> Option<InputCholesky> {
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
        let ljj = d.sqrt();
        f.l[j][j] = ljj;
        f.inv_diag[j] = 1.0 / ljj;
        for i in (j + 1)..NU {
            let mut v = a[j][i];
            for k in 0..j {
                v -= f.l[k][i] * f.l[k][j];
            }
            f.l[j][i] = v * f.inv_diag[j];
        }
    }
    Some(f)
}

/// Floating-point operations (a multiply-add counts 2) of one stage of [`Riccati::factor`],
/// counted from its loops: the work a GFLOP/s figure of the factorisation divides by. Per term,
/// in the order the loop body does them (N_OM = 6 dense OM rows, block starts 0, IV, IO):
/// - F = PA: NX columns of N_OM axpys of length NX, plus the dt·P[:, j − IV] axpy of the IV
///   velocity columns;
/// - G = PB: NU columns of h·P[:, i] + dt·P[:, IV + i] (two multiplies and an add per row) and
///   N_OM axpys, each of length NX;
/// - H_xx = Q + A'F from each column's block start: N_OM axpys of NX − start rows, plus the
///   double-integrator sums (one add on each position row and a multiply and two adds on each
///   velocity row that lie at or below the block start);
/// - H_ux' = S' + B'F: NX columns of NU (two multiplies and two adds) and N_OM axpys of NU;
/// - H_uu = R + B'G: NU columns of NU (two multiplies and two adds) and N_OM axpys of NU, then the
///   symmetrisation (an add and a multiply per pair) and the input shift;
/// - the NU×NU Cholesky factor: Σ_j (j multiply-adds for the diagonal, (NU − 1 − j)(j
///   multiply-adds + one multiply) below it);
/// - M = L⁻¹H_ux and K = −L'⁻¹M: NU(NU − 1)/2 axpys of length NX each, plus an NX-long scaling
///   per row (and the negation of K's rows);
/// - P's affine term P_{k+1}c_om: N_OM axpys of NX;
/// - P = H_xx − M'M from each column's block start: NU axpys of NX − start rows, plus the
///   NX diagonal shifts.
///
/// The finiteness check, the mirroring copies and the brake-row terms (at most 4 entries per
/// braking row with a weight) are not counted.
pub const fn factor_flops_per_stage() -> usize {
    let axpy = 2;
    // Rows from each column's block start, summed over the NX columns.
    let block_rows = IV * NX + (IO - IV) * (NX - IV) + (NX - IO) * (NX - IO);
    let f = NX * N_OM * NX * axpy + (IO - IV) * NX * axpy;
    let g = NU * NX * (3 + N_OM * axpy);
    // Position-block columns see both double-integrator row groups, velocity-block columns
    // only the velocity rows, OM columns neither.
    let hxx = N_OM * block_rows * axpy + IV * (N_AXES + 3 * N_AXES) + (IO - IV) * 3 * N_AXES;
    let hux = NX * (NU * 2 * axpy + N_OM * NU * axpy);
    let huu = NU * (NU * 2 * axpy + N_OM * NU * axpy) + NU * (NU - 1) + NU;
    let mut chol = 0;
    let mut j = 0;
    while j < NU {
        chol += j * axpy + (NU - 1 - j) * (j * axpy + 1);
        j += 1;
    }
    let tri = NU * (NU - 1) / 2 * NX * axpy + NU * NX;
    let m_and_k = 2 * tri + NU * NX;
    let p_c = N_OM * NX * axpy;
    let p = NU * block_rows * axpy + NX;
    f + g + hxx + hux + huu + chol + m_and_k + p_c + p
}

/// Factorisation storage, allocated once for `n` stages.
#[derive(Clone, Debug)]
pub struct Riccati {
    gain: Vec<GainMatrix>,
    chol: Vec<InputCholesky>,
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

/// First row of the block (q, q̇ or OM states) that column `c` of a symmetric state matrix
/// belongs to: the rows from there on are computed, the ones above are mirrored.
#[inline(always)]
fn block_start(c: usize) -> usize {
    if c < IV {
        0
    } else if c < IO {
        IV
    } else {
        IO
    }
}

/// y[S..] += a·x[S..] (fixed bounds: vectorised by the compiler).
#[inline(always)]
fn axpy_from<const S: usize>(y: &mut [f64; NX], a: f64, x: &[f64; NX]) {
    for r in S..NX {
        y[r] += a * x[r];
    }
}

/// Rows S.. of column c of H_xx = Q + A'F, with `v` = F[:, c] and `q` = Q[:, c] (A is the
/// double integrator plus the OM rows `a_om_t`).
#[inline(always)]
fn hxx_column<const S: usize>(
    col: &mut [f64; NX],
    q: &[f64; NX],
    v: &[f64; NX],
    dt: f64,
    a_om_t: &[[f64; NX]; N_OM],
) {
    col[S..].copy_from_slice(&q[S..]);
    for i in 0..N_AXES {
        if i >= S {
            col[i] += v[i];
        }
        if IV + i >= S {
            col[IV + i] += dt * v[i] + v[IV + i];
        }
    }
    for l in 0..N_OM {
        axpy_from::<S>(col, v[IO + l], &a_om_t[l]);
    }
}

/// Rows S.. of column c of P = H_xx − M'M (`m`: the rows of M = L⁻¹H_ux).
#[inline(always)]
fn p_column<const S: usize>(col: &mut [f64; NX], hxx: &[f64; NX], m: &[[f64; NX]; NU], c: usize) {
    col[S..].copy_from_slice(&hxx[S..]);
    for mi in m {
        axpy_from::<S>(col, -mi[c], mi);
    }
}

fn add_brake_rows(q: &mut StateMatrix, rows: &[BrakeRow; NB], w: &SVector<f64, NB>) {
    for (j, row) in rows.iter().enumerate() {
        let wj = w[j];
        if wj == 0.0 {
            continue;
        }
        let i = row.axis;
        q[(i, i)] += wj * row.coef_q * row.coef_q;
        q[(i, IV + i)] += wj * row.coef_q * row.coef_v;
        q[(IV + i, i)] += wj * row.coef_q * row.coef_v;
        q[(IV + i, IV + i)] += wj * row.coef_v * row.coef_v;
    }
}

impl Riccati {
    /// Storage for `n` stages.
    pub fn new(n: usize) -> Self {
        Self {
            gain: vec![GainMatrix::zeros(); n],
            chol: vec![InputCholesky::ZERO; n],
            p_c: vec![StateVector::zeros(); n],
            sweep_rows: vec![SweepRows::ZERO; n],
        }
    }

    /// Number of stages this storage was made for.
    pub fn stages(&self) -> usize {
        self.gain.len()
    }

    /// Backward factorisation of the QP's Hessian plus `shift`.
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

    /// [`Self::factor`] compiled for AVX2 and FMA (chosen at run time when the CPU has them).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn factor_avx2_fma(
        &mut self,
        qp: &StageQp,
        shift: &HessianShift,
    ) -> Result<(), FactorError> {
        self.factor_portable(qp, shift)
    }

    /// [`Self::factor`] compiled for the baseline target only (no run-time CPU dispatch); the
    /// same arithmetic. Public so benchmarks can compare the two code paths.
    #[inline(always)]
    pub fn factor_portable(
        &mut self,
        qp: &StageQp,
        shift: &HessianShift,
    ) -> Result<(), FactorError> {
        let n = qp.stages();
        let mut p = qp.terminal_q;
        for i in 0..NX {
            p[(i, i)] += shift.x_diag[n][i];
        }
        add_brake_rows(&mut p, &qp.state[n].brake, &shift.brake_weight[n]);
        // Column-major scratch (column j of a matrix is a contiguous array), so every product
        // below is a sequence of fixed-length axpys the compiler vectorises.
        let mut f = [[0.0; NX]; NX];
        let mut g = [[0.0; NX]; NU];
        let mut hxx = [[0.0; NX]; NX];
        let mut hux_t = [[0.0; NX]; NU];
        for k in (0..n).rev() {
            let dynamics = &qp.dynamics[k];
            let cost = &qp.cost[k];
            let dt = dynamics.dt;
            let h = 0.5 * dt * dt;
            // Rows of the OM blocks as contiguous arrays.
            let a_om_t: [[f64; NX]; N_OM] =
                std::array::from_fn(|l| std::array::from_fn(|j| dynamics.a_om[(l, j)]));
            let b_om_t: [[f64; NU]; N_OM] =
                std::array::from_fn(|l| std::array::from_fn(|i| dynamics.b_om[(l, i)]));
            let pc = &p.data.0;
            // F = P A: column j is P T[:, j] + Σ_l a_om[l, j] P[:, IO + l].
            for (j, col) in f.iter_mut().enumerate() {
                if j < IV {
                    *col = pc[j];
                } else if j < IO {
                    for i in 0..NX {
                        col[i] = pc[j][i] + dt * pc[j - IV][i];
                    }
                } else {
                    *col = [0.0; NX];
                }
                for l in 0..N_OM {
                    axpy(col, a_om_t[l][j], &pc[IO + l]);
                }
            }
            // G = P B: column i is h P[:, i] + dt P[:, IV + i] + Σ_l b_om[l, i] P[:, IO + l].
            for (i, col) in g.iter_mut().enumerate() {
                for r in 0..NX {
                    col[r] = h * pc[i][r] + dt * pc[IV + i][r];
                }
                for l in 0..N_OM {
                    axpy(col, b_om_t[l][i], &pc[IO + l]);
                }
            }
            // H_xx = Q + A'F (column c: A' F[:, c]); H_ux = S' + B'F, stored transposed.
            let qc = &cost.q.data.0;
            let sc = &cost.s.data.0;
            for c in 0..NX {
                let v = &f[c];
                // H_xx and P are symmetric: only the rows of column c from its block on (see
                // `block_start`) are computed, and mirrored below.
                match block_start(c) {
                    0 => hxx_column::<0>(&mut hxx[c], &qc[c], v, dt, &a_om_t),
                    IV => hxx_column::<IV>(&mut hxx[c], &qc[c], v, dt, &a_om_t),
                    _ => hxx_column::<IO>(&mut hxx[c], &qc[c], v, dt, &a_om_t),
                }
                let mut bu = [0.0; NU];
                for i in 0..NU {
                    bu[i] = sc[i][c] + h * v[i] + dt * v[IV + i];
                }
                for l in 0..N_OM {
                    axpy(&mut bu, v[IO + l], &b_om_t[l]);
                }
                for i in 0..NU {
                    hux_t[i][c] = bu[i];
                }
            }
            // H_uu = R + B'G (column i), symmetrised, with the input shift.
            let mut huu = cost.r.data.0;
            for i in 0..NU {
                let v = &g[i];
                let mut bu = [0.0; NU];
                for r in 0..NU {
                    bu[r] = h * v[r] + dt * v[IV + r];
                }
                for l in 0..N_OM {
                    axpy(&mut bu, v[IO + l], &b_om_t[l]);
                }
                for r in 0..NU {
                    huu[i][r] += bu[r];
                }
            }
            for i in 0..NU {
                for r in (i + 1)..NU {
                    let m = 0.5 * (huu[i][r] + huu[r][i]);
                    huu[i][r] = m;
                    huu[r][i] = m;
                }
                huu[i][i] += shift.u_diag[k][i];
            }
            // H_uu = L L' (column-major L), M = L⁻¹H_ux (rows of length NX), K = −L'⁻¹M and
            // P_k = H_xx − M'M = H_xx + H_ux'K.
            let chol = cholesky(&huu).ok_or(FactorError { stage: k })?;
            let mut m = hux_t;
            for i in 0..NU {
                for j in 0..i {
                    let (done, rest) = m.split_at_mut(i);
                    axpy(&mut rest[0], -chol.l[j][i], &done[j]);
                }
                let mi = &mut m[i];
                for v in mi.iter_mut() {
                    *v *= chol.inv_diag[i];
                }
            }
            let mut kt = [[0.0; NX]; NU];
            for i in (0..NU).rev() {
                let mut row = m[i];
                for v in row.iter_mut() {
                    *v = -*v;
                }
                for j in (i + 1)..NU {
                    axpy(&mut row, -chol.l[i][j], &kt[j]);
                }
                for v in row.iter_mut() {
                    *v *= chol.inv_diag[i];
                }
                kt[i] = row;
            }
            // v·0 is 0 iff v is finite; summed per column index (independent lanes, so the
            // check vectorises instead of one serial chain of NU·NX adds).
            let mut zero = [0.0; NX];
            for row in &kt {
                axpy(&mut zero, 0.0, row);
            }
            if zero.iter().any(|&z| z != 0.0) {
                return Err(FactorError { stage: k });
            }
            let mut p_c = [0.0; NX];
            for l in 0..N_OM {
                axpy(&mut p_c, dynamics.c_om[l], &pc[IO + l]);
            }
            self.p_c[k] = StateVector::from(p_c);
            if k > 0 {
                let pm = &mut p.data.0;
                for c in 0..NX {
                    match block_start(c) {
                        0 => p_column::<0>(&mut pm[c], &hxx[c], &m, c),
                        IV => p_column::<IV>(&mut pm[c], &hxx[c], &m, c),
                        _ => p_column::<IO>(&mut pm[c], &hxx[c], &m, c),
                    }
                }
                // The rows above each column's block from the columns computed in full there.
                for c in IV..NX {
                    for r in 0..block_start(c) {
                        pm[c][r] = pm[r][c];
                    }
                }
                for i in 0..NX {
                    pm[i][i] += shift.x_diag[k][i];
                }
                // Symmetric terms: P stays exactly symmetric.
                add_brake_rows(&mut p, &qp.state[k].brake, &shift.brake_weight[k]);
            }
            self.gain[k] = GainMatrix::from_fn(|i, c| kt[i][c]);
            self.chol[k] = chol;
            self.sweep_rows[k] = SweepRows {
                gain: kt,
                a_om: a_om_t,
                b_om: b_om_t,
            };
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
        let none: [&mut [StateVector]; 0] = [];
        let none_u: [&mut [InputVector]; 0] = [];
        self.sweep(qp, Some((lin_x, lin_u)), x, u, &[], none, none_u);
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
        self.sweep(
            qp,
            None,
            &mut [],
            &mut [],
            std::slice::from_ref(row),
            [x],
            [u],
        );
    }

    /// [`Self::solve`] and, in the same two sweeps over the stages, the homogeneous solves of
    /// `rows` (each as [`Self::solve_homogeneous`], into `col_x[j]`, `col_u[j]`): each stage's
    /// factor and dynamics are read from memory once for all of them. Every solve's arithmetic
    /// is exactly the one it has alone. At most [`MAX_COLUMNS`] rows.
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
        col_x: impl IntoIterator<Item = X>,
        col_u: impl IntoIterator<Item = U>,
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
        col_x: impl IntoIterator<Item = X>,
        col_u: impl IntoIterator<Item = U>,
    ) where
        X: AsMut<[StateVector]>,
        U: AsMut<[InputVector]>,
    {
        let n = qp.stages();
        let m = rows.len();
        assert!(m <= MAX_COLUMNS, "at most {MAX_COLUMNS} columns per sweep");
        let mut cx: [Option<X>; MAX_COLUMNS] = std::array::from_fn(|_| None);
        let mut cu: [Option<U>; MAX_COLUMNS] = std::array::from_fn(|_| None);
        for (slot, c) in cx.iter_mut().zip(col_x).take(m) {
            *slot = Some(c);
        }
        for (slot, c) in cu.iter_mut().zip(col_u).take(m) {
            *slot = Some(c);
        }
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
            let chol = &self.chol[k];
            let (rows_k, dt) = (&self.sweep_rows[k], dynamics.dt);
            if let Some((lin_x, lin_u)) = main {
                let cost = &qp.cost[k];
                let pc = (self.p_c[k] + p).data.0[0];
                let hu = cost.rv + lin_u[k] + InputVector::from(rows_k.bt_mul(dt, &pc));
                let mut d = hu;
                chol.solve(&mut d);
                u[k] = -d;
                if k > 0 {
                    let mut next = (cost.qv + lin_x[k]).data.0[0];
                    axpy(&mut next, 1.0, &rows_k.at_mul(dt, &pc));
                    rows_k.add_gain_t_mul(&mut next, &hu.data.0[0]);
                    p = StateVector::from(next);
                }
            }
            for ((row, cp), cu) in rows.iter().zip(col_p.iter_mut()).zip(cu.iter_mut()) {
                let cu = cu.as_mut().expect("one input column per row").as_mut();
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
                chol.solve(&mut d);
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
        for c in cx.iter_mut().take(m) {
            c.as_mut().expect("one state column per row").as_mut()[0] = StateVector::zeros();
        }
        for k in 0..n {
            let (dynamics, gain) = (&qp.dynamics[k], &self.gain[k]);
            if main.is_some() {
                let uk = mat_vec::mul(gain, &x[k]) + u[k];
                u[k] = uk;
                x[k + 1] = dynamics.apply(&x[k], &uk);
            }
            for (cx, cu) in cx.iter_mut().zip(cu.iter_mut()).take(m) {
                let (cx, cu) = (
                    cx.as_mut().expect("one state column per row").as_mut(),
                    cu.as_mut().expect("one input column per row").as_mut(),
                );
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_factorisation_flop_count_matches_the_hand_count() {
        // By hand from the loops at NX = 22, NU = 8, N_OM = 6 (block rows 8·22 + 8·14 + 6·6 =
        // 324): F 5808 + 352, G 8·22·15 = 2640, H_xx 3888 + 448, H_ux 22·128 = 2816, H_uu
        // 1024 + 56 + 8, Cholesky 196, M and K 2·1408 + 176, P c 264, P 5184 + 22.
        assert_eq!(factor_flops_per_stage(), 25_698);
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
