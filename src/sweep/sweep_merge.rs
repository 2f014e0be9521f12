//! `sweep merge`: the report of whatever points are complete, built by the experiments' own
//! report code (Experiment II's `PredictionReport`, Experiment III's `CwaReport`) or one row per
//! point, plus the list of missing points. It reads the points in index order, so the same
//! result folders give the same bytes whatever order the jobs finished in.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::point_run::read_result;
use super::sweep_plan::{coords_text, ManifestPoint, Plan};
use super::sweep_spec::ReportKind;
use crate::closed_loop_experiments::{
    CwaReport, PilotHoverScores, PredictionReport, Predictor, SessionFigures, TrialResult,
};
use crate::scenario::{ControllerKind, Scenario};

/// File listing the points without a result (one line each; empty when complete).
pub const MISSING_FILE: &str = "missing.txt";

/// What a merge wrote.
#[derive(Debug, Clone)]
pub struct MergeOutcome {
    /// Points with a result.
    pub complete: usize,
    /// Points without one: index and `id (coordinates)`.
    pub missing: Vec<(usize, String)>,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// The report's human table.
    pub table: String,
    /// The report's JSON.
    pub json: String,
}

/// One point with its scenario and, when complete, its figures.
struct Entry<'a> {
    point: &'a ManifestPoint,
    scenario: Scenario,
    figures: Option<SessionFigures>,
}

/// How a report kind groups the points; checked at plan time and at merge.
enum Layout {
    Prediction {
        duration: f64,
        trials: Vec<u32>,
        predictors: Vec<Predictor>,
        keys: Vec<(u32, Predictor)>,
    },
    Cwa {
        duration: f64,
        /// Per seed: the MPMCA point's and the CWA point's position in the entries.
        pilots: Vec<(u64, usize, usize)>,
    },
    Points,
}

/// Checks that the plan's points fit its report kind (an error names the point and what is
/// missing), without results.
pub fn check_layout(plan: &Plan) -> anyhow::Result<()> {
    let entries = load(plan, false)?;
    layout(plan, &entries).map(|_| ())
}

fn load(plan: &Plan, with_results: bool) -> anyhow::Result<Vec<Entry<'_>>> {
    plan.manifest
        .point
        .iter()
        .map(|p| {
            Ok(Entry {
                point: p,
                scenario: plan.scenario(p)?,
                figures: if with_results {
                    read_result(plan, p)?
                } else {
                    None
                },
            })
        })
        .collect()
}

fn same_duration(plan: &Plan, entries: &[Entry]) -> anyhow::Result<f64> {
    let d = entries.first().map_or(0.0, |e| e.scenario.duration);
    if let Some(e) = entries.iter().find(|e| e.scenario.duration != d) {
        anyhow::bail!(
            "{}: report `{}` needs one duration; point {} has {} s, point 0 {d} s",
            plan.dir.display(),
            plan.manifest.report.as_str(),
            e.point.index,
            e.scenario.duration
        );
    }
    Ok(d)
}

fn layout(plan: &Plan, entries: &[Entry]) -> anyhow::Result<Layout> {
    let here = |p: &ManifestPoint| format!("{} point {}", plan.dir.display(), p.index);
    match plan.manifest.report {
        ReportKind::Points => Ok(Layout::Points),
        ReportKind::Prediction => {
            let mut trials = Vec::new();
            let mut predictors = Vec::new();
            let mut keys = Vec::new();
            for e in entries {
                let trial = e
                    .point
                    .coords
                    .get("trial")
                    .and_then(toml::Value::as_integer)
                    .and_then(|t| u32::try_from(t).ok())
                    .filter(|t| *t >= 1)
                    .ok_or_else(|| {
                        anyhow::anyhow!(
                            "{}: report `prediction` needs an axis `trial` of integers ≥ 1",
                            here(e.point)
                        )
                    })?;
                let pr = Predictor::of_scenario(&e.scenario).ok_or_else(|| {
                    anyhow::anyhow!(
                        "{}: report `prediction` compares PMP and EDP; this point predicts by \
                         `{}`",
                        here(e.point),
                        e.scenario.prediction_label()
                    )
                })?;
                if keys.contains(&(trial, pr)) {
                    anyhow::bail!(
                        "{}: trial {trial} with {} appears twice",
                        here(e.point),
                        pr.label()
                    );
                }
                if !trials.contains(&trial) {
                    trials.push(trial);
                }
                if !predictors.contains(&pr) {
                    predictors.push(pr);
                }
                keys.push((trial, pr));
            }
            Ok(Layout::Prediction {
                duration: same_duration(plan, entries)?,
                trials,
                predictors,
                keys,
            })
        }
        ReportKind::Cwa => {
            let mut slots: Vec<(u64, Option<usize>, Option<usize>)> = Vec::new();
            for (i, e) in entries.iter().enumerate() {
                let seed = e.scenario.vehicle.seed;
                let pos = match slots.iter().position(|s| s.0 == seed) {
                    Some(k) => k,
                    None => {
                        slots.push((seed, None, None));
                        slots.len() - 1
                    }
                };
                let slot = match e.scenario.controller.kind {
                    ControllerKind::Mpmca => &mut slots[pos].1,
                    ControllerKind::Cwa => &mut slots[pos].2,
                };
                if slot.replace(i).is_some() {
                    anyhow::bail!(
                        "{}: seed {seed} with {} appears twice",
                        here(e.point),
                        e.scenario.controller_label()
                    );
                }
            }
            let pilots = slots
                .into_iter()
                .map(|(seed, m, c)| match (m, c) {
                    (Some(m), Some(c)) => Ok((seed, m, c)),
                    _ => Err(anyhow::anyhow!(
                        "{}: report `cwa` needs an MPMCA and a CWA point for every seed; seed \
                         {seed} has only one",
                        plan.dir.display()
                    )),
                })
                .collect::<anyhow::Result<_>>()?;
            Ok(Layout::Cwa {
                duration: same_duration(plan, entries)?,
                pilots,
            })
        }
    }
}

