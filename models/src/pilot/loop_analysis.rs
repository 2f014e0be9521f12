//! Frequency-domain analysis of the pilot × helicopter loops (paper Fig. 9, 10, 12): crossover,
//! margins and closed-loop stability, with the pure delays exact.

use super::{
    attitude_feedback, feedforward, position_feedback, velocity_feedback, AttitudeLoopParameters,
    PilotParameters,
};
use crate::lti::{
    margins, nyquist_closed_loop_rhp_poles, Complex, LoopMargins, LtiError, MarginSettings,
    NyquistSettings, TransferFunction,
};

/// One loop of the pilot model, opened at the pilot's error input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PilotLoop {
    /// Height: (18) × (17).
    Height,
    /// Heading: (21) × (20).
    Heading,
    /// Pitch inner loop: (25) × (24) (the feedforward is outside the loop).
    PitchInner,
    /// Longitudinal outer loop: (23) × [closed pitch loop with feedforward] × (22).
    LongitudinalOuter,
    /// Roll inner loop: (25) × roll stand-in.
    RollInner,
    /// Lateral outer loop: (23) × [closed roll loop with feedforward] × roll → v stand-in.
    LateralOuter,
}

/// Search settings for [`PilotLoop::analyse`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LoopAnalysisSettings {
    /// Crossover / margin search.
    pub margins: MarginSettings,
    /// Nyquist contour.
    pub nyquist: NyquistSettings,
}

/// Result of analysing one loop.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LoopAnalysis {
    /// Which loop.
    pub name: &'static str,
    /// Crossover (last 0 dB crossing), phase and gain margins of the open loop.
    pub margins: LoopMargins,
    /// Right-half-plane poles of the open loop (for the Nyquist count).
    pub open_loop_rhp_poles: usize,
    /// Closed-loop right-half-plane poles by the Nyquist criterion.
    pub closed_loop_rhp_poles: i64,
    /// True when the closed loop has no right-half-plane pole.
    pub closed_loop_stable: bool,
}

/// The pieces of one attitude channel evaluated at s.
struct AttitudeParts<'a> {
    p: &'a AttitudeLoopParameters,
    params: &'a PilotParameters,
    plant: &'a TransferFunction,
    velocity_from_attitude: &'a TransferFunction,
}

impl AttitudeParts<'_> {
    fn inner_pilot(&self, s: Complex) -> Result<Complex, LtiError> {
        Ok(attitude_feedback(self.p, &self.params.neuromuscular)?.eval(s))
    }

    /// Closed attitude loop from target to attitude, feedforward included:
    /// `H (Y_e + Y_t) / (1 + H Y_e)`.
    fn closed_attitude(&self, s: Complex) -> Result<Complex, LtiError> {
        let h = self.plant.eval(s);
        let ye = self.inner_pilot(s)?;
        let yt = feedforward(self.p, self.plant)?.eval(s);
        Ok(h * (ye + yt) / (1.0 + h * ye))
    }

    fn outer_plant(&self, s: Complex) -> Result<Complex, LtiError> {
        Ok(self.closed_attitude(s)? * self.velocity_from_attitude.eval(s))
    }
}

fn not_attitude() -> LtiError {
    LtiError::InvalidParameter {
        name: "loop",
        reason: "not an attitude loop".to_string(),
    }
}

impl PilotLoop {
    /// Every loop, in report order.
    pub const ALL: [PilotLoop; 6] = [
        PilotLoop::Height,
        PilotLoop::Heading,
        PilotLoop::PitchInner,
        PilotLoop::LongitudinalOuter,
        PilotLoop::RollInner,
        PilotLoop::LateralOuter,
    ];

