//! The real-time QP solver: an augmented Lagrangian method whose subproblems are minimised
//! exactly by a semismooth Newton method with an exact line search (the scheme of QPALM,
//! specialised to the stage-wise structure). Each Newton step is one Riccati solve of the LQ
//! problem in which the rows that are currently "active" carry their penalty as a Hessian shift
//! (diagonal on x and u, rank one on the braking rows, see [`HessianShift`]); the dynamics hold
//! exactly at every iterate. When the active set or a penalty changes, the Newton step comes
//! from the existing factorisation plus a low-rank (Woodbury) correction: each changed row j
//! costs one homogeneous Riccati solve w_j = −G c_j (G the dynamics-constrained inverse of the
//! factorised Hessian) and the step a small dense system; the Hessian is factorised again only
//! when more than [`MAX_CORRECTIONS`] rows differ. A warm start costs one factorisation.
//!
//! Constraint rows c_i'w ∈ [l_i, h_i] (input box, state box, braking rows) with multipliers λ_i
//! and penalties μ_i. The augmented Lagrangian subproblem of outer iteration j,
//! φ(w) = f(w) + Σ_i (μ_i/2)·dist²(c_i'w + λ_i/μ_i, [l_i, h_i])  s.t. dynamics,
//! is convex and piecewise quadratic; Newton's method with the exact line search minimises it in
//! finitely many steps. The multiplier update λ_i ← μ_i·(v_i − Π(v_i)), v_i = c_i'w + λ_i/μ_i,
//! keeps stationarity exact, so convergence is judged on the primal residual
//! max_i |c_i'w − Π(v_i)| = max_i |Δλ_i|/μ_i, which also bounds every row's violation.
//! Multipliers follow the sign convention of [`QpSolution`] (λ > 0 at an upper bound).

use std::time::Duration;

use nalgebra::{SMatrix, SVector};

// Row equilibration shared with ADMM (every row here has a finite bound, so never 0).
use crate::admm_solver::row_weight;
use crate::alm_rows::{BoundsSeen, RowArrays, RowBounds, RowLayout, ROW_CHUNK};
use crate::clock::Clock;
use crate::dims::*;
use crate::mat_vec::{self, dot};
use crate::qp::{QpSolution, StageQp};
use crate::riccati::{HessianShift, Riccati, RowTerms, MAX_COLUMNS};
use crate::solver::{SolveReport, SolveStatus, SolveTimer, TimedQpSolver};
use crate::wall_time::RecentWallTime;

/// Settings of the augmented Lagrangian / semismooth Newton solver.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AlmSettings {
    /// Initial penalty scale: row i's penalty is μ_i = `penalty`·weight_i (weight 1/half-width²
    /// of a two-sided box, 1 for one-sided rows).
    pub penalty: f64,
    /// Upper bound of a row's penalty scale.
    pub penalty_max: f64,
    /// Factor by which the penalty of a row grows when its residual fell by less than
    /// `residual_decrease` in an outer iteration (QPALM's rule).
    pub penalty_growth: f64,
    /// See `penalty_growth`.
    pub residual_decrease: f64,
    /// Tolerance on the primal residual (constraint units: m, rad, per s, per s², unit-norm
    /// braking rows).
    pub eps_abs: f64,
    /// Tolerance on the stationarity residual relative to its scale (see
    /// [`StageQp::stationarity`]); checked at convergence, it catches the rounding of the
    /// low-rank corrections (a fresh factorisation then finishes the solve).
    pub eps_dual_rel: f64,
    /// Limit on Newton steps (Riccati solves) per QP.
    pub max_iterations: usize,
    /// Limit on outer (multiplier) iterations per QP.
    pub max_outer_iterations: usize,
    /// Newton steps with a low-rank correction in one subproblem before the Hessian is
    /// factorised again.
    pub max_corrected_steps: usize,
}

impl Default for AlmSettings {
    fn default() -> Self {
        Self {
            penalty: 1e2,
            penalty_max: 1e8,
            penalty_growth: 10.0,
            residual_decrease: 0.25,
            eps_abs: 1e-6,
            eps_dual_rel: 1e-6,
            max_iterations: 60,
            max_outer_iterations: 30,
            max_corrected_steps: 4,
        }
    }
}

impl AlmSettings {
    /// Tight settings for accuracy comparisons (tests against the reference solver).
    pub fn precise() -> Self {
        Self {
            eps_abs: 1e-11,
            eps_dual_rel: 1e-11,
            max_iterations: 2000,
            max_outer_iterations: 500,
            ..Self::default()
        }
    }
}

/// Most rows by which the current model may differ from the factorised one (the rank of the
/// Woodbury correction) before the Hessian is factorised again.
pub const MAX_CORRECTIONS: usize = 12;
// Every new column of a step fits in the step's one sweep.
const _: () = assert!(MAX_CORRECTIONS <= MAX_COLUMNS);

/// Outer iterations on one factorisation (with low-rank corrections in use) after which the
/// next Newton step starts from a fresh one.
const STALE_OUTER_ITERATIONS: usize = 8;

/// The first bracket of the line search: τ ∈ [0, 4] (the Newton point is τ = 1).
const LINE_SEARCH_START_MAX: f64 = 4.0;

/// v clamped to [lo, hi] (lo ≤ hi, checked when the rows are collected): `f64::clamp` without
/// its assertion, so the per-row passes stay branch-free.
#[inline(always)]
fn project(v: f64, lo: f64, hi: f64) -> f64 {
    if v < lo {
        lo
    } else if v > hi {
        hi
    } else {
        v
    }
}

/// Whether a row's values v0 and v1 at both ends of a line-search bracket lie in [lo, hi]
/// (non-short-circuit: one branch per row, not four; NaN counts as outside).
#[inline(always)]
fn inside_at_both_ends(v0: f64, v1: f64, lo: f64, hi: f64) -> bool {
    (v0 >= lo) & (v0 <= hi) & (v1 >= lo) & (v1 <= hi)
}

