//! The plant node over UDP, the robot side of RSI: it sends the first state to the sensor
//! address its settings name (robot-initiated, as a KRC's RSI Ethernet configuration does) or,
//! in the legacy hello mode, waits for a controller's hello; then it runs cycles in lockstep or
//! on its own 12 ms clock, recording one CSV row per cycle.

use super::node_error::NodeError;
use super::node_traits::{MotionServer, ServerControl};
use super::pacing::Pacing;
use crate::clock::{CycleJitter, JitterSummary, WallClock};
use crate::net::UdpTransport;
use crate::recorder::{Column, CsvRecorder, RecorderSettings};
use crate::rsi::{
    CycleOutcome, PlantStatus, RsiDecodeCounters, RsiServer, ServerEvent, ServerSettings,
    ServerStats, StopReason, AXIS_COUNT,
};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Settings of [`PlantNode`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlantNodeSettings {
    /// Local address of the motion socket. Default 127.0.0.1:0 (loopback, ephemeral port).
    /// Robot-initiated: the address the states leave from (a KRC sends from its own address;
    /// the sensor side answers to it). Hello mode: the address controllers say hello to.
    pub listen: SocketAddr,
    /// The sensor PC's address, as a KRC's RSI Ethernet configuration names it (`IP_NUMBER`,
    /// `PORT`): the plant sends its first state there without waiting for anything and runs on
    /// its own clock. The default for external clients (ROS drivers, `cuebench mpmca
    /// --rsi-listen`). `None` (default): the legacy hello mode, where the plant waits for a
    /// `<Sen>` with IPOC 0 (not standard RSI; kept for the bench's own tools).
    pub sensor: Option<SocketAddr>,
    /// Protocol settings (cycle, deadline, late limit). With `sensor`, `server.peer` is set
    /// to it.
    pub server: ServerSettings,
    /// Lockstep (default) or real time.
    pub pacing: Pacing,
    /// Cycles to run at most (the plant may finish earlier). Default 5000.
    pub max_cycles: u64,
    /// Hello mode: longest wait for the controller's hello. Robot-initiated lockstep: longest
    /// wait for the sensor's reply to the first state. Default 10 s. Either way, a session in
    /// which the peer never answered ends with [`NodeError::NoSensor`] / [`NodeError::NoPeer`].
    pub accept_timeout: Duration,
    /// Robot-initiated lockstep: the first state is sent again (same IPOC) at this interval
    /// until the sensor answers it, since its socket may not be bound yet. Default 100 ms.
    /// Real time never repeats a state: every cycle sends a new one on the robot's clock.
    pub first_state_resend: Duration,
    /// Per-cycle CSV recording (see [`PLANT_RECORD_COLUMNS`]). Default none.
    pub record: Option<PathBuf>,
    /// Recorder flushing.
    pub recorder: RecorderSettings,
}

impl Default for PlantNodeSettings {
    fn default() -> Self {
        Self {
            listen: SocketAddr::from(([127, 0, 0, 1], 0)),
            sensor: None,
            server: ServerSettings::default(),
            pacing: Pacing::default(),
            max_cycles: 5000,
            accept_timeout: Duration::from_secs(10),
            first_state_resend: Duration::from_millis(100),
            record: None,
            recorder: RecorderSettings::default(),
        }
    }
}

/// Columns of the plant node's recording: protocol-level facts only (the root package records
/// the physics itself). Axis order [rail, A1..A6, cabin]; rail in m, the others in rad. One
/// row per state sent: each cycle's row once it resolved, then the final state (`status` 2,
/// `reply_fresh` 0, corrections NaN: none is applied to it). `stop` is the reason code on the
/// row of the cycle where the stop began, 0 elsewhere: [`STOP_LATE_REPLIES`],
/// [`STOP_SENSOR`], [`STOP_PLANT`].
pub const PLANT_RECORD_COLUMNS: [Column; 23] = [
    Column {
        name: "cycle",
        unit: "1",
    },
    Column {
        name: "ipoc",
        unit: "ms",
    },
    Column {
        name: "reply_fresh",
        unit: "1",
    },
    Column {
        name: "late_consecutive",
        unit: "1",
    },
    Column {
        name: "late_total",
        unit: "1",
    },
    Column {
        name: "stop",
        unit: "1",
    },
    Column {
        name: "position_actual_0",
        unit: "m",
    },
    Column {
        name: "position_actual_1",
        unit: "rad",
    },
    Column {
        name: "position_actual_2",
        unit: "rad",
    },
    Column {
        name: "position_actual_3",
        unit: "rad",
    },
    Column {
        name: "position_actual_4",
        unit: "rad",
    },
    Column {
        name: "position_actual_5",
        unit: "rad",
    },
    Column {
        name: "position_actual_6",
        unit: "rad",
    },
    Column {
        name: "position_actual_7",
        unit: "rad",
    },
    Column {
        name: "correction_0",
        unit: "m",
    },
    Column {
        name: "correction_1",
        unit: "rad",
    },
    Column {
        name: "correction_2",
        unit: "rad",
    },
    Column {
        name: "correction_3",
        unit: "rad",
    },
    Column {
        name: "correction_4",
        unit: "rad",
    },
    Column {
        name: "correction_5",
        unit: "rad",
    },
    Column {
        name: "correction_6",
        unit: "rad",
    },
    Column {
        name: "correction_7",
        unit: "rad",
    },
    Column {
        name: "status",
        unit: "1",
    },
];

/// `stop` code: the protocol's late limit (`StopReason::LateReplies`).
pub const STOP_LATE_REPLIES: f64 = 1.0;
/// `stop` code: the sensor's `<Stop>1</Stop>` (`StopReason::SensorStop`).
pub const STOP_SENSOR: f64 = 2.0;
/// `stop` code: the plant's own safety layer (its status left `Running` during the cycle:
/// missing commands, a limit, clearance; the plant's report says which).
pub const STOP_PLANT: f64 = 3.0;

/// What a plant run did.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantReport {
    /// Cycles applied.
    pub cycles: u64,
    /// Protocol counters.
    pub server: ServerStats,
    /// Rejected datagrams per kind.
    pub decode_errors: RsiDecodeCounters,
    /// First stop: (cycle, reason).
    pub stop: Option<(u64, StopReason)>,
    /// Real time only: lateness of cycle starts against the robot's schedule t0 + k × cycle.
    pub jitter: JitterSummary,
    /// Real time only: time between consecutive cycle starts (the robot's period), µs.
    pub period: JitterSummary,
    /// Real time only: the period over the cycles from the first one that started with the
    /// plant stopping (or asked to stop) to the end, µs: the clock while braking.
    pub period_stopping: JitterSummary,
    /// Real time only: cycles that started after the next cycle was due.
    pub overruns: u64,
    /// Wall time of the run.
    pub elapsed: Duration,
    /// The controller's address.
    pub peer: Option<SocketAddr>,
}

