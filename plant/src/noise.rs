//! A small, explicitly seeded Gaussian noise source (the project's SplitMix64 + Box–Muller),
//! rather than `rand` so that the sequence for a seed never changes with a dependency
//! upgrade: the same seed gives bit-identical IMU noise on every build.

/// Deterministic standard-normal generator.
#[derive(Debug, Clone)]
pub(crate) struct GaussianNoise {
    bits: models::identification::SplitMix64,
    spare: Option<f64>,
}

impl GaussianNoise {
    /// A generator whose sequence depends only on `seed`.
    pub(crate) fn new(seed: u64) -> GaussianNoise {
        GaussianNoise {
            bits: models::identification::SplitMix64::new(seed),
            spare: None,
        }
    }

    /// Uniform in (0, 1] (never 0, so its logarithm is finite).
    fn uniform(&mut self) -> f64 {
        ((self.bits.next_u64() >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64)
    }

    /// One standard-normal sample (mean 0, variance 1).
    pub(crate) fn standard_normal(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let u1 = self.uniform();
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let a = 2.0 * std::f64::consts::PI * u2;
        self.spare = Some(r * a.sin());
        r * a.cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_have_unit_variance_and_repeat_per_seed() {
        // Sample moments of 200 000 draws: mean within 4σ/√n = 0.009, variance within 0.02.
        let mut g = GaussianNoise::new(7);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| g.standard_normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.009, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "variance {var}");
        let mut h = GaussianNoise::new(7);
        assert!(xs
            .iter()
            .take(100)
            .all(|&x| x.to_bits() == h.standard_normal().to_bits()));
        let mut other = GaussianNoise::new(8);
        assert_ne!(xs[0].to_bits(), other.standard_normal().to_bits());
    }
}
