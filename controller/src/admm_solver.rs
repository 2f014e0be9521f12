//! ADMM, kept for comparison with the real-time solver (`alm_solver.rs`): the OSQP iteration
//! (relaxation, projection, dual update, residual-balancing ρ) whose equality-constrained
//! subproblem is one Riccati solve, so the dynamics hold exactly at every iterate and the
//! Hessian is factorised once per QP (again only when ρ is rebalanced). Warm-started from the
//! shifted previous solution.
//!
//! Constraint rows C w ∈ [l, h]: the input box, the state box and the braking rows. ADMM on
//! min ½w'Hw + h'w + I_dyn(w) + I_[l,h](z), Cw = z:
//! w̃ = argmin ½w'(H + σI + ρC'C)w + (h − σw + C'(y − ρz))'w  s.t. dynamics   (Riccati)
//! w⁺ = αw̃ + (1−α)w,  ẑ = αCw̃ + (1−α)z,  z⁺ = Π(ẑ + y/ρ),  y⁺ = y + ρ(ẑ − z⁺).

use nalgebra::SVector;

use crate::dims::*;
use crate::qp::{QpSolution, StageQp};
use crate::riccati::{HessianShift, Riccati};
use crate::solver::{SolveReport, SolveStatus, SolveTimer, TimedQpSolver};

/// ADMM settings. Defaults are tuned for the real-time path (measured with `cuebench bench mpc`).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AdmmSettings {
    /// Initial penalty ρ of the first solve; later solves start from the last balanced ρ.
    pub rho: f64,
    /// Bounds for the balanced ρ.
    pub rho_min: f64,
    /// Upper bound for the balanced ρ.
    pub rho_max: f64,
    /// Proximal regularisation σ (tiny; the Riccati subproblem is strictly convex in u anyway).
    pub sigma: f64,
    /// Over-relaxation α in (0, 2). Default 1.6 (OSQP's default).
    pub alpha: f64,
    /// Absolute tolerance on primal (constraint units) and dual (cost-gradient units) residuals.
    pub eps_abs: f64,
    /// Relative tolerance.
    pub eps_rel: f64,
    /// Iteration limit per solve.
    pub max_iterations: usize,
    /// Residuals are evaluated every this many iterations (and at the limit).
    pub check_interval: usize,
    /// ρ is rebalanced (a refactorisation) when the balanced value differs by more than this
    /// factor from the current one.
    pub rho_adapt_factor: f64,
    /// At most this many refactorisations per solve after the first factorisation.
    pub max_refactorisations: usize,
    /// Constraint screening: a two-sided row enters the iteration only if its warm-start value
    /// lies within this fraction of its half-width from a bound (≥ 1: every row).
    pub screen_fraction: f64,
    /// Screening margin of one-sided rows (braking rows, unit-norm, in their units).
    pub screen_margin: f64,
    /// At most this many times per solve, rows found violated at convergence are added and the
    /// iteration continues (each costs a factorisation). A screened solution is optimal for the
    /// full QP once it violates none of the left-out rows (convexity).
    pub max_screening_rounds: usize,
}

impl Default for AdmmSettings {
    fn default() -> Self {
        Self {
            rho: 1e-3,
            rho_min: 1e-6,
            rho_max: 1e6,
            sigma: 1e-9,
            alpha: 1.6,
            eps_abs: 1e-5,
            eps_rel: 1e-3,
            max_iterations: 200,
            check_interval: 5,
            rho_adapt_factor: 5.0,
            max_refactorisations: 1,
            screen_fraction: 1.0,
            screen_margin: 0.2,
            max_screening_rounds: 3,
        }
    }
}

impl AdmmSettings {
    /// Tight settings for accuracy comparisons (tests against the reference solver).
    pub fn precise() -> Self {
        Self {
            eps_abs: 1e-12,
            eps_rel: 1e-11,
            max_iterations: 200_000,
            check_interval: 10,
            max_refactorisations: 50,
            ..Self::default()
        }
    }
}

