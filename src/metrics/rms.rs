//! Root-mean-square differences, per axis (Table 3: RMS(f^e − f^m)).

/// RMS over samples of `a − b` for each of the first `K` components (e.g. K = 3 with
/// [fx, fy, fz] in m/s² gives Table 3's per-axis error). Empty input gives zeros.
pub fn rms_difference<const K: usize, const M: usize>(a: &[[f64; M]], b: &[[f64; M]]) -> [f64; K] {
    let n = a.len().min(b.len());
    if n == 0 {
        return [0.0; K];
    }
    let mut acc = [0.0; K];
    for (x, y) in a.iter().zip(b) {
        for k in 0..K {
            acc[k] += (x[k] - y[k]).powi(2);
        }
    }
    acc.map(|s| (s / n as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_hand_computation() {
        // x: differences [1, −1, 1, −1] → 1; y: [0, 0, 0, 2] → √(4/4) = 1; z: [3, 4, 0, 0]
        // → √(25/4) = 2.5.
        let a = [
            [1.0, 0.0, 3.0, 7.0],
            [-1.0, 0.0, 4.0, 7.0],
            [1.0, 0.0, 0.0, 7.0],
            [-1.0, 2.0, 0.0, 7.0],
        ];
        let b = [[0.0; 4]; 4];
        let r: [f64; 3] = rms_difference(&a, &b);
        assert_eq!(r, [1.0, 1.0, 2.5]);
    }
}
