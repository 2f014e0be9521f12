//! The best linear approximation, eq. (9): `H̃o(ω) = S_{f̂,fm}(ω) / S_{f̂,fe}(ω)` at the excited
//! lines, with the cross-spectral densities averaged over the whole periods of the record
//! (`S_{a,b}(k) = (1/P) Σ_p conj(A_p(k)) B_p(k)`, A_p the FFT of period p). Because both
//! densities are taken against the reference f̂, whatever the MPMCA does between f̂ and the
//! expected f^e (scaling, washout, tilt) cancels in the ratio.

use super::error::IdentificationError;
use crate::lti::Complex;
use rustfft::FftPlanner;
use std::f64::consts::TAU;

/// Periods needed after the lead-in (two, so the spread over periods is defined).
pub const MIN_PERIODS: usize = 2;

/// Where the periods are in a record: sample `lead_in_samples` starts the first analysed period,
/// then whole periods of `samples_per_period` follow (a trailing partial period is ignored).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct RecordLayout {
    /// Samples per period N of the excitation.
    pub samples_per_period: usize,
    /// Samples skipped at the start (transient), typically one period.
    pub lead_in_samples: usize,
}

/// Which FFT bins of one period are the excited lines.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum LineSelection {
    /// Known bins (from the design), each in 1..N/2.
    Bins(Vec<usize>),
    /// Bins whose reference power (averaged over periods) exceeds `relative_threshold` times
    /// the strongest bin's (DC excluded). 1e-4 (−40 dB) suits a multisine recorded with six
    /// significant digits.
    Detect {
        /// Power ratio to the strongest bin, in (0, 1).
        relative_threshold: f64,
    },
}

/// Eq. (9) at one line, with its quality.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BlaLine {
    /// FFT bin k of one period.
    pub bin: usize,
    /// ω = 2πk/(N dt), rad/s.
    pub omega_rad_s: f64,
    /// H̃o(ω) (measured over expected specific force, dimensionless), real part.
    pub response_re: f64,
    /// H̃o(ω), imaginary part.
    pub response_im: f64,
    /// Magnitude-squared coherence γ² = |S_{f̂,fm}|² / (S_{f̂,f̂} S_{fm,fm}) in [0, 1]; 1 without noise.
    pub coherence_measured: f64,
    /// γ² = |S_{f̂,fe}|² / (S_{f̂,f̂} S_{fe,fe}) in [0, 1].
    pub coherence_expected: f64,
    /// Standard deviation of H̃o from the spread of the per-period ratios
    /// (√(Σ|H_p − mean|² / (P(P−1))), dimensionless).
    pub standard_deviation: f64,
    /// Signal-to-noise ratio |H̃o| / standard deviation (infinite without noise; JSON `null`).
    pub snr: f64,
}

impl BlaLine {
    /// H̃o(ω) as a complex number.
    pub fn response(&self) -> Complex {
        Complex::new(self.response_re, self.response_im)
    }
}

/// Eq. (9) at every excited line.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BlaEstimate {
    /// Lines, ascending in frequency.
    pub lines: Vec<BlaLine>,
    /// Whole periods averaged, P.
    pub periods: usize,
    /// Sample time, s.
    pub sample_time_s: f64,
    /// Bin spacing 2π/(N dt), rad/s.
    pub frequency_resolution_rad_s: f64,
}

impl BlaEstimate {
    /// Removes a known pure delay τ (s) of f^m behind f^e (e.g. a transport delay the expected
    /// signal does not contain): H̃(ω) ← H̃(ω) e^{+jωτ}, the exact effect in the DFT of a
    /// periodic record. Standard deviations and coherences are unchanged (|e^{jωτ}| = 1).
    pub fn compensate_delay(&mut self, delay_s: f64) {
        for l in &mut self.lines {
            let h = l.response() * Complex::from_polar(1.0, l.omega_rad_s * delay_s);
            l.response_re = h.re;
            l.response_im = h.im;
        }
    }
}

