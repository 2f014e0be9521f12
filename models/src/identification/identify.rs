//! One call from a record of one axis to its identified OM: eq. (9), then eq. (10)/(11).

use super::bla::{estimate_bla, BlaEstimate, LineSelection, RecordLayout};
use super::error::IdentificationError;
use super::fit::{fit_om, FitSettings, OmFit};
use super::multisine::Multisine;

/// A record of one specific-force axis (m/s², head frame, sign as in DESIGN.md §3), all three
/// signals sampled together every `sample_time_s`, the excitation starting at sample 0 or
/// anywhere before `layout.lead_in_samples`.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentificationInput<'a> {
    /// Sample time, s (the MPMCA cycle when recorded through it).
    pub sample_time_s: f64,
    /// f̂: the multisine given to the MPMCA as reference.
    pub reference: &'a [f64],
    /// f^e: the MPMCA's expected specific force (its model output, without the OM).
    pub expected: &'a [f64],
    /// f^m: the measured specific force (IMU, transformed to the head point).
    pub measured: &'a [f64],
    /// Periods in the record.
    pub layout: RecordLayout,
    /// Excited lines.
    pub lines: LineSelection,
    /// Known delay of f^m behind f^e, s, removed from H̃ before the fit (0: none). Use it when
    /// the expected signal is stamped at the command and the measured one arrives later (a
    /// transport delay the MPMCA's f^e does not model), since eq. (10) has no delay term.
    pub measured_delay_s: f64,
    /// Fit settings.
    pub fit: FitSettings,
}

impl<'a> IdentificationInput<'a> {
    /// Input for a record made with `design` from its sample 0, skipping `lead_in_samples`,
    /// at the design's lines and sample time, with default fit settings.
    pub fn for_design(
        design: &Multisine,
        lead_in_samples: usize,
        reference: &'a [f64],
        expected: &'a [f64],
        measured: &'a [f64],
    ) -> Self {
        Self {
            sample_time_s: design.sample_time_s(),
            reference,
            expected,
            measured,
            layout: design.layout(lead_in_samples),
            lines: design.line_selection(),
            measured_delay_s: 0.0,
            fit: FitSettings::default(),
        }
    }
}

/// The identified OM of one axis: the BLA points (eq. 9) and the fit (eq. 10, 11, 12).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IdentifiedOm {
    /// H̃o at the excited lines.
    pub estimate: BlaEstimate,
    /// The fitted model in coefficient and Table 2 form.
    pub fit: OmFit,
}

/// Estimates eq. (9) from the record and fits eq. (10) by minimising eq. (11).
pub fn identify_axis(input: &IdentificationInput) -> Result<IdentifiedOm, IdentificationError> {
    if !input.measured_delay_s.is_finite() {
        return Err(IdentificationError::InvalidSetting {
            name: "measured_delay_s",
            reason: format!("must be finite, got {}", input.measured_delay_s),
        });
    }
    let mut estimate = estimate_bla(
        input.sample_time_s,
        input.reference,
        input.expected,
        input.measured,
        &input.layout,
        &input.lines,
    )?;
    estimate.compensate_delay(input.measured_delay_s);
    let fit = fit_om(&estimate, &input.fit)?;
    Ok(IdentifiedOm { estimate, fit })
}
