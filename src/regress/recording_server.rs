//! The emulator behind the motion channel with a per-cycle plant recording (hil's
//! [`CsvRecorder`], flushed every row, as the plant node records) and the session's end: it
//! finishes after the scenario's cycles unless a controlled stop is under way, which always
//! runs to rest (a guard ends it after `hard_limit` cycles).

use std::path::Path;

use hil::recorder::{Column, CsvRecorder, RecorderSettings};
use hil::rsi::{CycleOutcome, PlantStatus as WireStatus, RobotState};
use hil::runtime::{MotionServer, ServerControl};
use plant::PlantStatus;

use crate::nodes::PlantServer;

/// Columns of the fault harness's plant recording. Axis order [rail, A1..A6, cabin].
pub const FAULT_RECORD_COLUMNS: [Column; 23] = {
    const fn c(name: &'static str, unit: &'static str) -> Column {
        Column { name, unit }
    }
    [
        c("cycle", "1"),
        c("time", "s"),
        c("reply_fresh", "1"),
        c("late_consecutive", "1"),
        c("late_total", "1"),
        c("missing_cycles", "1"),
        c("status", "1"),
        c("position_measured_0", "m"),
        c("position_measured_1", "rad"),
        c("position_measured_2", "rad"),
        c("position_measured_3", "rad"),
        c("position_measured_4", "rad"),
        c("position_measured_5", "rad"),
        c("position_measured_6", "rad"),
        c("position_measured_7", "rad"),
        c("velocity_measured_0", "m/s"),
        c("velocity_measured_1", "rad/s"),
        c("velocity_measured_2", "rad/s"),
        c("velocity_measured_3", "rad/s"),
        c("velocity_measured_4", "rad/s"),
        c("velocity_measured_5", "rad/s"),
        c("velocity_measured_6", "rad/s"),
        c("velocity_measured_7", "rad/s"),
    ]
};

/// Progress callback: called with the number of cycles just done (shared across threads).
pub type Tick = std::sync::Arc<dyn Fn(u64) + Send + Sync>;

/// The wrapper.
pub struct RecordingServer<'a> {
    server: &'a mut PlantServer,
    recorder: CsvRecorder,
    cycles: u64,
    hard_limit: u64,
    applied: u64,
    write_error: Option<std::io::Error>,
    tick: Tick,
}

impl<'a> RecordingServer<'a> {
    /// Records into `path`; the session has `cycles` cycles.
    pub fn create(
        server: &'a mut PlantServer,
        path: &Path,
        cycles: u64,
        hard_limit: u64,
        tick: Tick,
    ) -> std::io::Result<Self> {
        let recorder = CsvRecorder::create(
            path,
            &FAULT_RECORD_COLUMNS,
            RecorderSettings { flush_every: 1 },
        )?;
        Ok(Self {
            server,
            recorder,
            cycles,
            hard_limit,
            applied: 0,
            write_error: None,
            tick,
        })
    }

    /// Flushes the recording; the first write error of the run, if any.
    pub fn finish(mut self) -> std::io::Result<u64> {
        if let Some(e) = self.write_error.take() {
            return Err(e);
        }
        self.recorder.flush()?;
        Ok(self.recorder.rows())
    }
}

impl MotionServer for RecordingServer<'_> {
    fn state(&mut self, cycle: u64) -> RobotState {
        self.server.state(cycle)
    }

    fn status(&self) -> WireStatus {
        self.server.status()
    }

    fn apply(&mut self, outcome: &CycleOutcome) -> ServerControl {
        let control = self.server.apply(outcome);
        self.applied += 1;
        (self.tick)(1);
        if let Some(r) = self.server.last_report() {
            let mut row = [0.0; FAULT_RECORD_COLUMNS.len()];
            row[0] = r.cycle as f64;
            row[1] = r.time_s;
            row[2] = f64::from(u8::from(outcome.fresh));
            row[3] = f64::from(outcome.consecutive_late);
            row[4] = outcome.total_late as f64;
            row[5] = f64::from(r.missing_cycles);
            row[6] = match r.status {
                PlantStatus::Running => 0.0,
                PlantStatus::Stopping => 1.0,
                PlantStatus::Stopped => 2.0,
            };
            row[7..15].copy_from_slice(r.position_measured.as_slice());
            row[15..23].copy_from_slice(r.velocity_measured.as_slice());
            if let Err(e) = self.recorder.row(&row) {
                self.write_error.get_or_insert(e);
            }
        }
        let stopping = self
            .server
            .last_report()
            .is_some_and(|r| r.status == PlantStatus::Stopping);
        if control == ServerControl::Finish
            || self.applied >= self.hard_limit
            || (self.applied >= self.cycles && !stopping)
        {
            ServerControl::Finish
        } else {
            ServerControl::Continue
        }
    }
}
