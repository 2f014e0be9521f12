//! The motion-cueing controller behind the RSI motion channel ([`hil::runtime::MotionClient`]):
//! the MPMCA (section 3) or the classic washout (appendix A), optionally with a CWA running
//! beside it on the same reference so both can be plotted together (Fig. 14/15).
//!
//! The MPMCA's initial state each cycle is the set-point the plant follows
//! ([`PlantSetpointTracker`]): normally its own previous set-point (position and velocity; the
//! servo tracks it and the measured state arrives a transport delay late, so the plan is
//! continued from the commanded trajectory, as on the real machine), and after a late or
//! missing reply the plant's reported set-point (`ASPos`/`ESPos`) with its rate since the last
//! taken one, so the first segment after late cycles rejoins what the plant really did. The
//! CWA runs on its own integrators (it takes no initial state). The measured positions and the
//! IMU are recorded. Corrections on the wire are relative to the start
//! position of the session (RSI). Units SI; head frame H (x forward, y right, z down).

use std::time::{Duration, Instant};

use controller::washout::Cwa;
use controller::{CycleInput, Mpmca, PlanSource};
use hil::reference::Reference;
use hil::rsi::{Correction, RobMessage};
use hil::runtime::MotionClient;
use models::cms::{AxisVector, Cms, OutputVector, N_AXES};

use super::plant_setpoint_tracker::{PlantSetpointTracker, SetpointState};
use crate::run_folder::CycleRecord;

/// The controller that drives the plant.
pub enum CueingController {
    /// The model predictive motion cueing algorithm; `budget` limits each solve's wall time
    /// (`None` in lockstep, so runs are reproducible).
    Mpmca {
        /// The controller.
        mpmca: Box<Mpmca<Cms>>,
        /// Wall-time budget of one solve.
        budget: Option<Duration>,
    },
    /// The classic washout algorithm.
    Cwa(Box<Cwa>),
}

/// Where each cycle's record goes (a CSV writer, a vector, a progress bar...).
pub type RecordSink = Box<dyn FnMut(&CycleRecord) + Send>;

/// The controller node's logic.
pub struct CueingClient {
    controller: CueingController,
    shadow: Option<Cwa>,
    cycle_s: f64,
    start: Option<AxisVector>,
    setpoint: PlantSetpointTracker,
    prediction: Vec<OutputVector>,
    clock: InstantClock,
    cycles: u64,
    deadline_misses: u64,
    sink: RecordSink,
    error: Option<String>,
    /// Fault injection: from this answered cycle on, the MPMCA is handed one prediction sample
    /// too few (see [`CueingClient::with_reference_length_fault`]).
    reference_length_fault_from: Option<u64>,
}

/// The wall clock the controller's time budget and solve-time report use (the one the
/// sessions and `cuebench bench mpc` give the controller), counted from its creation.
pub struct InstantClock(Instant);

impl InstantClock {
    /// A clock whose zero is now.
    pub fn started_now() -> Self {
        Self(Instant::now())
    }
}

impl controller::Clock for InstantClock {
    fn now(&self) -> Duration {
        self.0.elapsed()
    }
}

impl CueingClient {
    /// A client for cycles of `cycle_s` seconds with a prediction of `horizon` samples;
    /// `shadow` is a CWA stepped beside on the same reference (recorded, never sent).
    pub fn new(
        controller: CueingController,
        shadow: Option<Cwa>,
        cycle_s: f64,
        horizon: usize,
        sink: RecordSink,
    ) -> Self {
        Self {
            controller,
            shadow,
            cycle_s,
            start: None,
            setpoint: PlantSetpointTracker::new(cycle_s),
            prediction: vec![OutputVector::zeros(); horizon],
            clock: InstantClock::started_now(),
            cycles: 0,
            deadline_misses: 0,
            sink,
            error: None,
            reference_length_fault_from: None,
        }
    }