/// A bound plant node.
pub struct PlantNode {
    settings: PlantNodeSettings,
    transport: UdpTransport,
}

impl PlantNode {
    /// Bind the listen socket.
    pub fn bind(settings: PlantNodeSettings) -> Result<Self, NodeError> {
        settings.server.validate()?;
        let transport = UdpTransport::bind(settings.listen)?;
        Ok(Self {
            settings,
            transport,
        })
    }

    /// The bound address (give it to the controller).
    pub fn local_addr(&self) -> Result<SocketAddr, NodeError> {
        Ok(self.transport.local_addr()?)
    }

    /// Run the session to the end with `plant`.
    pub fn run<S: MotionServer>(mut self, plant: &mut S) -> Result<PlantReport, NodeError> {
        let st = self.settings.clone();
        let mut server_settings = st.pacing.server_settings(st.server);
        if let Some(sensor) = st.sensor {
            server_settings.peer = Some(sensor);
        }
        let mut server = RsiServer::new(server_settings)?;
        let clock = WallClock::new();
        let mut recorder = match &st.record {
            Some(p) => Some(
                CsvRecorder::create(p, &PLANT_RECORD_COLUMNS, st.recorder)
                    .map_err(|cause| record_error(p, "creating the recording", cause))?,
            ),
            None => None,
        };
        // Hello mode: wait for the hello. Robot-initiated, the session is open from the start.
        while !server.is_session_open() {
            if clock.now() >= st.accept_timeout {
                return Err(NodeError::NoPeer(st.accept_timeout));
            }
            if let Some((from, bytes)) =
                self.transport.recv_until(&clock, Some(st.accept_timeout))?
            {
                server.handle_datagram(clock.now(), from, bytes);
            }
        }
        while server.poll_event().is_some() {}

        let realtime = matches!(st.pacing, Pacing::RealTime);
        let cycle = server_settings.cycle;
        let capacity = if realtime { st.max_cycles } else { 0 };
        let mut jitter = CycleJitter::with_capacity(capacity);
        let mut period = CycleJitter::with_capacity(capacity);
        let mut period_stopping = CycleJitter::with_capacity(0);
        let mut stopping = false;
        // Whether a stop began (recorded once, on its row).
        let mut plant_stopped = false;
        let mut previous_start: Option<Duration> = None;
        let mut overruns = 0;
        let mut stop = None;
        let mut cycles = 0u64;
        let mut row = [0.0f64; PLANT_RECORD_COLUMNS.len()];
        let t0 = clock.now();
        let cycle_ns = cycle.as_nanos() as u64;
        while cycles < st.max_cycles {
            let k = server.next_cycle();
            // Real time: cycle k is due at t0 + k × cycle, whatever the peer did.
            let scheduled = t0 + Duration::from_nanos(cycle_ns.saturating_mul(k));
            let status = plant.status();
            if realtime {
                clock.sleep_until(scheduled);
                let actual = clock.now();
                jitter.record(scheduled, actual);
                if actual >= scheduled + cycle {
                    overruns += 1;
                }
                stopping |= stop.is_some() || status != PlantStatus::Running;
                if let Some(prev) = previous_start {
                    period.record(prev, actual);
                    if stopping {
                        period_stopping.record(prev, actual);
                    }
                }
                previous_start = Some(actual);
            }
            let state = plant.state(k);
            server.send_state(clock.now(), &state, status)?;
            if let Some(t) = server.poll_transmit() {
                self.transport.send(&t)?;
            }
            let next_due = realtime.then(|| scheduled + cycle);
            let outcome = self.wait_for_outcome(&mut server, &clock, &mut stop, next_due)?;
            cycles += 1;
            let control = plant.apply(&outcome);
            let stop_code = match outcome.stop {
                _ if plant_stopped => 0.0,
                Some(StopReason::LateReplies { .. }) => STOP_LATE_REPLIES,
                Some(StopReason::SensorStop) => STOP_SENSOR,
                None if plant.status() != PlantStatus::Running => STOP_PLANT,
                None => 0.0,
            };
            plant_stopped |= stop_code != 0.0 || plant.status() != PlantStatus::Running;
            if let Some(r) = recorder.as_mut() {
                fill_row(
                    &mut row,
                    &outcome,
                    &state.position_actual,
                    status,
                    stop_code,
                );
                r.row(&row)
                    .map_err(|cause| write_error(&st.record, cause))?;
            }
            if control == ServerControl::Finish {
                break;
            }
        }
        // Last state, marked ended, so the controller leaves cleanly; recorded as sent.
        let k = server.next_cycle();
        let state = plant.state(k);
        if let Ok(ipoc) = server.send_state(clock.now(), &state, PlantStatus::Ended) {
            if let Some(t) = server.poll_transmit() {
                self.transport.send(&t)?;
            }
            if let Some(r) = recorder.as_mut() {
                let stats = server.stats();
                let last = CycleOutcome {
                    cycle: k,
                    ipoc,
                    correction: None,
                    fresh: false,
                    consecutive_late: 0,
                    total_late: stats.late,
                    stop: None,
                };
                fill_row(
                    &mut row,
                    &last,
                    &state.position_actual,
                    PlantStatus::Ended,
                    0.0,
                );
                r.row(&row)
                    .map_err(|cause| write_error(&st.record, cause))?;
            }
        }
        if let Some(r) = recorder.as_mut() {
            r.flush().map_err(|cause| write_error(&st.record, cause))?;
        }
        if let Some(sensor) = st.sensor {
            if !server.peer_answered() {
                return Err(NodeError::NoSensor {
                    sensor,
                    waited: clock.now(),
                });
            }
        }
        Ok(PlantReport {
            cycles,
            server: server.stats(),
            decode_errors: server.decode_errors(),
            stop,
            jitter: jitter.summary(),
            period: period.summary(),
            period_stopping: period_stopping.summary(),
            overruns,
            elapsed: clock.now(),
            peer: server.peer(),
        })
    }