/// The four entries of `a` from `b` (a fixed-size block).
#[inline(always)]
fn four(a: &[f64], b: usize) -> [f64; 4] {
    a[b..b + 4].try_into().expect("a block of four rows")
}

/// Whether every value's bits are those of +0.0 (−0.0 and NaN are not; one branch-free pass).
#[inline(always)]
fn all_positive_zero(values: &[f64]) -> bool {
    values.iter().fold(0, |bits, v| bits | v.to_bits()) == 0
}

/// −1 below the lower bound, +1 above the upper bound, 0 inside.
#[inline]
fn side(v: f64, lo: f64, hi: f64) -> i8 {
    // Branch-free: the per-row passes vectorise.
    i8::from(v > hi) - i8::from(v < lo)
}

/// The augmented Lagrangian / semismooth Newton solver. Its storage is sized for the last
/// problem it saw; a problem with the same number of stages and rows allocates nothing.
#[derive(Clone, Debug)]
pub struct AlmSolver {
    settings: AlmSettings,
    riccati: Riccati,
    shift: HessianShift,
    /// Row layout of the last problem (see [`RowLayout`]), bounds and penalties μ_i per row.
    layout: RowLayout,
    bounds: RowBounds,
    mu: Vec<f64>,
    lambda: Vec<f64>,
    /// λ_i/μ_i (changes only with the multipliers and penalties).
    lambda_mu: Vec<f64>,
    /// Initial penalties of the rows, and their caps (`penalty_max`·weight), for the bounds
    /// they were computed from.
    mu_initial: Vec<f64>,
    mu_max: Vec<f64>,
    initial_bounds: BoundsSeen,
    /// c_i'w at the current iterate.
    cw: Vec<f64>,
    /// c_i'w at the Newton point.
    cw_newton: Vec<f64>,
    /// Active pattern at the current iterate.
    active: Vec<i8>,
    /// Hessian term of each row in the current factorisation: its penalty μ_i if it was
    /// active there, else 0 (what [`RowLayout::scatter_shift`] factorised).
    shift_factored: Vec<f64>,
    /// Rows whose Hessian term differs from the factorisation's, with the difference σ_j (kept
    /// by [`Self::pattern`]), and whether they were at most [`MAX_CORRECTIONS`].
    changed: Vec<(usize, f64)>,
    changes_fit: bool,
    /// Correction columns w_j = −G c_j for rows j (`column_rows`), valid for the current
    /// factorisation.
    column_rows: Vec<usize>,
    /// Linear terms of the rows whose columns the next sweep computes.
    new_rows: Vec<RowTerms>,
    column_x: Vec<Vec<StateVector>>,
    column_u: Vec<Vec<InputVector>>,
    /// Last outer iteration's residual per row (for the penalty update).
    residual_prev: Vec<f64>,
    /// Per chunk of rows ([`RowLayout::chunks`] order), whether every row's λ, λ/μ and, from
    /// the solve's first multiplier update on (which writes them all), last residual is +0.0
    /// (compared as bits). Most chunks rest so (braking rows far from their bounds), and the
    /// multiplier update skips such a chunk while its rows stay inside their boxes: it would
    /// write what the chunk holds.
    resting: Vec<bool>,
    lin_x: Vec<StateVector>,
    lin_u: Vec<InputVector>,
    xt: Vec<StateVector>,
    ut: Vec<InputVector>,
    /// Rows of the current line search: (v₀, s, lo, hi, μ).
    line_rows: Vec<[f64; 5]>,
    /// Wall time of one factorisation (to decide whether another fits the budget).
    factor_time: RecentWallTime,
    /// Wall time of a Newton step without its factorisation and correction columns (Riccati
    /// solve, low-rank correction, line search), and of one correction column: a step whose
    /// estimate (base + new columns · column) would end past the budget is not started. Within
    /// a solve the longest of each measured in it is the estimate; these windows stand in
    /// before the first measurement.
    step_time: RecentWallTime,
    column_time: RecentWallTime,
}

/// Estimates before the first measurement (s): about a factorisation, a Newton step and a
/// correction column at N = 409 on the bench machine.
const INITIAL_FACTOR_TIME: Duration = Duration::from_micros(2000);
const INITIAL_STEP_TIME: Duration = Duration::from_micros(500);
const INITIAL_COLUMN_TIME: Duration = Duration::from_micros(150);

impl AlmSolver {
    /// A solver with `settings`, storage for `n` stages.
    pub fn new(settings: AlmSettings, n: usize) -> Self {
        let mut s = Self {
            settings,
            riccati: Riccati::new(n),
            shift: HessianShift::zeros(n),
            layout: RowLayout::default(),
            bounds: RowBounds::default(),
            mu: Vec::new(),
            lambda: Vec::new(),
            lambda_mu: Vec::new(),
            mu_initial: Vec::new(),
            mu_max: Vec::new(),
            initial_bounds: BoundsSeen::default(),
            cw: Vec::new(),
            cw_newton: Vec::new(),
            active: Vec::new(),
            shift_factored: Vec::new(),
            changed: Vec::with_capacity(MAX_CORRECTIONS + 1),
            changes_fit: true,
            column_rows: Vec::with_capacity(MAX_CORRECTIONS),
            new_rows: Vec::with_capacity(MAX_CORRECTIONS),
            column_x: Vec::new(),
            column_u: Vec::new(),
            residual_prev: Vec::new(),
            resting: Vec::new(),
            lin_x: Vec::new(),
            lin_u: Vec::new(),
            xt: Vec::new(),
            ut: Vec::new(),
            line_rows: Vec::new(),
            factor_time: RecentWallTime::new(INITIAL_FACTOR_TIME),
            step_time: RecentWallTime::new(INITIAL_STEP_TIME),
            column_time: RecentWallTime::new(INITIAL_COLUMN_TIME),
        };
        s.resize(n);
        s
    }

    /// The settings.
    pub fn settings(&self) -> &AlmSettings {
        &self.settings
    }

