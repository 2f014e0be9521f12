//! A planned sweep on disk: `DIR/plan.toml` (the manifest: name, report, one entry per point
//! with its index, id and coordinates) and `DIR/points/<id>.toml` (the complete merged scenario
//! of each point, self-contained: every key written out, a recorded-input file as an absolute
//! path). Results go to `DIR/results/<id>/` (see `point_run`).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::sweep_spec::{ReportKind, SweepSpec};
use crate::scenario::{resolve, Scenario};

/// File name of the manifest in a sweep folder.
pub const MANIFEST_FILE: &str = "plan.toml";

/// The manifest of a planned sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Sweep name.
    pub name: String,
    /// What merge writes.
    pub report: ReportKind,
    /// Start of the hover-score window (eq. (29)), s.
    pub hover_score_start: f64,
    /// Axis names, outermost first.
    pub axes: Vec<String>,
    /// Every point, by index.
    pub point: Vec<ManifestPoint>,
}

/// One point of the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestPoint {
    /// Stable index (0-based; the Slurm array task id).
    pub index: usize,
    /// Zero-padded index: names `points/<id>.toml` and `results/<id>/`.
    pub id: String,
    /// Axis name → coordinate.
    pub coords: toml::Table,
}

/// A sweep folder with its manifest.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The sweep folder.
    pub dir: PathBuf,
    /// Its manifest.
    pub manifest: Manifest,
}

impl Plan {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.manifest.point.len()
    }

    /// Whether the plan has no points (never, for a written plan).
    pub fn is_empty(&self) -> bool {
        self.manifest.point.is_empty()
    }

    /// The point with `index`, or an error giving the valid range.
    pub fn point(&self, index: usize) -> anyhow::Result<&ManifestPoint> {
        self.manifest.point.get(index).ok_or_else(|| {
            anyhow::anyhow!(
                "{}: no point {index}; the sweep has points 0..={}",
                self.dir.display(),
                self.len().saturating_sub(1)
            )
        })
    }

    /// `DIR/points/<id>.toml`.
    pub fn scenario_file(&self, p: &ManifestPoint) -> PathBuf {
        self.dir.join("points").join(format!("{}.toml", p.id))
    }

    /// `DIR/results/<id>`: present only when the point is complete.
    pub fn result_dir(&self, p: &ManifestPoint) -> PathBuf {
        self.dir.join("results").join(&p.id)
    }

    /// The complete scenario of a point, parsed and validated.
    pub fn scenario(&self, p: &ManifestPoint) -> anyhow::Result<Scenario> {
        let file = self.scenario_file(p);
        let text = std::fs::read_to_string(&file)
            .map_err(|e| anyhow::anyhow!("reading {}: {e}", file.display()))?;
        let name = file.display().to_string();
        let table: toml::Table = toml::from_str(&text)
            .map_err(|e| anyhow::anyhow!("{name}: {}", e.to_string().trim_end()))?;
        Ok(Scenario::from_layers(vec![(name, table)])?)
    }

    /// Reads `DIR/plan.toml`.
    pub fn load(dir: &Path) -> anyhow::Result<Plan> {
        let file = dir.join(MANIFEST_FILE);
        let text = std::fs::read_to_string(&file).map_err(|e| {
            anyhow::anyhow!(
                "reading {}: {e} (is {} a folder written by `cuebench sweep plan`?)",
                file.display(),
                dir.display()
            )
        })?;
        let manifest: Manifest = toml::from_str(&text)
            .map_err(|e| anyhow::anyhow!("{}: {}", file.display(), e.to_string().trim_end()))?;
        for (i, p) in manifest.point.iter().enumerate() {
            if p.index != i {
                anyhow::bail!("{}: point {i} has index {}", file.display(), p.index);
            }
        }
        Ok(Plan {
            dir: dir.to_path_buf(),
            manifest,
        })
    }
}

/// The zero-padded id of `index` among `n` points (at least 4 digits).
pub fn point_id(index: usize, n: usize) -> String {
    let width = n.saturating_sub(1).to_string().len().max(4);
    format!("{index:0width$}")
}

