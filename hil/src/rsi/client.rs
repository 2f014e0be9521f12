//! The controller (MPMCA) side of the motion channel as a sans-IO state machine.
//!
//! Every `<Rob>` state with a newer IPOC becomes [`ClientEvent::State`]; the driver computes a
//! correction and calls [`RsiClient::reply`], which echoes that IPOC. Older or repeated IPOCs
//! (reordered or duplicated datagrams) are counted and dropped, so the controller never sees
//! time run backwards.

use super::client_settings::ClientSettings;
use super::codec_error::RsiEncodeError;
use super::correction::Correction;
use super::decode_counters::RsiDecodeCounters;
use super::rob_message::RobMessage;
use super::robot_state::PlantStatus;
use super::rsi_limits::RSI_MAX_DATAGRAM;
use super::sen_message::SenMessage;
use crate::session_peer::SessionPeer;
use crate::transmit::Transmit;
use std::collections::VecDeque;
use std::net::SocketAddr;
use std::time::Duration;

const EVENT_CAPACITY: usize = 64;

/// Events of [`RsiClient`].
// Events stay unboxed: boxing would allocate every cycle.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClientEvent {
    /// A new plant state (IPOC newer than any before). Reply with [`RsiClient::reply`].
    State(RobMessage),
    /// No state for `idle_timeout`, or the plant sent its last state (`Stat S="2"`).
    SessionLost,
}

/// Why a reply could not be sent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ReplyError {
    /// No state is waiting for a reply (already answered, or none received).
    #[error("no state waits for a reply")]
    NoPendingState,
    /// The correction does not encode.
    #[error("correction does not encode: {0}")]
    Encode(#[from] RsiEncodeError),
}

/// Counters of the client.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ClientStats {
    /// States accepted.
    pub states: u64,
    /// Replies queued.
    pub replies: u64,
    /// Hellos queued.
    pub hellos: u64,
    /// States with an IPOC equal to the last one (duplicated datagrams).
    pub duplicates: u64,
    /// States with an IPOC older than the last one (reordered datagrams).
    pub out_of_order: u64,
    /// Datagrams from an address other than the session peer.
    pub foreign: u64,
    /// States superseded before they were answered.
    pub unanswered: u64,
    /// Events dropped because nobody polled them.
    pub events_dropped: u64,
}

/// The controller side of RSI.
pub struct RsiClient {
    settings: ClientSettings,
    peer: SessionPeer,
    bound: bool,
    connecting: bool,
    next_hello: Option<Duration>,
    last_ipoc: Option<u64>,
    last_rx: Duration,
    lost: bool,
    pending_ipoc: Option<u64>,
    stats: ClientStats,
    decode_errors: RsiDecodeCounters,
    events: VecDeque<ClientEvent>,
    tx: Box<[u8; RSI_MAX_DATAGRAM]>,
    tx_len: usize,
    tx_ready: bool,
}

impl RsiClient {
    /// A client with `settings`.
    pub fn new(settings: ClientSettings) -> Self {
        Self {
            settings,
            peer: SessionPeer::new(settings.peer),
            bound: false,
            connecting: false,
            next_hello: None,
            last_ipoc: None,
            last_rx: Duration::ZERO,
            lost: false,
            pending_ipoc: None,
            stats: ClientStats::default(),
            decode_errors: RsiDecodeCounters::default(),
            events: VecDeque::with_capacity(EVENT_CAPACITY),
            tx: Box::new([0; RSI_MAX_DATAGRAM]),
            tx_len: 0,
            tx_ready: false,
        }
    }

    /// Counters.
    pub fn stats(&self) -> ClientStats {
        self.stats
    }

    /// Rejected datagrams per error kind.
    pub fn decode_errors(&self) -> RsiDecodeCounters {
        self.decode_errors
    }

    /// The plant, once known.
    pub fn peer(&self) -> Option<SocketAddr> {
        self.peer.address()
    }

    /// IPOC of the newest state not yet answered.
    pub fn pending_ipoc(&self) -> Option<u64> {
        self.pending_ipoc
    }

