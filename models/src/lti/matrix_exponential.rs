//! Matrix exponential by scaling and squaring with a diagonal [6/6] Padé approximant
//! (Golub & Van Loan, *Matrix Computations*, algorithm 11.3.1).

use nalgebra::DMatrix;

/// `e^M` for a square matrix. M is scaled by `2^-s` so that `‖M/2^s‖∞ ≤ 1/2`, where the [6/6]
/// Padé approximant has a relative backward error below 4e-16; the result is squared `s`
/// times. Non-finite input gives a non-finite result (callers validate their matrices).
pub fn expm(m: &DMatrix<f64>) -> DMatrix<f64> {
    assert!(m.is_square(), "expm needs a square matrix");
    let n = m.nrows();
    const Q: usize = 6;
    let norm = m
        .row_iter()
        .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let squarings = if norm > 0.5 {
        (norm / 0.5).log2().ceil() as i32
    } else {
        0
    };
    let a = m / 2f64.powi(squarings);
    let identity = DMatrix::<f64>::identity(n, n);
    let mut c = 0.5;
    let mut x = a.clone();
    let mut num = &identity + &a * c;
    let mut den = &identity - &a * c;
    for k in 2..=Q {
        c *= (Q - k + 1) as f64 / (k * (2 * Q - k + 1)) as f64;
        x = &a * &x;
        num += &x * c;
        if k % 2 == 0 {
            den += &x * c;
        } else {
            den -= &x * c;
        }
    }
    // den is well conditioned for ‖a‖ ≤ 1/2 (its eigenvalues stay near 1).
    let mut f = den
        .lu()
        .solve(&num)
        .unwrap_or_else(|| DMatrix::from_element(n, n, f64::NAN));
    for _ in 0..squarings {
        f = &f * &f;
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Taylor series Σ M^k/k! summed to convergence (independent computation for small ‖M‖).
    fn series(m: &DMatrix<f64>) -> DMatrix<f64> {
        let n = m.nrows();
        let mut term = DMatrix::identity(n, n);
        let mut sum = term.clone();
        for k in 1..60 {
            term = &term * m / k as f64;
            sum += &term;
        }
        sum
    }

    #[test]
    fn matches_taylor_series_and_rotation() {
        let m = DMatrix::from_row_slice(3, 3, &[0.1, 1.2, -0.4, -0.9, -0.3, 0.2, 0.5, 0.0, -1.1]);
        let (e, t) = (expm(&m), series(&m));
        assert!((&e - &t).amax() < 1e-13, "{}", (&e - &t).amax());
        // e^{[[0, w], [−w, 0]] t} is a rotation by wt: analytic, with many squarings (‖M‖ = 30).
        let w = 30.0;
        let r = expm(&DMatrix::from_row_slice(2, 2, &[0.0, w, -w, 0.0]));
        assert!((r[(0, 0)] - w.cos()).abs() < 1e-12 && (r[(0, 1)] - w.sin()).abs() < 1e-12);
    }
}
