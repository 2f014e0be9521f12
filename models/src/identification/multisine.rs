//! The multisine excitation of paper section 4.1: a sum of sines (15 by default) between 0.3 and
//! 45 rad/s with random phases, applied as the reference specific force f̂ of one axis (m/s²).
//! Every frequency lies exactly on a bin of the FFT of one period, so a record of whole periods
//! has no leakage and eq. (9) is evaluated exactly at the excited lines.

use super::bla::{LineSelection, RecordLayout};
use super::error::IdentificationError;
use super::split_mix::SplitMix64;
use std::f64::consts::TAU;

/// How the amplitude of each sine depends on its frequency.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum AmplitudeShape {
    /// Every sine has `amplitude_mps2`.
    Flat,
    /// `amplitude_mps2 · min(1, (ω/corner)²)`: constant displacement amplitude below the corner
    /// (rad/s), so the low lines do not ask the simulator for metres of travel.
    ConstantDisplacementBelow {
        /// Corner frequency, rad/s (> 0).
        corner_rad_s: f64,
    },
}

/// Design settings of the multisine. Defaults: the MPMCA cycle (12 ms), 3490 samples per period
/// (41.88 s, frequency resolution 0.150 rad/s, so bin 2 = 0.300 rad/s), 15 lines in
/// [0.3, 45] rad/s, 0.1 m/s² per line with constant displacement below 1.5 rad/s, seed 8.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MultisineSettings {
    /// Sample time of the record, s. Default 0.012 (the MPMCA cycle).
    pub sample_time_s: f64,
    /// Samples in one period N; the period is `N · sample_time_s`. Default 3490.
    pub samples_per_period: usize,
    /// Number of sines. Default 15 (paper section 4.1).
    pub line_count: usize,
    /// Lowest allowed frequency, rad/s. Default 0.3.
    pub omega_min_rad_s: f64,
    /// Highest allowed frequency, rad/s. Default 45.
    pub omega_max_rad_s: f64,
    /// Amplitude of each sine (before the shape), m/s². Default 0.1.
    pub amplitude_mps2: f64,
    /// Frequency dependence of the amplitude. Default constant displacement below 1.5 rad/s.
    pub amplitude_shape: AmplitudeShape,
    /// Seed of the random phases. Default 8.
    pub seed: u64,
}

impl Default for MultisineSettings {
    fn default() -> Self {
        Self {
            sample_time_s: 0.012,
            samples_per_period: 3490,
            line_count: 15,
            omega_min_rad_s: 0.3,
            omega_max_rad_s: 45.0,
            amplitude_mps2: 0.1,
            amplitude_shape: AmplitudeShape::ConstantDisplacementBelow { corner_rad_s: 1.5 },
            seed: 8,
        }
    }
}

/// One sine of the multisine: `amplitude · cos(ω t + phase)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MultisineLine {
    /// FFT bin k of one period: ω = 2π k / (N · dt).
    pub bin: usize,
    /// Frequency ω, rad/s.
    pub omega_rad_s: f64,
    /// Amplitude, m/s².
    pub amplitude_mps2: f64,
    /// Phase at t = 0, rad, in [0, 2π).
    pub phase_rad: f64,
}

/// A designed multisine: f̂(t) = Σ amplitude_k · cos(ω_k t + phase_k), periodic with
/// `samples_per_period · sample_time_s`, t = 0 at sample 0.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Multisine {
    sample_time_s: f64,
    samples_per_period: usize,
    lines: Vec<MultisineLine>,
}

