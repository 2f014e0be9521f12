//! The vehicle node's simulation: the helicopter at the vehicle step (6 ms) driven by a pilot
//! source, or a direct excitation; once per control cycle (12 ms) it produces the reference ŷ
//! and the prediction ŷp (N × 6) for the reference channel.

use models::helicopter::{
    default_model, head_reference, ControlInputs, HelicopterState, HelicopterStepper,
    HelicopterStepperSettings,
};
use models::pilot::PilotParameters;
use models::prediction::{ExponentialDecayPrediction, PilotModelPrediction};

use super::excitation::{Excitation, SumOfSines};
use super::recorded_inputs::RecordedInputs;
use super::stick_mapping::StickMapping;
use super::stick_source::StickSource;
use super::synthetic_pilot::SyntheticPilot;
use super::vehicle_error::VehicleError;
use super::vehicle_settings::{VehicleSettings, VehicleSource};
use crate::scenario::{PredictionMethod, PredictionSettings, Scenario};

/// What the vehicle sends on the reference channel once per control cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceFrame {
    /// Time of the cycle, s from the start.
    pub time: f64,
    /// The reference ŷ(t) = [fx, fy, fz, ωx, ωy, ωz] at the pilot head (H; m/s², rad/s).
    pub reference: [f64; 6],
    /// The prediction ŷp: row i at t + i·`prediction_dt`; row 0 is the current value.
    pub prediction: Vec<[f64; 6]>,
    /// Spacing of the prediction rows, s.
    pub prediction_dt: f64,
    /// Helicopter body velocity [u, v, w], m/s (NaN for an excitation source).
    pub helicopter_velocity: [f64; 3],
    /// Control inputs [δr, δp, δψ, δc] the helicopter receives now (NaN for an excitation).
    pub applied_inputs: [f64; 4],
}

enum Drive {
    Synthetic(Box<SyntheticPilot>),
    Recorded(RecordedInputs),
    Stick(Box<dyn StickSource>, Box<StickMapping>),
}

struct HelicopterSim {
    stepper: HelicopterStepper,
    state: HelicopterState,
    previous: ControlInputs,
    drive: Drive,
}

enum Source {
    Helicopter(Box<HelicopterSim>),
    Excitation(Excitation),
}

enum Predictor {
    Pmp(Box<PilotModelPrediction>),
    Edp(ExponentialDecayPrediction),
    Preview,
}

/// The vehicle: source, predictor and the preallocated frame.
pub struct Vehicle {
    dt: f64,
    steps_per_cycle: u64,
    step: u64,
    source: Source,
    predictor: Predictor,
    frame: ReferenceFrame,
    applied_log: Vec<ControlInputs>,
    /// ŷ at every vehicle step (helicopter sources; empty for an excitation).
    reference_log: Vec<[f64; 6]>,
    /// The motion the pilot feels, y^m (H; m/s², rad/s), held until the next [`Vehicle::feel`];
    /// at rest until the first.
    felt: [f64; 6],
}

impl Vehicle {
    /// Builds the vehicle of a scenario (reads the recorded-input file if it has one; a
    /// relative path is relative to the working directory) or opens its gamepad.
    pub fn from_scenario(s: &Scenario) -> Result<Vehicle, VehicleError> {
        let recorded = match s.vehicle.source {
            VehicleSource::Recorded => {
                let r = RecordedInputs::read(
                    std::path::Path::new(&s.vehicle.recorded.file),
                    s.vehicle.dt,
                )?;
                if r.duration() + 1e-9 < s.duration {
                    return Err(VehicleError::Invalid(format!(
                        "{}: covers {} s, the scenario lasts {} s",
                        s.vehicle.recorded.file,
                        r.duration(),
                        s.duration
                    )));
                }
                Some(r)
            }
            _ => None,
        };
        if s.vehicle.source == VehicleSource::Gamepad {
            return Self::with_stick(
                &s.vehicle,
                &s.prediction,
                open_gamepad(&s.vehicle)?,
                s.duration,
            );
        }
        Self::new(&s.vehicle, &s.prediction, recorded, s.duration)
    }

    /// Builds a vehicle from its settings; `recorded` is required for a recorded source;
    /// `duration` (s) sizes the input log once.
    pub fn new(
        vehicle: &VehicleSettings,
        prediction: &PredictionSettings,
        recorded: Option<RecordedInputs>,
        duration: f64,
    ) -> Result<Vehicle, VehicleError> {
        Self::build(vehicle, prediction, recorded, None, duration)
    }

