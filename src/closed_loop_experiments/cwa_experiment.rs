//! Experiment III (paper section 5, Fig. 14/15): the hover score D (eq. (29)) of the synthetic
//! pilot flying the default hover with the MPMCA and with the classic washout algorithm (CWA)
//! driving the motion, for several pilots (vehicle seeds). The pilot feels the motion
//! (`vehicle.synthetic.motion_perception`: vestibular channels on the cabin's measured y^m), so
//! D depends on the cueing: the report gives D per algorithm and the MPMCA − CWA difference
//! with its spread over the pilots.

use std::sync::atomic::AtomicU64;
use std::sync::Arc;

use serde::Serialize;

use super::experiment_duration::check_experiment_duration;
use super::parallel_sessions::{run_parallel, SharedProgress};
use super::prediction_experiment::session_progress;
use super::session_figures::{measure_session, SessionFigures};
use crate::scenario::{ControllerKind, Scenario};

/// Settings of Experiment III.
#[derive(Debug, Clone, PartialEq)]
pub struct CwaExperimentSettings {
    /// Synthetic pilots: vehicle seeds (default 1..=5).
    pub seeds: Vec<u64>,
    /// Session length, s (default 60, the paper's trials).
    pub duration: f64,
    /// Start of the hover-score window, s (eq. (29): 5).
    pub hover_score_start: f64,
    /// Sessions run at once; default: available parallelism.
    pub jobs: usize,
}

impl Default for CwaExperimentSettings {
    fn default() -> Self {
        Self {
            seeds: (1..=5).collect(),
            duration: 60.0,
            hover_score_start: crate::metrics::HOVER_SCORE_START_S,
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
        }
    }
}

/// D and J_y of one pilot with each algorithm.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PilotHoverScores {
    /// Vehicle seed of the pilot.
    pub seed: u64,
    /// Eq. (29) with the MPMCA, m/s.
    pub d_mpmca: Option<f64>,
    /// Eq. (29) with the CWA, m/s.
    pub d_cwa: Option<f64>,
    /// Eq. (27) with the MPMCA.
    pub j_y_mpmca: f64,
    /// Eq. (27) with the CWA.
    pub j_y_cwa: f64,
    /// Stop events of sessions that ended before their duration ("mpmca: …", "cwa: …").
    pub early_stops: Vec<String>,
}

/// What Experiment III measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CwaReport {
    /// Session length, s.
    pub duration_s: f64,
    /// Start of the hover-score window, s.
    pub hover_score_start_s: f64,
    /// One row per pilot.
    pub pilots: Vec<PilotHoverScores>,
    /// Mean D over pilots with the MPMCA and with the CWA, m/s (when every D exists).
    pub mean_d_mpmca: Option<f64>,
    /// Mean D with the CWA, m/s.
    pub mean_d_cwa: Option<f64>,
    /// Mean J_y with the MPMCA.
    pub mean_j_y_mpmca: f64,
    /// Mean J_y with the CWA.
    pub mean_j_y_cwa: f64,
    /// Mean over pilots of D_mpmca − D_cwa, m/s (when every D exists).
    pub mean_d_difference: Option<f64>,
    /// Sample standard deviation over pilots of D_mpmca − D_cwa, m/s (n − 1; two pilots or
    /// more).
    pub sd_d_difference: Option<f64>,
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    s / n as f64
}

fn mean_all(v: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let v: Option<Vec<f64>> = v.collect();
    v.filter(|v| !v.is_empty()).map(|v| mean(v.into_iter()))
}

/// Runs Experiment III: for every seed a session with the MPMCA and one with the CWA.
pub fn run_cwa_experiment(
    settings: &CwaExperimentSettings,
    progress: Option<SharedProgress>,
) -> anyhow::Result<CwaReport> {
    check_experiment_duration(settings.duration)?;
    let mut list = Vec::new();
    for &seed in &settings.seeds {
        for kind in [ControllerKind::Mpmca, ControllerKind::Cwa] {
            let mut s = Scenario::default_embedded();
            s.duration = settings.duration;
            s.vehicle.seed = seed;
            s.controller.kind = kind;
            s.vehicle.synthetic.motion_perception.enabled = true;
            s.name = format!("cwa-experiment-seed{seed}-{}", s.controller_label());
            list.push((seed, s));
        }
    }
    let done = Arc::new(AtomicU64::new(0));
    let results = run_parallel(&list, settings.jobs, |(seed, s)| {
        measure_session(
            s,
            settings.hover_score_start,
            session_progress(&done, progress.clone()),
        )
        .map_err(|e| e.context(format!("seed {seed}, {}", s.controller_label())))
    });
    let figures = results.into_iter().collect::<anyhow::Result<Vec<_>>>()?;
    let pilots = settings
        .seeds
        .iter()
        .zip(figures.chunks(2))
        .map(|(&seed, pair)| PilotHoverScores::from_pair(seed, &pair[0], &pair[1]))
        .collect();
    Ok(CwaReport::assemble(
        settings.duration,
        settings.hover_score_start,
        pilots,
    ))
}

impl PilotHoverScores {
    /// The row of pilot `seed` from its MPMCA and its CWA session.
    pub fn from_pair(seed: u64, mpmca: &SessionFigures, cwa: &SessionFigures) -> Self {
        PilotHoverScores {
            seed,
            d_mpmca: mpmca.hover_score_d,
            d_cwa: cwa.hover_score_d,
            j_y_mpmca: mpmca.j_y,
            j_y_cwa: cwa.j_y,
            early_stops: [mpmca, cwa]
                .iter()
                .filter_map(|f| {
                    f.early_stop
                        .as_ref()
                        .map(|e| format!("{}: {e}", f.controller))
                })
                .collect(),
        }
    }
}