    /// Fault injection for tests of error reporting: from answered cycle `from` on, the MPMCA
    /// is handed a prediction one sample shorter than its horizon, so [`Mpmca::step`] returns
    /// its wiring error ([`controller::InputError::ReferenceLength`]) exactly as for a horizon
    /// mismatch, and the cycle goes unanswered. No effect on the CWA.
    pub fn with_reference_length_fault(mut self, from: u64) -> Self {
        self.reference_length_fault_from = Some(from);
        self
    }

    /// Real time only (an MPMCA with a budget): solve the problem at rest at `start`
    /// [`WARM_UP_SOLVES`] times before the session, so the first cycle's budgeted solve starts
    /// warm ([`Mpmca::warm_up`]). Nothing is recorded and nothing is sent. Lockstep
    /// controllers and the CWA are left as they are.
    pub fn warm_up(&mut self, start: AxisVector) -> Result<(), String> {
        if let CueingController::Mpmca {
            mpmca,
            budget: Some(_),
        } = &mut self.controller
        {
            let rest = OutputVector::from_column_slice(&REST_REFERENCE);
            mpmca
                .warm_up(start, rest, WARM_UP_SOLVES, &self.clock)
                .map_err(|e| format!("MPMCA warm-up: {e}"))?;
        }
        Ok(())
    }

    /// Cycles answered so far.
    pub fn cycles(&self) -> u64 {
        self.cycles
    }

    /// The first controller error, in words with its cycle, if one occurred (from that cycle
    /// on the client records nothing and asks the plant for a controlled stop).
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }
}

impl CueingClient {
    /// The reply of a cycle the controller could not compute (after its error, every cycle):
    /// the set-point the plant follows, continued at its velocity without acceleration (what
    /// the plant itself does on a missing command, so the motion stays smooth), sent with a
    /// stop request ([`MotionClient::requests_stop`]). The plant brakes to rest under its own
    /// control and ends the session at once, in lockstep too, instead of waiting a
    /// [`crate::session::LOCKSTEP_PATIENCE`] for each missing reply.
    fn stop_reply(&mut self, from: &SetpointState, start: &AxisVector) -> Correction {
        let position = from.position + from.velocity * self.cycle_s;
        self.setpoint.sent(SetpointState {
            position,
            velocity: from.velocity,
        });
        Correction {
            position: std::array::from_fn(|i| position[i] - start[i]),
            velocity: Some(std::array::from_fn(|i| from.velocity[i])),
            acceleration: Some([0.0; N_AXES]),
        }
    }
}

/// Solves of [`CueingClient::warm_up`] (and of `bench mpc`'s): the first converges from the
/// cold plan, the next ones from a warm start, as the session's first cycle will.
pub const WARM_UP_SOLVES: usize = 3;

/// The reference at rest, ŷ = [0, 0, g, 0, 0, 0] (m/s², rad/s, head frame H): what the
/// warm-up solves track.
pub const REST_REFERENCE: [f64; 6] = [0.0, 0.0, models::helicopter::GRAVITY, 0.0, 0.0, 0.0];