    /// Builds a gamepad-source vehicle flown through `stick` (polled once per vehicle step and
    /// mapped by `vehicle.gamepad`); `duration` (s) sizes the input log once.
    pub fn with_stick(
        vehicle: &VehicleSettings,
        prediction: &PredictionSettings,
        stick: Box<dyn StickSource>,
        duration: f64,
    ) -> Result<Vehicle, VehicleError> {
        Self::build(vehicle, prediction, None, Some(stick), duration)
    }

    fn build(
        vehicle: &VehicleSettings,
        prediction: &PredictionSettings,
        recorded: Option<RecordedInputs>,
        stick: Option<Box<dyn StickSource>>,
        duration: f64,
    ) -> Result<Vehicle, VehicleError> {
        let dt = vehicle.dt;
        let ratio = prediction.dt / dt;
        if !(ratio.round() >= 1.0 && (ratio - ratio.round()).abs() < 1e-9) {
            return Err(VehicleError::Invalid(format!(
                "prediction.dt = {} s is not a multiple of vehicle.dt = {dt} s",
                prediction.dt
            )));
        }
        let model = default_model().map_err(|e| VehicleError::Invalid(e.to_string()))?;
        let source = match vehicle.source {
            VehicleSource::Synthetic | VehicleSource::Recorded | VehicleSource::Gamepad => {
                let stepper = HelicopterStepper::new(&model, &HelicopterStepperSettings { dt })
                    .map_err(|e| VehicleError::Invalid(format!("helicopter model: {e}")))?;
                let drive = match (vehicle.source, recorded, stick) {
                    (VehicleSource::Recorded, Some(r), _) => Drive::Recorded(r),
                    (VehicleSource::Recorded, None, _) => {
                        return Err(VehicleError::Invalid(
                            "a recorded source needs its recorded inputs".into(),
                        ))
                    }
                    (VehicleSource::Gamepad, _, Some(stick)) => Drive::Stick(
                        stick,
                        Box::new(
                            StickMapping::new(&vehicle.gamepad).map_err(VehicleError::Invalid)?,
                        ),
                    ),
                    (VehicleSource::Gamepad, _, None) => {
                        return Err(VehicleError::Invalid(
                            "a gamepad source needs its stick (Vehicle::with_stick)".into(),
                        ))
                    }
                    _ => Drive::Synthetic(Box::new(SyntheticPilot::new(
                        &vehicle.synthetic,
                        dt,
                        vehicle.seed,
                    )?)),
                };
                Source::Helicopter(Box::new(HelicopterSim {
                    state: stepper.trim_state(),
                    stepper,
                    previous: ControlInputs::default(),
                    drive,
                }))
            }
            VehicleSource::Doublet => {
                Source::Excitation(Excitation::Doublet(vehicle.doublet.clone()))
            }
            VehicleSource::SumOfSines => Source::Excitation(Excitation::SumOfSines(
                SumOfSines::new(&vehicle.sum_of_sines, vehicle.seed),
            )),
        };
        let predictor = match prediction.method {
            PredictionMethod::Pmp => Predictor::Pmp(Box::new(
                PilotModelPrediction::new(
                    &model,
                    &PilotParameters::default(),
                    &prediction.pmp,
                    prediction.dt,
                )
                .map_err(|e| VehicleError::Invalid(e.to_string()))?,
            )),
            PredictionMethod::Edp => {
                Predictor::Edp(ExponentialDecayPrediction::new(prediction.edp.alpha))
            }
            PredictionMethod::Preview => Predictor::Preview,
        };
        if matches!(predictor, Predictor::Pmp(_)) && matches!(source, Source::Excitation(_)) {
            return Err(VehicleError::Invalid(
                "the pilot-model prediction needs a helicopter source".into(),
            ));
        }
        if matches!(predictor, Predictor::Preview) && matches!(source, Source::Helicopter(_)) {
            return Err(VehicleError::Invalid(
                "the preview prediction needs an excitation source".into(),
            ));
        }
        // `as u64` saturates; the log grows past the pre-allocation as the flight goes on.
        let steps = ((duration / dt).ceil().max(0.0) as u64).saturating_add(1);
        Ok(Vehicle {
            dt,
            steps_per_cycle: ratio.round() as u64,
            step: 0,
            source,
            predictor,
            frame: ReferenceFrame {
                time: 0.0,
                reference: [f64::NAN; 6],
                prediction: vec![[f64::NAN; 6]; prediction.horizon_steps],
                prediction_dt: prediction.dt,
                helicopter_velocity: [f64::NAN; 3],
                applied_inputs: [f64::NAN; 4],
            },
            applied_log: Vec::with_capacity(hil::preallocation::preallocation(steps)),
            reference_log: Vec::with_capacity(hil::preallocation::preallocation(steps)),
            felt: super::excitation::REST,
        })
    }

