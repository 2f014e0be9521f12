//! What `cuebench identify` reports per axis (eq. (10) coefficients in Table 2's form, zeros and
//! poles with their uncertainty, the lines of eq. (9)) and the comparisons with a configured OM
//! (`--truth`, Table 2 as corrected by default) and with the emulator's mount mode.

use std::path::Path;

use anyhow::Context;
use models::identification::{
    detect_period, BlaLine, CoefficientUncertainty, FitStart, IdentifiedFactor, IdentifiedOm,
    LmStatus, OmCoefficients, RecordLayout,
};
use models::oscillation::{OscillationAxis, OscillationModel, SecondOrder};

use super::closed_loop::MeasuredAlignment;
use super::recording_csv::{AxisRecord, Recording};
use super::remote_session::{EndpointClock, Handshake};

/// The report of one identification (`identify.json`; `--json` prints it).
#[derive(Debug, serde::Serialize)]
pub struct IdentifyReport {
    /// The recording, or the closed-loop source and its scenarios.
    pub file: String,
    /// Sample time of the record, s (the 12 ms control cycle in closed loop).
    pub sample_time_s: f64,
    /// Samples per axis.
    pub samples: usize,
    /// Samples per multisine period.
    pub samples_per_period: usize,
    /// Samples before the first analysed period.
    pub lead_in_samples: usize,
    /// One report per identified axis.
    pub axes: Vec<AxisReport>,
    /// Files written (Bode plots; closed loop: and `identify.json`).
    pub plots: Vec<String>,
    /// --cms: the remote endpoint the record came from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub endpoint: Option<EndpointReport>,
}

/// The remote endpoint a closed-loop record came from.
#[derive(Debug, serde::Serialize)]
pub struct EndpointReport {
    /// host:port of the endpoint.
    pub address: String,
    /// How the session started (`--rsi-listen` or the legacy hello).
    pub handshake: Handshake,
    /// Who paced the cycles.
    pub clock: EndpointClock,
    /// Why there is no `mount` comparison.
    pub mount: &'static str,
}

/// What the report says instead of a mount comparison against a remote endpoint.
pub const UNKNOWN_MOUNT: &str = "unknown here (remote endpoint): no comparison with a configured \
     mode; --truth FILE compares with a model";

/// One axis of an [`IdentifyReport`].
#[derive(Debug, serde::Serialize)]
pub struct AxisReport {
    /// "x", "y" or "z".
    pub axis: String,
    /// Eq. (10) coefficients, SI (s, s²).
    pub coefficients: OmCoefficients,
    /// [a1, a2, b1, b2] × 10³ as Table 2 prints them.
    pub coefficients_x1e3: [f64; 4],
    /// The fit's own covariance of the coefficients (absent: too few lines or singular).
    pub uncertainty: Option<CoefficientUncertainty>,
    /// Zeros as the fit resolves them (`kind`: complex_pair [ζ̄, ω̄] as in Table 2, two_real,
    /// one_real when a2 is within 2 sd of 0, none), with standard deviations.
    pub zeros: IdentifiedFactor,
    /// Poles, classified as the zeros.
    pub poles: IdentifiedFactor,
    /// H′(0) = a1 − b1 (s): the fit's time shift at low frequency, Ho ≈ 1 + (a1 − b1)s
    /// (positive: f^m leads f^e). Any passive mount gives ≈ 0
    /// (`plant::MountMode::specific_force_response`); Table 2 as corrected has −8.5 ms (x),
    /// +10.0 ms (y), +10.2 ms (z).
    pub low_frequency_shift_s: f64,
    /// How the fit went (written flat into the axis's JSON).
    #[serde(flatten)]
    pub fit: FitFigures,
    /// Whole periods of the record averaged in eq. (9), after the lead-in (more periods, less
    /// noise in H̃o).
    pub periods: usize,
    /// The estimate H̃o of eq. (9) at each excited line.
    pub lines: Vec<BlaLine>,
    /// The configured OM of this axis compared with (`--truth`).
    pub configured: Option<OscillationAxis>,
    /// The identified OM against `configured`.
    pub errors: Option<AxisErrors>,
    /// Closed loop: the emulator's configured mount mode and the identified poles against it
    /// (absent against a remote endpoint).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mount: Option<MountComparison>,
    /// Closed loop: how f^m was aligned to the command that produced it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alignment: Option<MeasuredAlignment>,
}

