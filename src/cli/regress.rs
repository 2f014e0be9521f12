//! `cuebench regress`: the emulated-hardware regression suite. Runs every registered
//! regression scenario (or the fast subset, or those matching `--filter`), checks each one's
//! criteria, compares its figures with `fixtures/golden/<scenario>.json` and prints a pass/fail
//! table; exit status 1 on any failure. `--update` rewrites the goldens and says what changed.

use std::path::PathBuf;
use std::sync::Arc;

use cuebench::regress::{
    failure, json, nominal_cycles, passed, regress_registry, run_regress, select, table,
    RegressContext, RegressOptions, RegressProgress,
};

use super::progress::CycleProgress;

/// Options of `cuebench regress`.
#[derive(clap::Args)]
pub struct Args {
    /// Rewrite the golden files from this run (criteria still checked) and print what changed.
    #[arg(long)]
    pub update: bool,
    /// Print the results as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Only scenarios whose name contains this text.
    #[arg(long)]
    pub filter: Option<String>,
    /// Only the fast subset (what CI runs).
    #[arg(long)]
    pub fast: bool,
    /// The fixtures folder (goldens in `<fixtures>/golden`, hover trials in `<fixtures>/pilot`).
    #[arg(long, default_value = "fixtures")]
    pub fixtures: PathBuf,
    /// Parent folder of this run's recordings (`<out>/regress-<UTC time>/<scenario>/`).
    #[arg(long, default_value = "runs")]
    pub out: PathBuf,
    /// List the selected scenarios and exit.
    #[arg(long)]
    pub list: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let options = RegressOptions {
        fast: args.fast,
        filter: args.filter.clone(),
        update: args.update,
    };
    // The default `fixtures` is found from any directory (the source tree's).
    let fixtures = cuebench::fixture_path::resolve_fixture(&args.fixtures);
    let args = Args { fixtures, ..args };
    let scenarios = select(regress_registry(&args.fixtures), &options);
    if scenarios.is_empty() {
        anyhow::bail!(
            "no regression scenario matches{}",
            args.filter
                .as_ref()
                .map_or(String::new(), |f| format!(" --filter {f}"))
        );
    }
    if args.list {
        for s in &scenarios {
            println!(
                "{:<20} {:<5} {}",
                s.name,
                if s.fast { "fast" } else { "full" },
                s.summary
            );
        }
        return Ok(());
    }
    let context = RegressContext::create(
        &args.fixtures,
        &args.out,
        args.update,
        std::env::current_exe().ok(),
    )?;
    let out_dir = context.out_dir.clone();
    let total: u64 = scenarios.iter().map(nominal_cycles).sum();
    let bar = CycleProgress::new(
        "regress",
        total,
        "{prefix:<28} [{bar:30}] {pos}/{len} cycles  {elapsed_precise}, eta {eta}",
        args.quiet || args.json,
    );
    let tick_bar = bar.clone();
    let tick = Arc::new(move |n: u64| tick_bar.inc(n));
    let progress_bar = bar.clone();
    let progress = move |p: RegressProgress<'_>| match p {
        RegressProgress::Start { name, index, count } => {
            progress_bar.set_prefix(format!("{}/{count} {name}", index + 1));
        }
        RegressProgress::Done(r) => {
            if !passed(r, args.update) {
                progress_bar.println(&format!("{}: FAILED", r.name));
            }
        }
    };
    let results = run_regress(&scenarios, &context, &options, tick, &progress);
    bar.finish();
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&cuebench::json_output::envelope(
                json(&results, args.update),
                Some(&out_dir)
            ))?
        );
    } else {
        print!("{}", table(&results, args.update));
        println!("recordings: {}", out_dir.display());
        if args.update {
            println!("goldens written to {}", context.golden_dir.display());
        }
    }
    match failure(&results, args.update) {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
