//! The figures the experiments' reports take from one closed-loop session: J_y (eq. (27)), e
//! (eq. (28)) and D (eq. (29)), the cycles run and the stop event of a session that ended early.
//! One function measures them, for the in-process experiments and for a sweep point alike, so
//! both paths give the same bits.

use serde::{Deserialize, Serialize};

use crate::metrics::{paper_time_step_metrics, wy_diagonal};
use crate::run_folder::{RunInfo, Summary};
use crate::scenario::Scenario;
use crate::session::{run_session, Progress, SessionResult};

/// What one session measured (the inputs of the Experiment II and III reports).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SessionFigures {
    /// Scenario name.
    pub scenario: String,
    /// "mpmca" or "cwa".
    pub controller: String,
    /// "pmp", "edp α=…" or "preview".
    pub prediction: String,
    /// Eq. (27): cueing cost of y^e against ŷ over the session (12 ms samples).
    pub j_y: f64,
    /// Eq. (28) per channel `[fx, fy, fz, wx, wy, wz]` (dimensionless), ratio of sums over
    /// the 12 ms cycles.
    pub e: [f64; 6],
    /// Eq. (27) as the paper sums it, over the vehicle's 6 ms steps with y^e held over each
    /// cycle (`metrics::paper_time_step_metrics`); absent for an excitation source.
    #[serde(default)]
    pub j_y_step: Option<f64>,
    /// Eq. (28) as printed, Σ err²/ŷ² per sample over the 6 ms steps, per channel; absent for
    /// an excitation source.
    #[serde(default)]
    pub e_per_sample_step: Option<[f64; 6]>,
    /// Eq. (29): hover score from `hover_score_start_s` on, m/s; absent when the session is
    /// shorter than the window start.
    pub hover_score_d: Option<f64>,
    /// Start of the hover-score window, s.
    pub hover_score_start_s: f64,
    /// Control cycles recorded.
    pub cycles: usize,
    /// Control cycles of the whole duration.
    pub expected_cycles: u64,
    /// Wall time of the closed loop, s (the only figure that is not reproducible).
    pub wall_time_s: f64,
    /// The plant's stop event if the session ended before its duration, `None` otherwise.
    pub early_stop: Option<String>,
}

/// Runs the session of `scenario` in lockstep and measures it; D's window starts at
/// `hover_score_start` s.
pub fn measure_session(
    scenario: &Scenario,
    hover_score_start: f64,
    progress: Option<Progress>,
) -> anyhow::Result<SessionFigures> {
    let r = run_session(scenario, progress)?;
    let (figures, _) = figures_of(scenario, hover_score_start, &r);
    Ok(figures)
}

/// The figures and the full summary of a finished session.
pub fn figures_of(
    scenario: &Scenario,
    hover_score_start: f64,
    r: &SessionResult,
) -> (SessionFigures, Summary) {
    let info = RunInfo {
        scenario: scenario.name.clone(),
        controller: scenario.controller_label().into(),
        prediction: scenario.prediction_label(),
        cycle_dt: scenario.prediction.dt,
        wall_time: r.wall_time_s,
        hover_score_start,
    };
    let sum = Summary::from_records(&r.records, &info);
    let expected = scenario.timing().cycles;
    let e = &sum.normalized_error;
    let per_cycle: Vec<[f64; 6]> = r.records.iter().map(|c| c.expected).collect();
    let steps_per_cycle = (scenario.prediction.dt / scenario.vehicle.dt).round() as usize;
    let step = paper_time_step_metrics(
        &per_cycle,
        &r.vehicle_references,
        steps_per_cycle,
        &wy_diagonal(),
    );
    let figures = SessionFigures {
        scenario: scenario.name.clone(),
        controller: scenario.controller_label().into(),
        prediction: scenario.prediction_label(),
        j_y: sum.cueing_cost_j_y,
        e: [e.fx, e.fy, e.fz, e.wx, e.wy, e.wz],
        j_y_step: step.map(|m| m.cueing_cost_j_y),
        e_per_sample_step: step.map(|m| m.normalized_error_per_sample),
        hover_score_d: sum.hover_score_d,
        hover_score_start_s: hover_score_start,
        cycles: r.records.len(),
        expected_cycles: expected,
        wall_time_s: r.wall_time_s,
        early_stop: early_stop(r, expected),
    };
    (figures, sum)
}

/// The plant's stop event, if the session recorded fewer than `expected` cycles.
fn early_stop(r: &SessionResult, expected: u64) -> Option<String> {
    ((r.records.len() as u64) < expected).then(|| {
        format!(
            "{} of {expected} cycles; plant stop {:?}",
            r.records.len(),
            r.plant_summary.stop
        )
    })
}
