//! The cueing figures Experiment II reports per session and per predictor: eq. (27) and
//! eq. (28) over the 12 ms control cycles, and the paper's forms of both over the 6 ms vehicle
//! steps (`metrics::paper_time_step`). Serialised flat into the rows that carry them
//! ([`super::TrialResult`], [`super::PredictorMean`]), so their JSON keys stay the rows' own.

use serde::Serialize;

use crate::run_folder::ChannelValues;

/// J_y and e of one session, or their means over a predictor's trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CueingFigures {
    /// Eq. (27) of y^e against ŷ (12 ms samples).
    pub j_y: f64,
    /// Eq. (28) per channel (dimensionless), ratio of sums over the 12 ms cycles.
    pub e: ChannelValues,
    /// The paper's eq. (27): over the 6 ms vehicle steps, y^e held over each cycle (`None`
    /// without a step reference; for a mean, if a trial lacks it).
    pub j_y_step: Option<f64>,
    /// The paper's eq. (28) as printed: Σ err²/ŷ² per 6 ms sample, per channel (`None` as
    /// `j_y_step`).
    pub e_per_sample_step: Option<ChannelValues>,
}

#[cfg(test)]
mod tests {
    use super::super::{Predictor, TrialResult};
    use super::*;

    #[test]
    fn a_trial_row_keeps_its_flat_json_keys() {
        // The layout `report.json` had before the figures were factored out of the rows: the
        // four keys beside `trial` and `predictor`, not under a `figures` object.
        let row = TrialResult {
            trial: 2,
            predictor: Predictor::Pmp,
            figures: CueingFigures {
                j_y: 1.5,
                e: [0.25, 0.0, 0.0, 0.0, 0.0, 1.0].into(),
                j_y_step: None,
                e_per_sample_step: None,
            },
            wall_time_s: 3.0,
            cycles: 7,
            early_stop: None,
        };
        let v = serde_json::to_value(&row).unwrap();
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        let mut want = [
            "trial",
            "predictor",
            "j_y",
            "e",
            "j_y_step",
            "e_per_sample_step",
            "wall_time_s",
            "cycles",
            "early_stop",
        ];
        let mut got = keys.clone();
        got.sort_unstable();
        want.sort_unstable();
        assert_eq!(got, want);
        assert_eq!(v["j_y"], 1.5);
        assert_eq!(v["e"]["fx"], 0.25);
        assert!(v["j_y_step"].is_null() && v["e_per_sample_step"].is_null());
    }
}
