//! The reference solver: the same [`StageQp`] assembled as one sparse QP for Clarabel (interior
//! point). Used by tests and non-real-time runs; the only file that imports clarabel.
//! Variable order: [u_0, x_1, u_1, x_2, …, u_{N−1}, x_N].

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use crate::dims::*;
use crate::qp::{QpSolution, StageQp};
use crate::solver::{SolveReport, SolveStatus, SolveTimer, TimedQpSolver};

/// Clarabel settings used for the reference solves.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClarabelSettings {
    /// Feasibility and gap tolerance (absolute and relative). Default 1e-10.
    pub tolerance: f64,
    /// Interior-point iteration limit. Default 200.
    pub max_iterations: u32,
}

impl Default for ClarabelSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 200,
        }
    }
}

/// Clarabel behind [`QpSolver`]. Allocates per solve (it is not the real-time path).
#[derive(Clone, Debug, Default)]
pub struct ClarabelSolver {
    /// Settings.
    pub settings: ClarabelSettings,
}

const STRIDE: usize = NU + NX;

fn iu(k: usize) -> usize {
    STRIDE * k
}

fn ix(k: usize) -> usize {
    debug_assert!(k >= 1);
    STRIDE * (k - 1) + NU
}

#[derive(Default)]
struct Triplets {
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<f64>,
}

impl Triplets {
    fn push(&mut self, i: usize, j: usize, v: f64) {
        if v != 0.0 {
            self.i.push(i);
            self.j.push(j);
            self.v.push(v);
        }
    }
}

impl ClarabelSolver {
    /// A solver with `settings`.
    pub fn new(settings: ClarabelSettings) -> Self {
        Self { settings }
    }
}

