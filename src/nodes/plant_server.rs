//! The CMS emulator behind the RSI motion channel ([`hil::runtime::MotionServer`]).
//!
//! Corrections on the wire are relative to the start position of the session (RSI's
//! convention); this adapter adds them to the pose the plant started in. Units: SI, axis order
//! [rail, A1..A6, cabin].
//!
//! The state's set-points (`ASPos`/`ESPos`) are the set-point the emulator follows after the
//! previous cycle ([`Plant::position_setpoint`], absolute axis positions): the last accepted
//! command, or its constant-velocity extrapolation after a late cycle. With `Delay D` they
//! tell the controller where the plant really is when its own set-point was not taken.
//! `RIst`/`RSol` carry the flange pose at the measured and the set-point positions
//! ([`FlangePose`], from the kinematic model), as a KRC reports them.

use hil::rsi::{CycleOutcome, ImuSample, PlantStatus as WireStatus, RobotState};
use hil::runtime::{MotionServer, ServerControl};
use models::cms::AxisVector;
use plant::{AxisCommand, CycleReport, Plant, PlantStatus, RunSummary};

use super::felt_motion::FeltMotion;
use super::flange_pose::FlangePose;

/// The plant, its start pose and its newest report.
pub struct PlantServer {
    plant: Plant,
    start: AxisVector,
    /// Cycle period, s (`[plant] step_s × cycle_steps`).
    cycle_s: f64,
    /// The position the plant was last told to hold and the cycle from whose start it held
    /// it: the start pose from cycle 0, then each fresh command from the cycle after it.
    last_command: (u64, AxisVector),
    flange: Option<FlangePose>,
    last: Option<CycleReport>,
    /// Rows of every cycle, when asked for (`keep_reports`).
    reports: Option<Vec<CycleReport>>,
    /// Where each cycle's measured y^m goes for a pilot in the emulated cabin, if anywhere.
    felt_motion: Option<FeltMotion>,
    /// Sees every report as it is made (the live view).
    report_tap: Option<ReportTap>,
}

/// Called with every cycle's report, on the plant's thread (must not block).
pub type ReportTap = Box<dyn FnMut(&CycleReport) + Send>;

/// Whether the adapter keeps every [`CycleReport`] (for the run folder) or only the newest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReportRetention {
    /// Only the newest report.
    Newest,
    /// Every report, in cycle order.
    All,
}

impl PlantServer {
    /// Wraps `plant`; the session's start position is the plant's current position.
    pub fn new(plant: Plant, retention: ReportRetention) -> Self {
        let start = plant.position();
        let flange = FlangePose::new(plant.cms());
        let cycle_s = plant.config().cycle_s();
        Self {
            plant,
            start,
            cycle_s,
            last_command: (0, start),
            flange,
            last: None,
            reports: match retention {
                ReportRetention::Newest => None,
                ReportRetention::All => Some(Vec::new()),
            },
            felt_motion: None,
            report_tap: None,
        }
    }

    /// Publishes every cycle's measured y^m (the IMU's f^m, ω^m) to `felt`, for the emulated
    /// pilot who sits in the emulated cabin (see [`FeltMotion`]).
    pub fn with_felt_motion(mut self, felt: FeltMotion) -> Self {
        self.felt_motion = Some(felt);
        self
    }

    /// Hands every later report to `tap` as well (e.g. `foxglove::LiveTap::report`).
    pub fn set_report_tap(&mut self, tap: ReportTap) {
        self.report_tap = Some(tap);
    }

    /// The plant (for its summary and mount report after a run).
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The plant's run summary (extremes, minimum clearance, stop).
    pub fn summary(&self) -> &RunSummary {
        self.plant.summary()
    }

    /// The report of the newest cycle (`None` before the first).
    pub fn last_report(&self) -> Option<&CycleReport> {
        self.last.as_ref()
    }

    /// Every cycle's report, if kept.
    pub fn take_reports(&mut self) -> Vec<CycleReport> {
        self.reports.take().unwrap_or_default()
    }
}

impl MotionServer for PlantServer {
    fn state(&mut self, _cycle: u64) -> RobotState {
        let mut state = RobotState::default();
        let (position, imu) = match &self.last {
            Some(r) => (
                r.position_measured,
                Some(ImuSample {
                    specific_force: [
                        r.output_measured[0],
                        r.output_measured[1],
                        r.output_measured[2],
                    ],
                    angular_rate: [
                        r.output_measured[3],
                        r.output_measured[4],
                        r.output_measured[5],
                    ],
                }),
            ),
            None => (self.plant.position(), None),
        };
        let setpoint = self.plant.position_setpoint();
        state.position_actual.copy_from_slice(position.as_slice());
        state.position_setpoint.copy_from_slice(setpoint.as_slice());
        if let Some(f) = &mut self.flange {
            state.cartesian_actual = f.pose(&position);
            state.cartesian_setpoint = f.pose(&setpoint);
        }
        state.imu = imu.or(Some(ImuSample {
            specific_force: [0.0, 0.0, models::helicopter::GRAVITY],
            angular_rate: [0.0; 3],
        }));
        state
    }

    fn status(&self) -> WireStatus {
        match self.plant.status() {
            PlantStatus::Running => WireStatus::Running,
            PlantStatus::Stopping | PlantStatus::Stopped => WireStatus::Stopping,
        }
    }

    fn apply(&mut self, outcome: &CycleOutcome) -> ServerControl {
        if outcome.stop.is_some() {
            self.plant.request_stop();
        }
        // A late cycle (no fresh reply) is a missing command for the plant: it continues the
        // last set-point at constant velocity and stops after its configured count.
        let fresh = outcome.correction.filter(|_| outcome.fresh);
        let command = fresh.map(|c| {
            let mut position = self.start;
            for (i, p) in position.iter_mut().enumerate() {
                *p += c.position[i];
            }
            // A client without `Vel` (the ROS drivers stream positions only): the rate is the
            // backward difference to its previous fresh command, as a robot controller
            // interpolates a position stream; zero velocity at every knot would need
            // 6·Δ/T² of acceleration per segment (2.3 rad/s² at only 0.26 °/s).
            let (since, previous) = self.last_command;
            let velocity = match c.velocity {
                Some(v) => AxisVector::from_column_slice(&v),
                None if outcome.cycle + 1 > since => {
                    let elapsed = (outcome.cycle + 1 - since) as f64 * self.cycle_s;
                    (position - previous) / elapsed
                }
                None => AxisVector::zeros(),
            };
            self.last_command = (outcome.cycle + 1, position);
            AxisCommand { position, velocity }
        });
        let report = self.plant.cycle(command.as_ref());
        if let Some(tap) = &mut self.report_tap {
            tap(&report);
        }
        if let Some(all) = &mut self.reports {
            all.push(report.clone());
        }
        if let Some(felt) = &self.felt_motion {
            let m = &report.output_measured;
            felt.publish(std::array::from_fn(|i| m[i]));
        }
        let stopped = report.status == PlantStatus::Stopped;
        self.last = Some(report);
        if stopped {
            ServerControl::Finish
        } else {
            ServerControl::Continue
        }
    }
}
