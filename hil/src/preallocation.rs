//! How far a count may size an allocation up front.
//!
//! Counts come from users (`--cycles`, a scenario's `duration / dt`, `max_steps`): a buffer is
//! pre-allocated for at most [`PREALLOCATION_MAX`] elements and grows as it fills beyond that,
//! so a huge count costs memory only as far as a run actually gets (one element per cycle),
//! never at start-up.

/// Most elements a count pre-allocates: 65 536 (13 min of 12 ms cycles).
pub const PREALLOCATION_MAX: usize = 1 << 16;

/// Capacity to reserve for `count` elements: `count`, at most [`PREALLOCATION_MAX`].
pub fn preallocation(count: u64) -> usize {
    count.min(PREALLOCATION_MAX as u64) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_counts_are_exact_and_huge_ones_capped() {
        assert_eq!(preallocation(0), 0);
        assert_eq!(preallocation(5000), 5000);
        assert_eq!(preallocation(u64::MAX), 65_536);
        assert_eq!(preallocation(1_000_000_000_000), 65_536);
    }
}
