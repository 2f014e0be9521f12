//! Discrete-time state-space systems, exact zero-order-hold and Tustin discretisation, and a
//! stepper with an allocation-free step.

use super::polynomial::eigenvalues;
use super::{expm, Complex, LtiError, StateSpace, TransferFunction};
use nalgebra::{DMatrix, DVector, DVectorView, DVectorViewMut};

/// A discrete-time system `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]` with sample time
/// `dt` (s). The matrices live in a [`StateSpace`] so series/parallel/feedback apply unchanged.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteStateSpace {
    system: StateSpace,
    dt: f64,
}

/// The state of a [`DiscreteStateSpace`] plus a scratch vector, so stepping allocates nothing.
/// Cloning copies the whole state (for prediction simulations).
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteState {
    /// State vector x[k].
    pub x: DVector<f64>,
    scratch: DVector<f64>,
}

impl DiscreteState {
    /// A zero state of dimension `n`.
    pub fn zeros(n: usize) -> Self {
        Self {
            x: DVector::zeros(n),
            scratch: DVector::zeros(n),
        }
    }
}

/// Exact zero-order-hold discretisation at `dt` s: `[[Φ, Γ], [0, I]] = exp([[A, B], [0, 0]]·dt)`.
pub fn zoh(system: &StateSpace, dt: f64) -> Result<DiscreteStateSpace, LtiError> {
    check_dt(dt)?;
    let (phi, gamma) = zoh_matrices(system.a(), system.b(), dt);
    Ok(DiscreteStateSpace {
        system: StateSpace::new(phi, gamma, system.c().clone(), system.d().clone())?,
        dt,
    })
}

/// `(e^{A h}, ∫₀ʰ e^{A s} ds B)` from the exponential of the augmented matrix.
pub(crate) fn zoh_matrices(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    h: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let mut aug = DMatrix::zeros(n + m, n + m);
    aug.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    aug.view_mut((0, n), (n, m)).copy_from(&(b * h));
    let e = expm(&aug);
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}

/// Tustin (bilinear, `s = (2/dt)(z−1)/(z+1)`) discretisation at `dt` s:
/// `Ad = (I − A dt/2)⁻¹(I + A dt/2)`, `Bd = (I − A dt/2)⁻¹ B dt`, `Cd = C (I − A dt/2)⁻¹`,
/// `Dd = D + C (I − A dt/2)⁻¹ B dt/2`.
pub fn tustin(system: &StateSpace, dt: f64) -> Result<DiscreteStateSpace, LtiError> {
    check_dt(dt)?;
    let n = system.n_states();
    let i = DMatrix::<f64>::identity(n, n);
    let minus = (&i - system.a() * (dt / 2.0))
        .try_inverse()
        .ok_or(LtiError::Singular("Tustin: I − A dt/2 (pole at 2/dt)"))?;
    let a = &minus * (&i + system.a() * (dt / 2.0));
    let b = &minus * system.b() * dt;
    let c = system.c() * &minus;
    let d = system.d() + system.c() * &minus * system.b() * (dt / 2.0);
    Ok(DiscreteStateSpace {
        system: StateSpace::new(a, b, c, d)?,
        dt,
    })
}

fn check_dt(dt: f64) -> Result<(), LtiError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(LtiError::InvalidParameter {
            name: "dt",
            reason: format!("sample time must be finite and > 0 s, got {dt}"),
        })
    }
}

impl DiscreteStateSpace {
    /// Wrap discrete matrices with their sample time `dt` (s).
    pub fn new(system: StateSpace, dt: f64) -> Result<Self, LtiError> {
        check_dt(dt)?;
        Ok(Self { system, dt })
    }

    /// The matrices (A, B, C, D of the difference equation).
    pub fn system(&self) -> &StateSpace {
        &self.system
    }

    /// Sample time, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// A zero initial state.
    pub fn zero_state(&self) -> DiscreteState {
        DiscreteState::zeros(self.system.n_states())
    }

    /// Output `y[k] = C x[k] + D u[k]` into the first p entries of `y`, without advancing.
    /// Allocation-free. Panics if `u` has fewer than m or `y` fewer than p entries.
    pub fn output(&self, state: &DiscreteState, u: &[f64], y: &mut [f64]) {
        let s = &self.system;
        let u = DVectorView::from_slice(u, s.n_inputs());
        let mut y = DVectorViewMut::from_slice(&mut y[..s.n_outputs()], s.n_outputs());
        y.gemv(1.0, s.c(), &state.x, 0.0);
        y.gemv(1.0, s.d(), &u, 1.0);
    }

    /// One step: writes `y[k] = C x[k] + D u[k]` into `y` and advances
    /// `x ← A x + B u`. Allocation-free.
    pub fn step(&self, state: &mut DiscreteState, u: &[f64], y: &mut [f64]) {
        self.output(state, u, y);
        let s = &self.system;
        let uv = DVectorView::from_slice(u, s.n_inputs());
        state.scratch.gemv(1.0, s.a(), &state.x, 0.0);
        state.scratch.gemv(1.0, s.b(), &uv, 1.0);
        std::mem::swap(&mut state.x, &mut state.scratch);
    }

    /// Eigenvalues of A (z-plane poles).
    pub fn poles(&self) -> Result<Vec<Complex>, LtiError> {
        eigenvalues(self.system.a(), "discrete poles")
    }

