//! Experiment II (paper section 5, Fig. 18): the cueing cost J_y (eq. (27)) and the normalised
//! error e (eq. (28)) of the closed loop on recorded hover trials, with the exponential decay
//! prediction (EDP, eq. (16)) over an α grid and with the pilot-model prediction (PMP, Fig. 7).
//! Every (trial, predictor) pair is one lockstep session; figures are averaged over trials.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use serde::Serialize;

use super::alpha_grid::experiment_alpha_grid;
use super::cueing_figures::CueingFigures;
use super::experiment_duration::check_experiment_duration;
use super::hover_trials::existing_hover_trial;
use super::parallel_sessions::{run_parallel, SharedProgress};
use super::session_figures::{measure_session, SessionFigures};
use crate::run_folder::ChannelValues;
use crate::scenario::{PredictionMethod, Scenario};
use crate::session::session_cycles;

/// Start of the hover-score window of Experiment II's sessions, s (eq. (29); D is not part of
/// its report).
pub const PREDICTION_HOVER_SCORE_START_S: f64 = crate::metrics::HOVER_SCORE_START_S;
use crate::vehicle::VehicleSource;

/// A predictor of Experiment II.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "method", rename_all = "lowercase")]
pub enum Predictor {
    /// Pilot-model prediction (Fig. 7), default `[prediction.pmp]` settings.
    Pmp,
    /// Exponential decay prediction, eq. (16), with decay rate `alpha` (1/s).
    Edp {
        /// Decay rate α, 1/s.
        alpha: f64,
    },
}

impl Predictor {
    /// "pmp" or "edp α=…".
    pub fn label(&self) -> String {
        match self {
            Predictor::Pmp => "pmp".into(),
            Predictor::Edp { alpha } => format!("edp α={alpha:.4}"),
        }
    }

    /// The predictor `scenario` runs, `None` for the preview (not one of Experiment II's).
    pub fn of_scenario(scenario: &Scenario) -> Option<Predictor> {
        match scenario.prediction.method {
            PredictionMethod::Pmp => Some(Predictor::Pmp),
            PredictionMethod::Edp => Some(Predictor::Edp {
                alpha: scenario.prediction.edp.alpha,
            }),
            PredictionMethod::Preview => None,
        }
    }

    /// The EDP grid of Experiment II followed by the PMP.
    pub fn experiment_set() -> Vec<Predictor> {
        let mut v: Vec<Predictor> = experiment_alpha_grid()
            .into_iter()
            .map(|alpha| Predictor::Edp { alpha })
            .collect();
        v.push(Predictor::Pmp);
        v
    }
}

/// Settings of Experiment II.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictionExperimentSettings {
    /// Trial numbers (files `hover_trial_{n}.csv` in `trials_dir`); default 1..=5.
    pub trials: Vec<u32>,
    /// Folder of the recorded trials; default `fixtures/pilot`.
    pub trials_dir: PathBuf,
    /// Session length, s (default 60: the whole trial).
    pub duration: f64,
    /// Predictors; default [`Predictor::experiment_set`] (13 EDP α and the PMP).
    pub predictors: Vec<Predictor>,
    /// Sessions run at once (worker threads); default: available parallelism.
    pub jobs: usize,
}

impl Default for PredictionExperimentSettings {
    fn default() -> Self {
        Self {
            trials: (1..=5).collect(),
            trials_dir: PathBuf::from("fixtures/pilot"),
            duration: 60.0,
            predictors: Predictor::experiment_set(),
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
        }
    }
}

/// The figures of one session (one trial, one predictor).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrialResult {
    /// Trial number.
    pub trial: u32,
    /// Predictor.
    pub predictor: Predictor,
    /// J_y and e of the session (keys `j_y`, `e`, `j_y_step`, `e_per_sample_step`).
    #[serde(flatten)]
    pub figures: CueingFigures,
    /// Wall time of the session, s.
    pub wall_time_s: f64,
    /// Control cycles recorded.
    pub cycles: usize,
    /// The plant's stop event if the session ended before its duration (figures then cover
    /// fewer cycles), `None` for a complete session.
    pub early_stop: Option<String>,
}

/// The figures of one predictor averaged over the trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PredictorMean {
    /// Predictor.
    pub predictor: Predictor,
    /// Trials averaged.
    pub trials: usize,
    /// The means over the trials, in sum order (keys as [`TrialResult`]'s).
    #[serde(flatten)]
    pub figures: CueingFigures,
}

