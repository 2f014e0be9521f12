//! Figures and criteria every regression scenario shares, computed from the emulator's own
//! per-cycle reports (not from what the controller believes): limit usage, position margin,
//! the controlled stop, and the recording's completeness.

use models::cms::{AxisLimits, N_AXES};
use plant::{CycleReport, PlantStatus, RunSummary, StopReason};

use super::check::Check;
use super::figure::{Figure, Tolerance};
use super::recording_check::RecordingCheck;
use super::regress_scenario::KnownIssue;

/// What the plant side of a run produced.
pub struct PlantEvidence<'a> {
    /// Every cycle's report, in order.
    pub reports: &'a [CycleReport],
    /// The plant's extremes over every physics step.
    pub summary: &'a RunSummary,
    /// Axis limits of the emulator.
    pub limits: &'a AxisLimits,
    /// `[plant.safety] missing_cycles_max`: missing commands tolerated before a stop.
    pub missing_cycles_max: u32,
    /// Control cycle, s.
    pub cycle_s: f64,
    /// A waived, bounded acceleration excess (see [`KnownIssue`]).
    pub known_issue: Option<&'a KnownIssue>,
}

/// Name of a stop reason for tables (`missing_commands`, `position_limit`, ...): its serialised
/// `kind` (`plant::StopReason`'s serde names, the one owner of these words).
pub fn stop_reason_name(reason: &StopReason) -> String {
    serde_json::to_value(reason)
        .ok()
        .and_then(|v| v.get("kind")?.as_str().map(str::to_owned))
        .unwrap_or_else(|| format!("{reason:?}"))
}

/// Smallest distance of any measured axis position to its nearer limit over the run, as a
/// fraction of the axis' range (axes without a finite range are skipped; 0.5 = centred).
pub fn position_margin_min(reports: &[CycleReport], limits: &AxisLimits) -> f64 {
    let mut margin = f64::INFINITY;
    for r in reports {
        for i in 0..N_AXES {
            let (lo, hi) = (limits.position_min[i], limits.position_max[i]);
            if !(lo.is_finite() && hi.is_finite()) {
                continue;
            }
            let q = r.position_measured[i];
            margin = margin.min((q - lo).min(hi - q) / (hi - lo));
        }
    }
    margin
}

fn max_of(v: &[f64; N_AXES]) -> f64 {
    v.iter().copied().fold(0.0, f64::max)
}

/// Index of the largest entry (the first of equal ones).
fn argmax(v: &[f64; N_AXES]) -> usize {
    (0..N_AXES).fold(0, |best, i| if v[i] > v[best] { i } else { best })
}

