//! The paper's closed-loop experiments on the bench: Experiment I (OM on and off, Table 3),
//! Experiment II (prediction: EDP over an α
//! grid against PMP on recorded hover trials, Fig. 18) and Experiment III (hover score D of
//! eq. (29) with the MPMCA and with the CWA for several synthetic pilots).

mod alpha_grid;
mod cueing_figures;
mod cwa_experiment;
mod experiment_duration;
mod hover_trials;
mod lateral_oscillation;
mod oscillation_experiment;
mod parallel_sessions;
mod prediction_experiment;
mod session_figures;

pub use alpha_grid::{experiment_alpha_grid, log_spaced, ALPHA_COUNT, ALPHA_MAX, ALPHA_MIN};
pub use cueing_figures::CueingFigures;
pub use cwa_experiment::{run_cwa_experiment, CwaExperimentSettings, CwaReport, PilotHoverScores};
pub use hover_trials::{existing_hover_trial, hover_trial_csv, hover_trial_path, TRIAL_DURATION_S};
pub use lateral_oscillation::{
    lateral_oscillation_scenario, oscillation_figures, run_lateral_oscillation,
    LateralOscillationReport, LateralOscillationSettings, LateralRun, OscillationFigures,
    StabilityBoundary,
};
pub use oscillation_experiment::{
    axis_row, rms_error, run_oscillation_experiment, verdict, AxisRow, OscillationReport,
    OscillationSettings, Verdict,
};
pub use parallel_sessions::{run_parallel, SharedProgress};
/// A session's progress callback adding its cycles to a count shared by parallel sessions.
pub use prediction_experiment::session_progress as shared_session_progress;
pub use prediction_experiment::{
    aggregate, cycles_per_session, prediction_scenario, run_prediction_experiment,
    PredictionExperimentSettings, PredictionReport, Predictor, PredictorMean, TrialResult,
    PREDICTION_HOVER_SCORE_START_S,
};
pub use session_figures::{figures_of, measure_session, SessionFigures};
