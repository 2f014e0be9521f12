//! Percentiles of a sample (solver times, cycle times).

/// Summary of a sample: median, 99th percentile, maximum and count, in the sample's unit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Percentiles {
    /// Median (50th percentile).
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest value.
    pub max: f64,
    /// Number of finite values used.
    pub count: usize,
}

/// The `q`-th percentile (0 ≤ q ≤ 100) of `sorted` (ascending, finite), by linear
/// interpolation between closest ranks: rank = q/100 · (n − 1) (numpy's default).
pub fn percentile_of_sorted(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let rank = (q / 100.0).clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let lo = rank.floor() as usize;
    let hi = rank.ceil() as usize;
    Some(sorted[lo] + (sorted[hi] - sorted[lo]) * (rank - lo as f64))
}

/// p50, p99 and max of the finite values of `values`; `None` if there are none.
pub fn percentiles(values: &[f64]) -> Option<Percentiles> {
    let mut sorted: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    sorted.sort_by(f64::total_cmp);
    Some(Percentiles {
        p50: percentile_of_sorted(&sorted, 50.0)?,
        p99: percentile_of_sorted(&sorted, 99.0)?,
        max: *sorted.last()?,
        count: sorted.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_hand_computation() {
        // 1 … 101 shuffled: median 51; p99 at rank 0.99 · 100 = 99 → value 100; max 101.
        let mut v: Vec<f64> = (1..=101).map(f64::from).collect();
        v.reverse();
        v.push(f64::NAN);
        let p = percentiles(&v).unwrap();
        assert_eq!((p.p50, p.p99, p.max, p.count), (51.0, 100.0, 101.0, 101));
        // Interpolation: [0, 10], q = 25 → 2.5.
        assert_eq!(percentile_of_sorted(&[0.0, 10.0], 25.0), Some(2.5));
        assert_eq!(percentiles(&[]), None);
    }
}
