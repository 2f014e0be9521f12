//! The plant node over UDP: waits for a controller's hello, then runs cycles in lockstep or
//! real time, recording one CSV row per cycle.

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
    /// Listen address. Default 127.0.0.1:0 (loopback, ephemeral port).
    pub listen: SocketAddr,
    /// Protocol settings (cycle, deadline, late limit).
    pub server: ServerSettings,
    /// Lockstep (default) or real time.
    pub pacing: Pacing,
    /// Cycles to run at most (the plant may finish earlier). Default 5000.
    pub max_cycles: u64,
    /// Longest wait for the controller's hello. Default 10 s.
    pub accept_timeout: Duration,
    /// Per-cycle CSV recording (see [`PLANT_RECORD_COLUMNS`]). Default none.
    pub record: Option<PathBuf>,
    /// Recorder flushing.
    pub recorder: RecorderSettings,
}

impl Default for PlantNodeSettings {
    fn default() -> Self {
        Self {
            listen: SocketAddr::from(([127, 0, 0, 1], 0)),
            server: ServerSettings::default(),
            pacing: Pacing::default(),
            max_cycles: 5000,
            accept_timeout: Duration::from_secs(10),
            record: None,
            recorder: RecorderSettings::default(),
        }
    }
}

/// Columns of the plant node's recording: protocol-level facts only (the root package records
/// the physics itself). Axis order [rail, A1..A6, cabin]; rail in m, the others in rad.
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
    /// Real time only: lateness of cycle starts.
    pub jitter: JitterSummary,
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
        let server_settings = st.pacing.server_settings(st.server);
        let mut server = RsiServer::new(server_settings)?;
        let clock = WallClock::new();
        let mut recorder = match &st.record {
            Some(p) => Some(
                CsvRecorder::create(p, &PLANT_RECORD_COLUMNS, st.recorder)
                    .map_err(|cause| record_error(p, "creating the recording", cause))?,
            ),
            None => None,
        };
        // Wait for the hello.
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
        let mut jitter = CycleJitter::with_capacity(if realtime { st.max_cycles } else { 0 });
        let mut overruns = 0;
        let mut stop = None;
        let mut cycles = 0u64;
        let mut row = [0.0f64; PLANT_RECORD_COLUMNS.len()];
        let t0 = clock.now();
        while cycles < st.max_cycles {
            let k = server.next_cycle();
            if realtime {
                let scheduled = t0 + cycle * k as u32;
                clock.sleep_until(scheduled);
                let actual = clock.now();
                jitter.record(scheduled, actual);
                if actual >= scheduled + cycle {
                    overruns += 1;
                }
            }
            let state = plant.state(k);
            let status = plant.status();
            server.send_state(clock.now(), &state, status)?;
            if let Some(t) = server.poll_transmit() {
                self.transport.send(&t)?;
            }
            let outcome = self.wait_for_outcome(&mut server, &clock, &mut stop)?;
            cycles += 1;
            let control = plant.apply(&outcome);
            if let Some(r) = recorder.as_mut() {
                fill_row(&mut row, &outcome, &state.position_actual, status);
                r.row(&row).map_err(|cause| {
                    record_error(
                        st.record.as_deref().unwrap_or(Path::new("")),
                        "writing the recording",
                        cause,
                    )
                })?;
            }
            if control == ServerControl::Finish {
                break;
            }
        }
        // Last state, marked ended, so the controller leaves cleanly.
        let k = server.next_cycle();
        let state = plant.state(k);
        if server
            .send_state(clock.now(), &state, PlantStatus::Ended)
            .is_ok()
        {
            if let Some(t) = server.poll_transmit() {
                self.transport.send(&t)?;
            }
        }
        if let Some(r) = recorder.as_mut() {
            r.flush().map_err(|cause| {
                record_error(
                    st.record.as_deref().unwrap_or(Path::new("")),
                    "writing the recording",
                    cause,
                )
            })?;
        }
        Ok(PlantReport {
            cycles,
            server: server.stats(),
            decode_errors: server.decode_errors(),
            stop,
            jitter: jitter.summary(),
            overruns,
            elapsed: clock.now(),
            peer: server.peer(),
        })
    }

    fn wait_for_outcome(
        &mut self,
        server: &mut RsiServer,
        clock: &WallClock,
        stop: &mut Option<(u64, StopReason)>,
    ) -> Result<CycleOutcome, NodeError> {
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
            let deadline = server.poll_timeout();
            match self.transport.recv_until(clock, deadline)? {
                Some((from, bytes)) => server.handle_datagram(clock.now(), from, bytes),
                None => server.handle_timeout(clock.now()),
            }
        }
    }
}

fn fill_row(row: &mut [f64; 23], o: &CycleOutcome, q: &[f64; AXIS_COUNT], status: PlantStatus) {
    row[0] = o.cycle as f64;
    row[1] = o.ipoc as f64;
    row[2] = f64::from(u8::from(o.fresh));
    row[3] = f64::from(o.consecutive_late);
    row[4] = o.total_late as f64;
    row[5] = f64::from(u8::from(o.stop.is_some()));
    row[6..14].copy_from_slice(q);
    match &o.correction {
        Some(c) => row[14..22].copy_from_slice(&c.position),
        None => row[14..22].fill(f64::NAN),
    }
    row[22] = f64::from(status.code());
}

fn record_error(path: &Path, operation: &'static str, cause: std::io::Error) -> NodeError {
    NodeError::Record {
        path: path.to_path_buf(),
        operation,
        cause,
    }
}
