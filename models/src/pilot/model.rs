//! The discrete pilot model stepper.

use super::{
    attitude_feedback, feedforward_with_outer_loop, position_feedback, velocity_feedback,
    AttitudeLoopParameters, PilotParameters,
};
use crate::helicopter::{ControlInputs, HelicopterOutputs};
use crate::lti::{DelayedSiso, DelayedSisoState, LtiError, TransferFunction};

/// Settings of [`PilotModel`].
#[derive(Debug, Clone, PartialEq)]
pub struct PilotSettings {
    /// Step, s. Default 0.006 (the vehicle node, paper section 5.2.2).
    pub dt: f64,
}

impl Default for PilotSettings {
    fn default() -> Self {
        Self { dt: 0.006 }
    }
}

/// The pilot model discretised at `dt`: every element by exact ZOH, every pure delay exactly
/// (whole samples in a delay line, the remaining fraction of a sample in the ZOH, see
/// [`DelayedSiso`]). Immutable; the evolving part is [`PilotState`].
#[derive(Debug, Clone, PartialEq)]
pub struct PilotModel {
    height: DelayedSiso,
    heading: DelayedSiso,
    longitudinal: AttitudeChannel,
    lateral: AttitudeChannel,
    height_target: f64,
    heading_target: f64,
    dt: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct AttitudeChannel {
    velocity: DelayedSiso,
    attitude: DelayedSiso,
    feedforward: DelayedSiso,
}

/// The full pilot state: every element's state and every delay line. `Clone` copies all of it,
/// so a prediction simulation can run ahead from the current pilot state.
#[derive(Debug, Clone, PartialEq)]
pub struct PilotState {
    height: DelayedSisoState,
    heading: DelayedSisoState,
    longitudinal: AttitudeChannelState,
    lateral: AttitudeChannelState,
}

#[derive(Debug, Clone, PartialEq)]
struct AttitudeChannelState {
    velocity: DelayedSisoState,
    attitude: DelayedSisoState,
    feedforward: DelayedSisoState,
}

impl AttitudeChannelState {
    fn parts(&self) -> [&DelayedSisoState; 3] {
        [&self.velocity, &self.attitude, &self.feedforward]
    }
    fn parts_mut(&mut self) -> [&mut DelayedSisoState; 3] {
        [
            &mut self.velocity,
            &mut self.attitude,
            &mut self.feedforward,
        ]
    }
}

impl PilotState {
    fn parts(&self) -> Vec<&DelayedSisoState> {
        let mut v = vec![&self.height, &self.heading];
        v.extend(self.longitudinal.parts());
        v.extend(self.lateral.parts());
        v
    }

    /// Number of values in the flat form (element states and delay-line contents).
    pub fn flat_len(&self) -> usize {
        self.parts().iter().map(|p| p.flat_len()).sum()
    }

    /// The whole state as one vector (for linear analysis of the closed loop; the layout is
    /// internal but stable for a given [`PilotModel`]).
    pub fn to_flat(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.flat_len());
        for p in self.parts() {
            p.write_flat(&mut out);
        }
        out
    }

    /// Sets the whole state from [`Self::to_flat`]'s layout.
    pub fn set_flat(&mut self, values: &[f64]) -> Result<(), LtiError> {
        if values.len() != self.flat_len() {
            return Err(LtiError::DimensionMismatch {
                what: "pilot flat state",
                expected: self.flat_len(),
                found: values.len(),
            });
        }
        let mut offset = 0;
        let [a, b, c] = self.longitudinal.parts_mut();
        let [d, e, f] = self.lateral.parts_mut();
        for p in [&mut self.height, &mut self.heading, a, b, c, d, e, f] {
            offset += p.read_flat(&values[offset..]);
        }
        Ok(())
    }
}

impl AttitudeChannel {
    fn new(
        p: &AttitudeLoopParameters,
        params: &PilotParameters,
        plant: &TransferFunction,
        dt: f64,
    ) -> Result<Self, LtiError> {
        Ok(Self {
            velocity: DelayedSiso::new(&velocity_feedback(p)?, dt)?,
            attitude: DelayedSiso::new(&attitude_feedback(p, &params.neuromuscular)?, dt)?,
            feedforward: DelayedSiso::new(&feedforward_with_outer_loop(p, plant)?, dt)?,
        })
    }