    fn resize(&mut self, n: usize) {
        if self.riccati.stages() == n && self.lin_u.len() == n {
            return;
        }
        self.riccati = Riccati::new(n);
        self.shift = HessianShift::zeros(n);
        self.lin_x = vec![StateVector::zeros(); n + 1];
        self.lin_u = vec![InputVector::zeros(); n];
        self.xt = vec![StateVector::zeros(); n + 1];
        self.ut = vec![InputVector::zeros(); n];
        self.column_x = vec![vec![StateVector::zeros(); n + 1]; MAX_CORRECTIONS];
        self.column_u = vec![vec![InputVector::zeros(); n]; MAX_CORRECTIONS];
    }

    /// Sets up the rows of `qp` (bounds, initial penalties) and their warm-start multipliers
    /// from `sol`; false if a bound pair is inverted (an empty box: infeasible).
    #[inline(always)]
    fn collect_rows(&mut self, qp: &StageQp, sol: &QpSolution) -> bool {
        let mu0 = self.settings.penalty;
        self.layout = RowLayout::of(qp);
        let m = self.layout.len();
        for v in [
            &mut self.mu,
            &mut self.lambda,
            &mut self.lambda_mu,
            &mut self.cw,
            &mut self.cw_newton,
            &mut self.shift_factored,
        ] {
            v.resize(m, 0.0);
        }
        self.bounds.set(&self.layout, qp);
        let (lo, hi) = (&self.bounds.lo, &self.bounds.hi);
        let (ok, same) = self.bounds.check(&self.initial_bounds);
        // The initial penalties depend only on the bounds, which rarely change between cycles.
        if !same {
            self.mu_initial.resize(m, 0.0);
            self.mu_max.resize(m, 0.0);
            let mu_cap = self.settings.penalty_max;
            for (((mu, cap), &lo), &hi) in self
                .mu_initial
                .iter_mut()
                .zip(self.mu_max.iter_mut())
                .zip(lo)
                .zip(hi)
            {
                // A row without a finite bound is inert; any positive μ keeps λ/μ defined.
                let w = row_weight(lo, hi);
                *mu = if w > 0.0 { mu0 * w } else { 1.0 };
                *cap = mu_cap * w;
            }
            self.initial_bounds.record(&self.bounds);
        }
        self.layout.gather_duals(sol, &mut self.lambda);
        self.residual_prev.resize(m, 0.0);
        self.active.resize(m, 0);
        // Per chunk: initial penalties, finite warm-start multipliers (others as 0), λ/μ, and
        // whether the chunk rests (λ = +0.0 gives λ/μ = +0.0 without the divisions). The
        // factorised Hessian terms are written by the first factorisation, which every solve
        // starts with, and the residuals by the first multiplier update.
        self.resting.clear();
        for (start, end) in self.layout.chunks() {
            self.mu[start..end].copy_from_slice(&self.mu_initial[start..end]);
            let (lambda, q) = (
                &mut self.lambda[start..end],
                &mut self.lambda_mu[start..end],
            );
            let resting = all_positive_zero(lambda);
            if resting {
                q.fill(0.0);
            } else {
                for ((l, q), &mu0) in lambda.iter_mut().zip(q).zip(&self.mu_initial[start..end]) {
                    if !l.is_finite() {
                        *l = 0.0;
                    }
                    *q = *l / mu0;
                }
            }
            self.resting.push(resting);
        }
        self.column_rows.clear();
        ok
    }

    /// The active pattern at c'w = `cw` for the current multipliers, before the solve's first
    /// factorisation (which makes the changed rows moot): one pass over four arrays.
    #[inline(always)]
    fn initial_pattern(&mut self) {
        for (start, end) in self.layout.chunks() {
            let (lo, hi) = self.bounds.chunk(start, end);
            for (((a, &c), &q), (&lo, &hi)) in self.active[start..end]
                .iter_mut()
                .zip(&self.cw[start..end])
                .zip(&self.lambda_mu[start..end])
                .zip(lo.iter().zip(hi))
            {
                *a = side(c + q, lo, hi);
            }
        }
    }

    /// The active pattern at c'w = `cw` for the current multipliers and, in the same pass, the
    /// rows whose Hessian term (pattern and penalty) differs from the factorised one
    /// (`changed`; `changes_fit` false once there are more than [`MAX_CORRECTIONS`]).
    #[inline(always)]
    fn pattern(&mut self) {
        self.update_rows(None);
    }

    /// c'w ← c'w + τ·(c'w_newton − c'w), then [`Self::pattern`] there, in one pass.
    #[inline(always)]
    fn advance_rows(&mut self, tau: f64) {
        self.update_rows(Some(tau));
    }

    #[inline(always)]
    fn update_rows(&mut self, tau: Option<f64>) {
        self.changed.clear();
        let mut fit = true;
        for (start, end) in self.layout.chunks() {
            let cw = &mut self.cw[start..end];
            let active = &mut self.active[start..end];
            let (cn, q) = (&self.cw_newton[start..end], &self.lambda_mu[start..end]);
            let (lo, hi) = self.bounds.chunk(start, end);
            let (mu, then) = (&self.mu[start..end], &self.shift_factored[start..end]);
            // One row: its value after the step, its side, and whether its Hessian term
            // differs from the factorised one.
            let row = |c: f64, cn: f64, q: f64, lo: f64, hi: f64, mu: f64, then: f64| {
                let c = match tau {
                    Some(tau) => c + (cn - c) * tau,
                    None => c,
                };
                let a = side(c + q, lo, hi);
                let now = if a != 0 { mu } else { 0.0 };
                (c, a, now != then)
            };
            // Branch-free over the chunk, in blocks of four rows with every load before the
            // first store (see `update_multipliers`: so it vectorises); the rare chunk with a
            // changed row is scanned again for it.
            let mut differs = false;
            let len = end - start;
            let whole = len - len % 4;
            for b in (0..whole).step_by(4) {
                let (c4, cn4, q4, lo4, hi4) = (
                    four(cw, b),
                    four(cn, b),
                    four(q, b),
                    four(lo, b),
                    four(hi, b),
                );
                let (mu4, then4) = (four(mu, b), four(then, b));
                let rows: [_; 4] = std::array::from_fn(|l| {
                    row(c4[l], cn4[l], q4[l], lo4[l], hi4[l], mu4[l], then4[l])
                });
                if tau.is_some() {
                    cw[b..b + 4].copy_from_slice(&rows.map(|r| r.0));
                }
                active[b..b + 4].copy_from_slice(&rows.map(|r| r.1));
                differs |= rows.iter().fold(false, |d, r| d | r.2);
            }
            for i in whole..len {
                let (c, a, d) = row(cw[i], cn[i], q[i], lo[i], hi[i], mu[i], then[i]);
                (cw[i], active[i]) = (c, a);
                differs |= d;
            }
            // Past MAX_CORRECTIONS changed rows only the overflow matters (the next step
            // factorises afresh), so no later chunk needs its scan.
            if differs && fit {
                for (i, ((&a, &mu), &then)) in active.iter().zip(mu).zip(then).enumerate() {
                    let now = if a != 0 { mu } else { 0.0 };
                    if now != then {
                        if self.changed.len() == MAX_CORRECTIONS {
                            fit = false;
                            break;
                        } else {
                            self.changed.push((start + i, now - then));
                        }
                    }
                }
            }
        }
        self.changes_fit = fit;
    }

