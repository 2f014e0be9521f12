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
    /// Pull mode (lockstep): longest wait for the reference of one cycle; once a reference
    /// has arrived, a wait that ends unanswered declares the vehicle dead. Default 2 s.
    pub wait_timeout: Duration,
    /// Push mode (real time): no reference accepted for this long, after a first one,
    /// declares the vehicle dead. Default 500 ms.
    pub vehicle_silence: Duration,
    /// Once the vehicle is dead: states still answered on the rest reference (no reference:
    /// the controller cues nothing, ŷ = [0, 0, g, 0, 0, 0]) so the simulator washes out toward
    /// its neutral pose and comes to rest; then the node leaves ([`MpmcaEnd::VehicleDead`]) and
    /// the plant stops under control on the missing replies. Default 250 (3 s of 12 ms).
    pub washout_cycles: u64,
}

impl Default for ReferenceLink {
    fn default() -> Self {
        Self {
            listen: SocketAddr::from(([127, 0, 0, 1], 0)),
            receiver: ReceiverSettings::default(),
            mode: ReferenceMode::Pull,
            wait_timeout: Duration::from_secs(2),
            vehicle_silence: Duration::from_millis(500),
            washout_cycles: 250,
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

/// Why an MPMCA run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MpmcaEnd {
    /// The plant ended the session or went silent (RSI session lost).
    PlantGone,
    /// `max_cycles` states were answered.
    MaxCycles,
    /// The vehicle went silent: after the washout the node left.
    VehicleDead(VehicleDeath),
}

/// How the vehicle was declared dead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleDeath {
    /// States answered when it was declared dead (the washout started with the next).
    pub cycle: u64,
    /// Receiver time since the last accepted reference, s.
    pub silent_s: f64,
    /// Vehicle time of the last accepted reference, s.
    pub last_reference_time: f64,
    /// Pull mode: the vehicle time the unanswered pull asked for, s.
    pub waited_for_time: Option<f64>,
    /// The vehicle's address, if known.
    pub vehicle: Option<SocketAddr>,
}

impl std::fmt::Display for MpmcaEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MpmcaEnd::PlantGone => write!(f, "the plant ended the session or went silent"),
            MpmcaEnd::MaxCycles => write!(f, "the requested number of cycles was answered"),
            MpmcaEnd::VehicleDead(d) => {
                let who = d
                    .vehicle
                    .map_or("the vehicle".to_string(), |a| format!("vehicle {a}"));
                write!(f, "{who} silent for {:.3} s", d.silent_s)?;
                if let Some(t) = d.waited_for_time {
                    write!(f, " (no answer to the pull for vehicle time {t:.3} s)")?;
                }
                write!(
                    f,
                    " after its reference for {:.3} s: declared dead at cycle {}, washed out \
                     on the rest reference, then left",
                    d.last_reference_time, d.cycle
                )
            }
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
    /// Why the run ended.
    pub end: MpmcaEnd,
}

/// What [`MpmcaNode`]'s reference update found.
enum ReferenceUpdate {
    /// Up to date (or no reference link).
    Ready,
    /// Pull mode, before any reference: the wait ran out.
    TimedOut,
    /// The vehicle is dead.
    Dead(VehicleDeath),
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
        let mut death: Option<VehicleDeath> = None;
        let mut last_time = 0.0;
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
                last_time = time;
                if death.is_none() {
                    match self.update_reference(&clock, time)? {
                        ReferenceUpdate::Ready => {}
                        ReferenceUpdate::TimedOut => reference_timeouts += 1,
                        ReferenceUpdate::Dead(mut d) => {
                            reference_timeouts += u64::from(d.waited_for_time.is_some());
                            d.cycle = answered;
                            death = Some(d);
                        }
                    }
                }
                // After the vehicle's death the controller gets no reference: it cues
                // nothing and washes out.
                let reference = match death {
                    Some(_) => None,
                    None => self.reference.as_ref().and_then(|(_, r, _)| r.latest()),
                };
                if let Some(c) = controller.on_state(&m, reference) {
                    // A correction that does not encode (NaN, |x| > 1e9 wire units) is not
                    // sent: the plant counts the cycle late and stops after its limit, as for
                    // a silent controller.
                    let stop = controller.requests_stop();
                    if client.reply_with_stop(clock.now(), &c, stop).is_err() {
                        invalid_corrections += 1;
                    }
                    if let Some(t) = client.poll_transmit() {
                        self.motion.send(&t)?;
                    }
                }
                answered += 1;
            }
            let washed_out = death.is_some_and(|d| {
                let washout = self
                    .reference
                    .as_ref()
                    .map_or(0, |(_, _, l)| l.washout_cycles);
                answered > d.cycle + washout
            });
            if lost || washed_out || self.settings.max_cycles.is_some_and(|n| answered >= n) {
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
        // Tell the vehicle the session is over, so it ends now rather than after its patience
        // (a lockstep vehicle waits up to a minute for a pull; a pushing one to its last step).
        if let Some((transport, receiver, _)) = self.reference.as_mut() {
            receiver.end(last_time);
            if let Some(t) = receiver.poll_transmit() {
                transport.send(&t)?;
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
            // A dead vehicle is the cause even if the plant left during the washout.
            end: match death {
                Some(d) => MpmcaEnd::VehicleDead(d),
                None if lost => MpmcaEnd::PlantGone,
                None => MpmcaEnd::MaxCycles,
            },
        })
    }

    /// Bring the reference up to date for plant time `time` (s since the first state). Push:
    /// take what has arrived; dead after `vehicle_silence` without a reference. Pull: ask and
    /// wait at most `wait_timeout`; dead if that wait ends unanswered after a first reference.
    fn update_reference(
        &mut self,
        clock: &WallClock,
        time: f64,
    ) -> Result<ReferenceUpdate, NodeError> {
        let Some((transport, receiver, link)) = self.reference.as_mut() else {
            return Ok(ReferenceUpdate::Ready);
        };
        let death = |receiver: &ReferenceReceiver, now: Duration, waited: Option<f64>| {
            receiver.last_accepted_at().map(|at| VehicleDeath {
                cycle: 0,
                silent_s: now.saturating_sub(at).as_secs_f64(),
                last_reference_time: receiver.latest().map_or(0.0, |r| r.time),
                waited_for_time: waited,
                vehicle: receiver.peer(),
            })
        };
        match link.mode {
            ReferenceMode::Push => {
                while let Some((from, bytes)) = transport.try_recv()? {
                    receiver.handle_datagram(clock.now(), from, bytes);
                }
                let now = clock.now();
                receiver.handle_timeout(now);
                while receiver.poll_event().is_some() {}
                let silent = receiver
                    .last_accepted_at()
                    .is_some_and(|at| now >= at + link.vehicle_silence);
                match death(receiver, now, None) {
                    Some(d) if silent => Ok(ReferenceUpdate::Dead(d)),
                    _ => Ok(ReferenceUpdate::Ready),
                }
            }
            ReferenceMode::Pull => {
                let give_up = clock.now() + link.wait_timeout;
                loop {
                    if receiver.covers(time) {
                        while receiver.poll_event().is_some() {}
                        return Ok(ReferenceUpdate::Ready);
                    }
                    let now = clock.now();
                    if now >= give_up {
                        return Ok(match death(receiver, now, Some(time)) {
                            Some(d) => ReferenceUpdate::Dead(d),
                            None => ReferenceUpdate::TimedOut,
                        });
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
