//! The filter banks of the classic washout algorithm (CWA), paper appendix A, eq. (30)–(32), with
//! its scaling (0.1 on specific forces, 0.3 on angular rates), discretised by exact ZOH. The
//! Cartesian control law and the tilt-coordination geometry live elsewhere.

use crate::edp::REST_REFERENCE;
use crate::lti::{
    zoh, DiscreteState, DiscreteStateSpace, LtiError, Polynomial, StateSpace, TransferFunction,
};

/// Settings of [`WashoutFilters`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WashoutSettings {
    /// Scale on the specific-force deviation before filtering; default 0.1 (appendix A).
    pub force_scale: f64,
    /// Scale on the angular rates before filtering; default 0.3 (appendix A).
    pub rate_scale: f64,
    /// Sample time, s; default 0.012 (the motion channel cycle).
    pub dt: f64,
}

impl Default for WashoutSettings {
    fn default() -> Self {
        Self {
            force_scale: 0.1,
            rate_scale: 0.3,
            dt: 0.012,
        }
    }
}

/// Eq. (30): `s³ / ((s+0.5)²(s+0.3))`, specific-force high-pass (all axes).
pub fn specific_force_high_pass() -> TransferFunction {
    TransferFunction::new(Polynomial::new(vec![1.0, 0.0, 0.0, 0.0]), cwa_denominator())
        .expect("constant filter is valid")
}

/// Eq. (31): `0.075 / ((s+0.5)²(s+0.3))`, specific-force low-pass for tilt coordination (unit DC
/// gain).
pub fn specific_force_low_pass() -> TransferFunction {
    TransferFunction::new(Polynomial::constant(0.075), cwa_denominator())
        .expect("constant filter is valid")
}

/// Eq. (32): `s / (s+0.5)`, angular-rate high-pass.
pub fn angular_rate_high_pass() -> TransferFunction {
    TransferFunction::new(
        Polynomial::new(vec![1.0, 0.0]),
        Polynomial::new(vec![1.0, 0.5]),
    )
    .expect("constant filter is valid")
}

fn cwa_denominator() -> Polynomial {
    Polynomial::from_real_roots(&[-0.5, -0.5, -0.3])
}

/// The discrete CWA filter bank.
#[derive(Debug, Clone, PartialEq)]
pub struct WashoutFilters {
    settings: WashoutSettings,
    high_pass_force: DiscreteStateSpace,
    low_pass_force: DiscreteStateSpace,
    high_pass_rate: DiscreteStateSpace,
}

/// Filter states; `Clone` copies them.
#[derive(Debug, Clone, PartialEq)]
pub struct WashoutState {
    high_pass_force: [DiscreteState; 3],
    low_pass_force: [DiscreteState; 2],
    high_pass_rate: [DiscreteState; 3],
}

/// One step of filter outputs (head frame, x forward, y right, z down).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct WashoutOutputs {
    /// High-passed, scaled specific-force deviation `(30)·0.1·(f − [0, 0, g])`, m/s²: the
    /// translational acceleration cue (x, y, z).
    pub specific_force_high_pass: [f64; 3],
    /// Low-passed, scaled specific force `(31)·0.1·f` for x and y, m/s²: the part to render by
    /// tilt coordination.
    pub specific_force_low_pass: [f64; 2],
    /// High-passed, scaled angular rate `(32)·0.3·ω`, rad/s (x, y, z).
    pub angular_rate_high_pass: [f64; 3],
}

impl WashoutFilters {
    /// Discretise the filters (30)–(32) at `settings.dt` by exact ZOH.
    pub fn new(settings: &WashoutSettings) -> Result<Self, LtiError> {
        let d = |tf: TransferFunction| zoh(&StateSpace::from_transfer_function(&tf)?, settings.dt);
        Ok(Self {
            settings: settings.clone(),
            high_pass_force: d(specific_force_high_pass())?,
            low_pass_force: d(specific_force_low_pass())?,
            high_pass_rate: d(angular_rate_high_pass())?,
        })
    }

    /// Settings in use.
    pub fn settings(&self) -> &WashoutSettings {
        &self.settings
    }

    /// All filters at rest (reference at [`REST_REFERENCE`]).
    pub fn rest_state(&self) -> WashoutState {
        let hp = || self.high_pass_force.zero_state();
        let lp = || self.low_pass_force.zero_state();
        let hr = || self.high_pass_rate.zero_state();
        WashoutState {
            high_pass_force: [hp(), hp(), hp()],
            low_pass_force: [lp(), lp()],
            high_pass_rate: [hr(), hr(), hr()],
        }
    }

    /// Filters the reference `ŷ = [fx, fy, fz, ωx, ωy, ωz]` of one step and advances.
    pub fn step(&self, state: &mut WashoutState, reference: &[f64; 6]) -> WashoutOutputs {
        let mut out = WashoutOutputs::default();
        let mut y = [0.0];
        let (kf, kw) = (self.settings.force_scale, self.settings.rate_scale);
        for i in 0..3 {
            let f = kf * (reference[i] - REST_REFERENCE[i]);
            self.high_pass_force
                .step(&mut state.high_pass_force[i], &[f], &mut y);
            out.specific_force_high_pass[i] = y[0];
            self.high_pass_rate.step(
                &mut state.high_pass_rate[i],
                &[kw * reference[3 + i]],
                &mut y,
            );
            out.angular_rate_high_pass[i] = y[0];
        }
        for (i, lp) in state.low_pass_force.iter_mut().enumerate() {
            self.low_pass_force.step(lp, &[kf * reference[i]], &mut y);
            out.specific_force_low_pass[i] = y[0];
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_responses_match_analytic_limits() {
        let filters = WashoutFilters::new(&WashoutSettings::default()).unwrap();
        let mut st = filters.rest_state();
        // A held step of 1 m/s² in fx and 1 rad/s in ωx.
        let r = [1.0, 0.0, 9.81, 1.0, 0.0, 0.0];
        let first = filters.step(&mut st, &r);
        // Rate HP s/(s+0.5) under ZOH: first sample is D = 1, times the 0.3 scale.
        assert!((first.angular_rate_high_pass[0] - 0.3).abs() < 1e-12);
        // Force HP s³/… is biproper (D = 1): first sample is 0.1·1.
        assert!((first.specific_force_high_pass[0] - 0.1).abs() < 1e-12);
        // Rest fz produces nothing.
        assert_eq!(first.specific_force_high_pass[2], 0.0);
        let mut last = first;
        for _ in 0..5000 {
            last = filters.step(&mut st, &r);
        }
        // After 60 s: high-passes washed out, low-pass at DC gain 1 → 0.1·1 (tilt part).
        assert!(last.specific_force_high_pass[0].abs() < 1e-6);
        assert!(last.angular_rate_high_pass[0].abs() < 1e-6);
        assert!((last.specific_force_low_pass[0] - 0.1).abs() < 1e-6);
        // Rate HP at t: 0.3 e^{−0.5 t} exactly under ZOH of a constant input (t = 0.012·10).
        let mut st2 = filters.rest_state();
        let mut y = WashoutOutputs::default();
        for _ in 0..11 {
            y = filters.step(&mut st2, &r);
        }
        assert!((y.angular_rate_high_pass[0] - 0.3 * (-0.5f64 * 0.12).exp()).abs() < 1e-12);
    }
}