    /// Whether the active pattern at the Newton point (`cw_newton`) is the current one.
    #[inline(always)]
    fn newton_pattern_unchanged(&self) -> bool {
        for (start, end) in self.layout.chunks() {
            let (cn, q) = (&self.cw_newton[start..end], &self.lambda_mu[start..end]);
            let (lo, hi) = self.bounds.chunk(start, end);
            let a = &self.active[start..end];
            // No early exit within a chunk: the pass vectorises.
            let mut differs = false;
            for (((&c, &q), &a), (&lo, &hi)) in cn.iter().zip(q).zip(a).zip(lo.iter().zip(hi)) {
                differs |= side(c + q, lo, hi) != a;
            }
            if differs {
                return false;
            }
        }
        true
    }

    /// Linear terms (λ_i − μ_i·bound_i)·c_i of the active rows into (lin_x, lin_u).
    #[inline(always)]
    fn set_linear_terms(&mut self, qp: &StageQp) {
        let rows = RowArrays {
            active: &self.active,
            lambda: &self.lambda,
            mu: &self.mu,
            lo: &self.bounds.lo,
            hi: &self.bounds.hi,
        };
        self.layout
            .scatter_linear(qp, rows, &mut self.lin_x, &mut self.lin_u);
    }

    /// d'H_f d of the cost's Hessian for the step d = (xt − x, ut − u) (d_x0 = 0), from the
    /// stage costs' factors where they have them ([`crate::qp::StageCost::factor`]).
    #[inline(always)]
    fn curvature(&self, qp: &StageQp, sol: &QpSolution) -> f64 {
        let n = qp.stages();
        let mut c = 0.0;
        for k in 0..n {
            let cost = &qp.cost[k];
            let du = self.ut[k] - sol.u[k];
            if let Some(f) = &cost.factor {
                // d_x0 = 0.
                let dx = if k > 0 {
                    self.xt[k] - sol.x[k]
                } else {
                    StateVector::zeros()
                };
                c += f.curvature(&dx, &du);
                continue;
            }
            c += dot(&du.data.0[0], &mat_vec::mul(&cost.r, &du).data.0[0]);
            if k > 0 {
                let dx = self.xt[k] - sol.x[k];
                let dx_a = &dx.data.0[0];
                c += dot(dx_a, &mat_vec::mul(&cost.q, &dx).data.0[0])
                    + 2.0 * dot(dx_a, &mat_vec::mul(&cost.s, &du).data.0[0]);
            }
        }
        let dx = self.xt[n] - sol.x[n];
        c + dot(&dx.data.0[0], &mat_vec::mul(&qp.terminal_q, &dx).data.0[0])
    }

    /// Collects the rows that can contribute to φ' for τ ∈ [0, τ_max] (those outside their box
    /// at either end: each row's value is linear in τ and the box convex) as (v₀, s, lo, hi, μ),
    /// and in the same pass returns `g` − Σ_active μ s (s + e₀). With `g` = −d'H_f d that is f's
    /// directional derivative along the step from the model's optimality: m'(1) = 0 with
    /// m'' = d'Hd + Σ_active μ s², so f'(0) = −m'' − Σ_active μ s e₀.
    #[inline(always)]
    fn collect_line_rows(&mut self, tau_max: f64, mut g: f64) -> f64 {
        self.line_rows.clear();
        for (start, end) in self.layout.chunks() {
            let (cw, cn) = (&self.cw[start..end], &self.cw_newton[start..end]);
            let q = &self.lambda_mu[start..end];
            let (lo, hi) = self.bounds.chunk(start, end);
            // Branch-free over the chunk (it vectorises): whether any row is outside its box at
            // either end. Active rows are outside at τ = 0, so a chunk without such a row adds
            // nothing to g either, and the sum runs over the rows in their order as before.
            let mut outside = false;
            for ((&c, &cn), (&q, (&lo, &hi))) in
                cw.iter().zip(cn).zip(q.iter().zip(lo.iter().zip(hi)))
            {
                let v0 = c + q;
                let v1 = v0 + tau_max * (cn - c);
                outside |= !inside_at_both_ends(v0, v1, lo, hi);
            }
            if outside {
                let (mu, active) = (&self.mu[start..end], &self.active[start..end]);
                for (((&c, &cn), (&q, &mu)), (&a, (&lo, &hi))) in cw
                    .iter()
                    .zip(cn)
                    .zip(q.iter().zip(mu))
                    .zip(active.iter().zip(lo.iter().zip(hi)))
                {
                    let s = cn - c;
                    let v0 = c + q;
                    if a != 0 {
                        let e = v0 - project(v0, lo, hi);
                        g -= mu * s * (s + e);
                    }
                    let v1 = v0 + tau_max * s;
                    if !inside_at_both_ends(v0, v1, lo, hi) {
                        self.line_rows.push([v0, s, lo, hi, mu]);
                    }
                }
            }
        }
        g
    }

