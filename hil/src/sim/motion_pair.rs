//! A plant and a controller talking RSI over the [`VirtualNetwork`] on a virtual clock: the
//! test pair of the motion channel (quinn-proto style). The same [`MotionServer`] and
//! [`MotionClient`] implementations as over UDP; time only advances from event to event, so a
//! 10^4-cycle run with 5 % loss takes milliseconds and is reproducible from its seed.

use super::impairments::Impairments;
use super::virtual_network::{NetworkStats, VirtualNetwork};
use crate::reference::{Reference, MAX_HORIZON};
use crate::rsi::{
    ClientEvent, ClientSettings, ClientStats, CycleOutcome, RobMessage, RsiClient,
    RsiDecodeCounters, RsiServer, ServerEvent, ServerSettings, ServerStats, SettingsError,
    StopReason,
};
use crate::runtime::{MotionClient, MotionServer, Pacing, ReferenceSource, ServerControl};
use std::collections::VecDeque;
use std::net::{Ipv4Addr, SocketAddr};
use std::time::Duration;

/// Virtual address of the plant.
pub const PLANT_ADDR: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(Ipv4Addr::LOCALHOST), 49152);
/// Virtual address of the controller.
pub const CONTROLLER_ADDR: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(Ipv4Addr::LOCALHOST), 49153);
/// Virtual address of a third party sending garbage.
pub const INTRUDER_ADDR: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(Ipv4Addr::LOCALHOST), 49154);

/// Foreign traffic aimed at both nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Intruder {
    /// Interval between datagrams.
    pub every: Duration,
    /// Bytes sent (e.g. a valid `<Sen>` or random bytes) from [`INTRUDER_ADDR`].
    pub payload: Vec<u8>,
}

/// Settings of [`MotionPair`].
#[derive(Debug, Clone, PartialEq)]
pub struct PairSettings {
    /// Plant side (its `peer` is set to [`CONTROLLER_ADDR`]: robot-initiated, as a KRC whose
    /// RSI configuration names the sensor; it sends the first state at time 0).
    pub server: ServerSettings,
    /// Controller side (its `peer` is ignored: it binds to the first valid `<Rob>`).
    pub client: ClientSettings,
    /// Lockstep or real time, on the virtual clock.
    pub pacing: Pacing,
    /// Plant → controller link.
    pub to_controller: Impairments,
    /// Controller → plant link.
    pub to_plant: Impairments,
    /// Time the controller takes from a state to its reply. Default 1 ms.
    pub compute_time: Duration,
    /// Cycles to run at most. Default 1000.
    pub max_cycles: u64,
    /// Network seed. Default 1.
    pub seed: u64,
    /// Optional foreign traffic.
    pub intruder: Option<Intruder>,
}

impl Default for PairSettings {
    fn default() -> Self {
        Self {
            server: ServerSettings::default(),
            client: ClientSettings::default(),
            pacing: Pacing::RealTime,
            to_controller: Impairments::default(),
            to_plant: Impairments::default(),
            compute_time: Duration::from_millis(1),
            max_cycles: 1000,
            seed: 1,
            intruder: None,
        }
    }
}

/// The result of a pair run.
#[derive(Debug, Clone, PartialEq)]
pub struct PairReport {
    /// Cycles applied by the plant.
    pub cycles: u64,
    /// Plant-side counters.
    pub server: ServerStats,
    /// Controller-side counters.
    pub client: ClientStats,
    /// Rejected datagrams at the plant.
    pub server_decode_errors: RsiDecodeCounters,
    /// Rejected datagrams at the controller.
    pub client_decode_errors: RsiDecodeCounters,
    /// Network counters.
    pub network: NetworkStats,
    /// First stop event: (cycle, reason).
    pub stop: Option<(u64, StopReason)>,
    /// Virtual time at the end.
    pub elapsed: Duration,
    /// Every cycle's outcome, in order.
    pub outcomes: Vec<CycleOutcome>,
}

/// The virtual-clock pair.
pub struct MotionPair {
    settings: PairSettings,
}

impl MotionPair {
    /// A pair with `settings` (validated when run).
    pub fn new(settings: PairSettings) -> Self {
        Self { settings }
    }

    /// Run until `max_cycles` or the plant finishes; the controller gets no reference.
    pub fn run<S: MotionServer, C: MotionClient>(
        &self,
        plant: &mut S,
        controller: &mut C,
    ) -> Result<PairReport, SettingsError> {
        self.run_inner(plant, controller, None)
    }

    /// Run with a vehicle: for the state of cycle k the controller gets the reference at
    /// t = k × cycle, computed in process as the pull mode of the reference channel would
    /// (the vehicle advances until its time ≥ t − step/2).
    pub fn run_with_reference<S: MotionServer, C: MotionClient, V: ReferenceSource>(
        &self,
        plant: &mut S,
        controller: &mut C,
        vehicle: &mut V,
    ) -> Result<PairReport, SettingsError> {
        self.run_inner(plant, controller, Some(vehicle))
    }

