//! `cuebench sweep plan|run|merge|slurm`: a sweep of sessions as jobs (see `cuebench::sweep`).

use std::path::{Path, PathBuf};

use cuebench::closed_loop_experiments::SharedProgress;
use cuebench::sweep::{
    array_task_index, merge, plan_sweep, run_all_observed, run_experiment_sweep, run_point, submit,
    write_scripts, LocalRunObserver, LocalRunSummary, MergeOutcome, Plan, PointOutcome,
    SlurmSettings, SweepSpec,
};

use super::progress::CycleProgress;

/// `cuebench sweep ...`.
#[derive(clap::Subcommand)]
pub enum Command {
    /// Expands a sweep file into one complete scenario per point and a manifest (plan.toml).
    Plan(PlanArgs),
    /// Runs one point (--index, or SLURM_ARRAY_TASK_ID) or every point (--all) into results/.
    Run(RunArgs),
    /// Gathers the complete points into the sweep's report and lists the missing ones.
    Merge(MergeArgs),
    /// Writes the sbatch array script and the dependent merge job; --submit submits them.
    Slurm(SlurmArgs),
}

/// Options of `cuebench sweep plan`.
#[derive(clap::Args)]
pub struct PlanArgs {
    /// The sweep file (see fixtures/sweeps/).
    pub spec: PathBuf,
    /// The sweep folder to write (created; the same plan again changes nothing).
    #[arg(long)]
    pub out: PathBuf,
}

/// Options of `cuebench sweep run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// The sweep folder.
    pub dir: PathBuf,
    /// The point to run (default: $SLURM_ARRAY_TASK_ID).
    #[arg(long, conflicts_with = "all")]
    pub index: Option<usize>,
    /// Run every point that is not complete, on this machine.
    #[arg(long)]
    pub all: bool,
    /// With --all: points run at once (default: available parallelism).
    #[arg(long, requires = "all")]
    pub jobs: Option<usize>,
}

/// Options of `cuebench sweep merge`.
#[derive(clap::Args)]
pub struct MergeArgs {
    /// The sweep folder.
    pub dir: PathBuf,
    /// Folder of the report (default DIR/report).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the report as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Exit with status 1 when a point is missing (the report is written anyway).
    #[arg(long)]
    pub require_complete: bool,
}

/// Options of `cuebench sweep slurm`.
#[derive(clap::Args)]
pub struct SlurmArgs {
    /// The sweep folder (on a file system the nodes share).
    pub dir: PathBuf,
    /// Submit the scripts with sbatch (array job, then the merge depending on it).
    #[arg(long)]
    pub submit: bool,
    /// Array tasks running at once.
    #[arg(long, default_value_t = 32)]
    pub limit: usize,
    /// CPUs per task.
    #[arg(long, default_value_t = 1)]
    pub cpus_per_task: u32,
    /// Memory per task (sbatch syntax).
    #[arg(long, default_value = "2G")]
    pub mem: String,
    /// Time limit per task (sbatch syntax).
    #[arg(long, default_value = "01:00:00")]
    pub time: String,
    /// Partition (default: the cluster's default).
    #[arg(long)]
    pub partition: Option<String>,
    /// The cuebench binary the jobs run (default: this one).
    #[arg(long)]
    pub binary: Option<PathBuf>,
}

pub fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Plan(a) => plan(a),
        Command::Run(a) => run_points(a),
        Command::Merge(a) => merge_cmd(a),
        Command::Slurm(a) => slurm(a),
    }
}

fn plan(a: PlanArgs) -> anyhow::Result<()> {
    let spec = SweepSpec::from_file(&a.spec)?;
    let plan = plan_sweep(&spec, &a.out)?;
    println!(
        "sweep `{}`: {} point(s) planned in {} (report: {})",
        plan.manifest.name,
        plan.len(),
        plan.dir.display(),
        plan.manifest.report.as_str()
    );
    Ok(())
}

