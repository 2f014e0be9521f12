//! The recorded hover trials of Experiment II: the control inputs the default synthetic pilot
//! applies in the default 60 s hover with seeds 1..5, every 6 ms, written by
//! `examples/record_hover_trials.rs` to `fixtures/pilot/hover_trial_{seed}.csv`.

use std::path::{Path, PathBuf};

use crate::scenario::{PredictionMethod, Scenario};
use crate::vehicle::{Vehicle, RECORDED_HEADER};

/// Length of a recorded trial, s (the paper's 60 s hover trials).
pub const TRIAL_DURATION_S: f64 = 60.0;

/// `dir/hover_trial_{trial}.csv`.
pub fn hover_trial_path(dir: &Path, trial: u32) -> PathBuf {
    dir.join(format!("hover_trial_{trial}.csv"))
}

/// [`hover_trial_path`] of `trial`, an error naming the trial and the path if no file is there.
pub fn existing_hover_trial(dir: &Path, trial: u32) -> anyhow::Result<PathBuf> {
    let file = hover_trial_path(dir, trial);
    if !file.is_file() {
        anyhow::bail!(
            "trial {trial}: recorded inputs {} not found",
            file.display()
        );
    }
    Ok(file)
}

/// The recorded-input CSV (`t [s],dr [1],dp [1],dpsi [1],dc [1]`, one row per vehicle step) of the default
/// synthetic pilot flying the default hover for `duration` s with vehicle seed `seed`.
/// Deterministic: the same seed gives the same bytes. The predictor does not influence the
/// pilot (EDP is used: it is cheapest).
///
/// The inputs are written at round-trip precision (the shortest decimal that parses back to
/// the same `f64`), so a replay flies the recorded flight bit for bit. Rounded inputs do not
/// do: the hovering helicopter is open-loop unstable (a pole near +0.5 rad/s), and the replay
/// of inputs rounded to 6 significant digits left the flown hover after about 50 s (the
/// reference reached 40 m/s² at 60 s).
pub fn hover_trial_csv(seed: u64, duration: f64) -> anyhow::Result<String> {
    let mut s = Scenario::default_embedded();
    s.duration = duration;
    s.vehicle.seed = seed;
    s.prediction.method = PredictionMethod::Edp;
    let mut v = Vehicle::from_scenario(&s)?;
    let cycles = s.timing().cycles as usize;
    for _ in 0..cycles {
        v.next_cycle();
    }
    let mut text = String::with_capacity(48 * v.applied_log().len() + 32);
    text.push_str(RECORDED_HEADER);
    text.push('\n');
    for (k, d) in v.applied_log().iter().enumerate() {
        let a = d.to_array();
        text.push_str(&format!(
            "{:.3},{:e},{:e},{:e},{:e}\n",
            k as f64 * s.vehicle.dt,
            a[0],
            a[1],
            a[2],
            a[3]
        ));
    }
    Ok(text)
}
