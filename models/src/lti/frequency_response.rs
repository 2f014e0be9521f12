//! Sampled frequency responses (Bode data).

use super::Complex;

/// One point of a Bode plot.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BodePoint {
    /// Frequency, rad/s.
    pub omega: f64,
    /// Magnitude |H(jω)| (absolute, not dB).
    pub magnitude: f64,
    /// Phase ∠H(jω), degrees, unwrapped continuously along the frequency grid starting from the
    /// principal value (−180°, 180°] at the first frequency.
    pub phase_deg: f64,
}

/// `n` logarithmically spaced frequencies from `lo` to `hi` (both included, rad/s).
pub fn log_space(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n < 2 {
        return vec![lo];
    }
    let (a, b) = (lo.ln(), hi.ln());
    (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// Bode data of `response(ω)` (the complex frequency response, ω in rad/s) on `omegas`.
pub fn bode(response: &dyn Fn(f64) -> Complex, omegas: &[f64]) -> Vec<BodePoint> {
    let mut out = Vec::with_capacity(omegas.len());
    let mut previous: Option<f64> = None;
    for &omega in omegas {
        let h = response(omega);
        let mut phase = h.arg().to_degrees();
        if let Some(p) = previous {
            phase += 360.0 * ((p - phase) / 360.0).round();
        }
        previous = Some(phase);
        out.push(BodePoint {
            omega,
            magnitude: h.norm(),
            phase_deg: phase,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delay_phase_unwraps_linearly() {
        // e^{−jω·0.25} has phase −0.25ω rad exactly, far beyond −180°.
        let omegas = log_space(0.1, 100.0, 400);
        let b = bode(&|w| Complex::new(0.0, -0.25 * w).exp(), &omegas);
        for p in &b {
            assert!((p.phase_deg + (0.25 * p.omega).to_degrees()).abs() < 1e-9);
            assert!((p.magnitude - 1.0).abs() < 1e-15);
        }
    }
}
