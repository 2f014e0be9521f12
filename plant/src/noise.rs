//! A small, explicitly seeded Gaussian noise source (SplitMix64 + Box–Muller). Implemented here
//! rather than taken from `rand` so that the sequence for a seed never changes with a dependency
//! upgrade: the same seed gives bit-identical IMU noise on every build.

/// Deterministic standard-normal generator.
#[derive(Debug, Clone)]
pub(crate) struct GaussianNoise {
    state: u64,
    spare: Option<f64>,
}

impl GaussianNoise {
    /// A generator whose sequence depends only on `seed`.
    pub(crate) fn new(seed: u64) -> GaussianNoise {
        GaussianNoise {
            state: seed,
            spare: None,
        }
    }

    fn next_u64(&mut self) -> u64 {
        // SplitMix64 (Steele, Lea, Flood 2014).
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64)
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
