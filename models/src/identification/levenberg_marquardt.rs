//! A small Levenberg–Marquardt for dense least squares `min ½‖r(x)‖²` with an analytic
//! Jacobian (Marquardt's diagonal scaling, Nielsen's damping update). Written here for the
//! four parameters of eq. (10): the `levenberg-marquardt` crate would pull a second nalgebra.

use nalgebra::{DMatrix, DVector};

/// Stopping rules. Defaults suit a well-scaled problem of a few parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LmSettings {
    /// Iteration limit (accepted or rejected steps). Default 200.
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost by less than this fraction. Default 1e-14.
    pub cost_tolerance: f64,
    /// Stop when ‖step‖ ≤ this × (‖x‖ + this). Default 1e-12.
    pub step_tolerance: f64,
    /// Stop when ‖Jᵀr‖∞ ≤ this. Default 1e-14.
    pub gradient_tolerance: f64,
    /// Initial damping as a fraction of max diag(JᵀJ). Default 1e-3.
    pub initial_damping: f64,
}

impl Default for LmSettings {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            cost_tolerance: 1e-14,
            step_tolerance: 1e-12,
            gradient_tolerance: 1e-14,
            initial_damping: 1e-3,
        }
    }
}

/// Why the iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum LmStatus {
    /// A tolerance of [`LmSettings`] was met.
    Converged,
    /// `max_iterations` ran out first; the best point so far is returned.
    MaxIterations,
}

/// Result of [`minimise`].
#[derive(Debug, Clone, PartialEq)]
pub struct LmOutcome {
    /// Best parameters found.
    pub x: DVector<f64>,
    /// ‖r(x)‖² at `x` (the sum of squares itself, not halved).
    pub sum_of_squares: f64,
    /// Iterations used.
    pub iterations: usize,
    /// Stopping reason.
    pub status: LmStatus,
}

/// A residual model: fills r (length m) and the Jacobian (m × n) at x; false where undefined.
pub type ResidualModel<'a> =
    dyn FnMut(&DVector<f64>, &mut DVector<f64>, &mut DMatrix<f64>) -> bool + 'a;

/// Minimises ‖r(x)‖² from `start`. `model(x, r, j)` fills the residuals `r` (length m) and the
/// Jacobian `j` (m × n, ∂r_i/∂x_k) and returns false where the model is undefined (treated as
/// an infinitely bad point). Returns `None` if `start` itself is undefined.
pub fn minimise(
    model: &mut ResidualModel,
    start: DVector<f64>,
    residual_count: usize,
    settings: &LmSettings,
) -> Option<LmOutcome> {
    let n = start.len();
    let mut x = start;
    let mut r = DVector::zeros(residual_count);
    let mut j = DMatrix::zeros(residual_count, n);
    let finite = |r: &DVector<f64>, j: &DMatrix<f64>| {
        r.iter().all(|v| v.is_finite()) && j.iter().all(|v| v.is_finite())
    };
    if !model(&x, &mut r, &mut j) || !finite(&r, &j) {
        return None;
    }
    let mut cost = r.norm_squared();
    let (mut r_try, mut j_try) = (r.clone(), j.clone());
    let mut a = j.transpose() * &j;
    let mut g = j.transpose() * &r;
    let mut lambda = settings.initial_damping * a.diagonal().max().max(f64::MIN_POSITIVE);
    let mut nu = 2.0;
    let mut status = LmStatus::MaxIterations;
    let mut iterations = 0;
    while iterations < settings.max_iterations {
        iterations += 1;
        if g.amax() <= settings.gradient_tolerance {
            status = LmStatus::Converged;
            break;
        }
        let diag_floor = 1e-15 * a.diagonal().max().max(f64::MIN_POSITIVE);
        let mut damped = a.clone();
        for k in 0..n {
            damped[(k, k)] += lambda * a[(k, k)].max(diag_floor);
        }
        let Some(chol) = damped.cholesky() else {
            lambda *= nu;
            nu *= 2.0;
            continue;
        };
        let step = chol.solve(&(-&g));
        if step.norm() <= settings.step_tolerance * (x.norm() + settings.step_tolerance) {
            status = LmStatus::Converged;
            break;
        }
        let x_try = &x + &step;
        let ok = model(&x_try, &mut r_try, &mut j_try) && finite(&r_try, &j_try);
        let cost_try = if ok {
            r_try.norm_squared()
        } else {
            f64::INFINITY
        };
        // Predicted reduction of ½‖r‖² for the damped Gauss–Newton step: ½ δᵀ(λDδ − g).
        let mut predicted = 0.0;
        for k in 0..n {
            predicted += step[k] * (lambda * a[(k, k)].max(diag_floor) * step[k] - g[k]);
        }
        let rho = 0.5 * (cost - cost_try) / (0.5 * predicted).max(f64::MIN_POSITIVE);
        if cost_try < cost && rho > 0.0 {
            let reduction = cost - cost_try;
            x = x_try;
            std::mem::swap(&mut r, &mut r_try);
            std::mem::swap(&mut j, &mut j_try);
            cost = cost_try;
            a = j.transpose() * &j;
            g = j.transpose() * &r;
            lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
            nu = 2.0;
            if reduction <= settings.cost_tolerance * cost.max(f64::MIN_POSITIVE) {
                status = LmStatus::Converged;
                break;
            }
        } else {
            lambda *= nu;
            nu *= 2.0;
            if !lambda.is_finite() {
                status = LmStatus::Converged;
                break;
            }
        }
    }
    Some(LmOutcome {
        x,
        sum_of_squares: cost,
        iterations,
        status,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rosenbrock_minimum_from_the_classic_start() {
        // Rosenbrock as least squares r = [10(x2 − x1²), 1 − x1]: the minimum is (1, 1) with
        // zero cost (analytic); the classic start (−1.2, 1) needs a curved path.
        let mut model = |x: &DVector<f64>, r: &mut DVector<f64>, j: &mut DMatrix<f64>| {
            r[0] = 10.0 * (x[1] - x[0] * x[0]);
            r[1] = 1.0 - x[0];
            j[(0, 0)] = -20.0 * x[0];
            j[(0, 1)] = 10.0;
            j[(1, 0)] = -1.0;
            j[(1, 1)] = 0.0;
            true
        };
        let out = minimise(
            &mut model,
            DVector::from_vec(vec![-1.2, 1.0]),
            2,
            &LmSettings::default(),
        )
        .unwrap();
        assert_eq!(out.status, LmStatus::Converged);
        assert!(
            (out.x[0] - 1.0).abs() < 1e-8 && (out.x[1] - 1.0).abs() < 1e-8,
            "{}",
            out.x
        );
        assert!(out.sum_of_squares < 1e-16);
        assert!(out.iterations < 100, "iterations {}", out.iterations);
    }
}
