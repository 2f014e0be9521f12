//! The total normalised error of each channel, eq. (28), in two readings: the ratio of sums
//! the bench reports and the paper's printed sum of per-sample ratios.

/// Eq. (28) per channel: e_c = Σ_j (y^e_c(j) − ŷ_c(j))² / Σ_j ŷ_c(j)², for the six channels
/// [fx, fy, fz, ωx, ωy, ωz].
///
/// The paper prints the fraction inside the sum; read sample by sample it is unbounded
/// whenever ŷ_c crosses zero (every hover channel but fz does), so this is the ratio of the
/// sums, the usual "total normalised error". A channel whose reference is identically zero
/// gives +∞ if it has any error and 0 if it has none.
pub fn normalized_error(expected: &[[f64; 6]], reference: &[[f64; 6]]) -> [f64; 6] {
    let mut err = [0.0; 6];
    let mut energy = [0.0; 6];
    for (e, r) in expected.iter().zip(reference) {
        for i in 0..6 {
            err[i] += (e[i] - r[i]).powi(2);
            energy[i] += r[i].powi(2);
        }
    }
    std::array::from_fn(|i| {
        if err[i] == 0.0 {
            0.0
        } else {
            err[i] / energy[i]
        }
    })
}

/// Eq. (28) as printed, per channel: e_c = Σ_j (y^e_c(j) − ŷ_c(j))² / ŷ_c(j)², a sum of
/// per-sample ratios. Unbounded where ŷ_c crosses zero, so it is dominated by the few samples
/// nearest a crossing; reported beside [`normalized_error`], not instead of it. A sample with
/// ŷ_c = 0 adds 0 if it has no error and +∞ otherwise.
pub fn normalized_error_per_sample(expected: &[[f64; 6]], reference: &[[f64; 6]]) -> [f64; 6] {
    let mut sum = [0.0; 6];
    for (e, r) in expected.iter().zip(reference) {
        for i in 0..6 {
            let err = (e[i] - r[i]).powi(2);
            if err != 0.0 {
                sum[i] += err / r[i].powi(2);
            }
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_printed_form_sums_per_sample_ratios() {
        // Channel fx: ŷ = [1, 2], y^e = [1.5, 1] → 0.25/1 + 1/4 = 0.5 (the ratio of sums gives
        // 0.25: the two readings differ). Channel fz: ŷ = [10, 10], y^e = [9, 10] → 1/100.
        // Channel ωx: ŷ = [0, 0.1], y^e = [0, 0.2] → 0 (no error at ŷ = 0) + 0.01/0.01 = 1;
        // channel ωy: ŷ = [0, 1], y^e = [0.1, 1] → +∞.
        let reference = [
            [1.0, 0.0, 10.0, 0.0, 0.0, 0.0],
            [2.0, 0.0, 10.0, 0.1, 1.0, 0.0],
        ];
        let expected = [
            [1.5, 0.0, 9.0, 0.0, 0.1, 0.0],
            [1.0, 0.0, 10.0, 0.2, 1.0, 0.0],
        ];
        let e = normalized_error_per_sample(&expected, &reference);
        assert!((e[0] - 0.5).abs() < 1e-15, "{e:?}");
        assert!((e[2] - 0.01).abs() < 1e-15, "{e:?}");
        assert!((e[3] - 1.0).abs() < 1e-12, "{e:?}");
        assert_eq!(e[4], f64::INFINITY);
        assert_eq!(e[5], 0.0);
        assert!((normalized_error(&expected, &reference)[0] - 0.25).abs() < 1e-15);
    }

    #[test]
    fn matches_a_hand_computation() {
        // Channel fx: ŷ = [1, 2], y^e = [1.5, 1] → (0.25 + 1) / (1 + 4) = 0.25.
        // Channel fz: ŷ = [10, 10], y^e = [9, 10] → 1 / 200 = 0.005.
        // Channel ωz: ŷ = 0, y^e = 0 → 0; channel ωx: ŷ = 0, y^e ≠ 0 → ∞.
        let reference = [
            [1.0, 0.0, 10.0, 0.0, 0.0, 0.0],
            [2.0, 0.0, 10.0, 0.0, 0.0, 0.0],
        ];
        let expected = [
            [1.5, 0.0, 9.0, 0.1, 0.0, 0.0],
            [1.0, 0.0, 10.0, 0.0, 0.0, 0.0],
        ];
        let e = normalized_error(&expected, &reference);
        assert!((e[0] - 0.25).abs() < 1e-15, "{e:?}");
        assert!((e[2] - 0.005).abs() < 1e-15, "{e:?}");
        assert_eq!(e[3], f64::INFINITY);
        assert_eq!(e[5], 0.0);
    }
}