    /// φ'(τ) along the step from the current iterate to the Newton point, and its slope, where
    /// `g0` is f's directional derivative and `curv` its curvature along the step (rows from
    /// [`Self::collect_line_rows`]).
    #[inline(always)]
    fn derivative(&self, tau: f64, g0: f64, curv: f64) -> (f64, f64) {
        let (mut g, mut slope) = (g0 + tau * curv, curv);
        for &[v0, s, lo, hi, mu] in &self.line_rows {
            let v = v0 + tau * s;
            let e = v - project(v, lo, hi);
            if e != 0.0 {
                g += mu * s * e;
                slope += mu * s * s;
            }
        }
        (g, slope)
    }

    /// The exact minimiser τ* > 0 of the piecewise quadratic φ along the step: the root of the
    /// nondecreasing piecewise linear φ'. Returns None when the step is no descent direction.
    /// The rows must have been collected for τ_max = [`LINE_SEARCH_START_MAX`] (the pass that
    /// gave `g0`).
    #[inline(always)]
    fn line_search(&mut self, g0: f64, curv: f64) -> Option<f64> {
        let mut tau_max = LINE_SEARCH_START_MAX;
        let (g_start, _) = self.derivative(0.0, g0, curv);
        if g_start >= 0.0 {
            return None;
        }
        let tol = 1e-12 * g_start.abs();
        let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
        let mut tau = 1.0;
        for _ in 0..100 {
            if tau > tau_max {
                tau_max = 2.0 * tau;
                // A wider bracket: only the rows are wanted (the slope is known).
                self.collect_line_rows(tau_max, 0.0);
            }
            let (g, slope) = self.derivative(tau, g0, curv);
            if g.abs() <= tol {
                return Some(tau);
            }
            if g > 0.0 {
                hi = tau;
            } else {
                lo = tau;
            }
            let newton = if slope > 0.0 {
                tau - g / slope
            } else {
                f64::NAN
            };
            tau = if newton > lo && newton < hi {
                newton
            } else if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * tau.max(lo)
            };
        }
        Some(tau)
    }

    /// Factorises the Hessian of the current model; drops the correction columns.
    #[inline(always)]
    fn refactor(&mut self, qp: &StageQp) -> bool {
        for ((f, &a), &mu) in self
            .shift_factored
            .iter_mut()
            .zip(&self.active)
            .zip(&self.mu)
        {
            *f = if a != 0 { mu } else { 0.0 };
        }
        self.layout
            .scatter_shift(&self.shift_factored, &mut self.shift);
        if self.riccati.factor(qp, &self.shift).is_err() {
            return false;
        }
        self.column_rows.clear();
        self.changed.clear();
        self.changes_fit = true;
        true
    }

    /// Drops the columns of rows that no longer differ from the factorisation (keeps the
    /// storage: column vectors are swapped, not freed).
    fn drop_unused_columns(&mut self) {
        let mut keep = 0;
        for slot in 0..self.column_rows.len() {
            let j = self.column_rows[slot];
            if self.changed.iter().any(|&(c, _)| c == j) {
                self.column_rows.swap(keep, slot);
                self.column_x.swap(keep, slot);
                self.column_u.swap(keep, slot);
                keep += 1;
            }
        }
        self.column_rows.truncate(keep);
    }

    /// The changed rows without a correction column (those [`Self::plan_columns`] adds).
    #[inline(always)]
    fn new_columns(&self) -> usize {
        let fresh = |(j, _): &&(usize, f64)| !self.column_rows.contains(j);
        self.changed.iter().filter(fresh).count()
    }

    /// Assigns a column slot to each of the `new_columns` changed rows without a correction
    /// column and writes its linear terms into `new_rows`; the new columns are the slots from
    /// the returned index on.
    #[inline(always)]
    fn plan_columns(&mut self, qp: &StageQp, new_columns: usize) -> usize {
        self.new_rows.clear();
        if self.column_rows.len() + new_columns > MAX_CORRECTIONS {
            self.drop_unused_columns();
        }
        let first = self.column_rows.len();
        for c in 0..self.changed.len() {
            let j = self.changed[c].0;
            if !self.column_rows.contains(&j) {
                self.new_rows.push(self.layout.row_terms(qp, j));
                self.column_rows.push(j);
            }
        }
        first
    }

    /// Corrects the Newton point of the factorised model (in xt, ut) to the current model's:
    /// with H = H_f + Σ_j σ_j c_j c_j', w = a + Σ_j σ_j t_j w_j where (I − EΣ)t = C'a and
    /// E_ij = c_i'w_j. Returns false if the small system is singular.
    #[inline(always)]
    fn apply_correction(&mut self, qp: &StageQp) -> bool {
        let r = self.changed.len();
        if r == 0 {
            return true;
        }
        let mut m = SMatrix::<f64, MAX_CORRECTIONS, MAX_CORRECTIONS>::identity();
        let mut rhs = SVector::<f64, MAX_CORRECTIONS>::zeros();
        let slot_of = |j: usize, rows: &[usize]| rows.iter().position(|&x| x == j);
        for (a, &(i, _)) in self.changed.iter().enumerate() {
            rhs[a] = self.layout.value(qp, i, &self.xt, &self.ut);
            for (b, &(j, sigma)) in self.changed.iter().enumerate() {
                let Some(slot) = slot_of(j, &self.column_rows) else {
                    return false;
                };
                let e = self
                    .layout
                    .value(qp, i, &self.column_x[slot], &self.column_u[slot]);
                m[(a, b)] -= e * sigma;
            }
        }
        let Some(t) = m.lu().solve(&rhs) else {
            return false;
        };
        for (b, &(j, sigma)) in self.changed.iter().enumerate() {
            let coef = sigma * t[b];
            if coef == 0.0 || !coef.is_finite() {
                if !coef.is_finite() {
                    return false;
                }
                continue;
            }
            let Some(slot) = slot_of(j, &self.column_rows) else {
                return false;
            };
            for (x, c) in self.xt.iter_mut().zip(&self.column_x[slot]) {
                *x += c * coef;
            }
            for (u, c) in self.ut.iter_mut().zip(&self.column_u[slot]) {
                *u += c * coef;
            }
        }
        true
    }

    /// The multiplier update λ_i ← μ_i·(v_i − Π(v_i)) of every row, with QPALM's penalty rule
    /// (μ_i grows by `penalty_growth`, up to its cap, where the residual fell by less than
    /// `residual_decrease`); returns the primal residual max_i |c_i'w − Π(v_i)|. Per chunk of
    /// rows, one branch-free pass (it vectorises: the residual in four lanes, the growth as
    /// flags) and, for the rare chunk where a penalty grows, a second pass over its flags.
    #[inline(always)]
    fn update_multipliers(&mut self, first: bool) -> f64 {
        let st = &self.settings;
        let (eps, decrease, growth) = (st.eps_abs, st.residual_decrease, st.penalty_growth);
        let mut lanes = [0.0_f64; 4];
        let mut grow = [false; ROW_CHUNK];
        for (ci, (start, end)) in self.layout.chunks().enumerate() {
            let len = end - start;
            let cw = &self.cw[start..end];
            let (lo, hi) = self.bounds.chunk(start, end);
            // At rest with every row inside its box the update writes what the chunk holds
            // (λ = μ·0, λ/μ and the residual +0.0; no penalty grows, as the residual is not
            // above residual_decrease·0), so it is skipped.
            if self.resting[ci] {
                let mut inside = true;
                for ((&c, &lo), &hi) in cw.iter().zip(lo).zip(hi) {
                    // v = c'w + λ/μ as in `row` below (−0.0 + 0.0 is +0.0).
                    let v = c + 0.0;
                    inside &= (v >= lo) & (v <= hi);
                }
                if inside {
                    // The first update writes every residual (none is read before it).
                    if first {
                        self.residual_prev[start..end].fill(0.0);
                    }
                    continue;
                }
            }
            let mu = &self.mu[start..end];
            let lambda = &mut self.lambda[start..end];
            let q = &mut self.lambda_mu[start..end];
            let prev = &mut self.residual_prev[start..end];
            // One row: (λ, λ/μ for an unchanged penalty, residual, growth) from (c'w, λ/μ, lo,
            // hi, μ, previous residual).
            let row = |c: f64, q: f64, lo: f64, hi: f64, mu: f64, prev: f64| {
                let v = c + q;
                let p = project(v, lo, hi);
                let (r, d) = ((c - p).abs(), v - p);
                // No previous residual in the first update: no penalty grows.
                let g = !first & (r > eps) & (r > decrease * prev);
                // λ/μ = v − Π(v) for an unchanged penalty (no division).
                (mu * d, d, r, g)
            };
            let mut any = false;
            // Whether any λ, λ/μ or residual written has bits other than +0.0's.
            let mut bits = 0;
            // Blocks of four rows, one per lane, every load before the first store: the
            // compiler cannot tell these arrays apart (the solver owns them all), so row by
            // row it keeps each store before the next row's loads and the pass runs scalar.
            let whole = len - len % 4;
            for b in (0..whole).step_by(4) {
                let (c4, q4, lo4, hi4) = (four(cw, b), four(q, b), four(lo, b), four(hi, b));
                let (mu4, prev4) = (four(mu, b), four(prev, b));
                let rows: [_; 4] =
                    std::array::from_fn(|l| row(c4[l], q4[l], lo4[l], hi4[l], mu4[l], prev4[l]));
                for l in 0..4 {
                    lanes[l] = if rows[l].2 > lanes[l] {
                        rows[l].2
                    } else {
                        lanes[l]
                    };
                }
                lambda[b..b + 4].copy_from_slice(&rows.map(|r| r.0));
                q[b..b + 4].copy_from_slice(&rows.map(|r| r.1));
                prev[b..b + 4].copy_from_slice(&rows.map(|r| r.2));
                grow[b..b + 4].copy_from_slice(&rows.map(|r| r.3));
                any |= rows.iter().fold(false, |a, r| a | r.3);
                let block = rows.map(|r| r.0.to_bits() | r.1.to_bits() | r.2.to_bits());
                bits |= block.iter().fold(0, |b, &r| b | r);
            }
            for i in whole..len {
                let (l, d, r, g) = row(cw[i], q[i], lo[i], hi[i], mu[i], prev[i]);
                let lane = &mut lanes[i % 4];
                *lane = if r > *lane { r } else { *lane };
                (lambda[i], q[i], prev[i], grow[i]) = (l, d, r, g);
                any |= g;
                bits |= l.to_bits() | d.to_bits() | r.to_bits();
            }
            // λ/μ after a penalty grows is +0.0 iff λ is.
            self.resting[ci] = bits == 0;
            if any {
                let mu = &mut self.mu[start..end];
                let cap = &self.mu_max[start..end];
                for i in (0..len).filter(|&i| grow[i]) {
                    mu[i] = (mu[i] * growth).min(cap[i]);
                    q[i] = lambda[i] / mu[i];
                }
            }
        }
        lanes.iter().fold(0.0, |a, &b| a.max(b))
    }

    /// The multipliers back into the solution (zero on rows without a finite bound).
    #[inline(always)]
    fn store_duals(&self, sol: &mut QpSolution) {
        self.layout.scatter_duals(&self.lambda, sol);
    }
}