    /// Vehicle step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The control inputs applied at every vehicle step so far (empty for an excitation); the
    /// recorded-input format of a synthetic flight (replaying it reproduces the flight).
    pub fn applied_log(&self) -> &[ControlInputs] {
        &self.applied_log
    }

    /// The reference ŷ = [fx, fy, fz, ωx, ωy, ωz] (H; m/s², rad/s) at every vehicle step so
    /// far, y(x_k, δ_k) of step k (eq. (6)) as the frame of a cycle carries it at the cycle's
    /// first step; empty for an excitation. What eq. (27)/(28) sum over at the paper's ts.
    pub fn reference_log(&self) -> &[[f64; 6]] {
        &self.reference_log
    }

    /// Whether the pilot flies on the felt motion (a synthetic pilot with motion perception
    /// or biodynamic feedthrough): then the caller hands it the cabin's motion with
    /// [`Self::feel`] before every cycle.
    pub fn feels_motion(&self) -> bool {
        match &self.source {
            Source::Helicopter(h) => matches!(&h.drive, Drive::Synthetic(p) if p.feels_motion()),
            Source::Excitation(_) => false,
        }
    }

    /// The motion the pilot feels from now on: the cabin's measured y^m = [fx, fy, fz, ωx, ωy,
    /// ωz] (head frame H, m/s², rad/s), held over the vehicle steps until the next call. A
    /// non-finite sample is ignored (the last finite one is held).
    pub fn feel(&mut self, measured: [f64; 6]) {
        if measured.iter().all(|v| v.is_finite()) {
            self.felt = measured;
        }
    }

    /// Advances one control cycle: produces the frame at the current time (reference and
    /// prediction), then steps the simulation to the next cycle. Allocation-free (the input
    /// log was sized for the scenario's duration).
    pub fn next_cycle(&mut self) -> &ReferenceFrame {
        let t = self.step as f64 * self.dt;
        self.frame.time = t;
        for sub in 0..self.steps_per_cycle {
            let k = self.step;
            let first = sub == 0;
            match &mut self.source {
                Source::Helicopter(h) => {
                    let observed = h.stepper.outputs(&h.state, &h.previous);
                    let applied = match &mut h.drive {
                        Drive::Synthetic(p) => p.step(&observed, &self.felt).applied,
                        Drive::Recorded(r) => {
                            let i = (k as usize).min(r.inputs.len() - 1);
                            r.inputs[i]
                        }
                        Drive::Stick(stick, mapping) => {
                            mapping.map(&stick.poll().unwrap_or([f64::NAN; 4]))
                        }
                    };
                    let now = h.stepper.outputs(&h.state, &applied);
                    let reference = head_reference(&now);
                    self.reference_log.push(reference);
                    if first {
                        self.frame.reference = reference;
                        self.frame.helicopter_velocity = [now.u, now.v, now.w];
                        self.frame.applied_inputs = applied.to_array();
                        match &mut self.predictor {
                            Predictor::Pmp(p) => {
                                p.observe(&observed);
                                p.predict(&h.state, &applied, &mut self.frame.prediction);
                            }
                            Predictor::Edp(e) => e.predict_into(
                                &self.frame.reference,
                                self.frame.prediction_dt,
                                &mut self.frame.prediction,
                            ),
                            Predictor::Preview => {}
                        }
                    }
                    h.stepper.step(&mut h.state, &applied);
                    h.previous = applied;
                    self.applied_log.push(applied);
                }
                Source::Excitation(e) => {
                    if first {
                        self.frame.reference = e.value(t);
                        match &self.predictor {
                            Predictor::Edp(p) => p.predict_into(
                                &self.frame.reference,
                                self.frame.prediction_dt,
                                &mut self.frame.prediction,
                            ),
                            _ => {
                                let dtp = self.frame.prediction_dt;
                                for (i, row) in self.frame.prediction.iter_mut().enumerate() {
                                    *row = e.value(t + i as f64 * dtp);
                                }
                            }
                        }
                    }
                }
            }
            self.step += 1;
        }
        &self.frame
    }
}

/// Opens the scenario's gamepad (cargo feature `gamepad`).
#[cfg(feature = "gamepad")]
fn open_gamepad(v: &VehicleSettings) -> Result<Box<dyn StickSource>, VehicleError> {
    Ok(Box::new(super::gilrs_stick::GilrsStick::open(
        v.gamepad.device,
    )?))
}

/// Without the `gamepad` feature there is no device to open.
#[cfg(not(feature = "gamepad"))]
fn open_gamepad(_: &VehicleSettings) -> Result<Box<dyn StickSource>, VehicleError> {
    Err(VehicleError::Invalid(
        "vehicle.source = \"gamepad\" needs the gamepad feature: build with \
         `cargo run --release --features gamepad -- run --scenario hover-gamepad --realtime`"
            .into(),
    ))
}
