//! Stage-wise Riccati factorisation and solve of the equality-constrained (dynamics only) LQ
//! problem behind a [`StageQp`], with per-stage Hessian shifts (diagonal on x and u, rank-one on
//! the braking rows). It exploits the dynamics' structure: A_k is the identity/double-integrator
//! pattern plus six dense OM rows, B_k likewise, so products with P cost O(NX²·N_OM), not O(NX³).
//!
//! Backward pass (value function ½x'P_k x + p_k'x):
//! H_uu = R + B'PB, H_ux = S' + B'PA, H_xx = Q + A'PA, K = −H_uu⁻¹H_ux, P_k = H_xx + H_ux'K,
//! and with pc = P_{k+1}c_k + p_{k+1}: h_u = r + B'pc, h_x = q + A'pc, d = −H_uu⁻¹h_u,
//! p_k = h_x + K'h_u. Forward: u_k = K_k x_k + d_k, x_{k+1} = A_k x_k + B_k u_k + c_k.

use nalgebra::{Cholesky, SVector};

use crate::dims::*;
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

/// Factorisation storage, allocated once for `n` stages.
#[derive(Clone, Debug)]
pub struct Riccati {
    gain: Vec<GainMatrix>,
    chol: Vec<InputMatrix>,
    p_c: Vec<StateVector>,
    feedforward: Vec<InputVector>,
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
            chol: vec![InputMatrix::zeros(); n],
            p_c: vec![StateVector::zeros(); n],
            feedforward: vec![InputVector::zeros(); n],
        }
    }

    /// Number of stages this storage was made for.
    pub fn stages(&self) -> usize {
        self.gain.len()
    }

    /// Backward factorisation of the QP's Hessian plus `shift`.
    pub fn factor(&mut self, qp: &StageQp, shift: &HessianShift) -> Result<(), FactorError> {
        let n = qp.stages();
        let mut p = qp.terminal_q;
        for i in 0..NX {
            p[(i, i)] += shift.x_diag[n][i];
        }
        add_brake_rows(&mut p, &qp.state[n].brake, &shift.brake_weight[n]);
        for k in (0..n).rev() {
            let dynamics = &qp.dynamics[k];
            let cost = &qp.cost[k];
            let dt = dynamics.dt;
            let h = 0.5 * dt * dt;
            // F = P A = P T + P[:, o] a_om, with T the double-integrator pattern.
            let p_o = p.fixed_columns::<N_OM>(IO);
            let mut f: StateMatrix = p_o * dynamics.a_om;
            {
                let p_q = p.fixed_columns::<N_AXES>(0);
                let p_v = p.fixed_columns::<N_AXES>(IV);
                let mut f_q = f.fixed_columns_mut::<N_AXES>(0);
                f_q += p_q;
                let mut f_v = f.fixed_columns_mut::<N_AXES>(IV);
                f_v += p_v + p_q * dt;
            }
            // G = P B.
            let g: StateInputMatrix = p_o * dynamics.b_om
                + p.fixed_columns::<N_AXES>(0) * h
                + p.fixed_columns::<N_AXES>(IV) * dt;
            // H_xx = Q + A'F, A'F = T'F + a_om' F[o, :].
            let f_o = f.fixed_rows::<N_OM>(IO);
            let mut hxx: StateMatrix = dynamics.a_om.tr_mul(&f_o);
            {
                let f_q = f.fixed_rows::<N_AXES>(0).into_owned();
                let f_v = f.fixed_rows::<N_AXES>(IV).into_owned();
                let mut h_q = hxx.fixed_rows_mut::<N_AXES>(0);
                h_q += f_q;
                let mut h_v = hxx.fixed_rows_mut::<N_AXES>(IV);
                h_v += f_v + f_q * dt;
            }
            hxx += cost.q;
            // H_ux = S' + B'F, H_uu = R + B'G.
            let hux: GainMatrix = dynamics.b_om.tr_mul(&f_o)
                + f.fixed_rows::<N_AXES>(0) * h
                + f.fixed_rows::<N_AXES>(IV) * dt
                + cost.s.transpose();
            let g_o = g.fixed_rows::<N_OM>(IO);
            let mut huu: InputMatrix = dynamics.b_om.tr_mul(&g_o)
                + g.fixed_rows::<N_AXES>(0) * h
                + g.fixed_rows::<N_AXES>(IV) * dt
                + cost.r;
            for i in 0..NU {
                huu[(i, i)] += shift.u_diag[k][i];
            }
            let huu = (huu + huu.transpose()) * 0.5;
            let chol = Cholesky::new(huu).ok_or(FactorError { stage: k })?;
            let gain = -chol.solve(&hux);
            if !gain.iter().all(|v| v.is_finite()) {
                return Err(FactorError { stage: k });
            }
            self.p_c[k] = p_o * dynamics.c_om;
            self.gain[k] = gain;
            self.chol[k] = chol.unpack();
            if k > 0 {
                let mut p_new = hxx + hux.tr_mul(&gain);
                for i in 0..NX {
                    p_new[(i, i)] += shift.x_diag[k][i];
                }
                add_brake_rows(&mut p_new, &qp.state[k].brake, &shift.brake_weight[k]);
                p = (p_new + p_new.transpose()) * 0.5;
            }
        }
        Ok(())
    }

    /// Solves the factorised problem with extra linear terms `lin_x` (k = 0..N) and `lin_u`
    /// (k = 0..N−1) added to the QP's own, from the QP's x_0; writes x (N+1) and u (N).
    pub fn solve(
        &mut self,
        qp: &StageQp,
        lin_x: &[StateVector],
        lin_u: &[InputVector],
        x: &mut [StateVector],
        u: &mut [InputVector],
    ) {
        let n = qp.stages();
        let mut p = qp.terminal_qv + lin_x[n];
        for k in (0..n).rev() {
            let dynamics = &qp.dynamics[k];
            let cost = &qp.cost[k];
            let pc = self.p_c[k] + p;
            let hu = cost.rv + lin_u[k] + dynamics.bt_mul(&pc);
            let mut d = hu;
            let l = &self.chol[k];
            l.solve_lower_triangular_mut(&mut d);
            l.tr_solve_lower_triangular_mut(&mut d);
            self.feedforward[k] = -d;
            if k > 0 {
                let hx = cost.qv + lin_x[k] + dynamics.at_mul(&pc);
                p = hx + self.gain[k].tr_mul(&hu);
            }
        }
        x[0] = qp.x0;
        for k in 0..n {
            let uk = self.gain[k] * x[k] + self.feedforward[k];
            u[k] = uk;
            x[k + 1] = qp.dynamics[k].apply(&x[k], &uk);
        }
    }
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
