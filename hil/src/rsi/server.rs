//! The plant side of the motion channel as a sans-IO state machine.
//!
//! The plant is the master clock (DESIGN.md section 2): each cycle the driver calls
//! [`RsiServer::send_state`], sends the datagram from [`RsiServer::poll_transmit`], feeds every
//! received datagram to [`RsiServer::handle_datagram`] and calls
//! [`RsiServer::handle_timeout`] when [`RsiServer::poll_timeout`] expires. The cycle resolves
//! either with the fresh reply (the `<Sen>` echoing this cycle's IPOC) or at the deadline, as
//! late: the last correction is held, `Delay` counts it, and after `late_limit` consecutive late
//! cycles the server emits [`ServerEvent::Stop`].

use super::codec_error::RsiEncodeError;
use super::correction::Correction;
use super::decode_counters::RsiDecodeCounters;
use super::rob_message::RobMessage;
use super::robot_state::{PlantStatus, RobotState};
use super::rsi_limits::RSI_MAX_DATAGRAM;
use super::sen_message::SenMessage;
use super::server_event::{CycleOutcome, ServerEvent, ServerStats, StopReason};
use super::server_settings::{ServerSettings, SettingsError};
use crate::session_peer::SessionPeer;
use crate::transmit::Transmit;
use std::collections::VecDeque;
use std::net::SocketAddr;
use std::time::Duration;

/// Most events kept unpolled; older ones are dropped and counted.
const EVENT_CAPACITY: usize = 64;

/// Why a state could not be sent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum SendStateError {
    /// No client has opened the session yet.
    #[error("no session: no client has said hello yet")]
    NoSession,
    /// The state does not encode (non-finite or out-of-range value).
    #[error("state does not encode: {0}")]
    Encode(#[from] RsiEncodeError),
}

#[derive(Debug, Clone, Copy)]
struct PendingCycle {
    cycle: u64,
    ipoc: u64,
    deadline: Duration,
}

/// The plant (robot controller) side of RSI.
pub struct RsiServer {
    settings: ServerSettings,
    peer: SessionPeer,
    session_open: bool,
    next_cycle: u64,
    pending: Option<PendingCycle>,
    last_resolved_ipoc: u64,
    held: Option<Correction>,
    consecutive_late: u32,
    stop_emitted: bool,
    stats: ServerStats,
    decode_errors: RsiDecodeCounters,
    events: VecDeque<ServerEvent>,
    tx: Box<[u8; RSI_MAX_DATAGRAM]>,
    tx_len: usize,
    tx_ready: bool,
}

