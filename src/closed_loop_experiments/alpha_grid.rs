//! The EDP α grid of Experiment II (Fig. 18): 13 log-spaced values from 0.1 to 10.

/// Number of α values of Experiment II (issue 8; Fig. 18's grid).
pub const ALPHA_COUNT: usize = 13;
/// Smallest α of Experiment II, 1/s.
pub const ALPHA_MIN: f64 = 0.1;
/// Largest α of Experiment II, 1/s.
pub const ALPHA_MAX: f64 = 10.0;

/// `n` values from `lo` to `hi` (both included, both > 0) equally spaced in log10:
/// lo · (hi/lo)^(i/(n−1)). `n = 1` gives `[lo]`; `n = 0` gives nothing.
pub fn log_spaced(n: usize, lo: f64, hi: f64) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![lo],
        _ => {
            let (a, b) = (lo.log10(), hi.log10());
            (0..n)
                .map(|i| {
                    if i == n - 1 {
                        hi
                    } else {
                        10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64)
                    }
                })
                .collect()
        }
    }
}

/// The EDP decay rates α of Experiment II (eq. (16)), 1/s: 13 log-spaced values, 0.1 to 10.
pub fn experiment_alpha_grid() -> Vec<f64> {
    log_spaced(ALPHA_COUNT, ALPHA_MIN, ALPHA_MAX)
}
