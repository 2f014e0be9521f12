//! The wall clock the UDP runtimes use: monotonic time since the node started.

use std::time::{Duration, Instant};

/// Monotonic time since construction.
#[derive(Debug, Clone, Copy)]
pub struct WallClock {
    start: Instant,
}

impl Default for WallClock {
    fn default() -> Self {
        Self::new()
    }
}

impl WallClock {
    /// A clock reading zero now.
    pub fn new() -> Self {
        Self {
            start: Instant::now(),
        }
    }

    /// Time since construction.
    pub fn now(&self) -> Duration {
        self.start.elapsed()
    }

    /// Sleep until `t` (returns at once if `t` has passed). The OS adds its wake-up latency;
    /// [`super::CycleJitter`] measures it.
    pub fn sleep_until(&self, t: Duration) {
        let now = self.now();
        if t > now {
            std::thread::sleep(t - now);
        }
    }
}