fn jobs(j: Option<usize>) -> anyhow::Result<usize> {
    match j {
        Some(0) => anyhow::bail!("--jobs must be at least 1"),
        Some(j) => Ok(j),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

fn run_points(a: RunArgs) -> anyhow::Result<()> {
    let plan = Plan::load(&a.dir)?;
    if a.all {
        run_all_observed(&plan, jobs(a.jobs)?, &mut Bar(None))?;
        return Ok(());
    }
    let index = match a.index {
        Some(i) => i,
        None => array_task_index(std::env::var("SLURM_ARRAY_TASK_ID").ok().as_deref())?,
    };
    let started = std::time::Instant::now();
    match run_point(&plan, index, None)? {
        PointOutcome::Ran(f) => println!(
            "point {index}: J_y {:.6} over {} of {} cycles, {:.1} s{}",
            f.j_y,
            f.cycles,
            f.expected_cycles,
            started.elapsed().as_secs_f64(),
            f.early_stop
                .map_or(String::new(), |e| format!(" (ended early: {e})"))
        ),
        PointOutcome::AlreadyComplete => println!("point {index}: complete already, skipped"),
    }
    Ok(())
}

/// A local run's progress bar on stderr (made when the run starts) and its skipped-points note.
struct Bar(Option<CycleProgress>);

impl LocalRunObserver for Bar {
    fn started(&mut self, plan: &Plan, total_cycles: u64, jobs: usize) -> Option<SharedProgress> {
        let n = plan.len();
        let bar = CycleProgress::new(
            &plan.manifest.name,
            total_cycles,
            &format!(
                "{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} cycles of {n} sessions, {jobs} jobs, eta {{eta}}"
            ),
            false,
        );
        let shared = bar.shared();
        self.0 = Some(bar);
        Some(shared)
    }

    fn finished(&mut self, summary: &LocalRunSummary) {
        if let Some(bar) = self.0.take() {
            bar.finish();
        }
        if summary.skipped > 0 {
            eprintln!(
                "{} point(s) were complete already and skipped",
                summary.skipped
            );
        }
    }
}

fn print_outcome(o: &MergeOutcome, json: bool, folder: &std::path::Path) -> anyhow::Result<()> {
    if json {
        println!(
            "{}",
            cuebench::json_output::envelope_text(&o.json, Some(folder))?
        );
    } else {
        print!("{}", o.table);
    }
    if !o.missing.is_empty() {
        eprintln!("{} point(s) missing:", o.missing.len());
        for (i, s) in &o.missing {
            eprintln!("  {i} {s}");
        }
    }
    Ok(())
}

fn merge_cmd(a: MergeArgs) -> anyhow::Result<()> {
    let plan = Plan::load(&a.dir)?;
    let out = a.out.unwrap_or_else(|| a.dir.join("report"));
    let o = merge(&plan, &out)?;
    print_outcome(&o, a.json, &out)?;
    // With --json, stdout is the JSON alone.
    let line = format!(
        "{} of {} point(s) merged into {}",
        o.complete,
        plan.len(),
        out.display()
    );
    if a.json {
        eprintln!("{line}");
    } else {
        println!("{line}");
    }
    if a.require_complete && !o.missing.is_empty() {
        anyhow::bail!(
            "{} point(s) missing (see {}/missing.txt)",
            o.missing.len(),
            out.display()
        );
    }
    Ok(())
}

fn slurm(a: SlurmArgs) -> anyhow::Result<()> {
    let dir = std::fs::canonicalize(&a.dir)
        .map_err(|e| anyhow::anyhow!("sweep folder {}: {e}", a.dir.display()))?;
    let plan = Plan::load(&dir)?;
    let mut s = SlurmSettings {
        limit: a.limit,
        cpus_per_task: a.cpus_per_task,
        mem: a.mem,
        time: a.time,
        partition: a.partition,
        ..Default::default()
    };
    if let Some(b) = a.binary {
        s.binary = std::fs::canonicalize(&b)
            .map_err(|e| anyhow::anyhow!("--binary {}: {e}", b.display()))?;
    }
    let (run, merge_script) = write_scripts(&plan, &s)?;
    println!("array job script: {}", run.display());
    println!("merge job script: {}", merge_script.display());
    if a.submit {
        let (array, merge_id) = submit(&plan, &run, &merge_script)?;
        println!(
            "submitted array job {array} ({} task(s)), merge job {merge_id}",
            plan.len()
        );
    } else {
        println!(
            "submit: cuebench sweep slurm {} --submit (or sbatch the array, then the merge \
             with --dependency=afterany:<array id>)",
            dir.display()
        );
    }
    Ok(())
}

/// An experiment command's body: `cuebench::sweep::run_experiment_sweep` (a new run folder
/// `<out>/<name>-<UTC>`, the sweep path in it with `jobs` at once) with the progress bar, then
/// the report as a table or (`json`) as enveloped JSON on stdout.
pub(super) fn run_experiment(
    spec: &SweepSpec,
    out: &Path,
    name: &str,
    jobs: usize,
    json: bool,
) -> anyhow::Result<()> {
    let (folder, o) = run_experiment_sweep(spec, out, name, jobs, &mut Bar(None))?;
    if json {
        println!(
            "{}",
            cuebench::json_output::envelope_text(&o.json, Some(folder.path()))?
        );
    } else {
        print!("{}", o.table);
        println!("run folder: {}", folder.path().display());
    }
    Ok(())
}
