//! The total normalised error of each channel, eq. (28).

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

#[cfg(test)]
mod tests {
    use super::*;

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