/// The structure-exploiting ADMM solver. Its storage is sized for the last problem it saw;
/// solving a problem with the same number of stages allocates nothing.
#[derive(Clone, Debug)]
pub struct AdmmSolver {
    settings: AdmmSettings,
    rho: f64,
    riccati: Riccati,
    shift: HessianShift,
    /// Row weights (ρ_row = ρ·weight; 0 marks a free row).
    mask_x: Vec<StateVector>,
    mask_u: Vec<InputVector>,
    mask_b: Vec<SVector<f64, NB>>,
    z_x: Vec<StateVector>,
    z_u: Vec<InputVector>,
    z_b: Vec<SVector<f64, NB>>,
    lin_x: Vec<StateVector>,
    lin_u: Vec<InputVector>,
    xt: Vec<StateVector>,
    ut: Vec<InputVector>,
}

/// Relative penalty weight of a constraint row with bounds [lo, hi]: 1/scale² with scale the
/// half-width of a two-sided box (the row's natural range, an equilibration of the rows) and 1
/// for one-sided rows; 0 for a free row (no constraint).
pub(crate) fn row_weight(lo: f64, hi: f64) -> f64 {
    match (lo.is_finite(), hi.is_finite()) {
        (true, true) => {
            let half = 0.5 * (hi - lo);
            if half > 1e-9 {
                1.0 / (half * half)
            } else {
                // An equality row: a stiffer penalty, as OSQP does (ρ_eq = 10³ρ).
                1e3
            }
        }
        (false, false) => 0.0,
        _ => 1.0,
    }
}

impl AdmmSolver {
    /// A solver with `settings`, storage for `n` stages.
    pub fn new(settings: AdmmSettings, n: usize) -> Self {
        let rho = settings.rho;
        let mut s = Self {
            settings,
            rho,
            riccati: Riccati::new(n),
            shift: HessianShift::zeros(n),
            mask_x: Vec::new(),
            mask_u: Vec::new(),
            mask_b: Vec::new(),
            z_x: Vec::new(),
            z_u: Vec::new(),
            z_b: Vec::new(),
            lin_x: Vec::new(),
            lin_u: Vec::new(),
            xt: Vec::new(),
            ut: Vec::new(),
        };
        s.resize(n);
        s
    }

    /// The settings.
    pub fn settings(&self) -> &AdmmSettings {
        &self.settings
    }

    /// The current (balanced) penalty ρ.
    pub fn rho(&self) -> f64 {
        self.rho
    }

    fn resize(&mut self, n: usize) {
        if self.z_u.len() == n && self.riccati.stages() == n {
            return;
        }
        self.riccati = Riccati::new(n);
        self.shift = HessianShift::zeros(n);
        self.mask_x = vec![StateVector::zeros(); n + 1];
        self.mask_u = vec![InputVector::zeros(); n];
        self.mask_b = vec![SVector::zeros(); n + 1];
        self.z_x = vec![StateVector::zeros(); n + 1];
        self.z_u = vec![InputVector::zeros(); n];
        self.z_b = vec![SVector::zeros(); n + 1];
        self.lin_x = vec![StateVector::zeros(); n + 1];
        self.lin_u = vec![InputVector::zeros(); n];
        self.xt = vec![StateVector::zeros(); n + 1];
        self.ut = vec![InputVector::zeros(); n];
    }

    fn set_shift(&mut self) {
        let (rho, sigma) = (self.rho, self.settings.sigma);
        for k in 0..self.mask_x.len() {
            self.shift.x_diag[k] = self.mask_x[k].map(|m| sigma + rho * m);
            self.shift.brake_weight[k] = self.mask_b[k] * rho;
        }
        for k in 0..self.mask_u.len() {
            self.shift.u_diag[k] = self.mask_u[k].map(|m| sigma + rho * m);
        }
    }