impl Multisine {
    /// Places `line_count` lines, log-spaced, on the bins of one period inside
    /// [omega_min, omega_max] (below Nyquist), distinct bins, with phases uniform in [0, 2π)
    /// drawn from `seed`.
    pub fn design(settings: &MultisineSettings) -> Result<Self, IdentificationError> {
        let invalid = |name, reason: String| IdentificationError::InvalidSetting { name, reason };
        let dt = settings.sample_time_s;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(invalid("sample_time_s", format!("must be > 0 s, got {dt}")));
        }
        let n = settings.samples_per_period;
        if n < 4 {
            return Err(invalid(
                "samples_per_period",
                format!("must be ≥ 4, got {n}"),
            ));
        }
        let (lo, hi) = (settings.omega_min_rad_s, settings.omega_max_rad_s);
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
            return Err(invalid(
                "omega_min_rad_s",
                format!("need 0 < omega_min < omega_max, got [{lo}, {hi}] rad/s"),
            ));
        }
        if !(settings.amplitude_mps2.is_finite() && settings.amplitude_mps2 > 0.0) {
            return Err(invalid(
                "amplitude_mps2",
                format!("must be > 0, got {}", settings.amplitude_mps2),
            ));
        }
        if let AmplitudeShape::ConstantDisplacementBelow { corner_rad_s } = settings.amplitude_shape
        {
            if !(corner_rad_s.is_finite() && corner_rad_s > 0.0) {
                return Err(invalid(
                    "amplitude_shape",
                    format!("corner must be > 0 rad/s, got {corner_rad_s}"),
                ));
            }
        }
        let count = settings.line_count;
        if count == 0 {
            return Err(invalid("line_count", "must be ≥ 1".into()));
        }
        let resolution = TAU / (n as f64 * dt);
        // Bins inside [lo, hi] (a relative 1e-9 slack so a bin at exactly lo counts) and below
        // Nyquist (k < N/2, so each line has its own conjugate bin).
        let k_min = ((lo / resolution) * (1.0 - 1e-9)).ceil().max(1.0) as usize;
        let k_max = (((hi / resolution) * (1.0 + 1e-9)).floor() as usize).min((n - 1) / 2);
        if k_max < k_min || k_max - k_min + 1 < count {
            return Err(invalid(
                "line_count",
                format!(
                    "{count} lines do not fit on the bins between {lo} and {hi} rad/s at a \
                     resolution of {resolution:.5} rad/s (N = {n}, dt = {dt} s): only bins \
                     {k_min}..={k_max}; lengthen the period or widen the band"
                ),
            ));
        }
        let mut bins: Vec<usize> = (0..count)
            .map(|j| {
                if count == 1 {
                    return k_min;
                }
                let x = j as f64 / (count - 1) as f64;
                let k = ((k_min as f64).ln() * (1.0 - x) + (k_max as f64).ln() * x).exp();
                (k.round() as usize).clamp(k_min, k_max)
            })
            .collect();
        // Make them distinct: push up where rounding collided, then down from the top.
        for j in 1..count {
            bins[j] = bins[j].max(bins[j - 1] + 1);
        }
        bins[count - 1] = bins[count - 1].min(k_max);
        for j in (0..count - 1).rev() {
            bins[j] = bins[j].min(bins[j + 1] - 1);
        }
        let mut rng = SplitMix64::new(settings.seed);
        let lines = bins
            .into_iter()
            .map(|bin| {
                let omega = bin as f64 * resolution;
                let shape = match settings.amplitude_shape {
                    AmplitudeShape::Flat => 1.0,
                    AmplitudeShape::ConstantDisplacementBelow { corner_rad_s } => {
                        (omega / corner_rad_s).powi(2).min(1.0)
                    }
                };
                MultisineLine {
                    bin,
                    omega_rad_s: omega,
                    amplitude_mps2: settings.amplitude_mps2 * shape,
                    phase_rad: TAU * rng.uniform(),
                }
            })
            .collect();
        Ok(Self {
            sample_time_s: dt,
            samples_per_period: n,
            lines,
        })
    }

    /// Sample time, s.
    pub fn sample_time_s(&self) -> f64 {
        self.sample_time_s
    }

    /// Samples per period N.
    pub fn samples_per_period(&self) -> usize {
        self.samples_per_period
    }

    /// Period, s.
    pub fn period_s(&self) -> f64 {
        self.samples_per_period as f64 * self.sample_time_s
    }

    /// Frequency resolution 2π/period, rad/s (spacing of the FFT bins).
    pub fn frequency_resolution_rad_s(&self) -> f64 {
        TAU / self.period_s()
    }

    /// The sines, ascending in frequency.
    pub fn lines(&self) -> &[MultisineLine] {
        &self.lines
    }

    /// The FFT bins of the lines, ascending.
    pub fn bins(&self) -> Vec<usize> {
        self.lines.iter().map(|l| l.bin).collect()
    }

    /// f̂ at continuous time `t_s` (s), m/s².
    pub fn value(&self, t_s: f64) -> f64 {
        self.lines
            .iter()
            .map(|l| l.amplitude_mps2 * (l.omega_rad_s * t_s + l.phase_rad).cos())
            .sum()
    }

    /// f̂ at sample `index` (t = index · dt), m/s², with the phase reduced modulo the period
    /// (k · index mod N) so every period repeats to the last bit.
    pub fn sample(&self, index: usize) -> f64 {
        let n = self.samples_per_period;
        let i = index % n;
        self.lines
            .iter()
            .map(|l| {
                let turns = ((l.bin * i) % n) as f64 / n as f64;
                l.amplitude_mps2 * (TAU * turns + l.phase_rad).cos()
            })
            .sum()
    }

    /// `count` samples from index 0.
    pub fn samples(&self, count: usize) -> Vec<f64> {
        (0..count).map(|i| self.sample(i)).collect()
    }

    /// Record layout for a record that starts at sample 0 of this multisine and skips
    /// `lead_in_samples` before the first analysed period.
    pub fn layout(&self, lead_in_samples: usize) -> RecordLayout {
        RecordLayout {
            samples_per_period: self.samples_per_period,
            lead_in_samples,
        }
    }

    /// The known excited bins as a line selection for eq. (9).
    pub fn line_selection(&self) -> LineSelection {
        LineSelection::Bins(self.bins())
    }
}
