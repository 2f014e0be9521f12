//! Runs regression scenarios, compares them with their goldens, or rewrites the goldens.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::check::Check;
use super::figure::Figure;
use super::golden::{compare, describe_changes, FigureComparison, GoldenFile};
use super::killed_controller::run_killed_controller;
use super::pair_run::{run_pair, PairInjection};
use super::recording_server::Tick;
use super::regress_scenario::{RegressKind, RegressScenario};
use super::scenario_run::ScenarioRun;
use super::session_run::run_nominal;
use crate::scenario::{from_overlay_str, Scenario};

/// Where a regression run reads and writes.
#[derive(Debug, Clone)]
pub struct RegressContext {
    /// Golden files (`fixtures/golden`).
    pub golden_dir: PathBuf,
    /// Recordings of this run, one folder per scenario.
    pub out_dir: PathBuf,
    /// The `cuebench` executable, for the SIGKILL scenario (`None`: it fails, saying so).
    pub controller_binary: Option<PathBuf>,
}

impl RegressContext {
    /// The context of a run reading goldens from `<fixtures>/golden` and recording into a new
    /// `<out>/regress-<UTC now>/` (created), with `controller_binary` for the SIGKILL scenario.
    /// An error if the golden folder is missing (unless `update`, which writes it).
    pub fn create(
        fixtures: &Path,
        out: &Path,
        update: bool,
        controller_binary: Option<PathBuf>,
    ) -> anyhow::Result<Self> {
        use anyhow::Context;
        let golden_dir = fixtures.join("golden");
        if !golden_dir.is_dir() && !update {
            anyhow::bail!(
                "{} is not a folder (run from the repository root, or pass --fixtures)",
                golden_dir.display()
            );
        }
        let out_dir = out.join(format!(
            "regress-{}",
            crate::run_folder::utc_timestamp(std::time::SystemTime::now())
        ));
        std::fs::create_dir_all(&out_dir)
            .with_context(|| format!("creating {}", out_dir.display()))?;
        Ok(Self {
            golden_dir,
            out_dir,
            controller_binary,
        })
    }
}

/// Which scenarios and what to do with the goldens.
#[derive(Debug, Clone, Default)]
pub struct RegressOptions {
    /// Only the fast subset.
    pub fast: bool,
    /// Only scenarios whose name contains this.
    pub filter: Option<String>,
    /// Rewrite the goldens instead of comparing.
    pub update: bool,
}

/// The result of one scenario.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioResult {
    /// Scenario name.
    pub name: String,
    /// Its one-line summary.
    pub summary: String,
    /// Figures compared with the golden (empty with `--update` or when the run failed).
    pub comparisons: Vec<FigureComparison>,
    /// Criteria.
    pub checks: Vec<Check>,
    /// The run's figures.
    #[serde(skip)]
    pub figures: Vec<Figure>,
    /// The run failed or panicked (the message), or the golden could not be used.
    pub error: Option<String>,
    /// `--update`: what changed in the golden.
    pub changes: Vec<String>,
}

impl ScenarioResult {
    /// Whether the scenario passed: it ran, every criterion held and every figure matched.
    pub fn passed(&self) -> bool {
        self.error.is_none()
            && self.checks.iter().all(|c| c.passed)
            && self.comparisons.iter().all(|c| c.passed)
    }
}

/// Progress of a regression run.
pub enum RegressProgress<'a> {
    /// Scenario `index` of `count` starts; it runs about `cycles` cycles.
    Start {
        /// Its name.
        name: &'a str,
        /// 0-based.
        index: usize,
        /// Scenarios in this run.
        count: usize,
    },
    /// The scenario ended.
    Done(&'a ScenarioResult),
}

/// The scenarios `options` selects from `registry`.
pub fn select(registry: Vec<RegressScenario>, options: &RegressOptions) -> Vec<RegressScenario> {
    registry
        .into_iter()
        .filter(|s| !options.fast || s.fast)
        .filter(|s| {
            options
                .filter
                .as_ref()
                .is_none_or(|f| s.name.contains(f.as_str()))
        })
        .collect()
}

/// The scenario of a regression entry.
pub fn scenario_of(entry: &RegressScenario) -> anyhow::Result<Scenario> {
    Ok(from_overlay_str(
        &entry.overlay,
        &format!("regression scenario `{}`", entry.name),
    )?)
}

