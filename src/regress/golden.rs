//! Golden figures: `fixtures/golden/<scenario>.json`, one file per regression scenario, each
//! figure with the tolerance it is compared with. Written by `cuebench regress --update`.
//!
//! ```json
//! { "scenario": "fault-loss-5",
//!   "figures": { "cycles_late": { "value": 17, "unit": "1", "abs": 0, "rel": 0 }, ... } }
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::figure::{Figure, Tolerance};

/// One golden value and its tolerance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoldenFigure {
    /// Golden value; `null` when the run produced a non-finite number.
    pub value: Option<f64>,
    /// Unit (for readers; not compared).
    pub unit: String,
    /// Absolute tolerance (≥ 0, same unit).
    pub abs: f64,
    /// Relative tolerance (≥ 0, fraction of |value|).
    pub rel: f64,
}

impl GoldenFigure {
    /// The tolerance stored with the value.
    pub fn tolerance(&self) -> Tolerance {
        Tolerance {
            abs: self.abs,
            rel: self.rel,
        }
    }
}

/// The golden file of one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoldenFile {
    /// Scenario name (must match the file name).
    pub scenario: String,
    /// Figures by name.
    pub figures: BTreeMap<String, GoldenFigure>,
}

/// A golden file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum GoldenError {
    /// The file does not exist.
    #[error(
        "golden file {path} is missing (create it with `cuebench regress --update --filter {scenario}`)"
    )]
    Missing {
        /// The file.
        path: PathBuf,
        /// Its scenario.
        scenario: String,
    },
    /// The file cannot be read.
    #[error("cannot read golden file {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a valid golden file.
    #[error("golden file {path}: field `{field}`: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Key path of the offending field (`figures.cycles_late.abs`).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The file cannot be written.
    #[error("cannot write golden file {path}: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// Path of the golden file of `scenario` in `golden_dir`.
pub fn golden_path(golden_dir: &Path, scenario: &str) -> PathBuf {
    golden_dir.join(format!("{scenario}.json"))
}

impl GoldenFile {
    /// Builds the golden of `scenario` from a run's figures (their own tolerances).
    pub fn from_figures(scenario: &str, figures: &[Figure]) -> GoldenFile {
        GoldenFile {
            scenario: scenario.to_string(),
            figures: figures
                .iter()
                .map(|f| {
                    (
                        f.name.clone(),
                        GoldenFigure {
                            value: f.value,
                            unit: f.unit.to_string(),
                            abs: f.tolerance.abs,
                            rel: f.tolerance.rel,
                        },
                    )
                })
                .collect(),
        }
    }

    /// Parses golden text; `path` names the file in errors; `scenario` must match.
    pub fn parse(text: &str, path: &Path, scenario: &str) -> Result<GoldenFile, GoldenError> {
        let invalid = |field: String, message: String| GoldenError::Invalid {
            path: path.to_path_buf(),
            field,
            message,
        };
        let de = &mut serde_json::Deserializer::from_str(text);
        let golden: GoldenFile = serde_path_to_error::deserialize(de).map_err(|e| {
            let field = e.path().to_string();
            invalid(field, e.into_inner().to_string())
        })?;
        if golden.scenario != scenario {
            return Err(invalid(
                "scenario".into(),
                format!(
                    "names `{}`, but the file belongs to scenario `{scenario}`",
                    golden.scenario
                ),
            ));
        }
        for (name, f) in &golden.figures {
            for (key, v) in [("abs", f.abs), ("rel", f.rel)] {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(invalid(
                        format!("figures.{name}.{key}"),
                        format!("a tolerance must be a finite number ≥ 0, got {v}"),
                    ));
                }
            }
        }
        Ok(golden)
    }

    /// Reads the golden of `scenario` from `golden_dir`.
    pub fn load(golden_dir: &Path, scenario: &str) -> Result<GoldenFile, GoldenError> {
        let path = golden_path(golden_dir, scenario);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(GoldenError::Missing {
                    path,
                    scenario: scenario.to_string(),
                })
            }
            Err(source) => return Err(GoldenError::Read { path, source }),
        };
        GoldenFile::parse(&text, &path, scenario)
    }

    /// Writes this golden into `golden_dir` (creating the folder), pretty-printed, one figure
    /// per line group, names sorted.
    pub fn save(&self, golden_dir: &Path) -> Result<PathBuf, GoldenError> {
        let path = golden_path(golden_dir, &self.scenario);
        let write = |source| GoldenError::Write {
            path: path.clone(),
            source,
        };
        std::fs::create_dir_all(golden_dir).map_err(write)?;
        let mut text =
            serde_json::to_string_pretty(self).map_err(|e| write(std::io::Error::other(e)))?;
        text.push('\n');
        std::fs::write(&path, text).map_err(write)?;
        Ok(path)
    }
}

/// One figure compared with its golden.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigureComparison {
    /// Figure name.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Golden value (`None`: not in the golden, or non-finite there).
    pub golden: Option<f64>,
    /// This run's value (`None`: not produced, or non-finite).
    pub actual: Option<f64>,
    /// Whether the figure is in the golden file.
    pub in_golden: bool,
    /// Whether the run produced the figure.
    pub in_run: bool,
    /// Tolerance used (the golden's; the run's own for a figure the golden lacks).
    pub tolerance: Tolerance,
    /// Whether it passed: present on both sides and within tolerance.
    pub passed: bool,
}

impl FigureComparison {
    /// actual − golden, when both are finite.
    pub fn difference(&self) -> Option<f64> {
        Some(self.actual? - self.golden?)
    }
}

