//! A sweep as data: a base scenario, an overlay on it, and axes of values; the points are the
//! Cartesian product of the axes, the first axis outermost, numbered from 0 in that order.
//!
//! The file form (`fixtures/sweeps/*.toml`):
//!
//! ```toml
//! [sweep]
//! name = "experiment-cwa"      # folder and job names
//! report = "cwa"               # what `sweep merge` writes: "prediction", "cwa" or "points"
//! hover_score_start = 5.0      # start of the eq. (29) window, s (default 5)
//! base = "default"             # a registered scenario or a scenario file (default: the default)
//!
//! [set]                        # overlay on the base for every point (dotted keys allowed)
//! duration = 60.0
//!
//! [[axis]]                     # one key, a list of values
//! name = "pilot"
//! key = "vehicle.seed"
//! values = [1, 2, 3, 4, 5]
//!
//! [[axis]]                     # several cases, each with fixed keys and optionally a key swept
//! name = "predictor"
//! [[axis.case]]
//! set = { "prediction.method" = "edp" }
//! key = "prediction.edp.alpha"
//! log_spaced = { n = 13, lo = 0.1, hi = 10.0 }
//! [[axis.case]]
//! label = "pmp"
//! set = { "prediction.method" = "pmp" }
//! ```
//!
//! `format = "fixtures/pilot/hover_trial_{}.csv"` on a case sets the key to the string with `{}`
//! replaced by the value; the point's coordinate stays the value. A point's coordinate on an
//! axis is the value swept, or the case's `label` for a case without a key.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::dotted_keys::{expand_dotted, set_dotted};
use crate::closed_loop_experiments::log_spaced;

/// Points a sweep may have (a guard against a typo multiplying axes into millions).
pub const MAX_POINTS: usize = 100_000;

/// What `sweep merge` makes of the points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReportKind {
    /// Experiment II's report (Fig. 18): needs an integer axis `trial` and PMP/EDP points.
    Prediction,
    /// Experiment III's report: pairs of MPMCA and CWA points per vehicle seed.
    Cwa,
    /// One row of figures per point (any sweep).
    Points,
}

impl ReportKind {
    /// The name in a sweep file (`report = "…"`).
    pub fn as_str(self) -> &'static str {
        match self {
            ReportKind::Prediction => "prediction",
            ReportKind::Cwa => "cwa",
            ReportKind::Points => "points",
        }
    }
}

/// One value of an axis: its coordinate and the keys it sets (a nested overlay table).
#[derive(Debug, Clone, PartialEq)]
pub struct AxisValue {
    /// The point's coordinate on the axis (the value swept, or the case's label).
    pub label: toml::Value,
    /// The overlay this value applies.
    pub set: toml::Table,
}

/// One axis of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Axis name (a coordinate name in the manifest).
    pub name: String,
    /// Its values, in order.
    pub values: Vec<AxisValue>,
}

/// A sweep: base scenario, common overlay, axes.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Sweep name.
    pub name: String,
    /// What merge writes.
    pub report: ReportKind,
    /// Start of the hover-score window (eq. (29)), s.
    pub hover_score_start: f64,
    /// A registered scenario name or a scenario file; `None`: the embedded default.
    pub base: Option<String>,
    /// Overlay on the base for every point (nested table).
    pub set: toml::Table,
    /// The axes, outermost first.
    pub axes: Vec<Axis>,
}

/// One point of a sweep before it is written out.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSpec {
    /// Stable index, 0-based, in axis order.
    pub index: usize,
    /// Axis name → coordinate.
    pub coords: toml::Table,
    /// The axes' overlays merged, in axis order.
    pub overlay: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    sweep: RawHeader,
    #[serde(default)]
    set: toml::Table,
    #[serde(default)]
    axis: Vec<RawAxis>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHeader {
    name: String,
    #[serde(default = "default_report")]
    report: ReportKind,
    #[serde(default = "default_hover_score_start")]
    hover_score_start: f64,
    #[serde(default)]
    base: Option<String>,
    #[serde(default)]
    description: Option<String>,
}

fn default_report() -> ReportKind {
    ReportKind::Points
}