    /// Start saying hello (`<Sen>` with IPOC 0 and zero corrections) to the configured peer,
    /// repeated every `hello_interval` until the first state arrives. Does nothing without a
    /// configured peer.
    pub fn connect(&mut self, now: Duration) {
        if self.peer.address().is_some() && !self.bound {
            self.connecting = true;
            self.queue_hello(now);
        }
    }

    fn queue_hello(&mut self, now: Duration) {
        let hello = SenMessage {
            ipoc: 0,
            correction: Correction::default(),
            stop: false,
        };
        // A zero correction always fits the buffer.
        if let Ok(n) = hello.encode(&mut self.tx[..]) {
            self.tx_len = n;
            self.tx_ready = true;
            self.stats.hellos += 1;
        }
        self.next_hello = Some(now + self.settings.hello_interval);
    }

    fn push_event(&mut self, event: ClientEvent) {
        if self.events.len() == EVENT_CAPACITY {
            self.events.pop_front();
            self.stats.events_dropped += 1;
        }
        self.events.push_back(event);
    }

    /// Feed one received datagram.
    pub fn handle_datagram(&mut self, now: Duration, from: SocketAddr, bytes: &[u8]) {
        if !self.peer.accepts(from) {
            self.stats.foreign += 1;
            return;
        }
        let msg = match RobMessage::decode_with(bytes, &self.settings.limits) {
            Ok(m) => m,
            Err(e) => {
                self.decode_errors.record(&e);
                return;
            }
        };
        if let Some(last) = self.last_ipoc {
            if msg.ipoc == last {
                self.stats.duplicates += 1;
                return;
            }
            if msg.ipoc < last {
                self.stats.out_of_order += 1;
                return;
            }
        }
        if !self.bound {
            self.peer.bind(from);
            self.bound = true;
            self.connecting = false;
            self.next_hello = None;
        }
        if self.pending_ipoc.is_some() {
            self.stats.unanswered += 1;
        }
        self.last_ipoc = Some(msg.ipoc);
        self.last_rx = now;
        self.lost = false;
        self.pending_ipoc = Some(msg.ipoc);
        self.stats.states += 1;
        self.push_event(ClientEvent::State(msg));
        if msg.status == PlantStatus::Ended {
            self.lost = true;
            self.push_event(ClientEvent::SessionLost);
        }
    }

    /// Reply to the latest state with `correction` (echoing its IPOC).
    pub fn reply(&mut self, now: Duration, correction: &Correction) -> Result<(), ReplyError> {
        self.reply_with_stop(now, correction, false)
    }

    /// [`RsiClient::reply`], with `stop` asking the robot for a controlled stop
    /// (`<Stop>1</Stop>`, the RSI `Stop` input): a sensor that can no longer compute commands.
    pub fn reply_with_stop(
        &mut self,
        _now: Duration,
        correction: &Correction,
        stop: bool,
    ) -> Result<(), ReplyError> {
        let ipoc = self.pending_ipoc.ok_or(ReplyError::NoPendingState)?;
        let msg = SenMessage {
            ipoc,
            correction: *correction,
            stop,
        };
        self.tx_len = msg.encode(&mut self.tx[..])?;
        self.tx_ready = true;
        self.pending_ipoc = None;
        self.stats.replies += 1;
        Ok(())
    }

    /// The datagram to send, if any.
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

    /// When [`Self::handle_timeout`] must be called next (hello retry or idle guard).
    pub fn poll_timeout(&self) -> Option<Duration> {
        if self.connecting {
            return self.next_hello;
        }
        if self.bound && !self.lost {
            return Some(self.last_rx + self.settings.idle_timeout);
        }
        None
    }

    /// Handle expired timers.
    pub fn handle_timeout(&mut self, now: Duration) {
        if self.connecting {
            if let Some(t) = self.next_hello {
                if now >= t {
                    self.queue_hello(now);
                }
            }
            return;
        }
        if self.bound && !self.lost && now >= self.last_rx + self.settings.idle_timeout {
            self.lost = true;
            self.push_event(ClientEvent::SessionLost);
        }
    }

    /// Next event.
    pub fn poll_event(&mut self) -> Option<ClientEvent> {
        self.events.pop_front()
    }
}
