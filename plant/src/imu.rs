//! The inertial measurement unit on the cabin. It is rigidly fixed to the cabin body at
//! `offset_h` from the head point (H coordinates) with its axes along H, and reports, in H:
//! - specific force f = −a + R_HW g_W (eq. 6 convention; at rest and level f = [0, 0, +9.81]
//!   m/s²; an accelerometer itself reads −f), a being the acceleration of the IMU point;
//! - angular velocity ω of the cabin (rad/s).
//!
//! It is sampled every physics step: optional low-pass (second-order Butterworth), then bias
//! and white Gaussian noise (explicitly seeded) are applied per sample.

use serde::{Deserialize, Serialize};

use crate::error::PlantError;
use crate::low_pass::LowPass3;
use crate::noise::GaussianNoise;

/// IMU configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImuConfig {
    /// Position of the IMU relative to the head point, in H (m). Default [−0.2, 0.2, 0]:
    /// 20 cm behind and 20 cm to the right of the head, as in the paper's section 6.
    pub offset_h: [f64; 3],
    /// Standard deviation of white noise on each specific-force sample (m/s², per physics
    /// step). Default 0 (off).
    pub specific_force_noise_std: f64,
    /// Standard deviation of white noise on each angular-rate sample (rad/s). Default 0.
    pub angular_rate_noise_std: f64,
    /// Constant specific-force bias, H axes (m/s²). Default 0.
    pub specific_force_bias: [f64; 3],
    /// Constant angular-rate bias, H axes (rad/s). Default 0.
    pub angular_rate_bias: [f64; 3],
    /// Cutoff of the second-order Butterworth low-pass applied to both signals (Hz); `None`
    /// (default) for no filter. Must be below half the physics sampling rate.
    pub low_pass_cutoff_hz: Option<f64>,
    /// Seed of the noise generator. Default 1.
    pub seed: u64,
}

impl Default for ImuConfig {
    fn default() -> Self {
        ImuConfig {
            offset_h: [-0.2, 0.2, 0.0],
            specific_force_noise_std: 0.0,
            angular_rate_noise_std: 0.0,
            specific_force_bias: [0.0; 3],
            angular_rate_bias: [0.0; 3],
            low_pass_cutoff_hz: None,
            seed: 1,
        }
    }
}

impl ImuConfig {
    pub(crate) fn validate(&self, dt: f64) -> Result<(), PlantError> {
        let bad = |field: &str, message: String| PlantError::Config {
            field: format!("imu.{field}"),
            message,
        };
        if !self.offset_h.iter().all(|v| v.is_finite()) {
            return Err(bad("offset_h", "must be finite".into()));
        }
        for (field, v) in [
            ("specific_force_noise_std", self.specific_force_noise_std),
            ("angular_rate_noise_std", self.angular_rate_noise_std),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(field, format!("must be finite and ≥ 0, got {v}")));
            }
        }
        if !self
            .specific_force_bias
            .iter()
            .chain(self.angular_rate_bias.iter())
            .all(|v| v.is_finite())
        {
            return Err(bad("*_bias", "must be finite".into()));
        }
        if let Some(fc) = self.low_pass_cutoff_hz {
            if !(fc.is_finite() && fc > 0.0 && fc < 0.5 / dt) {
                return Err(bad(
                    "low_pass_cutoff_hz",
                    format!("must be in (0, {}) Hz, got {fc}", 0.5 / dt),
                ));
            }
        }
        Ok(())
    }
}

/// The IMU's signal chain (filter, bias, noise); the kinematics come from the plant.
#[derive(Debug, Clone)]
pub(crate) struct Imu {
    config: ImuConfig,
    filter_force: Option<LowPass3>,
    filter_rate: Option<LowPass3>,
    noise: GaussianNoise,
}

impl Imu {
    /// An IMU at rest reading `force_initial` (H, m/s²) and zero rate.
    pub(crate) fn new(config: ImuConfig, dt: f64, force_initial: [f64; 3]) -> Imu {
        let filter = |init| {
            config
                .low_pass_cutoff_hz
                .map(|fc| LowPass3::butterworth(fc, dt, init))
        };
        Imu {
            filter_force: filter(force_initial),
            filter_rate: filter([0.0; 3]),
            noise: GaussianNoise::new(config.seed),
            config,
        }
    }

    /// One sample: true specific force and rate (H) in, measured values out (in place).
    pub(crate) fn sample(&mut self, force: &mut [f64; 3], rate: &mut [f64; 3]) {
        if let Some(f) = &mut self.filter_force {
            f.filter(force);
        }
        if let Some(f) = &mut self.filter_rate {
            f.filter(rate);
        }
        for k in 0..3 {
            force[k] += self.config.specific_force_bias[k];
            rate[k] += self.config.angular_rate_bias[k];
            if self.config.specific_force_noise_std > 0.0 {
                force[k] += self.config.specific_force_noise_std * self.noise.standard_normal();
            }
            if self.config.angular_rate_noise_std > 0.0 {
                rate[k] += self.config.angular_rate_noise_std * self.noise.standard_normal();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bias_and_seeded_noise_are_applied() {
        // With bias b and noise σ, the sample mean is the truth + b (within 4σ/√n) and the
        // sample standard deviation σ (within 2 %); the same seed repeats bit for bit.
        let config = ImuConfig {
            specific_force_noise_std: 0.05,
            angular_rate_noise_std: 0.002,
            specific_force_bias: [0.1, -0.2, 0.3],
            angular_rate_bias: [0.01, 0.0, -0.01],
            ..ImuConfig::default()
        };
        let mut imu = Imu::new(config, 1e-3, [0.0, 0.0, 9.81]);
        let mut imu2 = Imu::new(config, 1e-3, [0.0, 0.0, 9.81]);
        let n = 40_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        let mut rate_sum = 0.0;
        for _ in 0..n {
            let mut f = [0.0, 0.0, 9.81];
            let mut w = [0.0; 3];
            imu.sample(&mut f, &mut w);
            let mut f2 = [0.0, 0.0, 9.81];
            let mut w2 = [0.0; 3];
            imu2.sample(&mut f2, &mut w2);
            assert_eq!(f[0].to_bits(), f2[0].to_bits());
            sum += f[2];
            sum2 += f[2] * f[2];
            rate_sum += w[2];
        }
        let mean = sum / n as f64;
        let std = (sum2 / n as f64 - mean * mean).sqrt();
        assert!(
            (mean - 10.11).abs() < 4.0 * 0.05 / (n as f64).sqrt(),
            "mean {mean}"
        );
        assert!((std - 0.05).abs() < 0.001, "std {std}");
        assert!((rate_sum / n as f64 + 0.01).abs() < 1e-4);
    }
}