impl MotionClient for CueingClient {
    fn on_state(
        &mut self,
        message: &RobMessage,
        reference: Option<&Reference>,
    ) -> Option<Correction> {
        let measured = AxisVector::from_column_slice(&message.state.position_actual);
        let start = *self.start.get_or_insert(measured);
        let (plant_setpoint, _) = self.setpoint.on_state(message);
        let current = reference.map_or(REST_REFERENCE, |r| r.current);
        // The prediction: the sent samples, held at the last one (or at the current value)
        // where the vehicle sent fewer than the controller's horizon.
        let mut last = OutputVector::from_column_slice(&current);
        for (k, p) in self.prediction.iter_mut().enumerate() {
            if let Some(s) = reference.and_then(|r| r.prediction.get(k)) {
                last = OutputVector::from_column_slice(s);
            }
            *p = last;
        }
        let mut record = CycleRecord::empty(self.cycles as f64 * self.cycle_s);
        record.reference = current;
        record.prediction_first = reference
            .and_then(|r| r.prediction.first().copied())
            .unwrap_or([f64::NAN; 6]);
        if let Some(imu) = message.state.imu {
            record.measured[..3].copy_from_slice(&imu.specific_force);
            record.measured[3..].copy_from_slice(&imu.angular_rate);
        }
        record.position_measured = message.state.position_actual;
        record.late_count = message.delay;
        let step = match &mut self.controller {
            CueingController::Mpmca { mpmca, budget } => {
                let faulty = self
                    .reference_length_fault_from
                    .is_some_and(|from| self.cycles >= from);
                let samples = self.prediction.len() - usize::from(faulty);
                let input = CycleInput {
                    position: plant_setpoint.position,
                    velocity: plant_setpoint.velocity,
                    reference: OutputVector::from_column_slice(&current),
                    reference_prediction: &self.prediction[..samples],
                };
                match mpmca.step(&input, &self.clock, *budget) {
                    Ok(out) => {
                        // y^e as the controller expects the IMU to measure it: through the
                        // OM when the OM is in the prediction model (eq. (13)–(15)), the
                        // kinematic output itself when it is excluded (identity pass-through).
                        record
                            .expected
                            .copy_from_slice(out.output_expected_om[0].as_slice());
                        // The solve's status when it is the plan applied, else the plan's
                        // source (docs/recordings.md).
                        record.solver_status = match out.source {
                            PlanSource::Solved => out.report.status.name(),
                            other => other.name(),
                        };
                        record.solver_time = out.report.solve_time.as_secs_f64();
                        if out.cycle_time.as_secs_f64() > self.cycle_s {
                            self.deadline_misses += 1;
                        }
                        let s = &out.setpoint;
                        Some((s.position, s.velocity, s.acceleration))
                    }
                    // A wiring error (prediction length): keep the reason for the session's
                    // report (`SessionResult::controller_error`, `cuebench run`'s summary and
                    // exit status, `cuebench mpmca`'s exit status) and ask for a stop below.
                    Err(e) => {
                        let cycle = self.cycles;
                        self.error
                            .get_or_insert_with(|| format!("MPMCA at cycle {cycle}: {e}"));
                        None
                    }
                }
            }
            CueingController::Cwa(cwa) => {
                let t0 = Instant::now();
                let step = cwa.step(&current);
                record.solver_time = t0.elapsed().as_secs_f64();
                record.solver_status = "cwa";
                record.expected.copy_from_slice(step.expected.as_slice());
                let s = step.setpoint;
                let a = |v: &AxisVector| {
                    let mut o = [0.0; N_AXES];
                    o.copy_from_slice(v.as_slice());
                    o
                };
                Some((a(&s.position), a(&s.velocity), a(&s.acceleration)))
            }
        };
        let Some((position, velocity, acceleration)) = step else {
            // Nothing recorded: the records end at the error.
            return Some(self.stop_reply(&plant_setpoint, &start));
        };
        if let Some(shadow) = &mut self.shadow {
            let step = shadow.step(&current);
            record
                .washout_expected
                .copy_from_slice(step.expected.as_slice());
        }
        self.setpoint.sent(SetpointState {
            position: AxisVector::from_column_slice(&position),
            velocity: AxisVector::from_column_slice(&velocity),
        });
        record.position_setpoint = position;
        record.velocity_setpoint = velocity;
        record.acceleration_setpoint = acceleration;
        record.deadline_misses = self.deadline_misses;
        (self.sink)(&record);
        self.cycles += 1;
        let mut relative = [0.0; N_AXES];
        for (i, r) in relative.iter_mut().enumerate() {
            *r = position[i] - start[i];
        }
        Some(Correction {
            position: relative,
            velocity: Some(velocity),
            acceleration: Some(acceleration),
        })
    }

    /// After a controller error every reply asks for a controlled stop.
    fn requests_stop(&self) -> bool {
        self.error.is_some()
    }
}
