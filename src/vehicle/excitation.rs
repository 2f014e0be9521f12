//! Direct reference excitations for the oscillation-model experiments: doublets (Table 3,
//! Fig. 4/5) and sums of sines (identification, eq. (9)). Their future is known exactly.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use super::vehicle_settings::{Channel, DoubletSettings, SumOfSinesSettings};

/// Rest value of the reference [fx, fy, fz, ωx, ωy, ωz] (H; m/s², rad/s).
pub const REST: [f64; 6] = [0.0, 0.0, models::helicopter::GRAVITY, 0.0, 0.0, 0.0];

/// A reference signal known in closed form.
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// Doublets on one channel.
    Doublet(DoubletSettings),
    /// A multisine on one channel.
    SumOfSines(SumOfSines),
}

/// A multisine: Σ a sin(k_i ω₀ t + φ_i) on one channel.
#[derive(Debug, Clone, PartialEq)]
pub struct SumOfSines {
    /// Channel excited.
    pub channel: Channel,
    /// Frequencies, rad/s (integer multiples of 2π/period).
    pub frequencies: Vec<f64>,
    /// Phases, rad.
    pub phases: Vec<f64>,
    /// Amplitude of each sine (m/s² or rad/s).
    pub amplitude: f64,
}

impl SumOfSines {
    /// Frequencies log-spaced on the grid of multiples of 2π/period in
    /// [frequency_min, frequency_max] (distinct), phases uniform from `seed`, equal amplitudes
    /// rms·√(2/count) so the sum's RMS over a period is `rms`.
    pub fn new(s: &SumOfSinesSettings, seed: u64) -> SumOfSines {
        let base = 2.0 * std::f64::consts::PI / s.period;
        let kmin = (s.frequency_min / base).ceil().max(1.0);
        let kmax = (s.frequency_max / base).floor().max(kmin);
        let mut ks: Vec<f64> = Vec::with_capacity(s.count);
        for i in 0..s.count {
            let frac = if s.count == 1 {
                0.0
            } else {
                i as f64 / (s.count - 1) as f64
            };
            let mut k = (kmin.ln() + frac * (kmax.ln() - kmin.ln())).exp().round();
            if let Some(&last) = ks.last() {
                k = k.max(last + 1.0);
            }
            ks.push(k);
        }
        // Pushing up may overrun kmax; pull the tail back down into distinct slots.
        for i in (0..ks.len()).rev() {
            let cap = kmax - (ks.len() - 1 - i) as f64;
            if ks[i] > cap {
                ks[i] = cap;
            }
        }
        let mut rng = StdRng::seed_from_u64(seed);
        SumOfSines {
            channel: s.channel,
            frequencies: ks.iter().map(|k| k * base).collect(),
            phases: (0..s.count)
                .map(|_| rng.random::<f64>() * 2.0 * std::f64::consts::PI)
                .collect(),
            amplitude: s.rms * (2.0 / s.count as f64).sqrt(),
        }
    }
}

impl Excitation {
    /// The reference at time `t` s.
    pub fn value(&self, t: f64) -> [f64; 6] {
        let mut y = REST;
        match self {
            Excitation::Doublet(d) => {
                let mut local = t - d.start;
                if d.repeat > 0.0 && local >= 0.0 {
                    local %= d.repeat;
                }
                let v = if (0.0..d.half_period).contains(&local) {
                    d.amplitude
                } else if (d.half_period..2.0 * d.half_period).contains(&local) {
                    -d.amplitude
                } else {
                    0.0
                };
                y[d.channel.index()] += v;
            }
            Excitation::SumOfSines(m) => {
                let v: f64 = m
                    .frequencies
                    .iter()
                    .zip(&m.phases)
                    .map(|(w, p)| m.amplitude * (w * t + p).sin())
                    .sum();
                y[m.channel.index()] += v;
            }
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn doublet_shape() {
        let d = Excitation::Doublet(DoubletSettings {
            channel: Channel::Fy,
            amplitude: 1.0,
            half_period: 1.0,
            start: 2.0,
            repeat: 10.0,
        });
        // Rest before 2 s, +1 in [2, 3), −1 in [3, 4), rest, again at 12 s.
        assert_eq!(d.value(1.9)[1], 0.0);
        assert_eq!(d.value(2.5)[1], 1.0);
        assert_eq!(d.value(3.5)[1], -1.0);
        assert_eq!(d.value(5.0)[1], 0.0);
        assert_eq!(d.value(12.5)[1], 1.0);
        assert_eq!(d.value(2.5)[2], REST[2]);
    }

    #[test]
    fn multisine_grid_and_rms() {
        // 15 sines in 0.3–45 rad/s on the 2π/20 s grid (0.314 rad/s): distinct multiples,
        // first ≥ 0.3, last ≤ 45; RMS over one period = 0.3 (orthogonal sines).
        let s = SumOfSinesSettings {
            channel: Channel::Fx,
            count: 15,
            frequency_min: 0.3,
            frequency_max: 45.0,
            period: 20.0,
            rms: 0.3,
        };
        let m = SumOfSines::new(&s, 1);
        let base = 2.0 * std::f64::consts::PI / 20.0;
        assert_eq!(m.frequencies.len(), 15);
        for w in m.frequencies.windows(2) {
            assert!(w[1] > w[0]);
        }
        for w in &m.frequencies {
            assert!(((w / base) - (w / base).round()).abs() < 1e-9);
        }
        assert!(m.frequencies[0] >= 0.3 && *m.frequencies.last().unwrap() <= 45.0);
        let e = Excitation::SumOfSines(m);
        let n = 20_000;
        let rms = ((0..n)
            .map(|i| e.value(i as f64 * 20.0 / n as f64)[0].powi(2))
            .sum::<f64>()
            / n as f64)
            .sqrt();
        assert!((rms - 0.3).abs() < 1e-3, "{rms}");
    }
}