    fn rest(&self) -> AttitudeChannelState {
        AttitudeChannelState {
            velocity: self.velocity.zero_state(),
            attitude: self.attitude.zero_state(),
            feedforward: self.feedforward.zero_state(),
        }
    }

    /// Fig. 11: `e_v = 0 − velocity`, attitude target `= (23) e_v` (strictly proper, so it depends
    /// on the state only), control `= (25)(target − attitude) + (23)(26) e_v`.
    fn step(&self, s: &mut AttitudeChannelState, velocity: f64, attitude: f64) -> f64 {
        let velocity_error = -velocity;
        let target = self.velocity.step(&mut s.velocity, velocity_error);
        let feedback = self.attitude.step(&mut s.attitude, target - attitude);
        let feedforward = self.feedforward.step(&mut s.feedforward, velocity_error);
        feedback + feedforward
    }
}

impl PilotModel {
    /// Discretise the pilot with `params` at `settings.dt`.
    pub fn new(params: &PilotParameters, settings: &PilotSettings) -> Result<Self, LtiError> {
        let dt = settings.dt;
        let nms = &params.neuromuscular;
        Ok(Self {
            height: DelayedSiso::new(&position_feedback(&params.height, nms)?, dt)?,
            heading: DelayedSiso::new(&position_feedback(&params.heading, nms)?, dt)?,
            longitudinal: AttitudeChannel::new(
                &params.longitudinal,
                params,
                &params.plant.pitch_from_cyclic,
                dt,
            )?,
            lateral: AttitudeChannel::new(
                &params.lateral,
                params,
                &params.plant.roll_from_cyclic,
                dt,
            )?,
            height_target: params.height_target,
            heading_target: params.heading_target,
            dt,
        })
    }

    /// Step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The pilot at rest: all element states and delay lines zero (no error for a long time).
    pub fn rest_state(&self) -> PilotState {
        PilotState {
            height: self.height.zero_state(),
            heading: self.heading.zero_state(),
            longitudinal: self.longitudinal.rest(),
            lateral: self.lateral.rest(),
        }
    }

