//! The MPMCA side of the reference channel as a sans-IO state machine.
//!
//! Keeps the newest valid reference (by sequence number; older or repeated ones are counted
//! and dropped). In lockstep the driver calls [`ReferenceReceiver::pull`] with the time it
//! needs and waits until [`ReferenceReceiver::covers`] holds; pulls are re-sent every
//! `pull_retry` until answered.

use super::reference_codec::{decode_datagram, encode_pull, ReferenceDatagram, PULL_LEN};
use super::reference_error::ReferenceDecodeCounters;
use super::reference_frame::{Reference, MAX_HORIZON};
use crate::session_peer::SessionPeer;
use crate::transmit::Transmit;
use std::net::SocketAddr;
use std::time::Duration;

/// Settings of [`ReferenceReceiver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReceiverSettings {
    /// The vehicle's address; `None`: the first valid reference binds the session. Default
    /// `None`.
    pub peer: Option<SocketAddr>,
    /// No new reference for this long → [`ReceiverEvent::ReferenceLost`]. Default 100 ms.
    pub stale_after: Duration,
    /// Re-send an unanswered pull after this long. Default 50 ms.
    pub pull_retry: Duration,
    /// A reference covers a requested time t if its time ≥ t − this, s. Default 1e-6 s
    /// (absorbs rounding of k × dt).
    pub time_tolerance: f64,
}

impl Default for ReceiverSettings {
    fn default() -> Self {
        Self {
            peer: None,
            stale_after: Duration::from_millis(100),
            pull_retry: Duration::from_millis(50),
            time_tolerance: 1e-6,
        }
    }
}

/// Events of [`ReferenceReceiver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReceiverEvent {
    /// A newer reference is available in [`ReferenceReceiver::latest`].
    NewReference {
        /// Its sequence number.
        sequence: u64,
        /// Its vehicle time, s.
        time: f64,
    },
    /// No new reference for `stale_after` (emitted once until the next one arrives).
    ReferenceLost,
}

/// Counters of the receiver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReceiverStats {
    /// References accepted.
    pub accepted: u64,
    /// References with a sequence not newer than the last (duplicated, reordered).
    pub stale: u64,
    /// Datagrams from another address than the vehicle.
    pub foreign: u64,
    /// Valid datagrams of the wrong kind (a pull sent to the MPMCA).
    pub unexpected: u64,
    /// Pulls queued (including retries).
    pub pulls: u64,
}

#[derive(Debug, Clone, Copy)]
struct PendingPull {
    time: f64,
    retry_at: Duration,
}

/// The MPMCA side of the reference channel.
pub struct ReferenceReceiver {
    settings: ReceiverSettings,
    peer: SessionPeer,
    latest: Option<Reference>,
    scratch: Reference,
    last_rx: Duration,
    lost: bool,
    pull: Option<PendingPull>,
    pull_sequence: u64,
    stats: ReceiverStats,
    decode_errors: ReferenceDecodeCounters,
    events: Vec<ReceiverEvent>,
    tx: [u8; PULL_LEN],
    tx_ready: bool,
}

impl ReferenceReceiver {
    /// A receiver; buffers for [`MAX_HORIZON`] rows are allocated here, once.
    pub fn new(settings: ReceiverSettings) -> Self {
        Self {
            settings,
            peer: SessionPeer::new(settings.peer),
            latest: None,
            scratch: Reference::with_capacity(MAX_HORIZON),
            last_rx: Duration::ZERO,
            lost: false,
            pull: None,
            pull_sequence: 0,
            stats: ReceiverStats::default(),
            decode_errors: ReferenceDecodeCounters::default(),
            events: Vec::with_capacity(8),
            tx: [0; PULL_LEN],
            tx_ready: false,
        }
    }

    /// Counters.
    pub fn stats(&self) -> ReceiverStats {
        self.stats
    }

    /// Rejected datagrams.
    pub fn decode_errors(&self) -> ReferenceDecodeCounters {
        self.decode_errors
    }

    /// The vehicle, once known.
    pub fn peer(&self) -> Option<SocketAddr> {
        self.peer.address()
    }