    /// Row weights of the rows that enter the iteration: rows with a finite bound whose
    /// warm-start value is near a bound (screening). Returns false if a bound pair is inverted
    /// (an infeasible box).
    fn set_masks(&mut self, qp: &StageQp, sol: &QpSolution) -> bool {
        let n = qp.stages();
        let (frac, margin) = (self.settings.screen_fraction, self.settings.screen_margin);
        let near = |v: f64, lo: f64, hi: f64| -> bool {
            let m = if lo.is_finite() && hi.is_finite() {
                frac * 0.5 * (hi - lo)
            } else {
                margin
            };
            frac >= 1.0 || !(v - lo > m && hi - v > m)
        };
        let mut ok = true;
        for k in 0..n {
            for i in 0..NU {
                let (lo, hi) = (qp.u_lo[k][i], qp.u_hi[k][i]);
                ok &= lo <= hi;
                self.mask_u[k][i] = if near(sol.u[k][i], lo, hi) {
                    row_weight(lo, hi)
                } else {
                    0.0
                };
            }
        }
        self.mask_x[0] = StateVector::zeros();
        self.mask_b[0] = SVector::zeros();
        for k in 1..=n {
            let s = &qp.state[k];
            let x = &sol.x[k];
            for i in 0..NX {
                ok &= s.lo[i] <= s.hi[i];
                self.mask_x[k][i] = if near(x[i], s.lo[i], s.hi[i]) {
                    row_weight(s.lo[i], s.hi[i])
                } else {
                    0.0
                };
            }
            for j in 0..NB {
                let up = s.brake[j].upper;
                self.mask_b[k][j] = if near(s.brake[j].eval(x), f64::NEG_INFINITY, up) {
                    row_weight(f64::NEG_INFINITY, up)
                } else {
                    0.0
                };
            }
        }
        ok
    }

    /// Adds the left-out rows that the current iterate violates by more than the primal
    /// tolerance (z = Π(Cw), y = 0); returns how many.
    fn add_violated_rows(&mut self, qp: &StageQp, sol: &mut QpSolution, prim_scale: f64) -> usize {
        let n = qp.stages();
        let tol = self.settings.eps_abs + self.settings.eps_rel * prim_scale;
        let mut added = 0;
        for k in 0..n {
            for i in 0..NU {
                let (lo, hi) = (qp.u_lo[k][i], qp.u_hi[k][i]);
                let v = sol.u[k][i];
                if self.mask_u[k][i] == 0.0 && (v > hi + tol || v < lo - tol) {
                    self.mask_u[k][i] = row_weight(lo, hi);
                    self.z_u[k][i] = v.clamp(lo, hi);
                    sol.dual_u[k][i] = 0.0;
                    added += 1;
                }
            }
        }
        for k in 1..=n {
            let s = &qp.state[k];
            for i in 0..NX {
                let v = sol.x[k][i];
                if self.mask_x[k][i] == 0.0 && (v > s.hi[i] + tol || v < s.lo[i] - tol) {
                    self.mask_x[k][i] = row_weight(s.lo[i], s.hi[i]);
                    self.z_x[k][i] = v.clamp(s.lo[i], s.hi[i]);
                    sol.dual_x[k][i] = 0.0;
                    added += 1;
                }
            }
            for j in 0..NB {
                let v = s.brake[j].eval(&sol.x[k]);
                if self.mask_b[k][j] == 0.0 && v > s.brake[j].upper + tol {
                    self.mask_b[k][j] = row_weight(f64::NEG_INFINITY, s.brake[j].upper);
                    self.z_b[k][j] = s.brake[j].upper;
                    sol.dual_brake[k][j] = 0.0;
                    added += 1;
                }
            }
        }
        added
    }

    /// z = Π(Cw) for a warm start; zero duals on unused rows.
    fn init_z(&mut self, qp: &StageQp, sol: &mut QpSolution) {
        let n = qp.stages();
        for k in 0..n {
            for i in 0..NU {
                self.z_u[k][i] = sol.u[k][i].clamp(qp.u_lo[k][i], qp.u_hi[k][i]);
                if self.mask_u[k][i] == 0.0 {
                    sol.dual_u[k][i] = 0.0;
                }
            }
        }
        for k in 1..=n {
            let s = &qp.state[k];
            for i in 0..NX {
                self.z_x[k][i] = sol.x[k][i].clamp(s.lo[i], s.hi[i]);
                if self.mask_x[k][i] == 0.0 {
                    sol.dual_x[k][i] = 0.0;
                }
            }
            for j in 0..NB {
                self.z_b[k][j] = s.brake[j].eval(&sol.x[k]).min(s.brake[j].upper);
                if self.mask_b[k][j] == 0.0 {
                    sol.dual_brake[k][j] = 0.0;
                }
            }
        }
    }

