//! What the plant side of the motion channel reports.

use super::correction::Correction;
use std::net::SocketAddr;

/// Why the server asks the plant to stop under control.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// This many consecutive cycles had no fresh reply before the deadline.
    LateReplies {
        /// Consecutive late cycles.
        consecutive: u32,
    },
    /// The sensor's fresh reply asked for a stop (`<Stop>1</Stop>`).
    SensorStop,
}

/// How one cycle ended: what the plant applies next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleOutcome {
    /// Cycle index (0-based).
    pub cycle: u64,
    /// IPOC of the cycle, ms.
    pub ipoc: u64,
    /// The correction to apply: this cycle's reply if fresh, else the last one held; `None`
    /// before any reply arrived.
    pub correction: Option<Correction>,
    /// Whether the reply of this very cycle arrived before the deadline.
    pub fresh: bool,
    /// Consecutive late cycles up to and including this one (0 if fresh).
    pub consecutive_late: u32,
    /// Late cycles in the session so far (the `Delay D` the next state carries).
    pub total_late: u64,
    /// Set on the cycle that reached the late limit, or whose fresh reply carried
    /// `<Stop>1</Stop>` (the first of these, once per session).
    pub stop: Option<StopReason>,
}

/// Events of [`super::RsiServer`], taken with `poll_event`.
// Events stay unboxed: boxing would allocate every cycle.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ServerEvent {
    /// A client bound the session.
    SessionOpened {
        /// The client's address.
        peer: SocketAddr,
    },
    /// The cycle is resolved (fresh reply, or deadline passed).
    CycleResolved(CycleOutcome),
    /// Stop under control (emitted once, right after the `CycleResolved` that reached the
    /// limit).
    Stop(StopReason),
}

/// Counters of the server, for reports and tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ServerStats {
    /// States sent.
    pub states_sent: u64,
    /// Cycles resolved by a fresh reply.
    pub fresh: u64,
    /// Cycles resolved late (no fresh reply by the deadline).
    pub late: u64,
    /// Replies whose IPOC belongs to an older cycle (arrived too late) or repeats a reply.
    pub stale: u64,
    /// Replies carrying an IPOC the server never sent.
    pub unknown_ipoc: u64,
    /// Datagrams from an address other than the session peer.
    pub foreign: u64,
    /// Hellos (IPOC 0) after the session was bound, and datagrams before it was bound that
    /// were not a hello.
    pub unexpected: u64,
    /// Events dropped because nobody polled them (should stay 0).
    pub events_dropped: u64,
    /// States sent again unchanged ([`super::RsiServer::retransmit`]).
    pub retransmits: u64,
}