impl RsiServer {
    /// A server with validated settings.
    pub fn new(settings: ServerSettings) -> Result<Self, SettingsError> {
        settings.validate()?;
        Ok(Self {
            settings,
            peer: SessionPeer::new(settings.peer),
            session_open: settings.peer.is_some(),
            next_cycle: 0,
            pending: None,
            last_resolved_ipoc: 0,
            held: None,
            consecutive_late: 0,
            stop_emitted: false,
            stats: ServerStats::default(),
            decode_errors: RsiDecodeCounters::default(),
            events: VecDeque::with_capacity(EVENT_CAPACITY),
            tx: Box::new([0; RSI_MAX_DATAGRAM]),
            tx_len: 0,
            tx_ready: false,
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &ServerSettings {
        &self.settings
    }

    /// The client, once the session is bound.
    pub fn peer(&self) -> Option<SocketAddr> {
        if self.session_open {
            self.peer.address()
        } else {
            None
        }
    }

    /// Whether a client has bound the session.
    pub fn is_session_open(&self) -> bool {
        self.session_open
    }

    /// Counters.
    pub fn stats(&self) -> ServerStats {
        self.stats
    }

    /// Rejected datagrams per error kind.
    pub fn decode_errors(&self) -> RsiDecodeCounters {
        self.decode_errors
    }

    /// Index of the next cycle [`Self::send_state`] starts.
    pub fn next_cycle(&self) -> u64 {
        self.next_cycle
    }

    /// Whether the current cycle still waits for its reply.
    pub fn is_waiting(&self) -> bool {
        self.pending.is_some()
    }

    /// IPOC of cycle `cycle`, ms.
    pub fn ipoc_of(&self, cycle: u64) -> u64 {
        self.settings.ipoc_origin + cycle * self.settings.cycle_ms()
    }

    fn push_event(&mut self, event: ServerEvent) {
        if self.events.len() == EVENT_CAPACITY {
            self.events.pop_front();
            self.stats.events_dropped += 1;
        }
        self.events.push_back(event);
    }

    /// Start the next cycle at `now`: encode `state` with this cycle's IPOC, the session's late
    /// count and `status`, and queue it for the peer. A cycle still unresolved is first resolved
    /// as late. Returns the cycle's IPOC.
    pub fn send_state(
        &mut self,
        now: Duration,
        state: &RobotState,
        status: PlantStatus,
    ) -> Result<u64, SendStateError> {
        if !self.session_open || self.peer.address().is_none() {
            return Err(SendStateError::NoSession);
        }
        if self.pending.is_some() {
            self.resolve_late();
        }
        let cycle = self.next_cycle;
        let ipoc = self.ipoc_of(cycle);
        let msg = RobMessage {
            ipoc,
            delay: self.stats.late,
            status,
            state: *state,
        };
        self.tx_len = msg.encode(&mut self.tx[..])?;
        self.tx_ready = true;
        self.next_cycle += 1;
        self.stats.states_sent += 1;
        self.pending = Some(PendingCycle {
            cycle,
            ipoc,
            deadline: now + self.reply_deadline(),
        });
        Ok(ipoc)
    }

    /// Reply deadline of the cycle being started: `late_reply_deadline` after a late cycle.
    fn reply_deadline(&self) -> Duration {
        match self.settings.late_reply_deadline {
            Some(d) if self.consecutive_late > 0 => d,
            _ => self.settings.reply_deadline,
        }
    }

    /// The datagram to send, if any (the state of the current cycle).
    pub fn poll_transmit(&mut self) -> Option<Transmit<'_>> {
        if !self.tx_ready {
            return None;
        }
        self.tx_ready = false;
        let destination = self.peer.address()?;
        Some(Transmit {
            destination,
            payload: &self.tx[..self.tx_len],
        })
    }

    /// When [`Self::handle_timeout`] must be called next: the reply deadline of the current
    /// cycle.
    pub fn poll_timeout(&self) -> Option<Duration> {
        self.pending.map(|p| p.deadline)
    }

    /// Resolve the current cycle as late if its deadline has passed.
    pub fn handle_timeout(&mut self, now: Duration) {
        if let Some(p) = self.pending {
            if now >= p.deadline {
                self.resolve_late();
            }
        }
    }

    /// The robot's next cycle is due at `now`: resolve the current cycle as late if its reply
    /// has not come, whatever its deadline. The real-time plant calls it at the start of the
    /// next cycle, so a cycle never outlasts its period (a KRC's clock does not wait for the
    /// sensor PC).
    pub fn end_cycle(&mut self, _now: Duration) {
        if self.pending.is_some() {
            self.resolve_late();
        }
    }

    /// Queue the current cycle's state again, unchanged (same IPOC), if it still waits for its
    /// reply; returns whether it did. The robot-initiated lockstep plant repeats its first
    /// state until the sensor answers it, since the sensor's socket may not be bound yet when
    /// the plant starts (a receiver drops the repeats as duplicates).
    pub fn retransmit(&mut self) -> bool {
        if self.pending.is_none() || self.tx_len == 0 {
            return false;
        }
        self.tx_ready = true;
        self.stats.retransmits += 1;
        true
    }

    /// Whether any reply of the session's peer has decoded so far (fresh or stale).
    pub fn peer_answered(&self) -> bool {
        self.stats.fresh + self.stats.stale + self.stats.unknown_ipoc > 0
    }

    /// Next event.
    pub fn poll_event(&mut self) -> Option<ServerEvent> {
        self.events.pop_front()
    }

    fn resolve_late(&mut self) {
        let Some(p) = self.pending.take() else {
            return;
        };
        self.consecutive_late += 1;
        self.stats.late += 1;
        self.last_resolved_ipoc = p.ipoc;
        let stop = if !self.stop_emitted && self.consecutive_late >= self.settings.late_limit {
            self.stop_emitted = true;
            Some(StopReason::LateReplies {
                consecutive: self.consecutive_late,
            })
        } else {
            None
        };
        self.push_event(ServerEvent::CycleResolved(CycleOutcome {
            cycle: p.cycle,
            ipoc: p.ipoc,
            correction: self.held,
            fresh: false,
            consecutive_late: self.consecutive_late,
            total_late: self.stats.late,
            stop,
        }));
        if let Some(reason) = stop {
            self.push_event(ServerEvent::Stop(reason));
        }
    }

    /// Feed one received datagram. Datagrams from other addresses than the session peer,
    /// undecodable ones, hellos after the session opened and replies with a stale or unknown
    /// IPOC are counted and dropped.
    // `%` rather than `is_multiple_of` (Rust 1.87): the workspace declares rust-version 1.85.
    #[allow(clippy::manual_is_multiple_of)]
    pub fn handle_datagram(&mut self, _now: Duration, from: SocketAddr, bytes: &[u8]) {
        if !self.peer.accepts(from) {
            self.stats.foreign += 1;
            return;
        }
        let msg = match SenMessage::decode_with(bytes, &self.settings.limits) {
            Ok(m) => m,
            Err(e) => {
                self.decode_errors.record(&e);
                return;
            }
        };
        if !self.session_open {
            if msg.ipoc == 0 {
                self.peer.bind(from);
                self.session_open = true;
                self.push_event(ServerEvent::SessionOpened { peer: from });
            } else {
                self.stats.unexpected += 1;
            }
            return;
        }
        if msg.ipoc == 0 {
            self.stats.unexpected += 1;
            return;
        }
        match self.pending {
            Some(p) if msg.ipoc == p.ipoc => {
                self.pending = None;
                self.held = Some(msg.correction);
                self.consecutive_late = 0;
                self.stats.fresh += 1;
                self.last_resolved_ipoc = p.ipoc;
                let stop = if msg.stop && !self.stop_emitted {
                    self.stop_emitted = true;
                    Some(StopReason::SensorStop)
                } else {
                    None
                };
                self.push_event(ServerEvent::CycleResolved(CycleOutcome {
                    cycle: p.cycle,
                    ipoc: p.ipoc,
                    correction: self.held,
                    fresh: true,
                    consecutive_late: 0,
                    total_late: self.stats.late,
                    stop,
                }));
                if let Some(reason) = stop {
                    self.push_event(ServerEvent::Stop(reason));
                }
            }
            _ => {
                let newest_sent = self.pending.map_or(self.last_resolved_ipoc, |p| p.ipoc);
                let known = msg.ipoc <= newest_sent
                    && msg.ipoc >= self.settings.ipoc_origin
                    && (msg.ipoc - self.settings.ipoc_origin) % self.settings.cycle_ms() == 0;
                if known {
                    self.stats.stale += 1;
                } else {
                    self.stats.unknown_ipoc += 1;
                }
            }
        }
    }
}
