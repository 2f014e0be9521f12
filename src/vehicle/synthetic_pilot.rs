//! The synthetic pilot: a stand-in for a human (DESIGN.md section 8), the pilot model with
//! perturbed parameters, coloured remnant noise and input-equivalent gust disturbances.

use models::helicopter::{ControlInputs, HelicopterOutputs};
use models::pilot::{
    AttitudeLoopParameters, BiodynamicFeedthrough, BiodynamicFeedthroughState,
    LoopAnalysisSettings, MotionPerception, MotionPerceptionState, PilotLoop, PilotModel,
    PilotParameters, PilotSettings, PilotState,
};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use super::coloured_noise::ColouredNoise;
use super::vehicle_error::VehicleError;
use super::vehicle_settings::SyntheticPilotSettings;

/// Draws before giving up on finding a perturbed pilot that keeps every loop stable.
const MAX_DRAWS: usize = 200;

/// A synthetic pilot flying at the vehicle step.
#[derive(Debug)]
pub struct SyntheticPilot {
    model: PilotModel,
    state: PilotState,
    parameters: PilotParameters,
    remnant: [ColouredNoise; 4],
    disturbance: [ColouredNoise; 4],
    /// Vestibular channels on the felt motion, when on.
    perception: Option<(MotionPerception, MotionPerceptionState)>,
    /// Biodynamic feedthrough into the cyclic, when on.
    feedthrough: Option<(BiodynamicFeedthrough, BiodynamicFeedthroughState)>,
}

/// One step of the synthetic pilot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PilotCommand {
    /// The pilot's control inputs δ (model output plus remnant).
    pub pilot: ControlInputs,
    /// What the helicopter receives: δ plus the gust disturbance.
    pub applied: ControlInputs,
}

fn perturb_attitude(p: &mut AttitudeLoopParameters, f: &mut impl FnMut() -> f64) {
    for v in [
        &mut p.velocity_gain,
        &mut p.velocity_lead,
        &mut p.velocity_lag,
        &mut p.attitude_gain,
        &mut p.attitude_lead_1,
        &mut p.attitude_lead_2,
        &mut p.attitude_delay,
        &mut p.feedforward_gain,
        &mut p.feedforward_lag,
        &mut p.feedforward_delay,
    ] {
        *v *= f();
    }
}

/// Table 4 with every gain, time constant, delay and neuromuscular parameter multiplied by an
/// independent log-normal factor e^{σ z}, z ~ N(0, 1), redrawn until every pilot loop (height,
/// heading, pitch and roll inner, both outer loops) is closed-loop stable by the Nyquist test.
///
/// The draw is a pure function of (spread, seed) and its stability analysis costs about a
/// second, so results are memoised for the process.
pub fn perturbed_parameters(spread: f64, seed: u64) -> Result<PilotParameters, VehicleError> {
    type Cache = Mutex<HashMap<(u64, u64), PilotParameters>>;
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let key = (spread.to_bits(), seed);
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(p) = cache.lock().ok().and_then(|c| c.get(&key).cloned()) {
        return Ok(p);
    }
    let p = draw_stable_parameters(spread, seed)?;
    if let Ok(mut c) = cache.lock() {
        c.insert(key, p.clone());
    }
    Ok(p)
}

fn draw_stable_parameters(spread: f64, seed: u64) -> Result<PilotParameters, VehicleError> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut normal = move || {
        // Box–Muller, one value per call (simplicity over speed: called ~30 times per draw).
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let settings = LoopAnalysisSettings::default();
    for _ in 0..MAX_DRAWS {
        let mut p = PilotParameters::default();
        let mut f = || (spread * normal()).exp();
        for loop_params in [&mut p.height, &mut p.heading] {
            loop_params.gain *= f();
            loop_params.lead *= f();
            loop_params.delay *= f();
        }
        perturb_attitude(&mut p.longitudinal, &mut f);
        perturb_attitude(&mut p.lateral, &mut f);
        p.neuromuscular.omega *= f();
        p.neuromuscular.zeta *= f();
        if spread == 0.0 {
            return Ok(p);
        }
        let stable = PilotLoop::ALL.iter().all(|l| {
            l.analyse(&p, &settings)
                .map(|a| a.closed_loop_stable)
                .unwrap_or(false)
        });
        if stable {
            return Ok(p);
        }
    }
    Err(VehicleError::Invalid(format!(
        "vehicle.synthetic.parameter_spread = {spread}: no stable perturbed pilot in {MAX_DRAWS} draws"
    )))
}