    /// Short snake_case name (`height`, `pitch_inner`, …).
    pub fn name(&self) -> &'static str {
        match self {
            PilotLoop::Height => "height",
            PilotLoop::Heading => "heading",
            PilotLoop::PitchInner => "pitch_inner",
            PilotLoop::LongitudinalOuter => "longitudinal_outer",
            PilotLoop::RollInner => "roll_inner",
            PilotLoop::LateralOuter => "lateral_outer",
        }
    }

    fn attitude<'a>(&self, params: &'a PilotParameters) -> Option<AttitudeParts<'a>> {
        match self {
            PilotLoop::PitchInner | PilotLoop::LongitudinalOuter => Some(AttitudeParts {
                p: &params.longitudinal,
                params,
                plant: &params.plant.pitch_from_cyclic,
                velocity_from_attitude: &params.plant.forward_velocity_from_pitch,
            }),
            PilotLoop::RollInner | PilotLoop::LateralOuter => Some(AttitudeParts {
                p: &params.lateral,
                params,
                plant: &params.plant.roll_from_cyclic,
                velocity_from_attitude: &params.plant.lateral_velocity_from_roll,
            }),
            _ => None,
        }
    }

    /// The pilot element Y(s) of this loop (delay included).
    pub fn pilot(&self, params: &PilotParameters, s: Complex) -> Result<Complex, LtiError> {
        let nms = &params.neuromuscular;
        match self {
            PilotLoop::Height => Ok(position_feedback(&params.height, nms)?.eval(s)),
            PilotLoop::Heading => Ok(position_feedback(&params.heading, nms)?.eval(s)),
            PilotLoop::PitchInner | PilotLoop::RollInner => self
                .attitude(params)
                .ok_or_else(not_attitude)?
                .inner_pilot(s),
            PilotLoop::LongitudinalOuter => Ok(velocity_feedback(&params.longitudinal)?.eval(s)),
            PilotLoop::LateralOuter => Ok(velocity_feedback(&params.lateral)?.eval(s)),
        }
    }

    /// What the pilot element closes the loop around, H(s): the helicopter TF, or for an outer
    /// loop the closed inner loop (with feedforward) times attitude → velocity.
    pub fn plant(&self, params: &PilotParameters, s: Complex) -> Result<Complex, LtiError> {
        let t = &params.plant;
        match self {
            PilotLoop::Height => Ok(t.height_from_collective.eval(s)),
            PilotLoop::Heading => Ok(t.heading_from_pedals.eval(s)),
            PilotLoop::PitchInner => Ok(t.pitch_from_cyclic.eval(s)),
            PilotLoop::RollInner => Ok(t.roll_from_cyclic.eval(s)),
            PilotLoop::LongitudinalOuter | PilotLoop::LateralOuter => self
                .attitude(params)
                .ok_or_else(not_attitude)?
                .outer_plant(s),
        }
    }

    /// The open loop L(s) = Y(s) H(s).
    pub fn open_loop(&self, params: &PilotParameters, s: Complex) -> Result<Complex, LtiError> {
        Ok(self.pilot(params, s)? * self.plant(params, s)?)
    }

    /// Open-loop RHP poles: counted from the rational factors' roots for the height, heading and
    /// inner loops; for an outer loop they are the closed inner loop's RHP poles (the pilot's
    /// (23), attitude → velocity and the feedforward path are stable).
    pub fn open_loop_rhp_poles(
        &self,
        params: &PilotParameters,
        settings: &LoopAnalysisSettings,
    ) -> Result<usize, LtiError> {
        let count = |tfs: &[&TransferFunction]| -> Result<usize, LtiError> {
            let mut n = 0;
            for tf in tfs {
                n += tf.poles()?.iter().filter(|p| p.re > 1e-9).count();
            }
            Ok(n)
        };
        let nms = &params.neuromuscular;
        let t = &params.plant;
        match self {
            PilotLoop::Height => count(&[
                &position_feedback(&params.height, nms)?,
                &t.height_from_collective,
            ]),
            PilotLoop::Heading => count(&[
                &position_feedback(&params.heading, nms)?,
                &t.heading_from_pedals,
            ]),
            PilotLoop::PitchInner => count(&[
                &attitude_feedback(&params.longitudinal, nms)?,
                &t.pitch_from_cyclic,
            ]),
            PilotLoop::RollInner => count(&[
                &attitude_feedback(&params.lateral, nms)?,
                &t.roll_from_cyclic,
            ]),
            PilotLoop::LongitudinalOuter => {
                let inner = PilotLoop::PitchInner.analyse(params, settings)?;
                Ok(inner.closed_loop_rhp_poles.max(0) as usize)
            }
            PilotLoop::LateralOuter => {
                let inner = PilotLoop::RollInner.analyse(params, settings)?;
                Ok(inner.closed_loop_rhp_poles.max(0) as usize)
            }
        }
    }

    /// Crossover, margins and Nyquist closed-loop stability of this loop.
    pub fn analyse(
        &self,
        params: &PilotParameters,
        settings: &LoopAnalysisSettings,
    ) -> Result<LoopAnalysis, LtiError> {
        // Validate once so the closures below cannot fail.
        self.open_loop(params, Complex::new(0.0, 1.0))?;
        let l = |s: Complex| {
            self.open_loop(params, s)
                .unwrap_or(Complex::new(f64::NAN, 0.0))
        };
        let m = margins(&|w| l(Complex::new(0.0, w)), &settings.margins);
        let p = self.open_loop_rhp_poles(params, settings)?;
        let z = nyquist_closed_loop_rhp_poles(&l, p, &settings.nyquist);
        Ok(LoopAnalysis {
            name: self.name(),
            margins: m,
            open_loop_rhp_poles: p,
            closed_loop_rhp_poles: z,
            closed_loop_stable: z == 0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_loop_is_closed_loop_stable_and_outer_loops_are_slower() {
        // Table 4 was chosen to stabilise every loop (paper section 5.2.2; DESIGN.md §4).
        let params = PilotParameters::default();
        let settings = LoopAnalysisSettings::default();
        let mut by_name = std::collections::HashMap::new();
        for l in PilotLoop::ALL {
            let a = l.analyse(&params, &settings).unwrap();
            assert!(a.closed_loop_stable, "{}: {:?}", a.name, a);
            if let Some(pm) = a.margins.phase_margin_deg {
                assert!(pm > 0.0, "{}: {pm}", a.name);
            }
            by_name.insert(a.name, a);
        }
        // The inner attitude loops close around an unstable pole (+0.5 rad/s): P = 1.
        assert_eq!(by_name["pitch_inner"].open_loop_rhp_poles, 1);
        assert_eq!(by_name["roll_inner"].open_loop_rhp_poles, 1);
        let wc = |n: &str| by_name[n].margins.crossover_rad_s.unwrap();
        // Oracle figures (fixtures/oracle/pilot_loops.json) are checked in tests/oracle.rs; the
        // outer loops' |L| stays below 1 (DC loop gain K_ue·(22)(0) = −0.008·(−39.4) = 0.315), so they
        // have no crossover at all.
        assert!(wc("pitch_inner") > 2.0);
        assert!(by_name["longitudinal_outer"]
            .margins
            .crossover_rad_s
            .is_none());
        assert!(by_name["lateral_outer"].margins.crossover_rad_s.is_none());
    }

    #[test]
    fn printed_longitudinal_lag_makes_the_outer_loop_unstable() {
        // Pins the reason for the one deviation from Table 4 (see PilotParameters): with the
        // printed T_u2e = 0.15 s the longitudinal outer loop has two closed-loop RHP poles.
        let mut params = PilotParameters::default();
        params.longitudinal.velocity_lag = 0.15;
        let a = PilotLoop::LongitudinalOuter
            .analyse(&params, &LoopAnalysisSettings::default())
            .unwrap();
        assert_eq!(a.closed_loop_rhp_poles, 2, "{a:?}");
    }

    #[test]
    fn a_too_high_gain_destabilises_the_height_loop() {
        // Raising K_ze by more than the gain margin must make the Nyquist count non-zero.
        let mut params = PilotParameters::default();
        let settings = LoopAnalysisSettings::default();
        let gm = PilotLoop::Height
            .analyse(&params, &settings)
            .unwrap()
            .margins
            .gain_margin
            .unwrap();
        params.height.gain *= gm * 1.1;
        let a = PilotLoop::Height.analyse(&params, &settings).unwrap();
        assert!(!a.closed_loop_stable, "{a:?}");
        params.height.gain /= 1.2;
        assert!(
            PilotLoop::Height
                .analyse(&params, &settings)
                .unwrap()
                .closed_loop_stable
        );
    }
}