impl TimedQpSolver for AlmSolver {
    fn name(&self) -> &'static str {
        "alm-newton-riccati"
    }

    fn solve_timed(&mut self, qp: &StageQp, sol: &mut QpSolution, t: &SolveTimer) -> SolveReport {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                // SAFETY: the CPU supports the features the function is compiled for.
                return unsafe { self.solve_avx2_fma(qp, sol, t) };
            }
        }
        self.solve_portable(qp, sol, t)
    }
}

impl AlmSolver {
    /// [`TimedQpSolver::solve_timed`] compiled for AVX2 and FMA, with the per-row passes and
    /// the Riccati solves inlined into it (chosen at run time when the CPU has them; the same
    /// arithmetic: Rust never fuses a multiply and an add or reorders a sum on its own, so the
    /// iterates are bit for bit those of [`Self::solve_portable`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn solve_avx2_fma(
        &mut self,
        qp: &StageQp,
        sol: &mut QpSolution,
        t: &SolveTimer,
    ) -> SolveReport {
        self.solve_portable(qp, sol, t)
    }

    /// The solve for the baseline target (see [`Self::solve_avx2_fma`]).
    #[inline(always)]
    fn solve_portable(
        &mut self,
        qp: &StageQp,
        sol: &mut QpSolution,
        t: &SolveTimer,
    ) -> SolveReport {
        let (clock, budget, start) = (t.clock(), t.budget(), t.start());
        let finish = |r, status| t.finish(r, status);
        let n = qp.stages();
        self.resize(n);
        let mut report = SolveReport::unsolved();
        if !self.collect_rows(qp, sol) {
            return finish(report, SolveStatus::Infeasible);
        }
        // A dynamically feasible start: the warm-start inputs rolled out through this QP.
        sol.x[0] = qp.x0;
        for k in 0..n {
            sol.x[k + 1] = qp.dynamics[k].apply(&sol.x[k], &sol.u[k]);
        }
        self.layout.eval(qp, &sol.x, &sol.u, &mut self.cw);
        self.initial_pattern();
        let st = self.settings.clone();
        let elapsed = |clock: &dyn Clock| clock.now().saturating_sub(start);
        let mut outer = 0;
        // Set when a converged point failed the stationarity check while low-rank corrections
        // were in use, or after STALE_OUTER_ITERATIONS on one factorisation: the next step
        // starts from a fresh factorisation.
        let mut polish = false;
        // Outer iterations since the last factorisation.
        let mut outer_since_factor = 0;
        // The longest Newton step (without its columns) and correction column measured in
        // this solve.
        let mut step_this_solve: Option<Duration> = None;
        let mut column_this_solve: Option<Duration> = None;
        loop {
            // Inner loop: minimise φ for the current multipliers and penalties.
            let mut inner_done = false;
            let mut corrected_steps = 0;
            while !inner_done {
                if report.iterations >= st.max_iterations {
                    self.store_duals(sol);
                    return finish(report, SolveStatus::IterationLimit);
                }
                let first = report.factorisations == 0;
                // Corrected steps carry the rounding of the small system; when they do not
                // finish the subproblem within a few steps, a fresh factorisation does.
                let stale = corrected_steps >= st.max_corrected_steps;
                if first || !self.changes_fit || ((stale || polish) && !self.changed.is_empty()) {
                    if let Some(b) = budget {
                        if !first && elapsed(clock) + self.factor_time.estimate() > b {
                            self.store_duals(sol);
                            return finish(report, SolveStatus::OutOfTime);
                        }
                    }
                    let t0 = clock.now();
                    if !self.refactor(qp) {
                        return finish(report, SolveStatus::NonFinite);
                    }
                    self.factor_time.observe(clock.now().saturating_sub(t0));
                    report.factorisations += 1;
                    outer_since_factor = 0;
                    corrected_steps = 0;
                    polish = false;
                }
                if !self.changed.is_empty() {
                    corrected_steps += 1;
                }
                let new_columns = self.new_columns();
                if let Some(b) = budget {
                    // What this solve measured is current; the recent window only stands in
                    // before that.
                    let step_estimate = step_this_solve.unwrap_or(self.step_time.estimate());
                    let column_estimate = column_this_solve.unwrap_or(self.column_time.estimate());
                    let step = step_estimate + column_estimate * new_columns as u32;
                    if elapsed(clock) + step > b {
                        // Refused work is never measured: a window estimate may be stale and
                        // is relaxed, so it cannot forbid the work for good.
                        if step_this_solve.is_none() {
                            self.step_time.relax();
                        }
                        if new_columns > 0 && column_this_solve.is_none() {
                            self.column_time.relax();
                        }
                        self.store_duals(sol);
                        return finish(report, SolveStatus::OutOfTime);
                    }
                }
                let step_start = clock.now();
                let first = self.plan_columns(qp, new_columns);
                report.correction_columns += new_columns;
                self.set_linear_terms(qp);
                // The Newton point and the new correction columns in one pair of sweeps.
                self.riccati.solve_with_columns(
                    qp,
                    &self.lin_x,
                    &self.lin_u,
                    &mut self.xt,
                    &mut self.ut,
                    &self.new_rows,
                    &mut self.column_x[first..],
                    &mut self.column_u[first..],
                );
                // A sweep with new columns is charged to them (with the main solve's share: a
                // conservative estimate), the rest of the step to the step.
                let step_start = if new_columns > 0 {
                    let now = clock.now();
                    let per_column = now.saturating_sub(step_start) / new_columns as u32;
                    self.column_time.observe(per_column);
                    // `None` orders below every `Some`: the running maximum.
                    column_this_solve = column_this_solve.max(Some(per_column));
                    now
                } else {
                    step_start
                };
                if !self.apply_correction(qp) {
                    return finish(report, SolveStatus::NonFinite);
                }
                report.iterations += 1;
                self.layout
                    .eval(qp, &self.xt, &self.ut, &mut self.cw_newton);
                // Same pattern at the Newton point as in the model: φ equals the model along the
                // whole step (each row's pattern is convex along a line), so the Newton point is
                // the exact minimiser.
                let same = self.newton_pattern_unchanged();
                let tau = if same {
                    inner_done = true;
                    1.0
                } else {
                    let curv = self.curvature(qp, sol);
                    let g0 = self.collect_line_rows(LINE_SEARCH_START_MAX, -curv);
                    match self.line_search(g0, curv) {
                        Some(t) => t,
                        None => {
                            inner_done = true;
                            0.0
                        }
                    }
                };
                if same {
                    // The full step to the Newton point, whose pattern is the current one: the
                    // iterate is the Newton point and its row values are c'w_newton, so the
                    // active rows and the changed ones stay as they are (no pass over them).
                    sol.u.copy_from_slice(&self.ut);
                    sol.x[1..].copy_from_slice(&self.xt[1..]);
                    std::mem::swap(&mut self.cw, &mut self.cw_newton);
                } else if tau != 0.0 {
                    for k in 0..n {
                        let du = (self.ut[k] - sol.u[k]) * tau;
                        sol.u[k] += du;
                        let dx = (self.xt[k + 1] - sol.x[k + 1]) * tau;
                        sol.x[k + 1] += dx;
                    }
                    self.advance_rows(tau);
                } else {
                    self.pattern();
                }
                if !sol.is_finite() {
                    return finish(report, SolveStatus::NonFinite);
                }
                let step_duration = clock.now().saturating_sub(step_start);
                self.step_time.observe(step_duration);
                step_this_solve = step_this_solve.max(Some(step_duration));
            }
            // Multiplier update and the primal residual.
            outer += 1;
            let residual = self.update_multipliers(outer == 1);
            report.primal_residual = residual;
            if residual <= st.eps_abs {
                self.store_duals(sol);
                // On a fresh factorisation the Newton point is exact up to its rounding; only
                // low-rank corrections call for the stationarity check (and its cost).
                if self.changed.is_empty() {
                    return finish(report, SolveStatus::Converged);
                }
                let (dual, scale) = qp.stationarity(sol);
                report.dual_residual = dual;
                if !dual.is_finite() {
                    return finish(report, SolveStatus::NonFinite);
                }
                if dual <= st.eps_dual_rel * scale.max(1.0) {
                    return finish(report, SolveStatus::Converged);
                }
                polish = true;
            }
            // `max_corrected_steps` counts within one subproblem, so one corrected step per
            // outer iteration never calls for a fresh factorisation, and the corrected model's
            // rounding can hold the residual above a tight tolerance for hundreds of outer
            // iterations: after STALE_OUTER_ITERATIONS of them the next step refactorises.
            outer_since_factor += 1;
            if outer_since_factor >= STALE_OUTER_ITERATIONS && !self.changed.is_empty() {
                polish = true;
            }
            if outer >= st.max_outer_iterations {
                self.store_duals(sol);
                return finish(report, SolveStatus::IterationLimit);
            }
            self.pattern();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::ManualClock;
    use crate::qp_builder::{LinearOutput, QpBuilder};
    use crate::solver::QpSolver;
    use crate::{MpcConfig, OutputModel, StandInModel};

    /// A QP of the paper's configuration at `n` stages, linearised at rest in the neutral pose,
    /// tracking sines of amplitude `a` (m/s², and a/5 rad/s) that drive many rows to bounds.
    fn sines_qp(n: usize, a: f64) -> StageQp {
        let config = MpcConfig {
            horizon_steps: n,
            ..MpcConfig::default()
        };
        let builder = QpBuilder::new(&config);
        let neutral = AxisVector::from_column_slice(&config.neutral[..N_AXES]);
        let mut x0 = StateVector::zeros();
        x0.fixed_rows_mut::<N_AXES>(0).copy_from(&neutral);
        let (v, u) = (AxisVector::zeros(), InputVector::zeros());
        let jac = StandInModel::new(neutral).output_jacobians(&neutral, &v, &u);
        let lin = vec![LinearOutput::new(&jac, &x0, &u); n];
        let reference: Vec<OutputVector> = (0..n)
            .map(|k| {
                let t = builder.grid.time[k];
                OutputVector::from_fn(|j, _| {
                    let base = if j == 2 { 9.81 } else { 0.0 };
                    let amp = if j < 3 { a } else { 0.2 * a };
                    base + amp * (2.0 * t + j as f64).sin()
                })
            })
            .collect();
        let mut qp = StageQp::zeros(n);
        builder.build(&mut qp, &x0, &lin, &reference);
        qp
    }

    /// The chunks the solver records as resting hold +0.0 in λ, λ/μ and the last residual,
    /// bit for bit (else the skipped multiplier updates would differ from the full ones);
    /// `(resting, not)` chunk counts.
    fn check_resting(s: &AlmSolver) -> (usize, usize) {
        let mut counts = (0, 0);
        for (ci, (start, end)) in s.layout.chunks().enumerate() {
            if s.resting[ci] {
                for a in [&s.lambda, &s.lambda_mu, &s.residual_prev] {
                    let values = &a[start..end];
                    assert!(all_positive_zero(values), "chunk {ci} at {start}..{end}");
                }
                counts.0 += 1;
            } else {
                counts.1 += 1;
            }
        }
        counts
    }

    #[test]
    fn resting_chunks_hold_resting_values_across_warm_and_cold_starts() {
        let n = 120;
        let clock = ManualClock::new(Duration::ZERO);
        let mut solver = AlmSolver::new(AlmSettings::precise(), n);
        let mut sol = QpSolution::zeros(n);
        let mut seen = (0, 0);
        // Each solve starts from the last one's plan and, every second one, multipliers, so
        // chunks turn from active to resting and back; the others start with λ = 0 beside the
        // last solve's residuals.
        for (i, a) in [2.0, 0.1, 3.0, 0.05, 1.0, 0.2, 0.5].into_iter().enumerate() {
            if i % 2 == 1 {
                let kept = (sol.x.clone(), sol.u.clone());
                sol = QpSolution::zeros(n);
                (sol.x, sol.u) = kept;
            }
            let qp = sines_qp(n, a);
            let report = solver.solve(&qp, &mut sol, &clock, None);
            assert_eq!(report.status, SolveStatus::Converged, "amplitude {a}");
            // What the solver counted as converged is (a skipped row outside its box would
            // not be counted).
            let tol = solver.settings().eps_abs;
            assert!(qp.max_violation(&sol) <= 10.0 * tol, "amplitude {a}");
            let (dual, scale) = qp.stationarity(&sol);
            assert!(dual <= 1e-8 * scale.max(1.0), "amplitude {a}: {dual:e}");
            let (resting, not) = check_resting(&solver);
            seen = (seen.0 + resting, seen.1 + not);
        }
        // Both kinds occur, so the check is not vacuous.
        assert!(seen.0 > 0 && seen.1 > 0, "{seen:?}");
    }
}
