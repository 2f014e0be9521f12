//! Seeded coloured noise: white Gaussian noise through a 2nd-order low-pass.

use nalgebra::{Matrix3, Vector2};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Damping of the colouring low-pass ω²/(s² + 2ζωs + ω²).
pub const COLOURING_DAMPING: f64 = 0.7;

/// Gaussian white noise through ω²/(s² + 2ζωs + ω²) (ζ = 0.7), discretised exactly (ZOH),
/// scaled so its stationary RMS is `rms`. Deterministic for a seed.
#[derive(Debug)]
pub struct ColouredNoise {
    rng: StdRng,
    phi: nalgebra::Matrix2<f64>,
    gamma: Vector2<f64>,
    x: Vector2<f64>,
    input_std: f64,
    spare: Option<f64>,
}

impl ColouredNoise {
    /// Noise of stationary RMS `rms` (signal units), corner `bandwidth` rad/s, step `dt` s.
    ///
    /// The white input's standard deviation σ_w = rms·√(4ζ/(ω·dt)) follows from the
    /// low-pass's noise bandwidth ∫|H(jω)|² dω/2π = ω/(4ζ) for a white density σ_w²·dt
    /// (accurate for ω·dt ≪ 1: 8 rad/s × 6 ms = 0.05).
    pub fn new(rms: f64, bandwidth: f64, dt: f64, seed: u64) -> Self {
        let w = bandwidth;
        let mut m = Matrix3::zeros();
        m[(0, 1)] = dt;
        m[(1, 0)] = -w * w * dt;
        m[(1, 1)] = -2.0 * COLOURING_DAMPING * w * dt;
        m[(1, 2)] = w * w * dt;
        let e = m.exp();
        Self {
            rng: StdRng::seed_from_u64(seed),
            phi: e.fixed_view::<2, 2>(0, 0).into_owned(),
            gamma: e.fixed_view::<2, 1>(0, 2).into_owned(),
            x: Vector2::zeros(),
            input_std: rms * (4.0 * COLOURING_DAMPING / (w * dt)).sqrt(),
            spare: None,
        }
    }

    /// A standard normal draw (Box–Muller, both values used).
    fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1: f64 = 1.0 - self.rng.random::<f64>(); // (0, 1]
        let u2: f64 = self.rng.random::<f64>();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (2.0 * std::f64::consts::PI * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// The next sample.
    pub fn next_sample(&mut self) -> f64 {
        let u = self.input_std * self.normal();
        self.x = self.phi * self.x + self.gamma * u;
        self.x[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stationary_rms_matches_the_setting_and_is_deterministic() {
        // 2 × 10⁵ samples (1200 s, ≈ 1500 correlation times of 1/ζω): the sample RMS is within
        // a few % of the target (theory: the ω/(4ζ) noise bandwidth).
        let mut n = ColouredNoise::new(0.02, 8.0, 0.006, 3);
        let samples: Vec<f64> = (0..200_000).map(|_| n.next_sample()).collect();
        let rms = (samples.iter().map(|v| v * v).sum::<f64>() / samples.len() as f64).sqrt();
        assert!((rms / 0.02 - 1.0).abs() < 0.05, "rms {rms}");
        let mut again = ColouredNoise::new(0.02, 8.0, 0.006, 3);
        assert_eq!(again.next_sample(), samples[0]);
        let mut other = ColouredNoise::new(0.02, 8.0, 0.006, 4);
        assert_ne!(other.next_sample(), samples[0]);
    }
}
