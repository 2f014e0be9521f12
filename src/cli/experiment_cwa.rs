//! `cuebench experiment cwa`: Experiment III. Hover score D (29) and J_y (27) of synthetic
//! pilots (seeds 1..N) with the MPMCA and with the CWA; writes `cwa.json` and `cwa.csv` into a
//! new run folder.

use std::path::PathBuf;

use cuebench::closed_loop_experiments::{
    cycles_per_session, run_cwa_experiment, CwaExperimentSettings,
};
use cuebench::run_folder::{utc_timestamp, RunFolder};

use super::progress::CycleProgress;

/// Options of `cuebench experiment cwa`.
#[derive(clap::Args)]
pub struct Args {
    /// Number of synthetic pilots (vehicle seeds 1..=N).
    #[arg(long, default_value_t = 5)]
    pub pilots: u64,
    /// Session length, s (D is taken from 5 s on, eq. (29)).
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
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

pub fn run(args: Args) -> anyhow::Result<()> {
    cuebench::scenario::limits::check_duration(args.duration)
        .map_err(|m| anyhow::anyhow!("--duration {m}"))?;
    if args.pilots == 0 {
        anyhow::bail!("--pilots must be at least 1");
    }
    let mut settings = CwaExperimentSettings {
        seeds: (1..=args.pilots).collect(),
        duration: args.duration,
        ..Default::default()
    };
    if let Some(j) = args.jobs {
        if j == 0 {
            anyhow::bail!("--jobs must be at least 1");
        }
        settings.jobs = j;
    }
    let sessions = 2 * settings.seeds.len();
    let bar = CycleProgress::new(
        "cwa",
        sessions as u64 * cycles_per_session(settings.duration),
        &format!(
            "{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} cycles of {sessions} sessions, eta {{eta}}"
        ),
        false,
    );
    let report = run_cwa_experiment(&settings, Some(bar.shared()))?;
    bar.finish();
    let folder = RunFolder::create(
        &args.out,
        "experiment-cwa",
        &utc_timestamp(std::time::SystemTime::now()),
    )?;
    for (name, text) in [("cwa.json", report.to_json()), ("cwa.csv", report.csv())] {
        std::fs::write(folder.file(name), text)
            .map_err(|e| anyhow::anyhow!("writing {}: {e}", folder.file(name).display()))?;
    }
    if args.json {
        println!("{}", report.to_json());
    } else {
        print!("{}", report.table());
        println!("run folder: {}", folder.path().display());
    }
    Ok(())
}