/// The figures of one eq. (11) fit.
#[derive(Debug, serde::Serialize)]
pub struct FitFigures {
    /// The minimised cost of eq. (11).
    pub cost_eq11: f64,
    /// RMS of the log-magnitude error of the fit at the lines.
    pub rms_log_error: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// How the Levenberg–Marquardt fit ended (`models::identification::LmStatus`; anything
    /// but convergence deserves a look at `lines`).
    pub status: LmStatus,
    /// The fit's starting point.
    pub start: FitStart,
}

/// Identified poles and zeros against the emulator's configured mount mode.
#[derive(Debug, serde::Serialize)]
pub struct MountComparison {
    /// The emulator's mount mode of this axis.
    pub configured: plant::MountMode,
    /// The configured mount's own f/f^e in eq. (10) form (`plant::MountMode::
    /// specific_force_response`: a single spring and damper, rigid arm).
    pub configured_coefficients: OmCoefficients,
    /// Its zeros (one real zero at ω/(2ζ)) and poles, classified as the identified ones.
    pub configured_zeros: IdentifiedFactor,
    /// See `configured_zeros`.
    pub configured_poles: IdentifiedFactor,
    /// Identified over configured pole frequency, minus 1 (None: poles not a complex pair).
    pub pole_omega_relative: Option<f64>,
    /// Identified minus configured pole damping.
    pub pole_zeta_absolute: Option<f64>,
    /// Identified vs configured zero frequency when both are one real zero, or both a pair.
    pub zero_omega_relative: Option<f64>,
    /// Poles: |Δω|/ω ≤ 5 % and |Δζ| ≤ 0.02 (issue 8's criterion).
    pub within_criterion: bool,
}

/// Identified against configured OM of one axis.
#[derive(Debug, serde::Serialize)]
pub struct AxisErrors {
    /// Identified vs configured OM (`--truth`; closed loop: Table 2 as corrected unless given).
    /// `None` where the identified factor is not a complex pair.
    /// Poles: identified over configured ω, minus 1.
    pub pole_omega_relative: Option<f64>,
    /// Poles: identified minus configured ζ.
    pub pole_zeta_absolute: Option<f64>,
    /// Zeros: identified over configured ω̄, minus 1.
    pub zero_omega_relative: Option<f64>,
    /// Zeros: identified minus configured ζ̄.
    pub zero_zeta_absolute: Option<f64>,
    /// Poles and zeros both complex pairs with |Δω|/ω ≤ 5 % and |Δζ| ≤ 0.03 (issue 18's
    /// criterion).
    pub within_criterion: bool,
}

/// The identified `om` against the emulator's configured `mount`.
pub fn mount_comparison(om: &IdentifiedOm, mount: &plant::MountMode) -> MountComparison {
    let c = mount.specific_force_response();
    let (configured_zeros, configured_poles) = models::identification::classify_fit(&c, None);
    let (dw, dz) = match om.fit.poles().complex_pair() {
        Some((zeta, omega)) => (
            Some(omega / mount.frequency_rad_s - 1.0),
            Some(zeta - mount.damping_ratio),
        ),
        None => (None, None),
    };
    let zero_omega_relative = match (om.fit.zeros(), configured_zeros) {
        (
            IdentifiedFactor::OneReal { omega: a, .. },
            IdentifiedFactor::OneReal { omega: b, .. },
        )
        | (
            IdentifiedFactor::ComplexPair { omega: a, .. },
            IdentifiedFactor::ComplexPair { omega: b, .. },
        ) => Some(a / b - 1.0),
        _ => None,
    };
    MountComparison {
        configured: *mount,
        configured_coefficients: c,
        configured_zeros,
        configured_poles,
        pole_omega_relative: dw,
        pole_zeta_absolute: dz,
        zero_omega_relative,
        within_criterion: matches!((dw, dz), (Some(w), Some(z)) if w.abs() <= 0.05 && z.abs() <= 0.02),
    }
}

