//! `cuebench experiment prediction`: Experiment II (Fig. 18). EDP at 13 log-spaced α in
//! 0.1–10 and PMP, closed loop on the recorded hover trials; J_y (27) and e (28) averaged over
//! trials; writes `prediction.json`, `prediction_means.csv`, `prediction_sessions.csv` and
//! `fig18_jy_vs_alpha.png` into a new run folder. It is the sweep `experiment-prediction`
//! (`fixtures/sweeps/experiment-prediction.toml`) planned into `<run folder>/sweep`, run on this
//! machine and merged.

use std::path::PathBuf;

use cuebench::closed_loop_experiments::{
    existing_hover_trial, PredictionExperimentSettings, Predictor,
};
use cuebench::sweep::prediction_sweep;

/// Options of `cuebench experiment prediction`.
#[derive(clap::Args)]
pub struct Args {
    /// Trials, as a range `A..B` (inclusive) or a comma list (files hover_trial_N.csv).
    #[arg(long, default_value = "1..5")]
    pub trials: String,
    /// Folder of the recorded trials.
    #[arg(long, default_value = "fixtures/pilot")]
    pub trials_dir: PathBuf,
    /// Session length, s (at most the trial's 60 s).
    #[arg(long = "duration-s", alias = "duration", default_value_t = 60.0)]
    pub duration: f64,
    /// Parent folder of the new run folder.
    #[arg(long, default_value = "runs")]
    pub out: PathBuf,
    /// Print the report as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Sessions run at once (default: available parallelism).
    #[arg(long)]
    pub jobs: Option<usize>,
}

/// Parses `A..B` (inclusive) or `a,b,c`.
fn parse_trials(text: &str) -> anyhow::Result<Vec<u32>> {
    let bad =
        || anyhow::anyhow!("--trials: expected `A..B` or `a,b,c` of numbers ≥ 1, got `{text}`");
    let v: Vec<u32> = if let Some((a, b)) = text.split_once("..") {
        let a: u32 = a.trim().parse().map_err(|_| bad())?;
        let b: u32 = b.trim().parse().map_err(|_| bad())?;
        (a..=b).collect()
    } else {
        text.split(',')
            .map(|s| s.trim().parse::<u32>().map_err(|_| bad()))
            .collect::<anyhow::Result<_>>()?
    };
    if v.is_empty() || v.contains(&0) {
        return Err(bad());
    }
    Ok(v)
}

pub fn run(args: Args) -> anyhow::Result<()> {
    if !(args.duration.is_finite() && args.duration > 0.0 && args.duration <= 60.0) {
        anyhow::bail!(
            "--duration-s must be seconds in (0, 60], got {}",
            args.duration
        );
    }
    let trials = parse_trials(&args.trials)?;
    for &t in &trials {
        existing_hover_trial(&args.trials_dir, t)?;
    }
    let jobs = match args.jobs {
        Some(0) => anyhow::bail!("--jobs must be at least 1"),
        Some(j) => j,
        None => PredictionExperimentSettings::default().jobs,
    };
    let spec = prediction_sweep(
        &trials,
        &args.trials_dir,
        args.duration,
        &Predictor::experiment_set(),
    );
    super::sweep::run_experiment(&spec, &args.out, "experiment-prediction", jobs, args.json)
}

#[cfg(test)]
mod tests {
    use super::parse_trials;

    #[test]
    fn trials_parse_as_inclusive_ranges_and_lists() {
        assert_eq!(parse_trials("1..5").unwrap(), vec![1, 2, 3, 4, 5]);
        assert_eq!(parse_trials("2,4").unwrap(), vec![2, 4]);
        assert!(parse_trials("0..2").is_err());
        assert!(parse_trials("x").is_err());
    }
}
