//! Eigenvalues of the discrete closed loop helicopter + pilot as it is simulated.

use super::{PilotModel, PilotState};
use crate::helicopter::{ControlInputs, HelicopterOutputs, HelicopterStepper, OUTPUT_NAMES};
use crate::lti::{eigenvalues, Complex, LtiError};
use nalgebra::DMatrix;

/// Spectrum of the one-step map of the simulated closed loop.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClosedLoopSpectrum {
    /// Step, s.
    pub dt: f64,
    /// State dimension analysed (helicopter states + pilot element states + delay-line samples,
    /// without the free integrators).
    pub states: usize,
    /// Helicopter states left out: pure integrators nothing in the loop reads (the positions x,
    /// y: the pilot holds velocity, not position, section 5.2.2), each an eigenvalue exactly 1.
    pub free_integrator_states: Vec<usize>,
    /// Largest |λ| (< 1: asymptotically stable).
    pub spectral_radius: f64,
    /// Time constant of the slowest mode, `−dt / ln ρ`, s (infinite when ρ ≥ 1).
    pub slowest_time_constant_s: f64,
    /// All eigenvalues (z plane).
    #[serde(skip)]
    pub eigenvalues: Vec<Complex>,
}

impl ClosedLoopSpectrum {
    /// True when every eigenvalue lies strictly inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.spectral_radius < 1.0
    }
}

/// Builds the matrix of one closed-loop step — `y = C x`, `δ = pilot(y)`, `x ← Φ x + Γ δ` — by
/// stepping the real steppers from each unit state, and returns its eigenvalues. This checks the
/// discretised system with its delay lines, independently of the Nyquist analysis. Errors if the
/// steps differ or if an output the pilot reads has direct feedthrough from δ (then the loop
/// would be algebraic).
pub fn closed_loop_spectrum(
    pilot: &PilotModel,
    helicopter: &HelicopterStepper,
) -> Result<ClosedLoopSpectrum, LtiError> {
    if (pilot.dt() - helicopter.dt()).abs() > 1e-12 {
        return Err(LtiError::InvalidParameter {
            name: "dt",
            reason: format!(
                "pilot step {} s differs from helicopter step {} s",
                pilot.dt(),
                helicopter.dt()
            ),
        });
    }
    let d = helicopter.discrete().system().d();
    for name in ["u", "v", "phi", "theta", "h", "psi"] {
        let row = OUTPUT_NAMES.iter().position(|o| *o == name).unwrap_or(0);
        if d.row(row).iter().any(|v| *v != 0.0) {
            return Err(LtiError::InvalidParameter {
                name: "D",
                reason: format!("output {name} read by the pilot has direct feedthrough"),
            });
        }
    }
    let mut heli = helicopter.trim_state();
    let mut pilot_state: PilotState = pilot.rest_state();
    let nh = heli.vector().len();
    let np = pilot_state.flat_len();
    let n = nh + np;
    let mut m = DMatrix::zeros(n, n);
    let mut unit = vec![0.0; n];
    for i in 0..n {
        unit.iter_mut().for_each(|v| *v = 0.0);
        unit[i] = 1.0;
        heli.vector_mut().copy_from_slice(&unit[..nh]);
        pilot_state.set_flat(&unit[nh..])?;
        let y: HelicopterOutputs = helicopter.outputs(&heli, &ControlInputs::default());
        let delta = pilot.step(&mut pilot_state, &y);
        helicopter.step(&mut heli, &delta);
        for (r, v) in heli.vector().iter().enumerate() {
            m[(r, i)] = *v;
        }
        for (r, v) in pilot_state.to_flat().into_iter().enumerate() {
            m[(nh + r, i)] = v;
        }
    }
    // A helicopter state whose column is the unit vector maps only to itself: a free
    // integrator (eigenvalue 1) that nothing depends on. Leave those out.
    let free: Vec<usize> = (0..nh)
        .filter(|&i| (0..n).all(|r| m[(r, i)] == if r == i { 1.0 } else { 0.0 }))
        .collect();
    let keep: Vec<usize> = (0..n).filter(|i| !free.contains(i)).collect();
    let m = DMatrix::from_fn(keep.len(), keep.len(), |r, c| m[(keep[r], keep[c])]);
    let eig = eigenvalues(&m, "closed-loop step matrix")?;
    let rho = eig.iter().map(|z| z.norm()).fold(0.0, f64::max);
    Ok(ClosedLoopSpectrum {
        dt: pilot.dt(),
        states: keep.len(),
        free_integrator_states: free,
        spectral_radius: rho,
        slowest_time_constant_s: if rho < 1.0 {
            -pilot.dt() / rho.ln()
        } else {
            f64::INFINITY
        },
        eigenvalues: eig,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helicopter::{default_model, HelicopterStepperSettings};
    use crate::pilot::{PilotParameters, PilotSettings};

    #[test]
    fn simulated_closed_loop_is_stable_and_matches_the_stepper() {
        let heli = HelicopterStepper::new(
            &default_model().unwrap(),
            &HelicopterStepperSettings::default(),
        )
        .unwrap();
        let pilot =
            PilotModel::new(&PilotParameters::default(), &PilotSettings::default()).unwrap();
        let model = default_model().unwrap();
        let s = closed_loop_spectrum(&pilot, &heli).unwrap();
        assert!(s.is_stable(), "ρ = {}", s.spectral_radius);
        // The positions are the only free integrators.
        let free: Vec<&str> = s
            .free_integrator_states
            .iter()
            .map(|&i| model.state_names()[i].as_str())
            .collect();
        assert_eq!(free, ["x", "y"]);
        // Without the pilot the helicopter has |λ| = e^{0.5·dt} > 1 (pole at +0.5 rad/s).
        let open = heli.discrete().poles().unwrap();
        let rho_open = open.iter().map(|z| z.norm()).fold(0.0, f64::max);
        assert!(
            (rho_open - (0.5f64 * 0.006).exp()).abs() < 1e-9,
            "{rho_open}"
        );
        // With the printed T_u2e = 0.15 s the longitudinal outer loop is unstable (Nyquist: 2 RHP
        // poles): the eigenvalue check must agree.
        let mut p = PilotParameters::default();
        p.longitudinal.velocity_lag = 0.15;
        let bad = PilotModel::new(&p, &PilotSettings::default()).unwrap();
        assert!(!closed_loop_spectrum(&bad, &heli).unwrap().is_stable());
    }
}
