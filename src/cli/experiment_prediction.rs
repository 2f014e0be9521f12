//! `cuebench experiment prediction`: Experiment II (Fig. 18). EDP at 13 log-spaced α in
//! 0.1–10 and PMP, closed loop on the recorded hover trials; J_y (27) and e (28) averaged over
//! trials; writes `prediction.json`, `prediction_means.csv`, `prediction_sessions.csv` and
//! `fig18_jy_vs_alpha.png` into a new run folder.

use std::path::PathBuf;

use cuebench::closed_loop_experiments::{
    cycles_per_session, run_prediction_experiment, PredictionExperimentSettings,
};
use cuebench::run_folder::{utc_timestamp, RunFolder};

use super::progress::CycleProgress;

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
    #[arg(long, default_value_t = 60.0)]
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
            "--duration must be seconds in (0, 60], got {}",
            args.duration
        );
    }
    let mut settings = PredictionExperimentSettings {
        trials: parse_trials(&args.trials)?,
        trials_dir: args.trials_dir,
        duration: args.duration,
        ..Default::default()
    };
    if let Some(j) = args.jobs {
        if j == 0 {
            anyhow::bail!("--jobs must be at least 1");
        }
        settings.jobs = j;
    }
    let sessions = settings.trials.len() * settings.predictors.len();
    let total = sessions as u64 * cycles_per_session(settings.duration);
    let bar = CycleProgress::new(
        "prediction",
        total,
        &format!(
            "{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} cycles of {sessions} sessions, {} jobs, eta {{eta}}",
            settings.jobs
        ),
        false,
    );
    let report = run_prediction_experiment(&settings, Some(bar.shared()))?;
    bar.finish();
    let folder = RunFolder::create(
        &args.out,
        "experiment-prediction",
        &utc_timestamp(std::time::SystemTime::now()),
    )?;
    let write = |name: &str, text: String| {
        std::fs::write(folder.file(name), text)
            .map_err(|e| anyhow::anyhow!("writing {}: {e}", folder.file(name).display()))
    };
    write("prediction.json", report.to_json())?;
    write("prediction_means.csv", report.means_csv())?;
    write("prediction_sessions.csv", report.sessions_csv())?;
    report.plot(&folder.file("fig18_jy_vs_alpha.png"))?;
    if args.json {
        println!("{}", report.to_json());
    } else {
        print!("{}", report.table());
        println!("run folder: {}", folder.path().display());
    }
    Ok(())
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