    /// Residuals at the current iterate: (primal, primal scale, dual, dual scale).
    fn residuals(&self, qp: &StageQp, sol: &QpSolution) -> (f64, f64, f64, f64) {
        let n = qp.stages();
        let (mut prim, mut prim_scale) = (0.0_f64, 0.0_f64);
        for k in 0..n {
            for i in 0..NU {
                if self.mask_u[k][i] != 0.0 {
                    prim = prim.max((sol.u[k][i] - self.z_u[k][i]).abs());
                    prim_scale = prim_scale.max(sol.u[k][i].abs()).max(self.z_u[k][i].abs());
                }
            }
        }
        for k in 1..=n {
            let s = &qp.state[k];
            for i in 0..NX {
                if self.mask_x[k][i] != 0.0 {
                    prim = prim.max((sol.x[k][i] - self.z_x[k][i]).abs());
                    prim_scale = prim_scale.max(sol.x[k][i].abs()).max(self.z_x[k][i].abs());
                }
            }
            for j in 0..NB {
                if self.mask_b[k][j] != 0.0 {
                    let cw = s.brake[j].eval(&sol.x[k]);
                    prim = prim.max((cw - self.z_b[k][j]).abs());
                    prim_scale = prim_scale.max(cw.abs()).max(self.z_b[k][j].abs());
                }
            }
        }
        // Dual residual: input stationarity with the dynamics multipliers from the adjoint pass
        // (which makes the state stationarity exact).
        let (dual, dual_scale) = qp.stationarity(sol);
        (prim, prim_scale, dual, dual_scale)
    }
}

