//! The cost-function output error term over a whole session, eq. (27).

/// Diagonal of W_y (Table 1) on [fx, fy, fz, ωx, ωy, ωz]: the squares of the MPMCA's default
/// output weights ([`controller::config::Weights`], their one owner), diag([1, 1, 0.5, 10, 10,
/// 10])².
pub fn wy_diagonal() -> [f64; 6] {
    controller::config::Weights::default().output.map(|w| w * w)
}

/// Eq. (27): J_y = Σ_j ‖y^e(j) − ŷ(j)‖_{W_y}, with ‖x‖_W = √(xᵀ W x) and W = diag(`weights`).
///
/// `expected` and `reference` are per-sample [fx, fy, fz, ωx, ωy, ωz] in the head frame
/// (m/s², rad/s), equally long (the shorter length is used). The paper sums over the 60 s at
/// the sample step; J_y therefore scales with the number of samples.
pub fn cueing_cost(expected: &[[f64; 6]], reference: &[[f64; 6]], weights: &[f64; 6]) -> f64 {
    expected
        .iter()
        .zip(reference)
        .map(|(e, r)| {
            (0..6)
                .map(|i| weights[i] * (e[i] - r[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_hand_computation() {
        // Sample 0: error [3, 4, 0, 0, 0, 0] → √(9 + 16) = 5.
        // Sample 1: error [0, 0, 2, 0, 0.1, 0] → √(0.25·4 + 100·0.01) = √2.
        let reference = [[0.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 2];
        let expected = [
            [3.0, 4.0, 9.81, 0.0, 0.0, 0.0],
            [0.0, 0.0, 11.81, 0.0, 0.1, 0.0],
        ];
        let j = cueing_cost(&expected, &reference, &wy_diagonal());
        assert!((j - (5.0 + 2f64.sqrt())).abs() < 1e-12, "{j}");
    }
}