fn default_hover_score_start() -> f64 {
    crate::metrics::HOVER_SCORE_START_S
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxis {
    name: String,
    key: Option<String>,
    values: Option<Vec<toml::Value>>,
    log_spaced: Option<LogSpaced>,
    format: Option<String>,
    label: Option<toml::Value>,
    set: Option<toml::Table>,
    #[serde(default)]
    case: Vec<RawCase>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawCase {
    key: Option<String>,
    values: Option<Vec<toml::Value>>,
    log_spaced: Option<LogSpaced>,
    format: Option<String>,
    label: Option<toml::Value>,
    set: Option<toml::Table>,
}

impl RawCase {
    fn is_empty(&self) -> bool {
        self.key.is_none()
            && self.values.is_none()
            && self.log_spaced.is_none()
            && self.format.is_none()
            && self.label.is_none()
            && self.set.is_none()
    }
}

/// `n` values from `lo` to `hi` equally spaced in log10 (the Experiment II α grid's rule).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogSpaced {
    /// Number of values.
    pub n: usize,
    /// First value (> 0).
    pub lo: f64,
    /// Last value (> lo).
    pub hi: f64,
}

impl SweepSpec {
    /// Reads a sweep file; errors name the file.
    pub fn from_file(path: &Path) -> anyhow::Result<SweepSpec> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("reading sweep {}: {e}", path.display()))?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses a sweep's TOML text; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> anyhow::Result<SweepSpec> {
        let raw: RawSpec = toml::from_str(text)
            .map_err(|e| anyhow::anyhow!("{file}: {}", e.to_string().trim_end()))?;
        let _ = raw.sweep.description;
        let set = expand_dotted(&raw.set).map_err(|e| anyhow::anyhow!("{file}: [set] {e}"))?;
        let mut axes = Vec::new();
        for a in raw.axis {
            let top = RawCase {
                key: a.key,
                values: a.values,
                log_spaced: a.log_spaced,
                format: a.format,
                label: a.label,
                set: a.set,
            };
            let mut cases = a.case;
            match (top.is_empty(), cases.is_empty()) {
                (false, true) => cases.push(top),
                (true, false) => {}
                (false, false) => anyhow::bail!(
                    "{file}: axis `{}`: give either key/values/set on the axis or [[axis.case]] \
                     entries, not both",
                    a.name
                ),
                (true, true) => anyhow::bail!("{file}: axis `{}` has no values", a.name),
            }
            let mut values = Vec::new();
            for (i, c) in cases.into_iter().enumerate() {
                values
                    .extend(case_values(c).map_err(|e| {
                        anyhow::anyhow!("{file}: axis `{}`, case {i}: {e}", a.name)
                    })?);
            }
            axes.push(Axis {
                name: a.name,
                values,
            });
        }
        let spec = SweepSpec {
            name: raw.sweep.name,
            report: raw.sweep.report,
            hover_score_start: raw.sweep.hover_score_start,
            base: raw.sweep.base,
            set,
            axes,
        };
        spec.validate()
            .map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
        Ok(spec)
    }

    /// Checks names, the window start and the number of points.
    pub fn validate(&self) -> Result<(), String> {
        let ok_name = |s: &str| {
            !s.is_empty()
                && s.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.')
        };
        if !ok_name(&self.name) {
            return Err(format!(
                "[sweep] name `{}`: use letters, digits, '-', '_' and '.' only (it names jobs \
                 and folders)",
                self.name
            ));
        }
        if !(self.hover_score_start.is_finite() && self.hover_score_start >= 0.0) {
            return Err(format!(
                "[sweep] hover_score_start must be finite seconds ≥ 0, got {}",
                self.hover_score_start
            ));
        }
        let mut seen = std::collections::BTreeSet::new();
        let mut n: usize = 1;
        for a in &self.axes {
            if !ok_name(&a.name) || !seen.insert(a.name.as_str()) {
                return Err(format!(
                    "axis name `{}` is empty, invalid or repeated",
                    a.name
                ));
            }
            if a.values.is_empty() {
                return Err(format!("axis `{}` has no values", a.name));
            }
            n = n.saturating_mul(a.values.len());
        }
        if n > MAX_POINTS {
            return Err(format!("{n} points; at most {MAX_POINTS} are allowed"));
        }
        Ok(())
    }

    /// Number of points (product of the axis lengths; 1 without axes).
    pub fn point_count(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Every point, index 0 first: the last axis varies fastest.
    pub fn points(&self) -> Vec<PointSpec> {
        let n = self.point_count();
        (0..n)
            .map(|index| {
                let mut rest = index;
                let mut picks = vec![0; self.axes.len()];
                for (k, a) in self.axes.iter().enumerate().rev() {
                    picks[k] = rest % a.values.len();
                    rest /= a.values.len();
                }
                let mut coords = toml::Table::new();
                let mut overlay = toml::Table::new();
                for (a, &p) in self.axes.iter().zip(&picks) {
                    let v = &a.values[p];
                    coords.insert(a.name.clone(), v.label.clone());
                    crate::scenario::deep_merge(&mut overlay, &v.set);
                }
                PointSpec {
                    index,
                    coords,
                    overlay,
                }
            })
            .collect()
    }
}

