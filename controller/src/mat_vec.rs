//! Products of the small fixed-size matrices of a Newton step with a vector (M·v and M'·v), as
//! plain loops in exactly nalgebra's operation order, so that they inline into the solver's
//! AVX2-compiled solve (nalgebra's own products stay out-of-line calls compiled for the
//! baseline target) and every result is bit for bit nalgebra's:
//! - M·v (nalgebra's `gemv`): y = M[:, 0]·v_0, then y = M[:, j]·v_j + y for j = 1, 2, …;
//! - M'·v (nalgebra's `dot` per column): eight partial sums over the rows in blocks of eight,
//!   combined as (s0 + s4), (s1 + s5), (s2 + s6), (s3 + s7) into the total, then the remaining
//!   rows one by one.
//!
//! nalgebra special-cases the dot product of 2-, 3- and 4-vectors; those lengths are refused
//! at compile time here.

use nalgebra::{SMatrix, SVector};

/// M·v.
#[inline(always)]
pub fn mul<const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
    v: &SVector<f64, C>,
) -> SVector<f64, R> {
    let cols = &m.data.0;
    let v = &v.data.0[0];
    let mut y = [0.0; R];
    if C > 0 {
        for (yi, a) in y.iter_mut().zip(&cols[0]) {
            *yi = a * v[0];
        }
    }
    for j in 1..C {
        let vj = v[j];
        for (yi, a) in y.iter_mut().zip(&cols[j]) {
            // y + a·v_j = a·v_j + y exactly (addition commutes in IEEE arithmetic).
            *yi += a * vj;
        }
    }
    SVector::from(y)
}

/// The dot product of two R-vectors in nalgebra's order (see the module docs).
#[inline(always)]
pub fn dot<const R: usize>(a: &[f64; R], b: &[f64; R]) -> f64 {
    const {
        assert!(
            R != 2 && R != 3 && R != 4,
            "nalgebra special-cases these lengths"
        )
    };
    let mut res = 0.0;
    let mut acc = [0.0; 8];
    let mut i = 0;
    while R - i >= 8 {
        for (l, s) in acc.iter_mut().enumerate() {
            *s += a[i + l] * b[i + l];
        }
        i += 8;
    }
    res += acc[0] + acc[4];
    res += acc[1] + acc[5];
    res += acc[2] + acc[6];
    res += acc[3] + acc[7];
    for k in i..R {
        res += a[k] * b[k];
    }
    res
}

/// M'·v.
#[inline(always)]
pub fn tr_mul<const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
    v: &SVector<f64, R>,
) -> SVector<f64, C> {
    let cols = &m.data.0;
    let v = &v.data.0[0];
    let mut y = [0.0; C];
    for (yj, col) in y.iter_mut().zip(cols) {
        *yj = dot(col, v);
    }
    SVector::from(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Entries of very different magnitudes and signs, so that any other summation order
    /// rounds differently (checked below for the reversed order).
    fn entry(i: usize, j: usize) -> f64 {
        let e = ((i * 7 + j * 13) % 17) as f64 - 8.0;
        e * 10f64.powi(((i * 5 + j * 3) % 9) as i32 - 4) + 1.0 / (1.0 + (i + 2 * j) as f64)
    }

    #[test]
    fn products_are_bit_identical_to_nalgebra() {
        let m22 = SMatrix::<f64, 22, 22>::from_fn(entry);
        let m8x22 = SMatrix::<f64, 8, 22>::from_fn(|i, j| entry(i + 3, j));
        let m6x22 = SMatrix::<f64, 6, 22>::from_fn(|i, j| entry(j, i + 5));
        let m6x8 = SMatrix::<f64, 6, 8>::from_fn(|i, j| entry(2 * i, j + 1));
        let v22 = SVector::<f64, 22>::from_fn(|i, _| entry(i, 11));
        let v8 = SVector::<f64, 8>::from_fn(|i, _| entry(i, 4));
        let v6 = SVector::<f64, 6>::from_fn(|i, _| entry(i, 9));
        assert_eq!(mul(&m22, &v22), m22 * v22);
        assert_eq!(mul(&m8x22, &v22), m8x22 * v22);
        assert_eq!(mul(&m6x22, &v22), m6x22 * v22);
        assert_eq!(mul(&m6x8, &v8), m6x8 * v8);
        assert_eq!(tr_mul(&m22, &v22), m22.tr_mul(&v22));
        assert_eq!(tr_mul(&m8x22, &v8), m8x22.tr_mul(&v8));
        assert_eq!(tr_mul(&m6x22, &v6), m6x22.tr_mul(&v6));
        assert_eq!(tr_mul(&m6x8, &v6), m6x8.tr_mul(&v6));
        assert_eq!(dot(&v22.data.0[0], &v22.data.0[0]), v22.dot(&v22));
        // Data for which the order matters: with a row (1, 10¹⁶, 1, …, 1, −10¹⁶), summing
        // from the first column gives 0 and from the last 1, and the dot product in blocks of
        // eight keeps some of the ones; so the equalities above could fail for a kernel in
        // another order.
        let mut row = [1.0; 22];
        row[1] = 1e16;
        row[21] = -1e16;
        let m = SMatrix::<f64, 1, 22>::from_fn(|_, j| row[j]);
        let ones = SVector::<f64, 22>::repeat(1.0);
        assert_eq!(mul(&m, &ones)[0], 0.0);
        assert_eq!(row.iter().rev().fold(0.0, |s, p| s + p), 1.0);
        let d = dot(&row, &ones.data.0[0]);
        assert_eq!(d, m.transpose().dot(&ones));
        assert!(d != 0.0 && d != 1.0, "{d}");
    }
}