/// What Experiment II measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PredictionReport {
    /// Session length, s.
    pub duration_s: f64,
    /// Trials used.
    pub trials: Vec<u32>,
    /// Every session.
    pub sessions: Vec<TrialResult>,
    /// Per predictor, in the settings' order.
    pub means: Vec<PredictorMean>,
    /// Whether the PMP's mean J_y is below every EDP's (issue 8's criterion); `None` without
    /// both a PMP and an EDP, or when a session ended early: eq. (27) sums over the cycles a
    /// session ran, so a shorter session's J_y is not comparable.
    pub pmp_below_every_edp: Option<bool>,
    /// Lowest EDP mean J_y and its α.
    pub best_edp: Option<(f64, f64)>,
    /// Lowest EDP mean of the paper's J_y at 6 ms and its α.
    pub best_edp_step: Option<(f64, f64)>,
}

/// Averages `results` per predictor, in the order of `predictors` (predictors without results
/// are left out). Sums in trial order, so the same results give the same bits.
pub fn aggregate(results: &[TrialResult], predictors: &[Predictor]) -> Vec<PredictorMean> {
    predictors
        .iter()
        .filter_map(|p| {
            let rows: Vec<&TrialResult> = results.iter().filter(|r| r.predictor == *p).collect();
            if rows.is_empty() {
                return None;
            }
            let n = rows.len() as f64;
            let mut e = [0.0; 6];
            let mut j = 0.0;
            let mut j_step = Some(0.0);
            let mut e_step = Some([0.0; 6]);
            for r in rows.iter().map(|r| &r.figures) {
                j += r.j_y;
                for (s, x) in e.iter_mut().zip(channels(&r.e)) {
                    *s += x;
                }
                j_step = j_step.zip(r.j_y_step).map(|(s, x)| s + x);
                e_step = e_step
                    .zip(r.e_per_sample_step.as_ref())
                    .map(|(s, x)| std::array::from_fn(|i| s[i] + channels(x)[i]));
            }
            Some(PredictorMean {
                predictor: *p,
                trials: rows.len(),
                figures: CueingFigures {
                    j_y: j / n,
                    e: e.map(|s| s / n).into(),
                    j_y_step: j_step.map(|s| s / n),
                    e_per_sample_step: e_step.map(|s| s.map(|x| x / n).into()),
                },
            })
        })
        .collect()
}

/// The CSV columns of the paper's forms at 6 ms.
const STEP_COLUMNS: &str = "j_y_step,e_per_sample_fx,e_per_sample_fy,e_per_sample_fz,\
                            e_per_sample_wx,e_per_sample_wy,e_per_sample_wz";

/// The cells of [`STEP_COLUMNS`] (empty when absent).
fn step_cells(j: Option<f64>, e: Option<&ChannelValues>) -> String {
    let j = j.map_or(String::new(), |j| format!("{j:.6e}"));
    let e = e.map_or(
        [
            String::new(),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
        ],
        |e| channels(e).map(|x| format!("{x:.6e}")),
    );
    format!("{j},{}", e.join(","))
}

fn channels(v: &ChannelValues) -> [f64; 6] {
    [v.fx, v.fy, v.fz, v.wx, v.wy, v.wz]
}

/// The CSV cells `predictor,alpha` (alpha empty for PMP).
fn predictor_cells(p: Predictor) -> String {
    match p {
        Predictor::Pmp => "pmp,".to_string(),
        Predictor::Edp { alpha } => format!("edp,{alpha:.6}"),
    }
}

/// The CSV cells `e_fx,…,e_wz` of eq. (28) per channel.
fn e_cells(e: &ChannelValues) -> String {
    channels(e).map(|x| format!("{x:.6e}")).join(",")
}

/// The scenario of one session: the embedded default hover replayed from `trial_file`, for
/// `duration` s, with `predictor`.
pub fn prediction_scenario(trial_file: &Path, duration: f64, predictor: Predictor) -> Scenario {
    let mut s = Scenario::default_embedded();
    s.duration = duration;
    s.vehicle.source = VehicleSource::Recorded;
    s.vehicle.recorded.file = trial_file.to_string_lossy().into_owned();
    match predictor {
        Predictor::Pmp => s.prediction.method = PredictionMethod::Pmp,
        Predictor::Edp { alpha } => {
            s.prediction.method = PredictionMethod::Edp;
            s.prediction.edp.alpha = alpha;
        }
    }
    s.name = format!("prediction-{}", predictor.label());
    s
}

/// Runs Experiment II: every (trial, predictor) session, `settings.jobs` at a time.
/// `progress` gets the cycles done over all sessions (total: sessions × cycles per session).
pub fn run_prediction_experiment(
    settings: &PredictionExperimentSettings,
    progress: Option<SharedProgress>,
) -> anyhow::Result<PredictionReport> {
    check_experiment_duration(settings.duration)?;
    let mut jobs_list = Vec::new();
    for &t in &settings.trials {
        let file = existing_hover_trial(&settings.trials_dir, t)?;
        for &p in &settings.predictors {
            jobs_list.push((t, p, prediction_scenario(&file, settings.duration, p)));
        }
    }
    let done = Arc::new(AtomicU64::new(0));
    let results = run_parallel(&jobs_list, settings.jobs, |(trial, predictor, s)| {
        let cb = session_progress(&done, progress.clone());
        let f = measure_session(s, PREDICTION_HOVER_SCORE_START_S, cb)
            .map_err(|e| e.context(format!("trial {trial}, {}", predictor.label())))?;
        anyhow::Ok(TrialResult::from_figures(*trial, *predictor, &f))
    });
    let sessions = results.into_iter().collect::<anyhow::Result<Vec<_>>>()?;
    Ok(PredictionReport::assemble(
        settings.duration,
        settings.trials.clone(),
        &settings.predictors,
        sessions,
    ))
}