    /// One step: from the helicopter outputs observed at step k (the pilot uses h, ψ, u, θ, v,
    /// φ), returns the pilot's control inputs δ[k] = [δr, δp, δψ, δc] and advances the state.
    /// Allocation-free.
    pub fn step(&self, state: &mut PilotState, observed: &HelicopterOutputs) -> ControlInputs {
        let collective = self
            .height
            .step(&mut state.height, self.height_target - observed.h);
        let pedals = self
            .heading
            .step(&mut state.heading, self.heading_target - observed.psi);
        let pitch_cyclic =
            self.longitudinal
                .step(&mut state.longitudinal, observed.u, observed.theta);
        let roll_cyclic = self
            .lateral
            .step(&mut state.lateral, observed.v, observed.phi);
        ControlInputs {
            roll_cyclic,
            pitch_cyclic,
            pedals,
            collective,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helicopter::{default_model, HelicopterStepper, HelicopterStepperSettings};

    fn closed_loop(
        pilot: &PilotModel,
        heli: &HelicopterStepper,
        steps: usize,
        init: impl Fn(&mut [f64]),
    ) -> Vec<HelicopterOutputs> {
        let mut x = heli.trim_state();
        init(x.vector_mut());
        let mut ps = pilot.rest_state();
        let mut delta = ControlInputs::default();
        let mut out = Vec::with_capacity(steps);
        for _ in 0..steps {
            // The pilot's observed outputs have no direct feedthrough from δ in this model.
            let y = heli.outputs(&x, &delta);
            delta = pilot.step(&mut ps, &y);
            out.push(heli.step(&mut x, &delta));
        }
        out
    }

    #[test]
    fn pilot_stabilises_the_helicopter_from_a_disturbance() {
        // Pitch and roll have an unstable pole at +0.5 rad/s and h, ψ integrate: without the
        // pilot the disturbance grows; with it every loop settles (closed loop stable).
        let model = default_model().unwrap();
        let heli = HelicopterStepper::new(&model, &HelicopterStepperSettings::default()).unwrap();
        let pilot =
            PilotModel::new(&PilotParameters::default(), &PilotSettings::default()).unwrap();
        let names = model.state_names().to_vec();
        let disturb = |x: &mut [f64]| {
            for (i, n) in names.iter().enumerate() {
                if n.ends_with("_xi0") {
                    x[i] = 0.1; // every block's internal variable displaced
                }
            }
        };
        // 240 s: the lateral outer loop (gain margin 1.12 with the DESIGN.md stand-in) rings
        // with a ~30 s period and decays slowly; everything else settles within a minute.
        let y = closed_loop(&pilot, &heli, 40_000, disturb);
        let peak = |range: std::ops::Range<usize>, f: &dyn Fn(&HelicopterOutputs) -> f64| {
            y[range].iter().map(|o| f(o).abs()).fold(0.0, f64::max)
        };
        let first = y[100];
        type Signal<'a> = (&'a str, &'a dyn Fn(&HelicopterOutputs) -> f64);
        let signals: [Signal; 6] = [
            ("theta", &|o| o.theta),
            ("phi", &|o| o.phi),
            ("u", &|o| o.u),
            ("v", &|o| o.v),
            ("h", &|o| o.h),
            ("psi", &|o| o.psi),
        ];
        for (name, f) in signals {
            let early = peak(0..3_334, f); // first 20 s
            let late = peak(38_334..40_000, f); // last 10 s
            assert!(early > 1e-2, "{name} not disturbed: {early}");
            assert!(
                late < 1e-2 * early,
                "{name}: peak {early} → {late} after 230 s"
            );
        }
        // Open loop (no pilot) the same disturbance diverges (pole at +0.5 rad/s).
        let mut x = heli.trim_state();
        disturb(x.vector_mut());
        let mut o = HelicopterOutputs::default();
        for _ in 0..2000 {
            o = heli.step(&mut x, &ControlInputs::default());
        }
        assert!(o.theta.abs() > 100.0 * first.theta.abs());
    }

    #[test]
    fn cloned_state_predicts_the_same_future() {
        // The PMP copies the pilot state: the copy must evolve bit-identically.
        let pilot =
            PilotModel::new(&PilotParameters::default(), &PilotSettings::default()).unwrap();
        let mut s = pilot.rest_state();
        let obs = |k: usize| HelicopterOutputs {
            h: (k as f64 * 0.01).sin(),
            u: 0.3,
            theta: -0.01,
            v: -0.2,
            phi: 0.02,
            psi: 0.1,
            ..Default::default()
        };
        for k in 0..100 {
            pilot.step(&mut s, &obs(k));
        }
        let mut copy = s.clone();
        for k in 100..600 {
            assert_eq!(pilot.step(&mut s, &obs(k)), pilot.step(&mut copy, &obs(k)));
        }
    }

    #[test]
    fn height_command_follows_the_loop_transfer_function() {
        // A held unit height error: δc must equal the step response of (18) delayed by 0.25 s,
        // i.e. zero for the first 41 steps (0.246 s) and non-zero from step 42 (0.252 s).
        let pilot =
            PilotModel::new(&PilotParameters::default(), &PilotSettings::default()).unwrap();
        let mut s = pilot.rest_state();
        let obs = HelicopterOutputs {
            h: -1.0,
            ..Default::default()
        };
        let d: Vec<f64> = (0..2000)
            .map(|_| pilot.step(&mut s, &obs).collective)
            .collect();
        assert!(d[..42].iter().all(|&v| v == 0.0));
        assert!(d[42] > 0.0);
        // Steady state: K_ze · Ynms(0) · 1 = 1.67.
        assert!((d[1999] - 1.67).abs() < 1e-9);
    }
}
