//! Closed-loop stability of `L/(1+L)` by the Nyquist criterion, evaluated numerically, so loops
//! with exact pure delays can be checked.

use super::Complex;

/// Contour and resolution of the Nyquist evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct NyquistSettings {
    /// Radius of the indentation around s = 0 (open-loop integrators), rad/s. Default 1e-6.
    pub indentation_radius: f64,
    /// Highest frequency on the imaginary axis, rad/s; L must be ≈ 0 beyond. Default 1e5.
    pub omega_max: f64,
    /// Initial samples along the contour. Default 4000.
    pub samples: usize,
    /// Largest accepted phase step of 1 + L between samples, rad; steps above it are bisected.
    /// Default 0.2.
    pub max_phase_step: f64,
}

impl Default for NyquistSettings {
    fn default() -> Self {
        Self {
            indentation_radius: 1e-6,
            omega_max: 1e5,
            samples: 4000,
            max_phase_step: 0.2,
        }
    }
}

/// Number of closed-loop poles of `L/(1+L)` in the open right half plane:
/// `Z = P + N`, with `P = open_loop_rhp_poles` (RHP poles of L, which the caller knows from its
/// rational factors) and `N` the clockwise encirclements of −1 by L along the Nyquist contour
/// (up the imaginary axis, around s = 0 on the right by a small quarter circle). `open_loop(s)`
/// evaluates L at complex s (a delay `e^{−sτ}` is fine: it is bounded on the RHP arc). L must be
/// strictly proper (→ 0 at `omega_max`). 0 means stable.
pub fn nyquist_closed_loop_rhp_poles(
    open_loop: &dyn Fn(Complex) -> Complex,
    open_loop_rhp_poles: usize,
    settings: &NyquistSettings,
) -> i64 {
    let eps = settings.indentation_radius;
    let split = 0.05;
    let path = |t: f64| -> Complex {
        if t <= split {
            Complex::from_polar(eps, (t / split) * std::f64::consts::FRAC_PI_2)
        } else {
            let u = (t - split) / (1.0 - split);
            Complex::new(0.0, eps * (settings.omega_max / eps).powf(u))
        }
    };
    let f = |t: f64| Complex::new(1.0, 0.0) + open_loop(path(t));
    let n = settings.samples.max(2);
    let mut total = 0.0;
    let mut t0 = 0.0;
    let mut f0 = f(t0);
    for i in 1..=n {
        let t1 = i as f64 / n as f64;
        let f1 = f(t1);
        total += phase_change(&f, t0, f0, t1, f1, settings.max_phase_step, 40);
        t0 = t1;
        f0 = f1;
    }
    // Conjugate symmetry: the lower half of the contour adds the same change.
    let counter_clockwise = (2.0 * total / std::f64::consts::TAU).round() as i64;
    open_loop_rhp_poles as i64 - counter_clockwise
}

/// Phase change of `f` from t0 to t1, bisecting until each step is below `max_step`.
fn phase_change(
    f: &dyn Fn(f64) -> Complex,
    t0: f64,
    f0: Complex,
    t1: f64,
    f1: Complex,
    max_step: f64,
    depth: u32,
) -> f64 {
    let step = (f1 / f0).arg();
    if step.abs() <= max_step || depth == 0 {
        return step;
    }
    let tm = 0.5 * (t0 + t1);
    let fm = f(tm);
    phase_change(f, t0, f0, tm, fm, max_step, depth - 1)
        + phase_change(f, tm, fm, t1, f1, max_step, depth - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrator_with_delay_stability_boundary() {
        // L = K e^{−sτ}/s is closed-loop stable iff Kτ < π/2 (analytic); τ = 0.25 → K < 2π.
        let s = NyquistSettings::default();
        let l = |k: f64| move |z: Complex| (-z * 0.25).exp() * k / z;
        assert_eq!(nyquist_closed_loop_rhp_poles(&l(6.0), 0, &s), 0);
        assert_eq!(nyquist_closed_loop_rhp_poles(&l(6.6), 0, &s), 2);
    }

    #[test]
    fn unstable_open_loop_stabilised_by_feedback() {
        // L = K/(s − 1): closed-loop pole at 1 − K, stable iff K > 1 (P = 1).
        let s = NyquistSettings::default();
        let l = |k: f64| move |z: Complex| Complex::new(k, 0.0) / (z - 1.0);
        assert_eq!(nyquist_closed_loop_rhp_poles(&l(2.0), 1, &s), 0);
        assert_eq!(nyquist_closed_loop_rhp_poles(&l(0.5), 1, &s), 1);
    }
}