    /// The newest reference.
    pub fn latest(&self) -> Option<&Reference> {
        self.latest.as_ref()
    }

    /// Whether the newest reference is for vehicle time ≥ `time` − tolerance.
    pub fn covers(&self, time: f64) -> bool {
        self.latest
            .as_ref()
            .is_some_and(|r| r.time >= time - self.settings.time_tolerance)
    }

    /// Whether a pull waits for its answer.
    pub fn pull_pending(&self) -> bool {
        self.pull.is_some()
    }

    /// Ask the vehicle for the reference at time `time` (s). No-op if the latest already covers
    /// it or no vehicle is known yet.
    pub fn pull(&mut self, now: Duration, time: f64) {
        if self.covers(time) || self.peer.address().is_none() {
            self.pull = None;
            return;
        }
        self.queue_pull(now, time);
    }

    fn queue_pull(&mut self, now: Duration, time: f64) {
        self.pull_sequence += 1;
        if let Ok(p) = encode_pull(self.pull_sequence, time) {
            self.tx = p;
            self.tx_ready = true;
            self.stats.pulls += 1;
            self.pull = Some(PendingPull {
                time,
                retry_at: now + self.settings.pull_retry,
            });
        }
    }

    /// Feed one received datagram.
    pub fn handle_datagram(&mut self, now: Duration, from: SocketAddr, bytes: &[u8]) {
        if !self.peer.accepts(from) {
            self.stats.foreign += 1;
            return;
        }
        match decode_datagram(bytes, &mut self.scratch) {
            Ok(ReferenceDatagram::Reference) => {
                if self
                    .latest
                    .as_ref()
                    .is_some_and(|l| self.scratch.sequence <= l.sequence)
                {
                    self.stats.stale += 1;
                    return;
                }
                if self.peer.address().is_none() {
                    self.peer.bind(from);
                }
                match &mut self.latest {
                    Some(l) => std::mem::swap(l, &mut self.scratch),
                    None => {
                        let mut fresh = Reference::with_capacity(MAX_HORIZON);
                        std::mem::swap(&mut fresh, &mut self.scratch);
                        self.latest = Some(fresh);
                    }
                }
                self.stats.accepted += 1;
                self.last_rx = now;
                self.lost = false;
                let (sequence, time) = self
                    .latest
                    .as_ref()
                    .map_or((0, 0.0), |l| (l.sequence, l.time));
                if self
                    .pull
                    .is_some_and(|p| time >= p.time - self.settings.time_tolerance)
                {
                    self.pull = None;
                }
                if self.events.len() < 64 {
                    self.events
                        .push(ReceiverEvent::NewReference { sequence, time });
                }
            }
            Ok(ReferenceDatagram::Pull { .. }) => self.stats.unexpected += 1,
            Err(e) => self.decode_errors.record(&e),
        }
    }

    /// The datagram to send, if any (a pull).
    pub fn poll_transmit(&mut self) -> Option<Transmit<'_>> {
        if !self.tx_ready {
            return None;
        }
        self.tx_ready = false;
        let destination = self.peer.address()?;
        Some(Transmit {
            destination,
            payload: &self.tx,
        })
    }

    /// When [`Self::handle_timeout`] must run next (pull retry or staleness guard).
    pub fn poll_timeout(&self) -> Option<Duration> {
        let stale =
            (self.latest.is_some() && !self.lost).then(|| self.last_rx + self.settings.stale_after);
        let retry = self.pull.map(|p| p.retry_at);
        match (stale, retry) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Handle expired timers.
    pub fn handle_timeout(&mut self, now: Duration) {
        if let Some(p) = self.pull {
            if now >= p.retry_at {
                self.queue_pull(now, p.time);
            }
        }
        if self.latest.is_some() && !self.lost && now >= self.last_rx + self.settings.stale_after {
            self.lost = true;
            if self.events.len() < 64 {
                self.events.push(ReceiverEvent::ReferenceLost);
            }
        }
    }

    /// Next event (oldest first).
    pub fn poll_event(&mut self) -> Option<ReceiverEvent> {
        if self.events.is_empty() {
            None
        } else {
            Some(self.events.remove(0))
        }
    }
}
