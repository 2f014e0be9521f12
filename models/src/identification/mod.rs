//! Identification of the oscillation model (OM), paper section 4.1: a multisine excitation of
//! the reference specific force f̂ (15 sines, 0.3–45 rad/s, random phases), the best linear
//! approximation eq. (9) `H̃o(ω) = S_{f̂,fm}(ω) / S_{f̂,fe}(ω)` from cross-spectral densities
//! averaged over periods, and the fit of the 2-zero/2-pole model eq. (10) by minimising eq. (11)
//! with a Levenberg–Marquardt, reported in Table 2's form ([ζ̄, ω̄]/[ζ, ω], eq. (12)).
//!
//! Pure math: signals come in as slices sampled at a fixed step, results go out as values. The
//! closed-loop excitation (through the MPMCA against the emulator or a real CMS) is wiring done
//! elsewhere; [`synthesize_record`] makes records of a known OM for validation.
//!
//! ```ignore
//! let design = Multisine::design(&MultisineSettings::default())?;
//! let input = IdentificationInput::for_design(&design, lead_in, &f_ref, &f_exp, &f_meas);
//! let om = identify_axis(&input)?;           // om.fit.axis is [ζ̄, ω̄]/[ζ, ω]
//! ```
//!
//! Files: `multisine.rs` (lines on FFT bins, phases from SplitMix64), `bla.rs` (eq. (9)),
//! `fit.rs` + `levenberg_marquardt.rs` (eq. (11) fit of eq. (10), `LmStatus`),
//! `fit_uncertainty.rs` (σ²(JᵀJ)⁻¹), `identified_factor.rs` (a fitted factor as complex pair,
//! two real, one real or no root), `om_coefficients.rs` (eq. (10) ↔ (12)), `identify.rs`,
//! `synthetic.rs`, `period.rs`, `split_mix.rs`, `error.rs`.

mod bla;
mod error;
mod fit;
mod fit_uncertainty;
mod identified_factor;
mod identify;
mod levenberg_marquardt;
mod multisine;
mod om_coefficients;
mod period;
mod split_mix;
mod synthetic;

pub use bla::{estimate_bla, BlaEstimate, BlaLine, LineSelection, RecordLayout, MIN_PERIODS};
pub use error::IdentificationError;
pub use fit::{fit_om, FitSettings, FitStart, OmFit, MIN_FIT_LINES};
pub use fit_uncertainty::CoefficientUncertainty;
pub use identified_factor::{classify_fit, IdentifiedFactor, RESOLVED_STANDARD_DEVIATIONS};
pub use identify::{identify_axis, IdentificationInput, IdentifiedOm};
pub use levenberg_marquardt::{minimise, LmOutcome, LmSettings, LmStatus, ResidualModel};
pub use multisine::{AmplitudeShape, Multisine, MultisineLine, MultisineSettings};
pub use om_coefficients::OmCoefficients;
pub use period::detect_period;
pub use split_mix::SplitMix64;
pub use synthetic::{synthesize_record, SyntheticRecord, SyntheticRecordSettings};