/// The complete scenario of each point of `spec`: base, `[set]`, the point's overlay and its
/// name `<sweep>-<id>`, merged on the embedded default and validated; a relative recorded-input
/// file is made absolute (relative to the working directory, as `cuebench run` reads it) and
/// must exist.
pub fn point_scenarios(spec: &SweepSpec) -> anyhow::Result<Vec<(ManifestPoint, String)>> {
    let mut base_layers = Vec::new();
    if let Some(base) = &spec.base {
        let b = resolve(base).map_err(|e| anyhow::anyhow!("[sweep] base: {e}"))?;
        let t: toml::Table = toml::from_str(&b.merged_toml())
            .map_err(|e| anyhow::anyhow!("[sweep] base `{base}`: {e}"))?;
        base_layers.push((format!("{base} (sweep base)"), t));
    }
    let n = spec.point_count();
    let axes: Vec<String> = spec.axes.iter().map(|a| a.name.clone()).collect();
    let mut out = Vec::with_capacity(n);
    for p in spec.points() {
        let id = point_id(p.index, n);
        let mut layers = base_layers.clone();
        layers.push((format!("sweep `{}` [set]", spec.name), spec.set.clone()));
        let mut overlay = p.overlay.clone();
        overlay.insert(
            "name".into(),
            toml::Value::String(format!("{}-{id}", spec.name)),
        );
        let label = format!(
            "sweep `{}` point {} ({})",
            spec.name,
            p.index,
            coords_text(&axes, &p.coords)
        );
        layers.push((label.clone(), overlay));
        let s = Scenario::from_layers(layers).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
        let mut table: toml::Table = toml::from_str(&s.merged_toml())
            .map_err(|e| anyhow::anyhow!("{label}: merged scenario: {e}"))?;
        if s.vehicle.source == crate::vehicle::VehicleSource::Recorded {
            let file = Path::new(&s.vehicle.recorded.file);
            let abs = std::fs::canonicalize(file).map_err(|e| {
                anyhow::anyhow!(
                    "{label}: vehicle.recorded.file {}: {e} (a relative path is relative to \
                     the working directory)",
                    file.display()
                )
            })?;
            super::dotted_keys::set_dotted(
                &mut table,
                "vehicle.recorded.file",
                toml::Value::String(abs.to_string_lossy().into_owned()),
            )
            .map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
        }
        let text = toml::to_string(&table)?;
        // What the point's job will parse: check it now, not on the cluster.
        let parsed: toml::Table = toml::from_str(&text)?;
        Scenario::from_layers(vec![(label.clone(), parsed)])
            .map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
        out.push((
            ManifestPoint {
                index: p.index,
                id,
                coords: p.coords,
            },
            text,
        ));
    }
    Ok(out)
}

/// `trial=1, predictor=0.1`: the coordinates in the order of `axes`.
pub fn coords_text(axes: &[String], coords: &toml::Table) -> String {
    axes.iter()
        .filter_map(|k| {
            coords
                .get(k)
                .map(|v| format!("{k}={}", super::sweep_spec::display(v)))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Writes the plan of `spec` into `dir` (created). Planning the same sweep into the same folder
/// again changes nothing (so a job script may re-plan); a different plan there is an error.
pub fn write_plan(spec: &SweepSpec, dir: &Path) -> anyhow::Result<Plan> {
    let points = point_scenarios(spec)?;
    let manifest = Manifest {
        name: spec.name.clone(),
        report: spec.report,
        hover_score_start: spec.hover_score_start,
        axes: spec.axes.iter().map(|a| a.name.clone()).collect(),
        point: points.iter().map(|(p, _)| p.clone()).collect(),
    };
    let manifest_text = format!(
        "# Written by `cuebench sweep plan`: {} point(s); scenarios in points/, results in \
         results/.\n{}",
        manifest.point.len(),
        toml::to_string(&manifest)?
    );
    let plan = Plan {
        dir: dir.to_path_buf(),
        manifest,
    };
    let manifest_file = dir.join(MANIFEST_FILE);
    if manifest_file.exists() {
        let same = std::fs::read_to_string(&manifest_file).ok().as_deref()
            == Some(manifest_text.as_str())
            && points.iter().all(|(p, text)| {
                std::fs::read_to_string(plan.scenario_file(p))
                    .ok()
                    .as_deref()
                    == Some(text.as_str())
            });
        if same {
            return Ok(plan);
        }
        anyhow::bail!(
            "{} already holds a different sweep plan; plan into a new folder or delete it",
            dir.display()
        );
    }
    let points_dir = dir.join("points");
    std::fs::create_dir_all(&points_dir)
        .map_err(|e| anyhow::anyhow!("creating {}: {e}", points_dir.display()))?;
    std::fs::create_dir_all(dir.join("results"))
        .map_err(|e| anyhow::anyhow!("creating {}/results: {e}", dir.display()))?;
    for (p, text) in &points {
        let f = plan.scenario_file(p);
        std::fs::write(&f, text).map_err(|e| anyhow::anyhow!("writing {}: {e}", f.display()))?;
    }
    // The manifest last: a folder with plan.toml is a complete plan.
    let tmp = dir.join(format!(".{MANIFEST_FILE}.tmp"));
    std::fs::write(&tmp, &manifest_text)
        .map_err(|e| anyhow::anyhow!("writing {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, &manifest_file)
        .map_err(|e| anyhow::anyhow!("writing {}: {e}", manifest_file.display()))?;
    Ok(plan)
}
