//! The injected clock: the controller never reads a clock itself (ARCHITECTURE.md invariant).

use std::cell::Cell;
use std::time::Duration;

/// A monotonic time source supplied by the caller, used for the solve time budget and for
/// reporting solve times. Only differences between readings are used.
pub trait Clock {
    /// Time since an arbitrary, fixed origin.
    fn now(&self) -> Duration;
}

/// A clock that advances by a fixed `tick` on every reading: deterministic, for tests and
/// lockstep runs. `ManualClock::new(Duration::ZERO)` never advances, so no time budget expires.
#[derive(Debug)]
pub struct ManualClock {
    current: Cell<Duration>,
    tick: Duration,
}

impl ManualClock {
    /// A clock starting at zero that advances by `tick` after each reading.
    pub fn new(tick: Duration) -> Self {
        Self {
            current: Cell::new(Duration::ZERO),
            tick,
        }
    }
}

impl Clock for ManualClock {
    fn now(&self) -> Duration {
        let t = self.current.get();
        self.current.set(t + self.tick);
        t
    }
}
