//! Axis limits of the CMS: position and velocity from the URDF `<limit>` elements, acceleration
//! from the sidecar TOML file (URDF has no acceleration limit). Values: DESIGN.md section 4 table.

use std::collections::BTreeMap;

use super::error::CmsError;
use super::model::{AXIS_JOINT_NAMES, N_AXES};
use super::AxisVector;

/// Per-axis limits in q order (rail m, m/s, m/s²; others rad, rad/s, rad/s²). Velocity and
/// acceleration bounds are symmetric: |q̇_i| ≤ velocity_max[i], |q̈_i| ≤ acceleration_max[i].
/// Axis 1 (index 1) is unlimited in position: ±`f64::INFINITY`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AxisLimits {
    /// Lower position bound per axis.
    pub position_min: [f64; N_AXES],
    /// Upper position bound per axis.
    pub position_max: [f64; N_AXES],
    /// Velocity bound per axis (> 0).
    pub velocity_max: [f64; N_AXES],
    /// Acceleration bound per axis (> 0).
    pub acceleration_max: [f64; N_AXES],
}

/// The first axis whose position lies outside its bounds (or is not finite), if any.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionViolation {
    /// Axis index (0 = rail, 1..=6 = A1..A6, 7 = cabin).
    pub axis: usize,
    /// The offending value.
    pub value: f64,
    /// Lower position bound of that axis.
    pub min: f64,
    /// Upper position bound of that axis.
    pub max: f64,
}

impl AxisLimits {
    /// The first axis of `q` outside [position_min, position_max] or not finite.
    pub fn position_violation(&self, q: &AxisVector) -> Option<PositionViolation> {
        (0..N_AXES).find_map(|i| {
            let v = q[i];
            let ok = v.is_finite() && v >= self.position_min[i] && v <= self.position_max[i];
            (!ok).then_some(PositionViolation {
                axis: i,
                value: v,
                min: self.position_min[i],
                max: self.position_max[i],
            })
        })
    }
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SidecarFile {
    acceleration_max: BTreeMap<String, f64>,
}

/// Parses the acceleration sidecar: a TOML table `[acceleration_max]` mapping each of the eight
/// axis joint names to a positive finite bound. Unknown keys and missing axes are errors.
pub(crate) fn parse_acceleration_sidecar(
    text: &str,
    file: &str,
) -> Result<[f64; N_AXES], CmsError> {
    let err = |message: String| CmsError::Sidecar {
        file: file.to_string(),
        message,
    };
    let parsed: SidecarFile =
        toml::from_str(text).map_err(|e| err(format!("not a valid sidecar: {e}")))?;
    let mut out = [0.0; N_AXES];
    for (i, name) in AXIS_JOINT_NAMES.iter().enumerate() {
        let v = *parsed
            .acceleration_max
            .get(*name)
            .ok_or_else(|| err(format!("acceleration_max.{name} is missing")))?;
        if !v.is_finite() || v <= 0.0 {
            return Err(err(format!(
                "acceleration_max.{name} must be positive and finite, got {v}"
            )));
        }
        out[i] = v;
    }
    if let Some(extra) = parsed
        .acceleration_max
        .keys()
        .find(|k| !AXIS_JOINT_NAMES.contains(&k.as_str()))
    {
        return Err(err(format!(
            "acceleration_max.{extra} is not a CMS axis joint"
        )));
    }
    Ok(out)
}