impl PlantEvidence<'_> {
    /// The first cycle by which the plant must have started a stop: the cycle with
    /// `missing_cycles_max + 1` consecutive missing commands.
    fn stop_due(&self) -> Option<u64> {
        self.reports
            .iter()
            .find(|r| r.missing_cycles > self.missing_cycles_max)
            .map(|r| r.cycle)
    }

    /// The first cycle whose report says the plant is at rest after a stop.
    fn stopped_at(&self) -> Option<&CycleReport> {
        self.reports
            .iter()
            .find(|r| r.status == PlantStatus::Stopped)
    }

    /// Figures: limit usage, margin, clearance, the stop.
    pub fn figures(&self) -> Vec<Figure> {
        let s = self.summary;
        let mut f = vec![
            Figure::measure(
                "peak_velocity_ratio",
                max_of(&s.velocity_usage_max),
                "1",
                Tolerance::PHYSICS,
            ),
            Figure::measure(
                "peak_acceleration_ratio",
                max_of(&s.acceleration_usage_max),
                "1",
                Tolerance::PHYSICS,
            ),
            Figure::count(
                "peak_acceleration_axis",
                argmax(&s.acceleration_usage_max) as u64,
            ),
            Figure::measure(
                "position_margin_min",
                position_margin_min(self.reports, self.limits),
                "1",
                Tolerance::PHYSICS,
            ),
            Figure::measure(
                "position_excess_max",
                max_of(&s.position_excess_max),
                "m|rad",
                Tolerance::PHYSICS,
            ),
            Figure::measure("clearance_min", s.clearance_min_m, "m", Tolerance::PHYSICS),
            Figure::count("stopped", u64::from(s.stop.is_some())),
        ];
        if let Some(stop) = &s.stop {
            f.push(Figure::count("stop_cycle", stop.cycle));
            // Time from the start of the stop cycle to the end of the first cycle at rest.
            if let Some(at_rest) = self.stopped_at() {
                f.push(Figure::measure(
                    "time_to_stop",
                    at_rest.time_s - stop.cycle as f64 * self.cycle_s,
                    "s",
                    Tolerance::PHYSICS,
                ));
            }
        }
        f
    }

    /// Criteria: inside the limits, stop in time after the link is gone, at rest after a stop.
    pub fn checks(&self) -> Vec<Check> {
        let s = self.summary;
        let vel = max_of(&s.velocity_usage_max);
        let acc = max_of(&s.acceleration_usage_max);
        let excess = max_of(&s.position_excess_max);
        let detail = format!(
            "position excess {excess:.3e}, peak |q̇|/limit {vel:.4}, peak |q̈|/limit {acc:.4} \
             (axis {})",
            argmax(&s.acceleration_usage_max)
        );
        let mut checks = Vec::new();
        match self.known_issue {
            None => checks.push(Check::new(
                "inside limits",
                excess == 0.0 && vel <= 1.0 && acc <= 1.0,
                detail,
            )),
            Some(issue) => {
                checks.push(Check::new(
                    "inside limits (acceleration: known issue waived)",
                    excess == 0.0 && vel <= 1.0 && acc <= issue.acceleration_ratio_max,
                    format!(
                        "{detail}; waived up to {} ({})",
                        issue.acceleration_ratio_max, issue.note
                    ),
                ));
                // Strict: once fixed, the waiver must go.
                checks.push(Check::new(
                    "known issue still present (remove the waiver when fixed)",
                    acc > 1.0,
                    format!("peak |q̈|/limit {acc:.4}"),
                ));
            }
        }
        if let Some(due) = self.stop_due() {
            let started = s.stop.as_ref().map(|e| e.cycle);
            checks.push(Check::new(
                "stop within missing_cycles_max of link loss",
                started.is_some_and(|c| c <= due),
                format!(
                    "{} missing commands reached at cycle {due}; stop started at {}",
                    self.missing_cycles_max + 1,
                    started.map_or("never".to_string(), |c| c.to_string())
                ),
            ));
        }
        if let Some(stop) = &s.stop {
            let rest = self.stopped_at();
            checks.push(Check::new(
                "stopped under control",
                rest.is_some(),
                format!(
                    "{} at cycle {}; at rest {}",
                    stop_reason_name(&stop.reason),
                    stop.cycle,
                    rest.map_or("never".to_string(), |r| format!("at cycle {}", r.cycle))
                ),
            ));
        }
        checks
    }
}

/// Figures and the criterion of a recording that should hold `expected_rows` rows.
pub fn recording_evidence(
    label: &str,
    check: &RecordingCheck,
    expected_rows: u64,
) -> (Vec<Figure>, Check) {
    let figures = vec![Figure::count(&format!("{label}_rows"), check.rows)];
    let passed = check.is_whole() && check.rows == expected_rows;
    let detail = format!(
        "{} rows of {expected_rows} expected{}",
        check.rows,
        check
            .problem
            .as_ref()
            .map_or(String::new(), |p| format!("; {p}"))
    );
    (
        figures,
        Check::new(&format!("{label} recording whole"), passed, detail),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stop_reason_names_are_the_serialised_kinds() {
        // The words `[expect] stop_reasons` of the regress registry name (registry.rs).
        assert_eq!(
            stop_reason_name(&StopReason::MissingCommands { count: 4 }),
            "missing_commands"
        );
        assert_eq!(stop_reason_name(&StopReason::Requested), "requested");
    }
}
