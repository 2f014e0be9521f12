//! The MPMCA node over UDP: RSI client towards the plant, reference receiver towards the
//! vehicle, and the [`MotionClient`] between them.

use super::node_error::NodeError;
use super::node_traits::MotionClient;
pub use super::reference_mode::ReferenceMode;
use crate::clock::WallClock;
use crate::net::UdpTransport;
use crate::reference::{
    ReceiverSettings, ReceiverStats, ReferenceDecodeCounters, ReferenceReceiver,
};
use crate::rsi::{ClientEvent, ClientSettings, ClientStats, RsiClient, RsiDecodeCounters};
use std::net::SocketAddr;
use std::time::Duration;

/// The reference channel of the MPMCA node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceLink {
    /// Where the vehicle sends references. Default 127.0.0.1:0.
    pub listen: SocketAddr,
    /// Receiver settings (its `peer`: the vehicle, or `None` to learn it).
    pub receiver: ReceiverSettings,
    /// Push or pull.
    pub mode: ReferenceMode,
    /// Pull mode: longest wait for the reference of one cycle. Default 2 s.
    pub wait_timeout: Duration,
}

impl Default for ReferenceLink {
    fn default() -> Self {
        Self {
            listen: SocketAddr::from(([127, 0, 0, 1], 0)),
            receiver: ReceiverSettings::default(),
            mode: ReferenceMode::Pull,
            wait_timeout: Duration::from_secs(2),
        }
    }
}

/// Settings of [`MpmcaNode`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpmcaNodeSettings {
    /// Local address of the motion socket. Default 127.0.0.1:0. Facing a robot (`client.peer`
    /// `None`), the address its RSI configuration names (`IP_NUMBER`, `PORT`).
    pub bind: SocketAddr,
    /// RSI client. `peer` `None` (default): robot-initiated, as on the real machine: bind
    /// `bind`, send nothing and wait for the robot's first `<Rob>`, whose sender becomes the
    /// session peer. `Some(plant)`: the legacy hello mode (say hello to the plant at `peer`).
    pub client: ClientSettings,
    /// Reference channel, if any.
    pub reference: Option<ReferenceLink>,
    /// Longest wait for the plant's first state (from the start of `run`); past it `run`
    /// returns [`NodeError::NoRobot`] naming the bound address when facing a robot, or
    /// [`NodeError::NoPeer`] in the hello mode. Default `None`: wait (and say hello) until a
    /// plant sends.
    pub connect_timeout: Option<Duration>,
    /// States handed to the controller at most: the node ends right after its reply to the
    /// last one (the controller's work is done; the plant sees it leave, as a silent
    /// controller). Default `None`: until the plant ends the session or goes silent.
    pub max_cycles: Option<u64>,
}

impl Default for MpmcaNodeSettings {
    fn default() -> Self {
        Self {
            bind: SocketAddr::from(([127, 0, 0, 1], 0)),
            client: ClientSettings::default(),
            reference: None,
            connect_timeout: None,
            max_cycles: None,
        }
    }
}

/// What an MPMCA run did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpmcaReport {
    /// Motion-channel counters.
    pub client: ClientStats,
    /// Rejected RSI datagrams.
    pub client_decode_errors: RsiDecodeCounters,
    /// Reference-channel counters (zero without a reference link).
    pub receiver: ReceiverStats,
    /// Rejected reference datagrams.
    pub reference_decode_errors: ReferenceDecodeCounters,
    /// Pull mode: cycles that went ahead without the reference they waited for.
    pub reference_timeouts: u64,
    /// Corrections the controller returned that do not encode (NaN, out of range); not sent.
    pub invalid_corrections: u64,
}

/// A bound MPMCA node.
pub struct MpmcaNode {
    settings: MpmcaNodeSettings,
    motion: UdpTransport,
    reference: Option<(UdpTransport, ReferenceReceiver, ReferenceLink)>,
}

impl MpmcaNode {
    /// Bind the motion socket and, with a reference link, the reference socket.
    pub fn bind(settings: MpmcaNodeSettings) -> Result<Self, NodeError> {
        let motion = UdpTransport::bind(settings.bind)?;
        let reference = match settings.reference {
            Some(link) => Some((
                UdpTransport::bind(link.listen)?,
                ReferenceReceiver::new(link.receiver),
                link,
            )),
            None => None,
        };
        Ok(Self {
            settings,
            motion,
            reference,
        })
    }

    /// Address of the motion socket.
    pub fn motion_addr(&self) -> Result<SocketAddr, NodeError> {
        Ok(self.motion.local_addr()?)
    }

    /// Address the vehicle must send to, if there is a reference link.
    pub fn reference_addr(&self) -> Result<Option<SocketAddr>, NodeError> {
        match &self.reference {
            Some((t, _, _)) => Ok(Some(t.local_addr()?)),
            None => Ok(None),
        }
    }