/// Cycles a scenario runs without a stop (for progress bars).
pub fn nominal_cycles(entry: &RegressScenario) -> u64 {
    scenario_of(entry).map_or(0, |s| s.timing().cycles)
}

/// Runs one scenario (no golden involved). Panics are caught and reported as errors.
pub fn run_one(
    entry: &RegressScenario,
    context: &RegressContext,
    tick: Tick,
) -> anyhow::Result<ScenarioRun> {
    let scenario = scenario_of(entry)?;
    let dir = context.out_dir.join(&entry.name);
    let run = catch_unwind(AssertUnwindSafe(|| match &entry.kind {
        RegressKind::Session => run_nominal(&scenario, &entry.expect, &dir, tick.clone()),
        RegressKind::Pair(fault) => run_pair(
            &scenario,
            PairInjection::Motion(fault.as_ref()),
            &entry.expect,
            &dir,
            tick.clone(),
        ),
        RegressKind::SolverFault(faults) => run_pair(
            &scenario,
            PairInjection::Solver(faults),
            &entry.expect,
            &dir,
            tick.clone(),
        ),
        RegressKind::KilledController { kill_after } => {
            let binary = context
                .controller_binary
                .as_deref()
                .ok_or_else(|| anyhow::anyhow!("this scenario needs the `cuebench` executable"))?;
            run_killed_controller(
                &scenario,
                binary,
                *kill_after,
                &entry.expect,
                &dir,
                tick.clone(),
            )
        }
    }));
    match run {
        Ok(r) => r,
        Err(panic) => {
            let message = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown payload".into());
            anyhow::bail!("panicked: {message}")
        }
    }
}

/// Runs `scenarios`: compares each with its golden in `context.golden_dir`, or with
/// `options.update` rewrites it and records what changed.
pub fn run_regress(
    scenarios: &[RegressScenario],
    context: &RegressContext,
    options: &RegressOptions,
    tick: Tick,
    progress: &dyn Fn(RegressProgress<'_>),
) -> Vec<ScenarioResult> {
    let mut results = Vec::with_capacity(scenarios.len());
    for (index, entry) in scenarios.iter().enumerate() {
        progress(RegressProgress::Start {
            name: &entry.name,
            index,
            count: scenarios.len(),
        });
        let mut result = ScenarioResult {
            name: entry.name.clone(),
            summary: entry.summary.clone(),
            comparisons: Vec::new(),
            checks: Vec::new(),
            figures: Vec::new(),
            error: None,
            changes: Vec::new(),
        };
        match run_one(entry, context, tick.clone()) {
            Err(e) => result.error = Some(format!("{e:#}")),
            Ok(run) => {
                result.checks = run.checks;
                result.figures = run.figures;
                finish_golden(&mut result, &context.golden_dir, options.update);
            }
        }
        progress(RegressProgress::Done(&result));
        results.push(result);
    }
    results
}

fn finish_golden(result: &mut ScenarioResult, golden_dir: &Path, update: bool) {
    let old = GoldenFile::load(golden_dir, &result.name);
    if update {
        let new = GoldenFile::from_figures(&result.name, &result.figures);
        result.changes = describe_changes(old.as_ref().ok(), &new);
        if let Err(e) = new.save(golden_dir) {
            result.error = Some(e.to_string());
        }
        return;
    }
    match old {
        Ok(golden) => result.comparisons = compare(&golden, &result.figures),
        Err(e) => result.error = Some(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_context_needs_goldens_unless_it_writes_them() {
        let root =
            std::env::temp_dir().join(format!("cuebench-regress-ctx-{}", std::process::id()));
        let fixtures = root.join("fixtures");
        let out = root.join("runs");
        let e = RegressContext::create(&fixtures, &out, false, None).unwrap_err();
        assert!(e.to_string().contains("golden is not a folder"), "{e}");
        assert!(!out.exists(), "nothing is created before the check");
        let c = RegressContext::create(&fixtures, &out, true, None).unwrap();
        assert_eq!(c.golden_dir, fixtures.join("golden"));
        assert!(c.out_dir.is_dir() && c.out_dir.parent() == Some(out.as_path()));
        let name = c
            .out_dir
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        // `regress-` and a UTC stamp YYYYMMDDTHHMMSSZ.
        assert!(
            name.starts_with("regress-") && name.len() == 8 + 16,
            "{name}"
        );
        let _ = std::fs::remove_dir_all(root);
    }
}
