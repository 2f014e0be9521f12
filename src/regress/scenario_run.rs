//! What one run of a regression scenario produced, and the checks of its [`Expectation`].

use std::collections::BTreeMap;

use plant::RunSummary;

use super::check::Check;
use super::figure::Figure;
use super::plant_evidence::stop_reason_name;
use super::regress_scenario::Expectation;
use crate::run_folder::CycleRecord;

/// Figures (compared with the golden) and criteria (checked on every run).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScenarioRun {
    /// Named figures, in report order.
    pub figures: Vec<Figure>,
    /// Criteria and whether they held.
    pub checks: Vec<Check>,
}

impl ScenarioRun {
    /// The figure `name`, if the run produced it (and it is finite).
    pub fn figure(&self, name: &str) -> Option<f64> {
        self.figures.iter().find(|f| f.name == name)?.value
    }

    /// The check `name`, if the run made it.
    pub fn check(&self, name: &str) -> Option<&Check> {
        self.checks.iter().find(|c| c.name == name)
    }

    /// Whether every criterion held.
    pub fn checks_passed(&self) -> bool {
        self.checks.iter().all(|c| c.passed)
    }
}

/// How many controller cycles ended with each solver status (`converged`, `shifted_plan`,
/// `braking`, `cwa`, ...).
pub fn status_counts(records: &[CycleRecord]) -> BTreeMap<&'static str, u64> {
    let mut m = BTreeMap::new();
    for r in records {
        *m.entry(r.solver_status).or_insert(0) += 1;
    }
    m
}

/// Facts the expectation is checked against.
pub struct ExpectationInput<'a> {
    /// The plant's run summary (its stop).
    pub summary: &'a RunSummary,
    /// Cycles resolved late at the plant.
    pub late: u64,
    /// Foreign datagrams the plant counted.
    pub foreign: u64,
    /// Controller solver-status counts.
    pub statuses: &'a BTreeMap<&'static str, u64>,
}

/// The checks of `expect`.
pub fn expectation_checks(expect: &Expectation, input: &ExpectationInput<'_>) -> Vec<Check> {
    let stop = input.summary.stop.as_ref();
    let stop_text = stop.map_or("no stop".to_string(), |s| {
        format!(
            "{} at cycle {} ({:?})",
            stop_reason_name(&s.reason),
            s.cycle,
            s.reason
        )
    });
    let mut checks = Vec::new();
    match expect.stop {
        Some(true) => checks.push(Check::new("plant stops", stop.is_some(), &stop_text)),
        Some(false) => checks.push(Check::new("plant never stops", stop.is_none(), &stop_text)),
        None => {}
    }
    if let (false, Some(s)) = (expect.stop_reasons.is_empty(), stop) {
        let name = stop_reason_name(&s.reason);
        checks.push(Check::new(
            "stop reason as expected",
            expect.stop_reasons.contains(&name.as_str()),
            format!("{name}; allowed: {}", expect.stop_reasons.join(", ")),
        ));
    }
    if let Some(c) = expect.stop_cycle {
        checks.push(Check::new(
            "stop starts in the expected cycle",
            stop.is_some_and(|s| s.cycle == c),
            format!("expected cycle {c}; {stop_text}"),
        ));
    }
    if let Some(m) = expect.late_max {
        checks.push(Check::new(
            "late cycles within bound",
            input.late <= m,
            format!("{} late, at most {m}", input.late),
        ));
    }
    if let Some(m) = expect.foreign_min {
        checks.push(Check::new(
            "foreign datagrams counted and ignored",
            input.foreign >= m,
            format!("{} foreign, at least {m}", input.foreign),
        ));
    }
    let count = |s: &str| input.statuses.get(s).copied().unwrap_or(0);
    let least = [
        (
            expect.shifted_plan_min,
            "shifted_plan",
            "shifted-plan fallback used",
            "on the shifted plan",
        ),
        (
            expect.braking_min,
            "braking",
            "braking fallback used",
            "on the braking plan",
        ),
        (
            expect.iterate_min,
            "iterate",
            "unfinished iterate applied",
            "on the iterate",
        ),
    ];
    for (min, status, name, what) in least {
        if let Some(m) = min {
            checks.push(Check::new(
                name,
                count(status) >= m,
                format!("{} cycles {what}, at least {m}", count(status)),
            ));
        }
    }
    checks
}