    /// True when every pole lies strictly inside the unit circle.
    pub fn is_stable(&self) -> Result<bool, LtiError> {
        Ok(self.poles()?.iter().all(|p| p.norm() < 1.0))
    }

    /// Steady-state gain `C (I − A)⁻¹ B + D`.
    pub fn dc_gain(&self) -> Result<DMatrix<f64>, LtiError> {
        let s = &self.system;
        let n = s.n_states();
        let x = (DMatrix::identity(n, n) - s.a())
            .lu()
            .solve(s.b())
            .ok_or(LtiError::Singular("I − A (pole at z = 1)"))?;
        Ok(s.c() * x + s.d())
    }

    /// Frequency response at `omega` rad/s: the transfer matrix at `z = e^{jω dt}`.
    pub fn frequency_response(&self, omega: f64) -> Result<DMatrix<Complex>, LtiError> {
        self.system.eval(Complex::new(0.0, omega * self.dt).exp())
    }

    /// SISO transfer function in z (polynomials highest power first; delay 0), not minimal.
    pub fn to_transfer_function(
        &self,
        input: usize,
        output: usize,
    ) -> Result<TransferFunction, LtiError> {
        self.system.to_transfer_function(input, output)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::Polynomial;

    #[test]
    fn zoh_of_first_order_lag_is_analytic() {
        // a/(s + a) → Φ = e^{−a dt}, Γ·C = 1 − e^{−a dt} (textbook ZOH result).
        let a = 3.0;
        let dt = 0.012;
        let g =
            TransferFunction::new(Polynomial::constant(a), Polynomial::new(vec![1.0, a])).unwrap();
        let d = zoh(&StateSpace::from_transfer_function(&g).unwrap(), dt).unwrap();
        let s = d.system();
        assert!((s.a()[(0, 0)] - (-a * dt).exp()).abs() < 1e-15);
        let gc = s.b()[(0, 0)] * s.c()[(0, 0)];
        assert!((gc - (1.0 - (-a * dt).exp())).abs() < 1e-15);
        assert!((d.dc_gain().unwrap()[(0, 0)] - 1.0).abs() < 1e-13);
    }

    #[test]
    fn zoh_matches_series_expanded_exponential() {
        // Φ = Σ (A dt)^k / k!, Γ = Σ A^k dt^(k+1) / (k+1)! · B, summed to convergence (an
        // independent computation of the ZOH integrals) for a 3-state, 2-input system.
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -6.0, -11.0, -6.0]);
        let b = DMatrix::from_row_slice(3, 2, &[0.0, 1.0, 0.0, 0.5, 1.0, -2.0]);
        let sys = StateSpace::new(
            a.clone(),
            b.clone(),
            DMatrix::identity(3, 3),
            DMatrix::zeros(3, 2),
        )
        .unwrap();
        let dt = 0.05;
        let d = zoh(&sys, dt).unwrap();
        let mut phi = DMatrix::<f64>::identity(3, 3);
        let mut gamma_sum = DMatrix::<f64>::identity(3, 3) * dt;
        let mut term = DMatrix::<f64>::identity(3, 3);
        for k in 1..40 {
            term = &term * &a * (dt / k as f64); // (A dt)^k / k!
            phi += &term;
            gamma_sum += &term * (dt / (k + 1) as f64);
        }
        assert!((d.system().a() - &phi).amax() < 1e-14);
        assert!((d.system().b() - gamma_sum * &b).amax() < 1e-14);
    }

    #[test]
    fn tustin_preserves_dc_gain_and_matches_at_low_frequency() {
        let g = TransferFunction::new(
            Polynomial::constant(4.0),
            Polynomial::new(vec![1.0, 0.8, 4.0]),
        )
        .unwrap();
        let ss = StateSpace::from_transfer_function(&g).unwrap();
        let d = tustin(&ss, 0.01).unwrap();
        // Tustin maps s = 0 to z = 1 exactly: DC gain 1 (4/4).
        assert!((d.dc_gain().unwrap()[(0, 0)] - 1.0).abs() < 1e-12);
        // At ω = 1 rad/s the warping error (ω dt/2)² ≈ 2.5e-5 bounds the deviation.
        let e = d.frequency_response(1.0).unwrap()[(0, 0)] - g.frequency_response(1.0);
        assert!(e.norm() < 1e-4, "{e}");
    }

    #[test]
    fn stepping_matches_matrix_powers() {
        // Impulse response h[k] = C A^{k−1} B: the stepper must reproduce it.
        let g = TransferFunction::new(
            Polynomial::new(vec![1.0, 2.0]),
            Polynomial::new(vec![1.0, 0.5, 2.0]),
        )
        .unwrap();
        let d = zoh(&StateSpace::from_transfer_function(&g).unwrap(), 0.1).unwrap();
        let mut st = d.zero_state();
        let mut y = [0.0];
        d.step(&mut st, &[1.0], &mut y);
        let s = d.system();
        let mut ak = DMatrix::<f64>::identity(2, 2);
        for _ in 0..20 {
            d.step(&mut st, &[0.0], &mut y);
            let h = (s.c() * &ak * s.b())[(0, 0)];
            assert!((y[0] - h).abs() < 1e-14);
            ak = s.a() * ak;
        }
    }
}