/// Identified vs configured OM; zero and pole errors only where the identified factor is a
/// complex pair (Table 2's form).
pub fn om_errors(om: &IdentifiedOm, t: &OscillationAxis) -> AxisErrors {
    let pair = |f: IdentifiedFactor, want: &SecondOrder| {
        f.complex_pair()
            .map(|(zeta, omega)| (omega / want.omega - 1.0, zeta - want.zeta))
    };
    let p = pair(om.fit.poles(), &t.poles);
    let z = pair(om.fit.zeros(), &t.zeros);
    let ok =
        |e: Option<(f64, f64)>| matches!(e, Some((w, d)) if w.abs() <= 0.05 && d.abs() <= 0.03);
    AxisErrors {
        pole_omega_relative: p.map(|e| e.0),
        pole_zeta_absolute: p.map(|e| e.1),
        zero_omega_relative: z.map(|e| e.0),
        zero_zeta_absolute: z.map(|e| e.1),
        within_criterion: ok(p) && ok(z),
    }
}

/// The period and lead-in of `recording` (from `path`): `period_samples` if given, else
/// detected from the first axis's reference; the lead-in defaults to one period.
pub fn layout_of(
    recording: &Recording,
    path: &Path,
    period_samples: Option<usize>,
    lead_in_samples: Option<usize>,
) -> anyhow::Result<RecordLayout> {
    let first = &recording.axes[0];
    let samples_per_period = match period_samples {
        Some(n) => n,
        None => detect_period(&first.reference, 1e-4).with_context(|| {
            format!(
                "{}: axis {}: the reference f̂ does not repeat (no two whole periods found); \
                 give --period-samples",
                path.display(),
                first.axis
            )
        })?,
    };
    Ok(RecordLayout {
        samples_per_period,
        lead_in_samples: lead_in_samples.unwrap_or(samples_per_period),
    })
}

/// The configured OM of `--truth`: `default` (Table 2 as corrected) or a JSON/TOML file.
pub fn load_truth(spec: &str) -> anyhow::Result<OscillationModel> {
    if spec == "default" {
        return Ok(OscillationModel::default());
    }
    let text = std::fs::read_to_string(spec).with_context(|| format!("reading --truth {spec}"))?;
    if spec.ends_with(".json") {
        serde_json::from_str(&text).with_context(|| format!("{spec}: not an OscillationModel"))
    } else {
        toml::from_str(&text).with_context(|| format!("{spec}: not an OscillationModel"))
    }
}

/// The `axis` ('x', 'y' or 'z') of `model`.
pub fn axis_of(model: &OscillationModel, axis: char) -> &OscillationAxis {
    match axis {
        'x' => &model.x,
        'y' => &model.y,
        _ => &model.z,
    }
}

/// The report of axis `rec.axis` identified as `om`, compared with `configured` if given.
pub fn axis_report(
    rec: &AxisRecord,
    om: &IdentifiedOm,
    configured: Option<OscillationAxis>,
) -> AxisReport {
    let c = om.fit.coefficients;
    AxisReport {
        axis: rec.axis.to_string(),
        coefficients: c,
        coefficients_x1e3: [c.a1 * 1e3, c.a2 * 1e3, c.b1 * 1e3, c.b2 * 1e3],
        uncertainty: om.fit.uncertainty,
        zeros: om.fit.zeros(),
        poles: om.fit.poles(),
        low_frequency_shift_s: c.a1 - c.b1,
        fit: FitFigures {
            cost_eq11: om.fit.cost,
            rms_log_error: om.fit.rms_log_error,
            iterations: om.fit.iterations,
            status: om.fit.status,
            start: om.fit.start,
        },
        periods: om.estimate.periods,
        lines: om.estimate.lines.clone(),
        configured,
        mount: None,
        alignment: None,
        errors: configured.map(|t| om_errors(om, &t)),
    }
}
