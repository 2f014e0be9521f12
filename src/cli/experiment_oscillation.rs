//! `cuebench experiment oscillation`: Experiment I of the paper (Table 3, Fig. 2, 4 and 5); the
//! experiment is `cuebench::closed_loop_experiments::run_oscillation_experiment`, this file
//! parses the arguments and prints the table.

use cuebench::closed_loop_experiments::{run_oscillation_experiment, OscillationSettings};
use cuebench::run_folder::{utc_timestamp, RunFolder};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Parent of the run folder `oscillation-<timestamp>/`.
    #[arg(long, value_name = "DIR", default_value = "runs")]
    out: PathBuf,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// Session length per run, s, in (0, 86400] (default: the scenarios' 30 s, three doublets).
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Axes to run (default all three).
    #[arg(long, value_delimiter = ',', default_value = "x,y,z")]
    axes: Vec<char>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let settings = OscillationSettings {
        axes: args.axes,
        duration: args.duration,
    };
    // Before the run folder is made, so a bad argument leaves none behind.
    settings
        .validate()
        .map_err(|e| anyhow::anyhow!("--axes/--duration: {e}"))?;
    let folder = RunFolder::create(
        &args.out,
        "oscillation",
        &utc_timestamp(std::time::SystemTime::now()),
    )?;
    let report = run_oscillation_experiment(&settings, &folder)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    let duration = report.duration_s;
    println!("Table 3: RMS(f^e − f^m) [m/s²], doublets, {duration} s per run");
    println!(
        "{:<6}{:>12}{:>14}{:>10}",
        "axis", "with OM", "without OM", "ratio"
    );
    for r in &report.rows {
        println!(
            "f{:<5}{:>12.4}{:>14.4}{:>10.2}",
            r.axis, r.rms_with_om, r.rms_without_om, r.improvement
        );
    }
    println!(
        "lateral RMS halved: {}; no axis worse by > 10 %: {}",
        match report.verdict.lateral_halved {
            Some(true) => "yes",
            Some(false) => "no",
            None => "fy not run",
        },
        if report.verdict.none_worse_than_10_percent {
            "yes"
        } else {
            "no"
        }
    );
    println!("wrote {}", folder.path().display());
    Ok(())
}
