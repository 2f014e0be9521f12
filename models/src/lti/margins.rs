//! Crossover frequency, phase margin and gain margin of an open loop, from its frequency
//! response (so pure delays are exact).

use super::Complex;

/// Where and how finely to search for crossings.
#[derive(Debug, Clone, PartialEq)]
pub struct MarginSettings {
    /// Lowest frequency searched, rad/s. Default 1e-3.
    pub omega_min: f64,
    /// Highest frequency searched, rad/s. Default 1e3.
    pub omega_max: f64,
    /// Log-spaced grid points before bisection refinement. Default 20 000.
    pub grid_points: usize,
}

impl Default for MarginSettings {
    fn default() -> Self {
        Self {
            omega_min: 1e-3,
            omega_max: 1e3,
            grid_points: 20_000,
        }
    }
}

/// Stability margins of an open loop L(jω) under negative feedback.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LoopMargins {
    /// Crossover frequency ωc, rad/s: the last (highest) frequency where |L| = 1. None if |L|
    /// never crosses 1 in the searched band.
    pub crossover_rad_s: Option<f64>,
    /// Phase margin, degrees: `180° + ∠L(jωc)`, wrapped to (−180°, 180°].
    pub phase_margin_deg: Option<f64>,
    /// Phase-crossover frequency ω180 (rad/s) used for the gain margin: of all frequencies where
    /// ∠L = −180° (mod 360°), the one whose |L| is closest to 1 (the most critical).
    pub phase_crossover_rad_s: Option<f64>,
    /// Gain margin `1/|L(jω180)|` (absolute; > 1 means the gain may grow by that factor).
    pub gain_margin: Option<f64>,
    /// Gain margin in dB, `20 log10(gain_margin)`.
    pub gain_margin_db: Option<f64>,
}

/// Crossover and margins of `open_loop(ω)` (complex L(jω), ω in rad/s).
pub fn margins(open_loop: &dyn Fn(f64) -> Complex, settings: &MarginSettings) -> LoopMargins {
    let grid = super::log_space(settings.omega_min, settings.omega_max, settings.grid_points);
    let log_mag = |w: f64| open_loop(w).norm().ln();
    let imag = |w: f64| open_loop(w).im;
    let mut crossover = None;
    let mut phase_crossings: Vec<f64> = Vec::new();
    for pair in grid.windows(2) {
        let (w0, w1) = (pair[0], pair[1]);
        let (l0, l1) = (open_loop(w0), open_loop(w1));
        let (m0, m1) = (l0.norm().ln(), l1.norm().ln());
        if m0.is_finite() && m1.is_finite() && (m0 >= 0.0) != (m1 >= 0.0) {
            crossover = Some(bisect(&log_mag, w0, w1, m0));
        }
        if l0.re < 0.0 && l1.re < 0.0 && (l0.im >= 0.0) != (l1.im >= 0.0) {
            phase_crossings.push(bisect(&imag, w0, w1, l0.im));
        }
    }
    let phase_margin = crossover.map(|wc| {
        let pm = 180.0 + open_loop(wc).arg().to_degrees();
        wrap_degrees(pm)
    });
    let critical = phase_crossings
        .iter()
        .copied()
        .min_by(|a, b| log_mag(*a).abs().total_cmp(&log_mag(*b).abs()));
    let gain_margin = critical.map(|w| 1.0 / open_loop(w).norm());
    LoopMargins {
        crossover_rad_s: crossover,
        phase_margin_deg: phase_margin,
        phase_crossover_rad_s: critical,
        gain_margin,
        gain_margin_db: gain_margin.map(|g| 20.0 * g.log10()),
    }
}

/// Root of `f` in [a, b] (geometric bisection, 60 halvings), given `f(a)`.
fn bisect(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, mut fa: f64) -> f64 {
    for _ in 0..60 {
        let m = (a * b).sqrt();
        let fm = f(m);
        if (fm >= 0.0) == (fa >= 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    (a * b).sqrt()
}

/// Wrap an angle in degrees to (−180, 180].
fn wrap_degrees(x: f64) -> f64 {
    let y = x - 360.0 * (x / 360.0).round();
    if y <= -180.0 {
        y + 360.0
    } else {
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrator_with_delay_has_analytic_margins() {
        // L = K e^{−sτ}/s: |L| = K/ω → ωc = K; PM = 90° − Kτ (deg); phase −180° at ω = π/(2τ),
        // GM = ω180/K. K = 2, τ = 0.25: ωc = 2, PM = 90 − 28.648 = 61.352°, ω180 = 2π, GM = π.
        let (k, tau) = (2.0, 0.25);
        let l = |w: f64| Complex::new(0.0, -w * tau).exp() * k / Complex::new(0.0, w);
        let m = margins(&l, &MarginSettings::default());
        assert!((m.crossover_rad_s.unwrap() - 2.0).abs() < 1e-9);
        assert!((m.phase_margin_deg.unwrap() - (90.0 - (k * tau).to_degrees())).abs() < 1e-7);
        assert!((m.phase_crossover_rad_s.unwrap() - std::f64::consts::TAU).abs() < 1e-8);
        assert!((m.gain_margin.unwrap() - std::f64::consts::PI).abs() < 1e-8);
    }
}
