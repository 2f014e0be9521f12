//! The hover score, eq. (29): the mean norm of the helicopter velocity.

/// Start T₀ of the eq. (29) window, s: the paper leaves out the first 5 s (the start
/// transient). The one owner of that figure for the run folder, the experiments, the sweeps and
/// the regressions.
pub const HOVER_SCORE_START_S: f64 = 5.0;

/// Eq. (29): D = (1 / (T − T₀)) Σ_{j = T₀/t_s}^{T/t_s} t_s ‖[u, v, w](j)‖, with T₀ = `start`
/// (the paper: 5 s, excluding the start transient) and T = (samples − 1) · t_s the end of the
/// record (the paper: 60 s, so 1 / (T − T₀) = 1/55).
///
/// `velocity` holds body velocities [u, v, w] (m/s) sampled every `dt` s from t = 0; the result
/// is in m/s. Returns `None` if the record does not reach past `start`.
pub fn hover_score(velocity: &[[f64; 3]], dt: f64, start: f64) -> Option<f64> {
    let first = (start / dt).round() as usize;
    let last = velocity.len().checked_sub(1)?;
    if last <= first {
        return None;
    }
    let span = (last - first) as f64 * dt;
    let sum: f64 = velocity[first..=last]
        .iter()
        .map(|v| dt * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
        .sum();
    Some(sum / span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_hand_computation() {
        // dt = 1 s, start = 1 s, samples j = 0..=3, T = 3 s: D = (1/2)·(‖v1‖ + ‖v2‖ + ‖v3‖)
        // = (1/2)·(5 + 2 + 0) = 3.5 (sample 0 excluded, as eq. (29) excludes the first 5 s).
        let v = [
            [100.0, 0.0, 0.0],
            [3.0, 4.0, 0.0],
            [0.0, 0.0, -2.0],
            [0.0, 0.0, 0.0],
        ];
        assert_eq!(hover_score(&v, 1.0, 1.0), Some(3.5));
        assert_eq!(hover_score(&v[..2], 1.0, 1.0), None);
    }

    #[test]
    fn paper_normalisation_of_a_constant_speed() {
        // 60 s at 6 ms with a constant 0.5 m/s. Eq. (29) as printed: (1/55) Σ_{j=833}^{10000}
        // 0.006 · 0.5 = 9168 · 0.003 / 55 = 0.50007; the exact span (55.002 s, since 5/0.006 is
        // not an integer) gives 0.500055. Both are 0.5 to 1e-4.
        let v = vec![[0.3, 0.4, 0.0]; 10_001];
        let d = hover_score(&v, 0.006, 5.0).unwrap();
        let paper = 9168.0 * 0.006 * 0.5 / 55.0;
        assert!((d - paper).abs() < 1e-4, "{d} vs {paper}");
        assert!((d - 0.5).abs() < 1e-4, "{d}");
    }
}