/// Compares a run's figures with `golden`, in the run's order, then figures only the golden has.
pub fn compare(golden: &GoldenFile, figures: &[Figure]) -> Vec<FigureComparison> {
    let mut out: Vec<FigureComparison> = figures
        .iter()
        .map(|f| match golden.figures.get(&f.name) {
            Some(g) => FigureComparison {
                name: f.name.clone(),
                unit: f.unit.to_string(),
                golden: g.value,
                actual: f.value,
                in_golden: true,
                in_run: true,
                tolerance: g.tolerance(),
                passed: g.tolerance().accepts(g.value, f.value),
            },
            None => FigureComparison {
                name: f.name.clone(),
                unit: f.unit.to_string(),
                golden: None,
                actual: f.value,
                in_golden: false,
                in_run: true,
                tolerance: f.tolerance,
                passed: false,
            },
        })
        .collect();
    for (name, g) in &golden.figures {
        if !figures.iter().any(|f| &f.name == name) {
            out.push(FigureComparison {
                name: name.clone(),
                unit: g.unit.clone(),
                golden: g.value,
                actual: None,
                in_golden: true,
                in_run: false,
                tolerance: g.tolerance(),
                passed: false,
            });
        }
    }
    out
}

/// What `--update` changed in one golden file, one line per changed figure.
pub fn describe_changes(old: Option<&GoldenFile>, new: &GoldenFile) -> Vec<String> {
    let show = |v: Option<f64>| v.map_or("null".to_string(), |v| format!("{v}"));
    let Some(old) = old else {
        return vec![format!("new file, {} figures", new.figures.len())];
    };
    let mut lines = Vec::new();
    for (name, f) in &new.figures {
        match old.figures.get(name) {
            None => lines.push(format!("+ {name} = {}", show(f.value))),
            Some(o) if o.value != f.value => lines.push(format!(
                "~ {name}: {} -> {} ({})",
                show(o.value),
                show(f.value),
                match (o.value, f.value) {
                    (Some(a), Some(b)) => format!("{:+e}", b - a),
                    _ => "n/a".into(),
                }
            )),
            Some(o) if o.abs != f.abs || o.rel != f.rel => lines.push(format!(
                "~ {name}: tolerance abs {} rel {} -> abs {} rel {}",
                o.abs, o.rel, f.abs, f.rel
            )),
            Some(_) => {}
        }
    }
    for name in old.figures.keys() {
        if !new.figures.contains_key(name) {
            lines.push(format!("- {name}"));
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> GoldenFile {
        GoldenFile::from_figures(
            "s",
            &[
                Figure::count("cycles_run", 100),
                Figure::measure("peak_velocity_ratio", 0.5, "1", Tolerance::PHYSICS),
            ],
        )
    }

    #[test]
    fn round_trip_and_comparison() {
        let g = sample();
        let text = serde_json::to_string(&g).unwrap();
        let back = GoldenFile::parse(&text, Path::new("g.json"), "s").unwrap();
        assert_eq!(back, g);
        // 0.5 × (1 + 2e-6) is outside rel 1e-6 + abs 1e-9 (the PHYSICS tolerance).
        let run = [
            Figure::count("cycles_run", 100),
            Figure::measure(
                "peak_velocity_ratio",
                0.5 * (1.0 + 2e-6),
                "1",
                Tolerance::EXACT,
            ),
            Figure::count("new_figure", 1),
        ];
        let c = compare(&g, &run);
        assert!(c[0].passed);
        assert!(!c[1].passed, "{c:?}");
        assert!(!c[2].passed && !c[2].in_golden);
        let run_ok = [
            Figure::count("cycles_run", 100),
            Figure::measure(
                "peak_velocity_ratio",
                0.5 * (1.0 + 5e-7),
                "1",
                Tolerance::EXACT,
            ),
        ];
        assert!(compare(&g, &run_ok).iter().all(|c| c.passed));
        // A figure the run no longer produces fails.
        let missing = compare(&g, &run_ok[..1]);
        assert!(!missing[1].passed && !missing[1].in_run);
    }

    #[test]
    fn bad_files_name_the_file_and_field() {
        let p = Path::new("fixtures/golden/s.json");
        let e = GoldenFile::parse(
            r#"{"scenario":"s","figures":{"a":{"value":1,"unit":"1","abs":-1,"rel":0}}}"#,
            p,
            "s",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("fixtures/golden/s.json") && e.contains("figures.a.abs"),
            "{e}"
        );
        let e = GoldenFile::parse(
            r#"{"scenario":"s","figures":{"a":{"value":"x","unit":"1","abs":0,"rel":0}}}"#,
            p,
            "s",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("figures.a.value"), "{e}");
        let e = GoldenFile::parse(r#"{"scenario":"t","figures":{}}"#, p, "s")
            .unwrap_err()
            .to_string();
        assert!(e.contains("field `scenario`"), "{e}");
        let e = GoldenFile::load(Path::new("/nonexistent-golden-dir"), "s")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("/nonexistent-golden-dir/s.json") && e.contains("--update"),
            "{e}"
        );
    }

    #[test]
    fn update_describes_changes() {
        let old = sample();
        let mut new = sample();
        new.figures.get_mut("cycles_run").unwrap().value = Some(101.0);
        let lines = describe_changes(Some(&old), &new);
        assert_eq!(lines, vec!["~ cycles_run: 100 -> 101 (+1e0)".to_string()]);
        assert_eq!(describe_changes(None, &new), vec!["new file, 2 figures"]);
    }
}