/// Estimates eq. (9) from a record of the reference f̂, the expected f^e (the MPMCA's model
/// output) and the measured f^m of one axis, all in m/s², sampled every `sample_time_s`.
pub fn estimate_bla(
    sample_time_s: f64,
    reference: &[f64],
    expected: &[f64],
    measured: &[f64],
    layout: &RecordLayout,
    lines: &LineSelection,
) -> Result<BlaEstimate, IdentificationError> {
    if !(sample_time_s.is_finite() && sample_time_s > 0.0) {
        return Err(IdentificationError::InvalidSetting {
            name: "sample_time_s",
            reason: format!("must be > 0 s, got {sample_time_s}"),
        });
    }
    let n = layout.samples_per_period;
    if n < 4 {
        return Err(IdentificationError::InvalidSetting {
            name: "samples_per_period",
            reason: format!("must be ≥ 4, got {n}"),
        });
    }
    if reference.len() != expected.len() || reference.len() != measured.len() {
        return Err(IdentificationError::LengthMismatch {
            reference: reference.len(),
            expected: expected.len(),
            measured: measured.len(),
        });
    }
    let needed = layout.lead_in_samples + MIN_PERIODS * n;
    if reference.len() < needed {
        return Err(IdentificationError::TooShortRecord {
            samples: reference.len(),
            needed,
            lead_in_samples: layout.lead_in_samples,
            samples_per_period: n,
            min_periods: MIN_PERIODS,
        });
    }
    for (signal, values) in [
        ("reference", reference),
        ("expected", expected),
        ("measured", measured),
    ] {
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(IdentificationError::NonFinite { signal, index });
        }
    }
    let periods = (reference.len() - layout.lead_in_samples) / n;
    let half = n / 2;

    // FFT of every period of the three signals; keep bins 0..=N/2.
    let fft = FftPlanner::<f64>::new().plan_fft_forward(n);
    let mut buffer = vec![Complex::new(0.0, 0.0); n];
    let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    let mut spectrum = |signal: &[f64], p: usize, out: &mut Vec<Complex>| {
        let start = layout.lead_in_samples + p * n;
        for (b, x) in buffer.iter_mut().zip(&signal[start..start + n]) {
            *b = Complex::new(*x, 0.0);
        }
        fft.process_with_scratch(&mut buffer, &mut scratch);
        out.extend_from_slice(&buffer[..=half]);
    };
    let (mut r, mut e, mut m) = (Vec::new(), Vec::new(), Vec::new());
    for p in 0..periods {
        spectrum(reference, p, &mut r);
        spectrum(expected, p, &mut e);
        spectrum(measured, p, &mut m);
    }
    let at = |s: &[Complex], p: usize, k: usize| s[p * (half + 1) + k];
    let auto = |s: &[Complex], k: usize| (0..periods).map(|p| at(s, p, k).norm_sqr()).sum::<f64>();

    let bins = match lines {
        LineSelection::Bins(bins) => {
            for &bin in bins {
                if bin == 0 || 2 * bin >= n {
                    return Err(IdentificationError::InvalidLine {
                        bin,
                        reason: format!(
                            "must lie in 1..{} (DC and Nyquist excluded)",
                            n.div_ceil(2)
                        ),
                    });
                }
            }
            bins.clone()
        }
        LineSelection::Detect { relative_threshold } => {
            if !(*relative_threshold > 0.0 && *relative_threshold < 1.0) {
                return Err(IdentificationError::InvalidSetting {
                    name: "relative_threshold",
                    reason: format!("must lie in (0, 1), got {relative_threshold}"),
                });
            }
            let power: Vec<f64> = (1..n.div_ceil(2)).map(|k| auto(&r, k)).collect();
            let max = power.iter().cloned().fold(0.0, f64::max);
            // Compare with the total power, so a constant (or all-zero) reference whose bins
            // hold only rounding noise is not mistaken for an excitation.
            let total: f64 = reference[layout.lead_in_samples..]
                .iter()
                .map(|x| x * x)
                .sum::<f64>();
            if max <= 1e-20 * total * n as f64 {
                return Err(IdentificationError::NoExcitation {
                    reason: "the reference f̂ has no periodic content in any bin of one period"
                        .into(),
                });
            }
            (1..n.div_ceil(2))
                .filter(|&k| power[k - 1] > relative_threshold * max)
                .collect()
        }
    };

    let resolution = TAU / (n as f64 * sample_time_s);
    let mut out = Vec::with_capacity(bins.len());
    for &k in &bins {
        let omega = k as f64 * resolution;
        let (mut s_re, mut s_rm) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
        for p in 0..periods {
            let rc = at(&r, p, k).conj();
            s_re += rc * at(&e, p, k);
            s_rm += rc * at(&m, p, k);
        }
        let (s_rr, s_ee, s_mm) = (auto(&r, k), auto(&e, k), auto(&m, k));
        if s_rr == 0.0 {
            return Err(IdentificationError::NoExcitation {
                reason: format!("the reference f̂ is zero at line {k} ({omega:.4} rad/s)"),
            });
        }
        if s_re.norm() <= 1e-12 * (s_rr * s_ee).sqrt() || s_ee == 0.0 {
            return Err(IdentificationError::NoExcitation {
                reason: format!(
                    "the expected f^e does not follow f̂ at line {k} ({omega:.4} rad/s): \
                     S_f̂,fe = 0, eq. (9) is undefined"
                ),
            });
        }
        let h = s_rm / s_re;
        // Spread of the per-period ratios H_p = M_p / E_p (= conj(R)M / conj(R)E).
        let hp: Vec<Complex> = (0..periods).map(|p| at(&m, p, k) / at(&e, p, k)).collect();
        let mean = hp.iter().sum::<Complex>() / periods as f64;
        let var = hp.iter().map(|x| (x - mean).norm_sqr()).sum::<f64>()
            / (periods * (periods - 1)) as f64;
        let sd = var.sqrt();
        out.push(BlaLine {
            bin: k,
            omega_rad_s: omega,
            response_re: h.re,
            response_im: h.im,
            coherence_measured: (s_rm.norm_sqr() / (s_rr * s_mm)).min(1.0),
            coherence_expected: (s_re.norm_sqr() / (s_rr * s_ee)).min(1.0),
            standard_deviation: sd,
            snr: if sd > 0.0 {
                h.norm() / sd
            } else {
                f64::INFINITY
            },
        });
    }
    Ok(BlaEstimate {
        lines: out,
        periods,
        sample_time_s,
        frequency_resolution_rad_s: resolution,
    })
}