    fn run_inner<S: MotionServer, C: MotionClient>(
        &self,
        plant: &mut S,
        controller: &mut C,
        mut vehicle: Option<&mut dyn ReferenceSource>,
    ) -> Result<PairReport, SettingsError> {
        let st = &self.settings;
        let mut server_settings = st.pacing.server_settings(st.server);
        server_settings.peer = Some(CONTROLLER_ADDR);
        let mut server = RsiServer::new(server_settings)?;
        let mut client_settings = st.client;
        client_settings.peer = None;
        let mut client = RsiClient::new(client_settings);
        let mut net = VirtualNetwork::new(st.seed);
        net.set_link(PLANT_ADDR, CONTROLLER_ADDR, st.to_controller.clone());
        net.set_link(CONTROLLER_ADDR, PLANT_ADDR, st.to_plant.clone());

        let cycle = server_settings.cycle;
        let mut now = Duration::ZERO;
        let mut replies: VecDeque<(Duration, RobMessage)> = VecDeque::new();
        // The session is open from the start: the plant's first cycle is at time 0.
        let mut next_tick: Option<Duration> = Some(now);
        let mut next_intrusion = st.intruder.as_ref().map(|i| i.every);
        let mut outcomes = Vec::with_capacity(crate::preallocation::preallocation(st.max_cycles));
        let mut stop = None;
        let mut finished = false;
        let mut reference = Reference::with_capacity(MAX_HORIZON);
        let mut first_ipoc: Option<u64> = None;

        while !finished && (outcomes.len() as u64) < st.max_cycles {
            // Flush transmits.
            if let Some(t) = client.poll_transmit() {
                net.send(now, CONTROLLER_ADDR, t.destination, t.payload);
            }
            if let Some(t) = server.poll_transmit() {
                net.send(now, PLANT_ADDR, t.destination, t.payload);
            }
            // Next instant something happens.
            let candidates = [
                net.next_delivery(),
                server.poll_timeout(),
                client.poll_timeout(),
                next_tick,
                replies.front().map(|r| r.0),
                next_intrusion,
            ];
            let Some(t) = candidates.iter().flatten().min().copied() else {
                break;
            };
            now = now.max(t);
            while let Some(d) = net.pop_due(now) {
                if d.to == PLANT_ADDR {
                    server.handle_datagram(now, d.from, &d.payload);
                } else if d.to == CONTROLLER_ADDR {
                    client.handle_datagram(now, d.from, &d.payload);
                }
            }
            if next_intrusion.is_some_and(|t| t <= now) {
                if let Some(i) = &st.intruder {
                    net.inject(now, INTRUDER_ADDR, PLANT_ADDR, &i.payload);
                    net.inject(now, INTRUDER_ADDR, CONTROLLER_ADDR, &i.payload);
                    next_intrusion = Some(now + i.every);
                }
            }
            if server.poll_timeout().is_some_and(|t| t <= now) {
                server.handle_timeout(now);
            }
            if client.poll_timeout().is_some_and(|t| t <= now) {
                client.handle_timeout(now);
            }
            while let Some(e) = client.poll_event() {
                if let ClientEvent::State(m) = e {
                    replies.push_back((now + st.compute_time, m));
                }
            }
            while replies.front().is_some_and(|r| r.0 <= now) {
                if let Some((_, m)) = replies.pop_front() {
                    // Answer only the newest state, as the MPMCA node does after a backlog.
                    if client.pending_ipoc() != Some(m.ipoc) {
                        continue;
                    }
                    let first = *first_ipoc.get_or_insert(m.ipoc);
                    let current = match vehicle.as_mut() {
                        Some(v) => {
                            let t = m.ipoc.saturating_sub(first) as f64 / 1000.0;
                            let half_step = v.step_duration().as_secs_f64() / 2.0;
                            while v.time() + half_step < t && v.advance() {}
                            v.reference(&mut reference);
                            Some(&reference)
                        }
                        None => None,
                    };
                    if let Some(c) = controller.on_state(&m, current) {
                        // A state superseded meanwhile has no pending IPOC: skip quietly.
                        let _ = client.reply_with_stop(now, &c, controller.requests_stop());
                        if let Some(t) = client.poll_transmit() {
                            net.send(now, CONTROLLER_ADDR, t.destination, t.payload);
                        }
                    }
                }
            }
            let mut start_cycle = false;
            while let Some(e) = server.poll_event() {
                match e {
                    ServerEvent::SessionOpened { .. } => {
                        next_tick = Some(now);
                    }
                    ServerEvent::CycleResolved(o) => {
                        outcomes.push(o);
                        if plant.apply(&o) == ServerControl::Finish {
                            finished = true;
                        }
                        if matches!(st.pacing, Pacing::Lockstep { .. }) {
                            start_cycle = true;
                        }
                    }
                    ServerEvent::Stop(reason) => {
                        if stop.is_none() {
                            stop = Some((outcomes.len() as u64 - 1, reason));
                        }
                    }
                }
            }
            if next_tick.is_some_and(|t| t <= now) {
                start_cycle = true;
                next_tick = match st.pacing {
                    Pacing::RealTime => next_tick.map(|t| t + cycle),
                    Pacing::Lockstep { .. } => None,
                };
            }
            if start_cycle && !finished && (outcomes.len() as u64) < st.max_cycles {
                let k = server.next_cycle();
                let state = plant.state(k);
                // A plant state that does not encode is a plant bug; end the run.
                if server.send_state(now, &state, plant.status()).is_err() {
                    break;
                }
            }
        }
        Ok(PairReport {
            cycles: outcomes.len() as u64,
            server: server.stats(),
            client: client.stats(),
            server_decode_errors: server.decode_errors(),
            client_decode_errors: client.decode_errors(),
            network: net.stats(),
            stop,
            elapsed: now,
            outcomes,
        })
    }
}