    /// Run until the plant ends the session, goes silent for `idle_timeout`, or `max_cycles`
    /// states are answered. Without any state within `connect_timeout`: [`NodeError::NoPeer`].
    pub fn run<C: MotionClient>(mut self, controller: &mut C) -> Result<MpmcaReport, NodeError> {
        let clock = WallClock::new();
        let mut client = RsiClient::new(self.settings.client);
        let mut first_ipoc: Option<u64> = None;
        let mut reference_timeouts = 0;
        let mut invalid_corrections = 0;
        let mut answered = 0u64;
        client.connect(clock.now());
        let mut lost = false;
        loop {
            if let Some(limit) = self.settings.connect_timeout {
                // While connecting the client wakes at least every hello interval.
                if client.stats().states == 0 && clock.now() >= limit {
                    return Err(match self.settings.client.peer {
                        None => NodeError::NoRobot {
                            listen: self.motion.local_addr()?,
                            waited: limit,
                        },
                        Some(_) => NodeError::NoPeer(limit),
                    });
                }
            }
            if let Some(t) = client.poll_transmit() {
                self.motion.send(&t)?;
            }
            // Answer only the newest state: after a stall, older queued states are skipped
            // (counted in `ClientStats::unanswered`).
            let mut newest = None;
            while let Some(e) = client.poll_event() {
                match e {
                    ClientEvent::State(m) => newest = Some(m),
                    ClientEvent::SessionLost => lost = true,
                }
            }
            if let Some(m) = newest {
                let first = *first_ipoc.get_or_insert(m.ipoc);
                let time = m.ipoc.saturating_sub(first) as f64 / 1000.0;
                if !self.update_reference(&clock, time)? {
                    reference_timeouts += 1;
                }
                let reference = self.reference.as_ref().and_then(|(_, r, _)| r.latest());
                if let Some(c) = controller.on_state(&m, reference) {
                    // A correction that does not encode (NaN, |x| > 1e9 wire units) is not
                    // sent: the plant counts the cycle late and stops after its limit, as for
                    // a silent controller.
                    if client.reply(clock.now(), &c).is_err() {
                        invalid_corrections += 1;
                    }
                    if let Some(t) = client.poll_transmit() {
                        self.motion.send(&t)?;
                    }
                }
                answered += 1;
            }
            if lost || self.settings.max_cycles.is_some_and(|n| answered >= n) {
                break;
            }
            let mut deadline = client.poll_timeout();
            if client.stats().states == 0 {
                if let Some(limit) = self.settings.connect_timeout {
                    deadline = Some(deadline.map_or(limit, |d| d.min(limit)));
                }
            }
            match self.motion.recv_until(&clock, deadline)? {
                Some((from, bytes)) => {
                    client.handle_datagram(clock.now(), from, bytes);
                    while let Some((from, bytes)) = self.motion.try_recv()? {
                        client.handle_datagram(clock.now(), from, bytes);
                    }
                }
                None => client.handle_timeout(clock.now()),
            }
        }
        let (receiver, reference_decode_errors) = match &self.reference {
            Some((_, r, _)) => (r.stats(), r.decode_errors()),
            None => (ReceiverStats::default(), ReferenceDecodeCounters::default()),
        };
        Ok(MpmcaReport {
            client: client.stats(),
            client_decode_errors: client.decode_errors(),
            receiver,
            reference_decode_errors,
            reference_timeouts,
            invalid_corrections,
        })
    }

    /// Bring the reference up to date for plant time `time` (s since the first state). Push:
    /// take what has arrived. Pull: ask and wait. Returns false on a pull timeout.
    fn update_reference(&mut self, clock: &WallClock, time: f64) -> Result<bool, NodeError> {
        let Some((transport, receiver, link)) = self.reference.as_mut() else {
            return Ok(true);
        };
        match link.mode {
            ReferenceMode::Push => {
                while let Some((from, bytes)) = transport.try_recv()? {
                    receiver.handle_datagram(clock.now(), from, bytes);
                }
                receiver.handle_timeout(clock.now());
                while receiver.poll_event().is_some() {}
                Ok(true)
            }
            ReferenceMode::Pull => {
                let give_up = clock.now() + link.wait_timeout;
                loop {
                    if receiver.covers(time) {
                        while receiver.poll_event().is_some() {}
                        return Ok(true);
                    }
                    let now = clock.now();
                    if now >= give_up {
                        return Ok(false);
                    }
                    if !receiver.pull_pending() {
                        receiver.pull(now, time);
                    }
                    if let Some(t) = receiver.poll_transmit() {
                        transport.send(&t)?;
                    }
                    let deadline = receiver.poll_timeout().map_or(give_up, |t| t.min(give_up));
                    match transport.recv_until(clock, Some(deadline))? {
                        Some((from, bytes)) => receiver.handle_datagram(clock.now(), from, bytes),
                        None => receiver.handle_timeout(clock.now()),
                    }
                }
            }
        }
    }
}
