//! Running estimates of recurring wall times, for the decisions a time budget makes: whether
//! another factorisation, another Newton step or the rest of a control step still fits.
//!
//! Timing noise on a shared machine is one-sided (preemption only lengthens a piece of work), and
//! a single preempted sample must not steer the following cycles. An estimate is therefore the
//! second-largest of the last [`WINDOW`] samples: an isolated spike is ignored, a slower machine
//! is followed within a few samples. Work an estimate refuses is never measured, so a caller
//! that refused work without a current measurement of it calls [`RecentWallTime::relax`];
//! without that, one long sample could forbid the work for good.

use std::time::Duration;

/// Samples an estimate looks back over.
pub const WINDOW: usize = 16;

/// A recurring piece of work's recent wall times (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct RecentWallTime {
    samples: [Duration; WINDOW],
    len: usize,
    next: usize,
    initial: Duration,
}

impl RecentWallTime {
    /// No samples yet: the estimate is `initial`.
    pub fn new(initial: Duration) -> Self {
        Self {
            samples: [Duration::ZERO; WINDOW],
            len: 0,
            next: 0,
            initial,
        }
    }

    /// Records one sample (replacing the oldest once the window is full).
    pub fn observe(&mut self, d: Duration) {
        self.samples[self.next] = d;
        self.next = (self.next + 1) % WINDOW;
        self.len = (self.len + 1).min(WINDOW);
    }

    /// The second-largest recent sample; the only one after one sample, `initial` before any.
    pub fn estimate(&self) -> Duration {
        let (mut first, mut second) = (Duration::ZERO, Duration::ZERO);
        for &s in &self.samples[..self.len] {
            if s > first {
                second = first;
                first = s;
            } else if s > second {
                second = s;
            }
        }
        match self.len {
            0 => self.initial,
            1 => first,
            _ => second,
        }
    }

    /// Shrinks every sample (and the initial value) to 3/4 (after the estimate refused work).
    pub fn relax(&mut self) {
        for s in self.samples[..self.len].iter_mut() {
            *s = s.mul_f64(0.75);
        }
        self.initial = self.initial.mul_f64(0.75);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(v: u64) -> Duration {
        Duration::from_millis(v)
    }

    #[test]
    fn the_estimate_ignores_one_spike_and_follows_a_slower_machine() {
        let mut t = RecentWallTime::new(ms(5));
        assert_eq!(t.estimate(), ms(5));
        t.observe(ms(2));
        assert_eq!(t.estimate(), ms(2));
        t.observe(ms(40));
        for _ in 0..5 {
            t.observe(ms(2));
        }
        // One preempted sample of 40 ms among 2 ms ones.
        assert_eq!(t.estimate(), ms(2));
        // A machine that became slower: two samples of 3 ms.
        t.observe(ms(3));
        t.observe(ms(3));
        assert_eq!(t.estimate(), ms(3));
        // The spike leaves the window after WINDOW more samples.
        for _ in 0..WINDOW {
            t.observe(ms(1));
        }
        assert_eq!(t.estimate(), ms(1));
    }

    #[test]
    fn relaxing_brings_a_refusing_estimate_down_geometrically() {
        let mut t = RecentWallTime::new(ms(5));
        t.observe(ms(8));
        t.observe(ms(8));
        for _ in 0..4 {
            t.relax();
        }
        // 8 ms · (3/4)⁴ = 2.53125 ms.
        assert_eq!(
            t.estimate(),
            Duration::from_micros(2531) + Duration::from_nanos(250)
        );
    }
}