/// A session's progress callback that adds its cycles to the shared count.
pub fn session_progress(
    done: &Arc<AtomicU64>,
    progress: Option<SharedProgress>,
) -> Option<crate::session::Progress> {
    let progress = progress?;
    let done = Arc::clone(done);
    let last = AtomicU64::new(0);
    Some(Box::new(move |n: u64| {
        let delta = n.saturating_sub(last.swap(n, Ordering::Relaxed));
        let total = done.fetch_add(delta, Ordering::Relaxed) + delta;
        progress(total);
    }))
}

/// Control cycles of one session of `duration` s (for a progress total).
pub fn cycles_per_session(duration: f64) -> u64 {
    let s = Scenario::default_embedded();
    let mut s2 = s.clone();
    s2.duration = duration;
    session_cycles(&s2, s.prediction.dt)
}

impl TrialResult {
    /// The row of `trial` with `predictor` from its session's figures.
    pub fn from_figures(trial: u32, predictor: Predictor, f: &SessionFigures) -> TrialResult {
        TrialResult {
            trial,
            predictor,
            figures: CueingFigures {
                j_y: f.j_y,
                e: f.e.into(),
                j_y_step: f.j_y_step,
                e_per_sample_step: f.e_per_sample_step.map(Into::into),
            },
            wall_time_s: f.wall_time_s,
            cycles: f.cycles,
            early_stop: f.early_stop.clone(),
        }
    }
}

impl PredictionReport {
    /// The report of `sessions` (in trial-major order), averaged per predictor in the order of
    /// `predictors` ([`aggregate`]); `trials` are the trials planned.
    pub fn assemble(
        duration_s: f64,
        trials: Vec<u32>,
        predictors: &[Predictor],
        sessions: Vec<TrialResult>,
    ) -> PredictionReport {
        let means = aggregate(&sessions, predictors);
        let pmp = means
            .iter()
            .find(|m| m.predictor == Predictor::Pmp)
            .map(|m| m.figures.j_y);
        let edp_of = |j: &dyn Fn(&PredictorMean) -> Option<f64>| -> Vec<(f64, f64)> {
            means
                .iter()
                .filter_map(|m| match m.predictor {
                    Predictor::Edp { alpha } => j(m).map(|j| (alpha, j)),
                    Predictor::Pmp => None,
                })
                .collect()
        };
        let edp = edp_of(&|m| Some(m.figures.j_y));
        let best = |v: &[(f64, f64)]| v.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
        let best_edp_step = best(&edp_of(&|m| m.figures.j_y_step));
        let mut report = PredictionReport {
            duration_s,
            trials,
            sessions,
            means,
            pmp_below_every_edp: None,
            best_edp: best(&edp),
            best_edp_step,
        };
        if let (Some(p), false, 0) = (pmp, edp.is_empty(), report.early_stops()) {
            report.pmp_below_every_edp = Some(edp.iter().all(|(_, j)| p < *j));
        }
        report
    }

    /// Sessions that ended before their duration (a plant stop).
    pub fn early_stops(&self) -> usize {
        self.sessions
            .iter()
            .filter(|r| r.early_stop.is_some())
            .count()
    }

    /// CSV of the means: `predictor,alpha,trials,j_y,e_fx,…,e_wz` (the bench's forms, 12 ms),
    /// then `j_y_step,e_per_sample_fx,…,e_per_sample_wz` (the paper's, 6 ms; empty when
    /// absent); alpha empty for PMP.
    pub fn means_csv(&self) -> String {
        let mut s = format!(
            "predictor,alpha,trials,j_y,e_fx,e_fy,e_fz,e_wx,e_wy,e_wz,{}\n",
            STEP_COLUMNS
        );
        for m in &self.means {
            s += &format!(
                "{},{},{:.6e},{},{}\n",
                predictor_cells(m.predictor),
                m.trials,
                m.figures.j_y,
                e_cells(&m.figures.e),
                step_cells(m.figures.j_y_step, m.figures.e_per_sample_step.as_ref())
            );
        }
        s
    }