/// One row of the `points` report.
#[derive(Serialize)]
struct PointRow<'a> {
    index: usize,
    coords: &'a toml::Table,
    figures: &'a SessionFigures,
}

/// Merges the complete points of `plan` into `out` (created): the report's files and
/// `missing.txt`.
pub fn merge(plan: &Plan, out: &Path) -> anyhow::Result<MergeOutcome> {
    let entries = load(plan, true)?;
    let layout = layout(plan, &entries)?;
    std::fs::create_dir_all(out).map_err(|e| anyhow::anyhow!("creating {}: {e}", out.display()))?;
    let missing: Vec<(usize, String)> = entries
        .iter()
        .filter(|e| e.figures.is_none())
        .map(|e| {
            (
                e.point.index,
                format!(
                    "{} ({})",
                    e.point.id,
                    coords_text(&plan.manifest.axes, &e.point.coords)
                ),
            )
        })
        .collect();
    let mut files = Vec::new();
    let mut write = |name: &str, text: &str| -> anyhow::Result<()> {
        let path = out.join(name);
        std::fs::write(&path, text)
            .map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
        files.push(path);
        Ok(())
    };
    let mut plots = Vec::new();
    let (table, json) = match layout {
        Layout::Prediction {
            duration,
            trials,
            predictors,
            keys,
        } => {
            let sessions: Vec<TrialResult> = entries
                .iter()
                .zip(&keys)
                .filter_map(|(e, (t, p))| {
                    e.figures
                        .as_ref()
                        .map(|f| TrialResult::from_figures(*t, *p, f))
                })
                .collect();
            let report = PredictionReport::assemble(duration, trials, &predictors, sessions);
            write("prediction.json", &report.to_json())?;
            write("prediction_means.csv", &report.means_csv())?;
            write("prediction_sessions.csv", &report.sessions_csv())?;
            if !report.means.is_empty() {
                let png = out.join("fig18_jy_vs_alpha.png");
                report.plot(&png)?;
                plots.push(png);
            }
            (report.table(), report.to_json())
        }
        Layout::Cwa { duration, pilots } => {
            let rows: Vec<PilotHoverScores> = pilots
                .iter()
                .filter_map(|&(seed, m, c)| {
                    let (fm, fc) = (entries[m].figures.as_ref()?, entries[c].figures.as_ref()?);
                    Some(PilotHoverScores::from_pair(seed, fm, fc))
                })
                .collect();
            let report = CwaReport::assemble(duration, plan.manifest.hover_score_start, rows);
            write("cwa.json", &report.to_json())?;
            write("cwa.csv", &report.csv())?;
            (report.table(), report.to_json())
        }
        Layout::Points => {
            let rows: Vec<PointRow> = entries
                .iter()
                .filter_map(|e| {
                    e.figures.as_ref().map(|f| PointRow {
                        index: e.point.index,
                        coords: &e.point.coords,
                        figures: f,
                    })
                })
                .collect();
            let json = serde_json::to_string_pretty(&rows)?;
            let csv = points_csv(&plan.manifest.axes, &rows);
            write("points.json", &json)?;
            write("points.csv", &csv)?;
            (csv, json)
        }
    };
    let missing_text: String = missing.iter().map(|(i, s)| format!("{i} {s}\n")).collect();
    write(MISSING_FILE, &missing_text)?;
    files.extend(plots);
    Ok(MergeOutcome {
        complete: entries.len() - missing.len(),
        missing,
        files,
        table,
        json,
    })
}

/// `index,<axes…>,scenario,controller,prediction,j_y,d,e_fx,…,e_wz,cycles,expected_cycles,early_stop`.
fn points_csv(axes: &[String], rows: &[PointRow]) -> String {
    let mut s = String::from("index");
    for a in axes {
        s += &format!(",{a}");
    }
    s += ",scenario,controller,prediction,j_y,d,e_fx,e_fy,e_fz,e_wx,e_wy,e_wz,cycles,\
          expected_cycles,early_stop\n";
    for r in rows {
        let f = r.figures;
        s += &r.index.to_string();
        for a in axes {
            let c = r.coords.get(a).map(super::sweep_spec::display);
            s += &format!(",{}", c.unwrap_or_default().replace(',', ";"));
        }
        s += &format!(
            ",{},{},{},{:.6e},{},{},{},{},\"{}\"\n",
            f.scenario,
            f.controller,
            f.prediction,
            f.j_y,
            f.hover_score_d
                .map_or(String::new(), |d| format!("{d:.6e}")),
            f.e.map(|x| format!("{x:.6e}")).join(","),
            f.cycles,
            f.expected_cycles,
            f.early_stop.as_deref().unwrap_or("").replace('"', "'")
        );
    }
    s
}