impl TimedQpSolver for ClarabelSolver {
    fn name(&self) -> &'static str {
        "clarabel"
    }

    fn solve_timed(&mut self, qp: &StageQp, sol: &mut QpSolution, t: &SolveTimer) -> SolveReport {
        let n = qp.stages();
        let nv = STRIDE * n;
        let mut report = SolveReport::unsolved();
        // Cost (upper triangle).
        let mut p = Triplets::default();
        let mut q = vec![0.0; nv];
        for k in 0..n {
            let c = &qp.cost[k];
            for a in 0..NU {
                for b in a..NU {
                    p.push(iu(k) + a, iu(k) + b, c.r[(a, b)]);
                }
                q[iu(k) + a] += c.rv[a];
            }
            if k == 0 {
                let lin = c.s.tr_mul(&qp.x0);
                for a in 0..NU {
                    q[iu(0) + a] += lin[a];
                }
            } else {
                for a in 0..NX {
                    for b in a..NX {
                        p.push(ix(k) + a, ix(k) + b, c.q[(a, b)]);
                    }
                    for b in 0..NU {
                        p.push(ix(k) + a, iu(k) + b, c.s[(a, b)]);
                    }
                    q[ix(k) + a] += c.qv[a];
                }
            }
        }
        for a in 0..NX {
            for b in a..NX {
                p.push(ix(n) + a, ix(n) + b, qp.terminal_q[(a, b)]);
            }
            q[ix(n) + a] += qp.terminal_qv[a];
        }
        // Constraints: dynamics (zero cone), then bounds (nonnegative cone).
        let mut a_t = Triplets::default();
        let mut b = Vec::new();
        let mut row = 0;
        for k in 0..n {
            let d = &qp.dynamics[k];
            let (ad, bd, cd) = (d.a_dense(), d.b_dense(), d.c_dense());
            let rhs_x0 = if k == 0 {
                ad * qp.x0
            } else {
                StateVector::zeros()
            };
            for r in 0..NX {
                a_t.push(row + r, ix(k + 1) + r, 1.0);
                for cidx in 0..NU {
                    a_t.push(row + r, iu(k) + cidx, -bd[(r, cidx)]);
                }
                if k > 0 {
                    for cidx in 0..NX {
                        a_t.push(row + r, ix(k) + cidx, -ad[(r, cidx)]);
                    }
                }
                b.push(cd[r] + rhs_x0[r]);
            }
            row += NX;
        }
        let n_eq = row;
        // Bound rows remembered as (row, variable kind, stage, index, sign).
        enum Kind {
            U,
            X,
            Brake,
        }
        let mut rows: Vec<(Kind, usize, usize, f64)> = Vec::new();
        let mut bound =
            |a_t: &mut Triplets, b: &mut Vec<f64>, col: usize, value: f64, sign: f64| {
                a_t.push(row, col, sign);
                b.push(sign * value);
                row += 1;
            };
        for k in 0..n {
            for i in 0..NU {
                if qp.u_hi[k][i].is_finite() {
                    bound(&mut a_t, &mut b, iu(k) + i, qp.u_hi[k][i], 1.0);
                    rows.push((Kind::U, k, i, 1.0));
                }
                if qp.u_lo[k][i].is_finite() {
                    bound(&mut a_t, &mut b, iu(k) + i, qp.u_lo[k][i], -1.0);
                    rows.push((Kind::U, k, i, -1.0));
                }
            }
        }
        for k in 1..=n {
            let s = &qp.state[k];
            for i in 0..NX {
                if s.hi[i].is_finite() {
                    bound(&mut a_t, &mut b, ix(k) + i, s.hi[i], 1.0);
                    rows.push((Kind::X, k, i, 1.0));
                }
                if s.lo[i].is_finite() {
                    bound(&mut a_t, &mut b, ix(k) + i, s.lo[i], -1.0);
                    rows.push((Kind::X, k, i, -1.0));
                }
            }
        }
        for k in 1..=n {
            let s = &qp.state[k];
            for (j, br) in s.brake.iter().enumerate() {
                if br.upper.is_finite() {
                    let i = br.axis;
                    a_t.push(row, ix(k) + i, br.coef_q);
                    a_t.push(row, ix(k) + IV + i, br.coef_v);
                    b.push(br.upper);
                    row += 1;
                    rows.push((Kind::Brake, k, j, 1.0));
                }
            }
        }
        let n_ineq = row - n_eq;
        let all_finite = q
            .iter()
            .chain(b.iter())
            .chain(p.v.iter())
            .chain(a_t.v.iter())
            .all(|v| v.is_finite());
        if !all_finite {
            return t.finish(report, SolveStatus::NonFinite);
        }
        let p_csc = CscMatrix::new_from_triplets(nv, nv, p.i, p.j, p.v);
        let a_csc = CscMatrix::new_from_triplets(row, nv, a_t.i, a_t.j, a_t.v);
        let cones = [
            SupportedConeT::ZeroConeT(n_eq),
            SupportedConeT::NonnegativeConeT(n_ineq),
        ];
        let tol = self.settings.tolerance;
        let mut builder = DefaultSettingsBuilder::default();
        builder
            .verbose(false)
            .max_iter(self.settings.max_iterations)
            .tol_gap_abs(tol)
            .tol_gap_rel(tol)
            .tol_feas(tol)
            .tol_ktratio(tol.max(1e-12));
        if let Some(bud) = t.budget() {
            builder.time_limit(bud.as_secs_f64());
        }
        let settings = match builder.build() {
            Ok(s) => s,
            Err(_) => return t.finish(report, SolveStatus::NonFinite),
        };
        let mut solver = match DefaultSolver::new(&p_csc, &q, &a_csc, &b, &cones, settings) {
            Ok(s) => s,
            Err(_) => return t.finish(report, SolveStatus::NonFinite),
        };
        solver.solve();
        let status = match solver.solution.status {
            SolverStatus::Solved => SolveStatus::Converged,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                SolveStatus::Infeasible
            }
            SolverStatus::MaxIterations => SolveStatus::IterationLimit,
            SolverStatus::MaxTime => SolveStatus::OutOfTime,
            _ => SolveStatus::NonFinite,
        };
        report.iterations = solver.info.iterations as usize;
        report.factorisations = report.iterations;
        report.primal_residual = solver.info.res_primal;
        report.dual_residual = solver.info.res_dual;
        let x = &solver.solution.x;
        sol.x[0] = qp.x0;
        for k in 0..n {
            sol.u[k] = InputVector::from_column_slice(&x[iu(k)..iu(k) + NU]);
            sol.x[k + 1] = StateVector::from_column_slice(&x[ix(k + 1)..ix(k + 1) + NX]);
            sol.dual_u[k] = InputVector::zeros();
        }
        for k in 0..=n {
            sol.dual_x[k] = StateVector::zeros();
            sol.dual_brake[k] = nalgebra::SVector::zeros();
        }
        let z = &solver.solution.z;
        for (r, (kind, k, i, sign)) in rows.iter().enumerate() {
            let y = sign * z[n_eq + r];
            match kind {
                Kind::U => sol.dual_u[*k][*i] += y,
                Kind::X => sol.dual_x[*k][*i] += y,
                Kind::Brake => sol.dual_brake[*k][*i] += y,
            }
        }
        if status == SolveStatus::Converged && !sol.is_finite() {
            t.finish(report, SolveStatus::NonFinite)
        } else {
            t.finish(report, status)
        }
    }
}