    /// CSV of every session: `trial,predictor,alpha,j_y,e_fx,…,e_wz,wall_time_s,cycles`, then
    /// the paper's forms as in [`Self::means_csv`].
    pub fn sessions_csv(&self) -> String {
        let mut s = format!(
            "trial,predictor,alpha,j_y,e_fx,e_fy,e_fz,e_wx,e_wy,e_wz,wall_time_s,cycles,{}\n",
            STEP_COLUMNS
        );
        for r in &self.sessions {
            s += &format!(
                "{},{},{:.6e},{},{:.3},{},{}\n",
                r.trial,
                predictor_cells(r.predictor),
                r.figures.j_y,
                e_cells(&r.figures.e),
                r.wall_time_s,
                r.cycles,
                step_cells(r.figures.j_y_step, r.figures.e_per_sample_step.as_ref())
            );
        }
        s
    }

    /// Pretty JSON (non-finite numbers become `null`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// Fig. 18: mean J_y against log10 α for the EDP, the PMP as a horizontal line, to `path`.
    pub fn plot(&self, path: &Path) -> anyhow::Result<()> {
        use crate::plot::{lines, Series};
        let edp: Vec<(f64, f64)> = self
            .means
            .iter()
            .filter_map(|m| match m.predictor {
                Predictor::Edp { alpha } => Some((alpha.log10(), m.figures.j_y)),
                Predictor::Pmp => None,
            })
            .collect();
        let mut series = vec![Series::new("EDP", edp.clone())];
        if let Some(p) = self.means.iter().find(|m| m.predictor == Predictor::Pmp) {
            let (x0, x1) = edp
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (x, _)| {
                    (a.min(*x), b.max(*x))
                });
            let (x0, x1) = if x0.is_finite() {
                (x0, x1)
            } else {
                (-1.0, 1.0)
            };
            series.push(Series::new(
                "PMP",
                vec![(x0, p.figures.j_y), (x1, p.figures.j_y)],
            ));
        }
        lines(
            path,
            &format!(
                "Experiment II: J_y (27), mean of {} trial(s), {} s",
                self.trials.len(),
                self.duration_s
            ),
            "log10 α [α in 1/s]",
            "J_y",
            &series,
        )
    }

    /// A short human table.
    pub fn table(&self) -> String {
        let mut s = format!(
            "Experiment II: {} trial(s) × {} s, {} session(s)\n{:<14} {:>10}  {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}\n",
            self.trials.len(),
            self.duration_s,
            self.sessions.len(),
            "predictor",
            "J_y",
            "e_fx",
            "e_fy",
            "e_fz",
            "e_wx",
            "e_wy",
            "e_wz"
        );
        for m in &self.means {
            let e = &m.figures.e;
            s += &format!(
                "{:<14} {:>10.4}  {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3}\n",
                m.predictor.label(),
                m.figures.j_y,
                e.fx,
                e.fy,
                e.fz,
                e.wx,
                e.wy,
                e.wz
            );
        }
        s += &format!(
            "the paper's forms (ts = 6 ms, y^e held over each cycle): J_y (27) and e (28) as \
             printed, Σ err²/ŷ² per sample\n{:<14} {:>10}  {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n",
            "predictor", "J_y 6 ms", "e_fx", "e_fy", "e_fz", "e_wx", "e_wy", "e_wz"
        );
        for m in &self.means {
            let j = m
                .figures
                .j_y_step
                .map_or("-".to_string(), |j| format!("{j:.4}"));
            let e = m.figures.e_per_sample_step.as_ref().map_or(
                [
                    "-".to_string(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                ],
                |e| channels(e).map(|x| format!("{x:.3e}")),
            );
            s += &format!(
                "{:<14} {:>10}  {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n",
                m.predictor.label(),
                j,
                e[0],
                e[1],
                e[2],
                e[3],
                e[4],
                e[5]
            );
        }
        if let Some((a, j)) = self.best_edp {
            s += &format!("best EDP by J_y at 12 ms (the bench's form): α = {a:.4} (J_y {j:.4})\n");
        }
        if let Some((a, j)) = self.best_edp_step {
            s += &format!("best EDP by J_y at 6 ms (the paper's form): α = {a:.4} (J_y {j:.4})\n");
        }
        for r in self.sessions.iter().filter(|r| r.early_stop.is_some()) {
            s += &format!(
                "WARNING: trial {} {} ended early: {}\n",
                r.trial,
                r.predictor.label(),
                r.early_stop.as_deref().unwrap_or("")
            );
        }
        match self.pmp_below_every_edp {
            Some(b) => s += &format!("PMP below every EDP: {}\n", if b { "yes" } else { "NO" }),
            None if self.early_stops() > 0 => {
                s += &format!(
                    "PMP below every EDP: not decided ({} session(s) ended early; J_y (27) sums \
                     over the cycles run, so a shorter session is not comparable)\n",
                    self.early_stops()
                )
            }
            None => {}
        }
        s
    }
}