impl SyntheticPilot {
    /// A synthetic pilot at step `dt` s, all randomness from `seed`.
    pub fn new(
        settings: &SyntheticPilotSettings,
        dt: f64,
        seed: u64,
    ) -> Result<Self, VehicleError> {
        let parameters = perturbed_parameters(settings.parameter_spread, seed)?;
        let model = PilotModel::new(&parameters, &PilotSettings { dt })
            .map_err(|e| VehicleError::Invalid(format!("synthetic pilot model: {e}")))?;
        let remnant = std::array::from_fn(|i| {
            ColouredNoise::new(
                settings.remnant_rms[i] * settings.remnant_scale,
                settings.remnant_bandwidth,
                dt,
                seed.wrapping_mul(31).wrapping_add(101 + i as u64),
            )
        });
        let disturbance = std::array::from_fn(|i| {
            ColouredNoise::new(
                settings.disturbance_rms[i] * settings.disturbance_scale,
                settings.disturbance_bandwidth,
                dt,
                seed.wrapping_mul(37).wrapping_add(211 + i as u64),
            )
        });
        // The motion elements use the drawn pilot's neuromuscular dynamics; their own
        // parameters are not perturbed (one set, from the scenario).
        let perception = if settings.motion_perception.enabled {
            let m = MotionPerception::new(
                &settings.motion_perception.parameters,
                &parameters.neuromuscular,
                dt,
            )
            .map_err(|e| VehicleError::Invalid(format!("motion perception: {e}")))?;
            let s = m.rest_state();
            Some((m, s))
        } else {
            None
        };
        let feedthrough = if settings.biodynamic_feedthrough.enabled {
            let b = BiodynamicFeedthrough::new(&settings.biodynamic_feedthrough.parameters, dt)
                .map_err(|e| VehicleError::Invalid(format!("biodynamic feedthrough: {e}")))?;
            let s = b.rest_state();
            Some((b, s))
        } else {
            None
        };
        Ok(Self {
            state: model.rest_state(),
            model,
            parameters,
            remnant,
            disturbance,
            perception,
            feedthrough,
        })
    }

    /// The perturbed parameters this pilot flies with.
    pub fn parameters(&self) -> &PilotParameters {
        &self.parameters
    }

    /// Whether the pilot uses the felt motion (motion perception or feedthrough on).
    pub fn feels_motion(&self) -> bool {
        self.perception.is_some() || self.feedthrough.is_some()
    }

    /// One step: observes the helicopter and feels `felt` = y^m = [fx, fy, fz, ωx, ωy, ωz] (the
    /// cabin's measured motion, head frame H, m/s² and rad/s; ignored unless
    /// [`Self::feels_motion`]); returns the pilot's δ (Table 4 loops + motion channels +
    /// feedthrough + remnant) and the applied input (δ + gust).
    pub fn step(&mut self, observed: &HelicopterOutputs, felt: &[f64; 6]) -> PilotCommand {
        let mut m = self.model.step(&mut self.state, observed).to_array();
        if let Some((p, s)) = &mut self.perception {
            let d = p.step(s, felt).to_array();
            m = std::array::from_fn(|i| m[i] + d[i]);
        }
        if let Some((b, s)) = &mut self.feedthrough {
            let d = b.step(s, felt).to_array();
            m = std::array::from_fn(|i| m[i] + d[i]);
        }
        let pilot: [f64; 4] = std::array::from_fn(|i| m[i] + self.remnant[i].next_sample());
        let applied: [f64; 4] =
            std::array::from_fn(|i| pilot[i] + self.disturbance[i].next_sample());
        PilotCommand {
            pilot: ControlInputs::from_array(pilot),
            applied: ControlInputs::from_array(applied),
        }
    }
}
