//! Fig. 3 of an identification: H̃o at the lines of eq. (9) and the fitted Ho of eq. (10).

use std::path::Path;

use models::identification::{IdentifiedOm, OmCoefficients};
use models::lti::{log_space, BodePoint};
use models::oscillation::{OscillationAxis, OscillationModel};

use super::identify_report::axis_of;
use crate::plot::{bode, BodeCurve};

/// Fig. 3: H̃o at the lines (markers) and the fitted Ho (line), plus the configured OM
/// (`--truth`; closed loop: Table 2 as corrected by default) and, against the emulator, its
/// configured mount's own response.
pub fn write_bode(
    path: &Path,
    axis: char,
    om: &IdentifiedOm,
    configured: Option<&OscillationAxis>,
    mount: Option<&plant::MountMode>,
) -> anyhow::Result<()> {
    let fit = om.fit.coefficients;
    let dense = log_space(0.1, 100.0, 300);
    let mut curves = vec![BodeCurve::new(
        "fit Ho, eq. (10)",
        models::lti::bode(&|w| fit.frequency_response(w), &dense),
    )];
    if let Some(t) = configured {
        let c = OmCoefficients::from_axis(t);
        let label = if *t == *axis_of(&OscillationModel::default(), axis) {
            "Table 2 (corrected)"
        } else {
            "configured OM"
        };
        curves.push(BodeCurve::new(
            label,
            models::lti::bode(&|w| c.frequency_response(w), &dense),
        ));
    }
    if let Some(m) = mount {
        let c = m.specific_force_response();
        curves.push(BodeCurve::new(
            "emulator mount (configured)",
            models::lti::bode(&|w| c.frequency_response(w), &dense),
        ));
    }
    // Measured phases placed on the same branch as the fit at each line.
    let omegas: Vec<f64> = om.estimate.lines.iter().map(|l| l.omega_rad_s).collect();
    let fit_at_lines = models::lti::bode(&|w| fit.frequency_response(w), &omegas);
    let measured: Vec<BodePoint> = om
        .estimate
        .lines
        .iter()
        .zip(&fit_at_lines)
        .map(|(l, f)| {
            let h = l.response();
            let phase = h.arg().to_degrees();
            BodePoint {
                omega: l.omega_rad_s,
                magnitude: h.norm(),
                phase_deg: phase + 360.0 * ((f.phase_deg - phase) / 360.0).round(),
            }
        })
        .collect();
    bode(
        path,
        &format!("Oscillation model f{axis}: estimate eq. (9) and fit eq. (10)"),
        &curves,
        &[BodeCurve::new("H̃o, eq. (9)", measured)],
    )
}