    /// Wait until the current cycle resolves: its reply, its deadline, or (real time,
    /// `next_due`) the start of the next cycle, whichever comes first. Robot-initiated in
    /// lockstep, the first state is repeated until the sensor answers, for at most
    /// `accept_timeout`.
    fn wait_for_outcome(
        &mut self,
        server: &mut RsiServer,
        clock: &WallClock,
        stop: &mut Option<(u64, StopReason)>,
        next_due: Option<Duration>,
    ) -> Result<CycleOutcome, NodeError> {
        let opening = self.settings.sensor.is_some()
            && next_due.is_none()
            && server.next_cycle() == 1
            && !server.peer_answered();
        let opened_at = clock.now();
        let mut next_resend = opening.then(|| opened_at + self.settings.first_state_resend);
        loop {
            let mut outcome = None;
            while let Some(e) = server.poll_event() {
                match e {
                    ServerEvent::CycleResolved(o) => outcome = Some(o),
                    ServerEvent::Stop(reason) => {
                        if stop.is_none() {
                            *stop = outcome.map(|o: CycleOutcome| (o.cycle, reason));
                        }
                    }
                    ServerEvent::SessionOpened { .. } => {}
                }
            }
            if let Some(o) = outcome {
                return Ok(o);
            }
            if let Some(resend) = next_resend {
                if server.peer_answered() {
                    next_resend = None;
                } else if clock.now() >= resend {
                    if clock.now() >= opened_at + self.settings.accept_timeout {
                        return Err(NodeError::NoSensor {
                            sensor: self.settings.sensor.unwrap_or(self.settings.listen),
                            waited: self.settings.accept_timeout,
                        });
                    }
                    if server.retransmit() {
                        if let Some(t) = server.poll_transmit() {
                            self.transport.send(&t)?;
                        }
                    }
                    next_resend = Some(resend + self.settings.first_state_resend);
                }
            }
            let deadline = [server.poll_timeout(), next_due, next_resend]
                .into_iter()
                .flatten()
                .min();
            match self.transport.recv_until(clock, deadline)? {
                Some((from, bytes)) => server.handle_datagram(clock.now(), from, bytes),
                None => {
                    let now = clock.now();
                    if next_due.is_some_and(|due| now >= due) {
                        server.end_cycle(now);
                    } else {
                        server.handle_timeout(now);
                    }
                }
            }
        }
    }
}

fn fill_row(
    row: &mut [f64; 23],
    o: &CycleOutcome,
    q: &[f64; AXIS_COUNT],
    status: PlantStatus,
    stop_code: f64,
) {
    row[0] = o.cycle as f64;
    row[1] = o.ipoc as f64;
    row[2] = f64::from(u8::from(o.fresh));
    row[3] = f64::from(o.consecutive_late);
    row[4] = o.total_late as f64;
    row[5] = stop_code;
    row[6..14].copy_from_slice(q);
    match &o.correction {
        Some(c) => row[14..22].copy_from_slice(&c.position),
        None => row[14..22].fill(f64::NAN),
    }
    row[22] = f64::from(status.code());
}

/// A failed write of the recording at `record` (the path is always set when a recorder is).
fn write_error(record: &Option<std::path::PathBuf>, cause: std::io::Error) -> NodeError {
    record_error(
        record.as_deref().unwrap_or(Path::new("")),
        "writing the recording",
        cause,
    )
}

fn record_error(path: &Path, operation: &'static str, cause: std::io::Error) -> NodeError {
    NodeError::Record {
        path: path.to_path_buf(),
        operation,
        cause,
    }
}