/// The values of one case.
fn case_values(c: RawCase) -> Result<Vec<AxisValue>, String> {
    let fixed = match &c.set {
        Some(t) => expand_dotted(t)?,
        None => toml::Table::new(),
    };
    let Some(key) = c.key else {
        if c.values.is_some() || c.log_spaced.is_some() || c.format.is_some() {
            return Err("`values`, `log_spaced` and `format` need a `key`".into());
        }
        let label = c
            .label
            .ok_or("a case without `key` needs a `label` (its coordinate)")?;
        return Ok(vec![AxisValue { label, set: fixed }]);
    };
    if c.label.is_some() {
        return Err("`label` is for a case without `key` (a swept value is its own label)".into());
    }
    let swept: Vec<toml::Value> = match (c.values, c.log_spaced) {
        (Some(v), None) => v,
        (None, Some(l)) => {
            if !(l.n >= 1 && l.lo.is_finite() && l.hi.is_finite() && l.lo > 0.0 && l.hi >= l.lo) {
                return Err(format!(
                    "log_spaced needs n ≥ 1 and 0 < lo ≤ hi, got n = {}, lo = {}, hi = {}",
                    l.n, l.lo, l.hi
                ));
            }
            log_spaced(l.n, l.lo, l.hi)
                .into_iter()
                .map(toml::Value::Float)
                .collect()
        }
        (None, None) => return Err(format!("key `{key}` needs `values` or `log_spaced`")),
        (Some(_), Some(_)) => return Err("give `values` or `log_spaced`, not both".into()),
    };
    if swept.is_empty() {
        return Err(format!("key `{key}` has an empty `values` list"));
    }
    swept
        .into_iter()
        .map(|v| {
            let mut set = fixed.clone();
            let value = match &c.format {
                Some(f) if f.contains("{}") => toml::Value::String(f.replace("{}", &display(&v))),
                Some(f) => return Err(format!("format `{f}` has no `{{}}`")),
                None => v.clone(),
            };
            set_dotted(&mut set, &key, value)?;
            Ok(AxisValue { label: v, set })
        })
        .collect()
}

/// A coordinate as text: strings bare, numbers as TOML writes them.
pub fn display(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEC: &str = r#"
[sweep]
name = "t"
[set]
duration = 3.0
[[axis]]
name = "trial"
key = "vehicle.recorded.file"
values = [1, 2]
format = "dir/hover_trial_{}.csv"
[[axis]]
name = "predictor"
[[axis.case]]
set = { "prediction.method" = "edp" }
key = "prediction.edp.alpha"
log_spaced = { n = 3, lo = 0.1, hi = 10.0 }
[[axis.case]]
label = "pmp"
set = { "prediction.method" = "pmp" }
"#;

    #[test]
    fn points_are_the_product_last_axis_fastest() {
        let s = SweepSpec::from_toml_str(SPEC, "t.toml").unwrap();
        // 2 trials × (3 α + PMP) = 8 points.
        assert_eq!(s.point_count(), 8);
        let p = s.points();
        assert_eq!(p.len(), 8);
        // Index 5 = trial 2 (5 / 4 = 1), predictor 1 (5 % 4): α = 1 (log-spaced middle).
        assert_eq!(p[5].coords["trial"].as_integer(), Some(2));
        assert_eq!(
            p[5].coords["predictor"].as_float(),
            Some(log_spaced(3, 0.1, 10.0)[1])
        );
        assert_eq!(
            p[5].overlay["vehicle"]["recorded"]["file"].as_str(),
            Some("dir/hover_trial_2.csv")
        );
        assert_eq!(p[5].overlay["prediction"]["method"].as_str(), Some("edp"));
        assert_eq!(p[7].coords["predictor"].as_str(), Some("pmp"));
        assert!(p[7].overlay["prediction"].get("edp").is_none());
    }

    #[test]
    fn bad_specs_are_errors_naming_file_and_axis() {
        let e = SweepSpec::from_toml_str(
            "[sweep]\nname = \"t\"\n[[axis]]\nname = \"a\"\nkey = \"x\"\n",
            "s.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("s.toml") && e.contains("axis `a`"), "{e}");
        let e = SweepSpec::from_toml_str("[sweep]\nname = \"a b\"\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("name"), "{e}");
        let e = SweepSpec::from_toml_str("[sweep]\nname = \"t\"\nbogus = 1\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("bogus"), "{e}");
    }
}
