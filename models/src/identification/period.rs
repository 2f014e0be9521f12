//! Detection of the period of a recorded periodic excitation (the multisine f̂), for records
//! whose design is not at hand (a CSV recording).

/// The smallest N (2 ≤ N ≤ len/2, so two whole periods are present) with
/// |x[i+N] − x[i]| ≤ `relative_tolerance` · max|x − mean| for every i, or `None` if the signal
/// is constant (to 1e-12 relative) or no such N exists. O(len · N) worst case, early exit per candidate.
pub fn detect_period(signal: &[f64], relative_tolerance: f64) -> Option<usize> {
    if signal.len() < 4 || signal.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mean = signal.iter().sum::<f64>() / signal.len() as f64;
    let span = signal.iter().map(|x| (x - mean).abs()).fold(0.0, f64::max);
    // Constant up to the rounding of the mean (a gravity-only channel): no excitation.
    let scale = signal.iter().map(|x| x.abs()).fold(0.0, f64::max);
    if span <= 1e-12 * scale {
        return None;
    }
    let tol = relative_tolerance * span;
    (2..=signal.len() / 2).find(|&n| {
        signal[n..]
            .iter()
            .zip(signal)
            .all(|(later, earlier)| (later - earlier).abs() <= tol)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identification::{Multisine, MultisineSettings};

    #[test]
    fn finds_the_design_period_of_a_rounded_multisine() {
        // The default design repeats every 3490 samples (its construction); rounded to six
        // decimals, as a CSV holds it, the period is still found and no shorter one.
        let d = Multisine::design(&MultisineSettings::default()).unwrap();
        let x: Vec<f64> = d
            .samples(2 * 3490 + 100)
            .into_iter()
            .map(|v| (v * 1e6).round() / 1e6)
            .collect();
        assert_eq!(detect_period(&x, 1e-4), Some(3490));
        // Fewer than two periods: none. A constant: none.
        assert_eq!(detect_period(&x[..3490 + 3000], 1e-4), None);
        assert_eq!(detect_period(&[9.81; 100], 1e-4), None);
    }
}
