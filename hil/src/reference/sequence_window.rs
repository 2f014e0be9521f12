//! Serial-number order of the reference channel's u64 sequence numbers (RFC 1982 style).
//!
//! A number is *ahead* of the last accepted one by `new − last` taken modulo 2^64; it is newer
//! only if that distance is in `1..=window`. So `u64::MAX` is not "newer than everything" (a
//! later frame with sequence 7 is 8 ahead of it), and a jump far ahead is not taken at all: one
//! datagram can never make every later genuine number look old.

/// Default window: 1024 numbers (12 s of 12 ms frames lost in a row, or 51 s of 50 ms retries).
pub const SEQUENCE_WINDOW_DEFAULT: u64 = 1024;

/// How `new` relates to `last` within `window`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SequenceOrder {
    /// `new − last` (mod 2^64) in `1..=window`: newer.
    Ahead,
    /// The same number, or behind (duplicated, reordered).
    Stale,
    /// More than `window` ahead (mod 2^64) but not behind: a jump.
    TooFarAhead,
}

/// Where `new` lies relative to `last` (half the number circle ahead, half behind).
pub fn sequence_order(new: u64, last: u64, window: u64) -> SequenceOrder {
    let d = new.wrapping_sub(last);
    if d == 0 || d > u64::MAX / 2 {
        SequenceOrder::Stale
    } else if d <= window {
        SequenceOrder::Ahead
    } else {
        SequenceOrder::TooFarAhead
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_past_u64_max_and_refuses_jumps() {
        let w = SEQUENCE_WINDOW_DEFAULT;
        assert_eq!(sequence_order(6, 5, w), SequenceOrder::Ahead);
        assert_eq!(sequence_order(5, 5, w), SequenceOrder::Stale);
        assert_eq!(sequence_order(4, 5, w), SequenceOrder::Stale);
        assert_eq!(sequence_order(5 + 1024, 5, w), SequenceOrder::Ahead);
        assert_eq!(sequence_order(5 + 1025, 5, w), SequenceOrder::TooFarAhead);
        // u64::MAX after 5 is 6 behind (mod 2^64): stale, not the newest forever.
        assert_eq!(sequence_order(u64::MAX, 5, w), SequenceOrder::Stale);
        // ... and after u64::MAX, 7 is 8 ahead.
        assert_eq!(sequence_order(7, u64::MAX, w), SequenceOrder::Ahead);
        assert_eq!(
            sequence_order(5 + (1 << 62), 5, w),
            SequenceOrder::TooFarAhead
        );
    }
}
