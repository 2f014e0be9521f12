//! What the virtual network does to datagrams on one direction of a link.

use std::time::Duration;

/// Impairments of one link direction. Each datagram independently: dropped with probability
/// `loss`; otherwise delayed by `latency` plus a uniform extra in [0, `jitter`]; with
/// probability `reorder` delayed a further `reorder_delay` (so later datagrams overtake it);
/// with probability `corruption` one random bit flipped; with probability `duplication`
/// delivered twice (the copy with its own delay). Datagrams sent inside an outage window are
/// dropped; datagrams due inside a receiver stall arrive at its end. Defaults: a perfect link (all zero).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Impairments {
    /// Fixed one-way delay.
    pub latency: Duration,
    /// Upper bound of the uniform extra delay.
    pub jitter: Duration,
    /// Drop probability, 0..1.
    pub loss: f64,
    /// Duplication probability, 0..1.
    pub duplication: f64,
    /// Probability of an extra `reorder_delay`, 0..1.
    pub reorder: f64,
    /// Extra delay of reordered datagrams.
    pub reorder_delay: Duration,
    /// Probability of one flipped bit, 0..1.
    pub corruption: f64,
    /// Windows [start, end) of virtual time in which everything sent is lost.
    pub outages: Vec<(Duration, Duration)>,
    /// Windows [start, end) in which the receiver is frozen (a stalled process): datagrams due
    /// inside one are delivered, in order, at its end, as a socket buffer would hold them.
    pub receiver_stalls: Vec<(Duration, Duration)>,
}