impl CwaReport {
    /// The report of `pilots` (means over them, in their order).
    pub fn assemble(
        duration_s: f64,
        hover_score_start_s: f64,
        pilots: Vec<PilotHoverScores>,
    ) -> CwaReport {
        let differences: Option<Vec<f64>> =
            pilots.iter().map(|p| Some(p.d_mpmca? - p.d_cwa?)).collect();
        let differences = differences.filter(|d| !d.is_empty());
        let mean_d_difference = differences.as_ref().map(|d| mean(d.iter().copied()));
        let sd_d_difference = differences
            .as_ref()
            .zip(mean_d_difference)
            .and_then(|(d, m)| {
                (d.len() >= 2).then(|| {
                    (d.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (d.len() - 1) as f64).sqrt()
                })
            });
        CwaReport {
            mean_d_difference,
            sd_d_difference,
            duration_s,
            hover_score_start_s,
            mean_d_mpmca: mean_all(pilots.iter().map(|p| p.d_mpmca)),
            mean_d_cwa: mean_all(pilots.iter().map(|p| p.d_cwa)),
            mean_j_y_mpmca: mean(pilots.iter().map(|p| p.j_y_mpmca)),
            mean_j_y_cwa: mean(pilots.iter().map(|p| p.j_y_cwa)),
            pilots,
        }
    }

    /// CSV: `seed,d_mpmca,d_cwa,j_y_mpmca,j_y_cwa` (empty D when the run is too short).
    pub fn csv(&self) -> String {
        let o = |d: Option<f64>| d.map_or(String::new(), |d| format!("{d:.6e}"));
        let mut s = String::from("seed,d_mpmca,d_cwa,j_y_mpmca,j_y_cwa\n");
        for p in &self.pilots {
            s += &format!(
                "{},{},{},{:.6e},{:.6e}\n",
                p.seed,
                o(p.d_mpmca),
                o(p.d_cwa),
                p.j_y_mpmca,
                p.j_y_cwa
            );
        }
        s
    }

    /// Pretty JSON (non-finite numbers become `null`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// A short human table.
    pub fn table(&self) -> String {
        let o = |d: Option<f64>| d.map_or("-".to_string(), |d| format!("{d:.4}"));
        let mut s = format!(
            "Experiment III: {} pilot(s) × {} s, D (29) from {} s\n{:>6} {:>10} {:>10} {:>10} {:>10}\n",
            self.pilots.len(),
            self.duration_s,
            self.hover_score_start_s,
            "seed",
            "D mpmca",
            "D cwa",
            "J_y mpmca",
            "J_y cwa"
        );
        for p in &self.pilots {
            s += &format!(
                "{:>6} {:>10} {:>10} {:>10.4} {:>10.4}\n",
                p.seed,
                o(p.d_mpmca),
                o(p.d_cwa),
                p.j_y_mpmca,
                p.j_y_cwa
            );
        }
        s += &format!(
            "{:>6} {:>10} {:>10} {:>10.4} {:>10.4}\n",
            "mean",
            o(self.mean_d_mpmca),
            o(self.mean_d_cwa),
            self.mean_j_y_mpmca,
            self.mean_j_y_cwa
        );
        if let Some(m) = self.mean_d_difference {
            s += &format!(
                "D mpmca − D cwa: mean {m:.4} m/s, sd over pilots {}\n",
                self.sd_d_difference
                    .map_or("- (one pilot)".to_string(), |v| format!("{v:.4} m/s"))
            );
        }
        for p in &self.pilots {
            for e in &p.early_stops {
                s += &format!("WARNING: seed {} ended early, {e}\n", p.seed);
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pilot(seed: u64, d_mpmca: f64, d_cwa: f64) -> PilotHoverScores {
        PilotHoverScores {
            seed,
            d_mpmca: Some(d_mpmca),
            d_cwa: Some(d_cwa),
            j_y_mpmca: 1.0,
            j_y_cwa: 2.0,
            early_stops: Vec::new(),
        }
    }

    #[test]
    fn report_states_the_difference_and_its_spread_over_pilots() {
        // Differences 0.02, −0.01, 0.05: mean 0.02; sd √((0 + 0.0009 + 0.0009)/2) = 0.03.
        let r = CwaReport::assemble(
            60.0,
            5.0,
            vec![
                pilot(1, 0.20, 0.18),
                pilot(2, 0.15, 0.16),
                pilot(3, 0.30, 0.25),
            ],
        );
        assert!((r.mean_d_difference.unwrap() - 0.02).abs() < 1e-12);
        assert!((r.sd_d_difference.unwrap() - 0.03).abs() < 1e-12);
        assert!(r
            .table()
            .contains("D mpmca − D cwa: mean 0.0200 m/s, sd over pilots 0.0300"));
        // One pilot: a difference, no spread; a missing D: neither.
        let one = CwaReport::assemble(60.0, 5.0, vec![pilot(1, 0.2, 0.1)]);
        assert_eq!(one.sd_d_difference, None);
        assert!((one.mean_d_difference.unwrap() - 0.1).abs() < 1e-12);
        let mut short = pilot(1, 0.2, 0.1);
        short.d_cwa = None;
        assert_eq!(
            CwaReport::assemble(1.0, 5.0, vec![short]).mean_d_difference,
            None
        );
    }
}
