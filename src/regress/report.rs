//! The regression report: a pass/fail table with the per-scenario figures, the differences of
//! failing figures and criteria, or JSON.

use std::fmt::Write as _;

use super::runner::ScenarioResult;

fn figure(r: &ScenarioResult, name: &str) -> Option<f64> {
    r.figures.iter().find(|f| f.name == name)?.value
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |v| format!("{v:.digits$}"))
}

/// Recorded rows / cycles run: the plant's recording where there is one, else the
/// controller's.
fn rows_vs_cycles(r: &ScenarioResult) -> String {
    let rows = figure(r, "plant_rows").or_else(|| figure(r, "controller_rows"));
    match (rows, figure(r, "cycles_run")) {
        (Some(rows), Some(c)) => format!("{rows}/{c}"),
        _ => "-".into(),
    }
}

/// The table (one line per scenario), then every failing criterion and figure.
pub fn table(results: &[ScenarioResult], update: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<20} {:<6} {:>6} {:>5} {:>9} {:>8} {:>8} {:>8} {:>7} {:>9} {:>7}",
        "scenario",
        "result",
        "cycles",
        "late",
        "stop@",
        "t_stop s",
        "|v|/lim",
        "|a|/lim",
        "margin",
        "rows/cyc",
        "figures"
    );
    for r in results {
        let verdict = if r.error.is_some() {
            "ERROR"
        } else if update {
            if r.checks.iter().all(|c| c.passed) {
                "update"
            } else {
                "FAIL"
            }
        } else if r.passed() {
            if r.checks.iter().any(|c| c.name.starts_with("known issue")) {
                "pass*"
            } else {
                "pass"
            }
        } else {
            "FAIL"
        };
        let matched = r.comparisons.iter().filter(|c| c.passed).count();
        let _ = writeln!(
            s,
            "{:<20} {:<6} {:>6} {:>5} {:>9} {:>8} {:>8} {:>8} {:>7} {:>9} {:>7}",
            r.name,
            verdict,
            fmt_opt(figure(r, "cycles_run"), 0),
            fmt_opt(figure(r, "cycles_late"), 0),
            fmt_opt(figure(r, "stop_cycle"), 0),
            fmt_opt(figure(r, "time_to_stop"), 3),
            fmt_opt(figure(r, "peak_velocity_ratio"), 4),
            fmt_opt(figure(r, "peak_acceleration_ratio"), 4),
            fmt_opt(figure(r, "position_margin_min"), 4),
            rows_vs_cycles(r),
            if update {
                format!("{}", r.figures.len())
            } else {
                format!("{matched}/{}", r.comparisons.len())
            },
        );
    }
    for r in results {
        let mut lines = Vec::new();
        if let Some(e) = &r.error {
            lines.push(format!("  error: {e}"));
        }
        for c in r.checks.iter().filter(|c| !c.passed) {
            lines.push(format!("  criterion failed: {}: {}", c.name, c.detail));
        }
        for c in r.comparisons.iter().filter(|c| !c.passed) {
            let what = match (c.in_golden, c.in_run) {
                (false, _) => "not in the golden (run --update)".to_string(),
                (_, false) => "no longer produced".to_string(),
                _ => format!(
                    "golden {} actual {} diff {} (tolerance abs {} + rel {})",
                    fmt_g(c.golden),
                    fmt_g(c.actual),
                    c.difference().map_or("-".into(), |d| format!("{d:+.3e}")),
                    c.tolerance.abs,
                    c.tolerance.rel
                ),
            };
            lines.push(format!("  figure {} [{}]: {what}", c.name, c.unit));
        }
        if update {
            for c in &r.changes {
                lines.push(format!("  golden: {c}"));
            }
        }
        if !lines.is_empty() {
            let _ = writeln!(s, "{}:", r.name);
            for l in lines {
                let _ = writeln!(s, "{l}");
            }
        }
    }
    let _ = writeln!(
        s,
        "rows/cyc: recorded rows / cycles run (the plant's recording; for sessions the \
         controller's, which also holds the plant's last state, marked ended)"
    );
    let known: Vec<&str> = results
        .iter()
        .filter(|r| r.checks.iter().any(|c| c.name.starts_with("known issue")))
        .map(|r| r.name.as_str())
        .collect();
    if !known.is_empty() {
        let _ = writeln!(
            s,
            "* with a waived known issue (bounded, see the criterion): {}",
            known.join(", ")
        );
    }
    let failed = results.iter().filter(|r| !passed(r, update)).count();
    let _ = writeln!(
        s,
        "{} scenarios, {} passed, {failed} failed",
        results.len(),
        results.len() - failed
    );
    s
}

fn fmt_g(v: Option<f64>) -> String {
    v.map_or("null".into(), |v| format!("{v}"))
}

/// Whether a result counts as passed (with `--update`: it ran and its criteria held).
pub fn passed(r: &ScenarioResult, update: bool) -> bool {
    if update {
        r.error.is_none() && r.checks.iter().all(|c| c.passed)
    } else {
        r.passed()
    }
}

/// The error of a run where some of `results` did not pass ([`passed`] with `update`), or
/// `None`.
pub fn failure(results: &[ScenarioResult], update: bool) -> Option<anyhow::Error> {
    let failed = results.iter().filter(|r| !passed(r, update)).count();
    (failed > 0)
        .then(|| anyhow::anyhow!("{failed} of {} regression scenarios failed", results.len()))
}

/// The results as JSON: per scenario its verdict, figures, comparisons, criteria, error.
pub fn json(results: &[ScenarioResult], update: bool) -> serde_json::Value {
    let scenarios: Vec<serde_json::Value> = results
        .iter()
        .map(|r| {
            let figures: serde_json::Map<String, serde_json::Value> = r
                .figures
                .iter()
                .map(|f| (f.name.clone(), serde_json::json!(f.value)))
                .collect();
            serde_json::json!({
                "name": r.name,
                "summary": r.summary,
                "passed": passed(r, update),
                "error": r.error,
                "figures": figures,
                "comparisons": r.comparisons,
                "checks": r.checks,
                "golden_changes": r.changes,
            })
        })
        .collect();
    serde_json::json!({
        "update": update,
        "passed": results.iter().all(|r| passed(r, update)),
        "scenarios": scenarios,
    })
}