impl TimedQpSolver for AdmmSolver {
    fn name(&self) -> &'static str {
        "admm-riccati"
    }

    fn solve_timed(&mut self, qp: &StageQp, sol: &mut QpSolution, t: &SolveTimer) -> SolveReport {
        let n = qp.stages();
        self.resize(n);
        let mut report = SolveReport::unsolved();
        if !self.set_masks(qp, sol) {
            return t.finish(report, SolveStatus::Infeasible);
        }
        let mut screening_rounds = 0;
        sol.x[0] = qp.x0;
        self.init_z(qp, sol);
        self.set_shift();
        if self.riccati.factor(qp, &self.shift).is_err() {
            return t.finish(report, SolveStatus::NonFinite);
        }
        report.factorisations = 1;
        let st = self.settings.clone();
        let alpha = st.alpha;
        let over_budget = || t.budget().is_some_and(|b| t.elapsed() >= b);
        for iter in 1..=st.max_iterations {
            report.iterations = iter;
            let rho = self.rho;
            // Linear terms of the subproblem: −σw + C'(y − ρz).
            for k in 0..n {
                let mut l = -sol.u[k] * st.sigma;
                for i in 0..NU {
                    let w = self.mask_u[k][i];
                    if w != 0.0 {
                        l[i] += sol.dual_u[k][i] - rho * w * self.z_u[k][i];
                    }
                }
                self.lin_u[k] = l;
            }
            self.lin_x[0] = StateVector::zeros();
            for k in 1..=n {
                let mut l = -sol.x[k] * st.sigma;
                for i in 0..NX {
                    let w = self.mask_x[k][i];
                    if w != 0.0 {
                        l[i] += sol.dual_x[k][i] - rho * w * self.z_x[k][i];
                    }
                }
                let s = &qp.state[k];
                for j in 0..NB {
                    let w = self.mask_b[k][j];
                    if w != 0.0 {
                        let a = sol.dual_brake[k][j] - rho * w * self.z_b[k][j];
                        let i = s.brake[j].axis;
                        l[i] += s.brake[j].coef_q * a;
                        l[IV + i] += s.brake[j].coef_v * a;
                    }
                }
                self.lin_x[k] = l;
            }
            self.riccati
                .solve(qp, &self.lin_x, &self.lin_u, &mut self.xt, &mut self.ut);
            // Relaxation, projection and dual update.
            for k in 0..n {
                let ut = self.ut[k];
                for i in 0..NU {
                    let w = self.mask_u[k][i];
                    if w != 0.0 {
                        let r = rho * w;
                        let zh = alpha * ut[i] + (1.0 - alpha) * self.z_u[k][i];
                        let y = sol.dual_u[k][i];
                        let zn = (zh + y / r).clamp(qp.u_lo[k][i], qp.u_hi[k][i]);
                        sol.dual_u[k][i] = y + r * (zh - zn);
                        self.z_u[k][i] = zn;
                    }
                }
                sol.u[k] = ut * alpha + sol.u[k] * (1.0 - alpha);
            }
            for k in 1..=n {
                let xt = self.xt[k];
                let s = &qp.state[k];
                for i in 0..NX {
                    let w = self.mask_x[k][i];
                    if w != 0.0 {
                        let r = rho * w;
                        let zh = alpha * xt[i] + (1.0 - alpha) * self.z_x[k][i];
                        let y = sol.dual_x[k][i];
                        let zn = (zh + y / r).clamp(s.lo[i], s.hi[i]);
                        sol.dual_x[k][i] = y + r * (zh - zn);
                        self.z_x[k][i] = zn;
                    }
                }
                for j in 0..NB {
                    let w = self.mask_b[k][j];
                    if w != 0.0 {
                        let r = rho * w;
                        let cw = s.brake[j].eval(&xt);
                        let zh = alpha * cw + (1.0 - alpha) * self.z_b[k][j];
                        let y = sol.dual_brake[k][j];
                        let zn = (zh + y / r).min(s.brake[j].upper);
                        sol.dual_brake[k][j] = y + r * (zh - zn);
                        self.z_b[k][j] = zn;
                    }
                }
                sol.x[k] = xt * alpha + sol.x[k] * (1.0 - alpha);
            }
            if iter % st.check_interval == 0 || iter == st.max_iterations {
                let (prim, prim_scale, dual, dual_scale) = self.residuals(qp, sol);
                report.primal_residual = prim;
                report.dual_residual = dual;
                if !(prim.is_finite() && dual.is_finite()) {
                    return t.finish(report, SolveStatus::NonFinite);
                }
                // Rows are in SI units of order one (m, rad, per s, per s², unit-norm braking
                // rows): the primal tolerance is per row, eps_abs + eps_rel, not scaled by the
                // largest row value (the rail position would loosen every other row).
                let prim_ok = prim <= st.eps_abs + st.eps_rel * prim_scale.min(1.0);
                let dual_ok = dual <= st.eps_abs + st.eps_rel * dual_scale;
                if prim_ok && dual_ok {
                    if self.add_violated_rows(qp, sol, prim_scale) == 0 {
                        return t.finish(report, SolveStatus::Converged);
                    }
                    screening_rounds += 1;
                    if screening_rounds > st.max_screening_rounds || over_budget() {
                        let status = if over_budget() {
                            SolveStatus::OutOfTime
                        } else {
                            SolveStatus::IterationLimit
                        };
                        return t.finish(report, status);
                    }
                    self.set_shift();
                    if self.riccati.factor(qp, &self.shift).is_err() {
                        return t.finish(report, SolveStatus::NonFinite);
                    }
                    report.factorisations += 1;
                    continue;
                }
                // Residual balancing (OSQP's rule).
                let pr = prim / prim_scale.max(1e-30);
                let dr = dual / dual_scale.max(1e-30);
                if report.factorisations <= st.max_refactorisations && dr > 0.0 && pr > 0.0 {
                    let rho_new = (rho * (pr / dr).sqrt()).clamp(st.rho_min, st.rho_max);
                    if rho_new > rho * st.rho_adapt_factor || rho_new < rho / st.rho_adapt_factor {
                        if over_budget() {
                            return t.finish(report, SolveStatus::OutOfTime);
                        }
                        self.rho = rho_new;
                        self.set_shift();
                        if self.riccati.factor(qp, &self.shift).is_err() {
                            return t.finish(report, SolveStatus::NonFinite);
                        }
                        report.factorisations += 1;
                    }
                }
            }
            if over_budget() {
                return t.finish(report, SolveStatus::OutOfTime);
            }
        }
        t.finish(report, SolveStatus::IterationLimit)
    }
}
