//! Cycle-start jitter of the real-time clock: how late each cycle started.

use crate::preallocation::preallocation;
use std::time::Duration;

/// Lateness of each cycle start relative to its schedule, collected during a run.
#[derive(Debug, Clone, Default)]
pub struct CycleJitter {
    samples_us: Vec<f64>,
}

/// Summary of [`CycleJitter`], µs.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct JitterSummary {
    /// Cycles measured.
    pub count: usize,
    /// Median lateness, µs.
    pub p50_us: f64,
    /// 99th percentile, µs.
    pub p99_us: f64,
    /// Largest, µs.
    pub max_us: f64,
}

impl CycleJitter {
    /// Room for `cycles` samples, at most [`crate::preallocation::PREALLOCATION_MAX`] up
    /// front (beyond that the buffer grows with the run: any `cycles`, `u64::MAX` included,
    /// is safe to pass).
    pub fn with_capacity(cycles: u64) -> Self {
        Self {
            samples_us: Vec::with_capacity(preallocation(cycles)),
        }
    }

    /// Record a cycle that started at `actual` and was scheduled at `scheduled`.
    pub fn record(&mut self, scheduled: Duration, actual: Duration) {
        let late = actual.saturating_sub(scheduled);
        self.samples_us.push(late.as_secs_f64() * 1e6);
    }

    /// Percentiles (nearest rank).
    pub fn summary(&self) -> JitterSummary {
        if self.samples_us.is_empty() {
            return JitterSummary::default();
        }
        let mut s = self.samples_us.clone();
        s.sort_by(f64::total_cmp);
        let rank = |p: f64| s[((p * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1];
        JitterSummary {
            count: s.len(),
            p50_us: rank(0.5),
            p99_us: rank(0.99),
            max_us: s[s.len() - 1],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn any_cycle_count_is_accepted_without_a_huge_allocation() {
        // `plant --realtime --cycles 18446744073709551615` panicked here with "capacity
        // overflow" (8 × 2^64 bytes), `--cycles 1000000000000` aborted allocating 8 TB.
        for cycles in [u64::MAX, 1_000_000_000_000] {
            let j = CycleJitter::with_capacity(cycles);
            assert_eq!(
                j.samples_us.capacity(),
                crate::preallocation::PREALLOCATION_MAX
            );
        }
    }

    #[test]
    fn nearest_rank_percentiles_of_1_to_100_us() {
        // Samples 1..=100 µs: nearest-rank p50 = 50, p99 = 99, max = 100.
        let mut j = CycleJitter::with_capacity(100);
        for i in 1..=100u64 {
            j.record(
                Duration::from_millis(12),
                Duration::from_millis(12) + Duration::from_micros(i),
            );
        }
        let s = j.summary();
        assert_eq!(s.count, 100);
        assert!((s.p50_us - 50.0).abs() < 1e-6);
        assert!((s.p99_us - 99.0).abs() < 1e-6);
        assert!((s.max_us - 100.0).abs() < 1e-6);
    }
}
