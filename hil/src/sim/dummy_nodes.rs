//! Small stand-ins for the plant, the controller and the vehicle, for tests, benchmarks and
//! smoke runs of the wiring. Deterministic; not physics.

use crate::reference::Reference;
use crate::rsi::{
    Correction, CycleOutcome, ImuSample, PlantStatus, RobMessage, RobotState, AXIS_COUNT,
};
use crate::runtime::{MotionClient, MotionServer, ReferenceSource, ServerControl};
use std::time::Duration;

/// A plant whose axes follow `start + correction` with a first-order lag (gain 0.5 per cycle).
/// On a stop event it freezes (status [`PlantStatus::Stopping`]) and ignores corrections.
#[derive(Debug, Clone)]
pub struct DummyPlant {
    /// Start position, SI units.
    pub start: [f64; AXIS_COUNT],
    /// Current position.
    pub position: [f64; AXIS_COUNT],
    /// Cycles after which it finishes.
    pub cycles: u64,
    /// Cycles applied.
    pub applied: u64,
    /// Cycles applied with a fresh reply.
    pub fresh: u64,
    /// Whether a stop was commanded.
    pub stopping: bool,
}

impl DummyPlant {
    /// A plant at the paper's neutral position x̂ (Table 1) that finishes after `cycles`.
    pub fn new(cycles: u64) -> Self {
        let start = models::cms::NEUTRAL_POSE;
        Self {
            start,
            position: start,
            cycles,
            applied: 0,
            fresh: 0,
            stopping: false,
        }
    }
}

impl MotionServer for DummyPlant {
    fn state(&mut self, _cycle: u64) -> RobotState {
        RobotState {
            position_actual: self.position,
            position_setpoint: self.position,
            cartesian_actual: [1.0, 0.5, 2.0, 0.0, 0.1, 0.2],
            cartesian_setpoint: [1.0, 0.5, 2.0, 0.0, 0.1, 0.2],
            imu: Some(ImuSample {
                specific_force: [0.0, 0.0, 9.81],
                angular_rate: [0.0; 3],
            }),
        }
    }

    fn status(&self) -> PlantStatus {
        if self.stopping {
            PlantStatus::Stopping
        } else {
            PlantStatus::Running
        }
    }

    fn apply(&mut self, outcome: &CycleOutcome) -> ServerControl {
        self.applied += 1;
        if outcome.fresh {
            self.fresh += 1;
        }
        if outcome.stop.is_some() {
            self.stopping = true;
        }
        if !self.stopping {
            if let Some(c) = &outcome.correction {
                for i in 0..AXIS_COUNT {
                    let target = self.start[i] + c.position[i];
                    self.position[i] += 0.5 * (target - self.position[i]);
                }
            }
        }
        if self.applied >= self.cycles {
            ServerControl::Finish
        } else {
            ServerControl::Continue
        }
    }
}

/// A controller commanding small sines (0.01 rad or m, 0.5 Hz, phase per axis), scaled by
/// `1 + current[0]` of the reference when there is one. Stops replying after
/// `reply_limit` states, if set.
#[derive(Debug, Clone, Default)]
pub struct DummyController {
    /// Stop replying after this many states.
    pub reply_limit: Option<u64>,
    /// States seen.
    pub states: u64,
    /// Sum of the reference times seen, s (to check which references arrived).
    pub reference_time_sum: f64,
}

impl MotionClient for DummyController {
    fn on_state(
        &mut self,
        message: &RobMessage,
        reference: Option<&Reference>,
    ) -> Option<Correction> {
        self.states += 1;
        if self.reply_limit.is_some_and(|n| self.states > n) {
            return None;
        }
        let t = message.ipoc as f64 / 1000.0;
        let scale = 1.0 + reference.map_or(0.0, |r| r.current[0]);
        if let Some(r) = reference {
            self.reference_time_sum += r.time;
        }
        let mut c = Correction::default();
        for (i, p) in c.position.iter_mut().enumerate() {
            *p = 0.01 * scale * (std::f64::consts::TAU * 0.5 * t + i as f64).sin();
        }
        Some(c)
    }
}

/// A vehicle whose reference is a slow sine, with an `horizon`-row prediction.
#[derive(Debug, Clone)]
pub struct DummyVehicle {
    step: Duration,
    steps: u64,
    max_steps: u64,
    horizon: usize,
}

impl DummyVehicle {
    /// A vehicle stepping every `step`, for at most `max_steps`, predicting `horizon` rows.
    pub fn new(step: Duration, max_steps: u64, horizon: usize) -> Self {
        Self {
            step,
            steps: 0,
            max_steps,
            horizon,
        }
    }
}

impl ReferenceSource for DummyVehicle {
    fn step_duration(&self) -> Duration {
        self.step
    }

    fn time(&self) -> f64 {
        self.steps as f64 * self.step.as_secs_f64()
    }

    fn reference(&mut self, out: &mut Reference) {
        let t = self.time();
        let dt = 0.012;
        out.time = t;
        out.dt = dt;
        out.current = [0.1 * t.sin(), 0.0, 9.81, 0.0, 0.0, 0.01 * t.cos()];
        out.prediction.clear();
        for k in 0..self.horizon {
            let tk = t + (k + 1) as f64 * dt;
            out.prediction
                .push([0.1 * tk.sin(), 0.0, 9.81, 0.0, 0.0, 0.01 * tk.cos()]);
        }
    }

    fn advance(&mut self) -> bool {
        if self.steps >= self.max_steps {
            return false;
        }
        self.steps += 1;
        true
    }
}
