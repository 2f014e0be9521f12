//! `summary.json`: the metrics of one session.

use std::collections::BTreeMap;

use serde::Serialize;

use super::cycle_record::CycleRecord;
use crate::metrics::{
    cueing_cost, hover_score, normalized_error, percentiles, rms_difference, wy_diagonal,
    Percentiles,
};

/// One value per reference channel (m/s² or rad/s based, per the metric).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChannelValues {
    /// Specific force along H x.
    pub fx: f64,
    /// Specific force along H y.
    pub fy: f64,
    /// Specific force along H z.
    pub fz: f64,
    /// Angular rate about H x.
    pub wx: f64,
    /// Angular rate about H y.
    pub wy: f64,
    /// Angular rate about H z.
    pub wz: f64,
}

impl From<[f64; 6]> for ChannelValues {
    fn from(v: [f64; 6]) -> Self {
        Self {
            fx: v[0],
            fy: v[1],
            fz: v[2],
            wx: v[3],
            wy: v[4],
            wz: v[5],
        }
    }
}

/// One value per translational axis of the head frame, m/s².
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisValues {
    /// H x.
    pub x: f64,
    /// H y.
    pub y: f64,
    /// H z.
    pub z: f64,
}

/// Facts about the run that the records do not hold.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// Scenario name.
    pub scenario: String,
    /// Controller used ("mpmca" or "cwa").
    pub controller: String,
    /// Predictor used ("pmp", "edp α=…", "preview").
    pub prediction: String,
    /// Control-cycle step, s (0.012).
    pub cycle_dt: f64,
    /// Wall time of the session, s.
    pub wall_time: f64,
    /// Start of the hover-score window, s (eq. (29): 5).
    pub hover_score_start: f64,
}

/// The metrics of one session (`summary.json`). Metrics are evaluated on the control-cycle
/// samples (12 ms); the paper evaluates eq. (27)–(28) at the vehicle's 6 ms, so J_y here holds
/// half as many terms.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Controller used.
    pub controller: String,
    /// Predictor used.
    pub prediction: String,
    /// Control cycles recorded.
    pub cycles: usize,
    /// Simulated time, s.
    pub simulated_time_s: f64,
    /// Wall time, s.
    pub wall_time_s: f64,
    /// Eq. (27) of y^e against ŷ, over cycles where both are finite.
    pub cueing_cost_j_y: f64,
    /// Eq. (28) of y^e against ŷ, per channel.
    pub normalized_error: ChannelValues,
    /// Eq. (27) of the washout's expected output against ŷ, if the run has one.
    pub washout_cueing_cost_j_y: Option<f64>,
    /// Eq. (28) of the washout's expected output against ŷ, if the run has one.
    pub washout_normalized_error: Option<ChannelValues>,
    /// Eq. (29), m/s, if the run has a helicopter and lasts beyond `hover_score_start`.
    pub hover_score_d: Option<f64>,
    /// RMS(f^e − f^m) per axis, m/s² (Table 3), over cycles where both are finite.
    pub rms_expected_minus_measured: AxisValues,
    /// Solver time percentiles, s.
    pub solver_time_s: Option<Percentiles>,
    /// Count of each solver status.
    pub solver_status_counts: BTreeMap<String, usize>,
    /// Cycles whose command missed the deadline (last cumulative value).
    pub deadline_misses: u64,
    /// Late packets reported by the plant (last cumulative value).
    pub late_count: u64,
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Pairs of (a, b) from the records where both are finite.
fn finite_pairs(
    records: &[CycleRecord],
    a: impl Fn(&CycleRecord) -> [f64; 6],
    b: impl Fn(&CycleRecord) -> [f64; 6],
) -> (Vec<[f64; 6]>, Vec<[f64; 6]>) {
    records
        .iter()
        .map(|r| (a(r), b(r)))
        .filter(|(x, y)| finite(x) && finite(y))
        .unzip()
}

impl Summary {
    /// Computes every metric from the records of a session.
    pub fn from_records(records: &[CycleRecord], info: &RunInfo) -> Summary {
        let (expected, reference) = finite_pairs(records, |r| r.expected, |r| r.reference);
        let (washout, washout_ref) = finite_pairs(records, |r| r.washout_expected, |r| r.reference);
        let (fe, fm) = finite_pairs(records, |r| r.expected, |r| r.measured);
        let rms: [f64; 3] = rms_difference(&fe, &fm);
        let velocity: Vec<[f64; 3]> = records.iter().map(|r| r.vehicle_velocity).collect();
        let hover = if velocity.iter().all(|v| finite(v)) {
            hover_score(&velocity, info.cycle_dt, info.hover_score_start)
        } else {
            None
        };
        let solver_times: Vec<f64> = records.iter().map(|r| r.solver_time).collect();
        let mut solver_status_counts = BTreeMap::new();
        for r in records {
            *solver_status_counts
                .entry(r.solver_status.to_string())
                .or_insert(0) += 1;
        }
        let last = records.last();
        Summary {
            scenario: info.scenario.clone(),
            controller: info.controller.clone(),
            prediction: info.prediction.clone(),
            cycles: records.len(),
            simulated_time_s: records.len() as f64 * info.cycle_dt,
            wall_time_s: info.wall_time,
            cueing_cost_j_y: cueing_cost(&expected, &reference, &wy_diagonal()),
            normalized_error: normalized_error(&expected, &reference).into(),
            washout_cueing_cost_j_y: (!washout.is_empty())
                .then(|| cueing_cost(&washout, &washout_ref, &wy_diagonal())),
            washout_normalized_error: (!washout.is_empty())
                .then(|| normalized_error(&washout, &washout_ref).into()),
            hover_score_d: hover,
            rms_expected_minus_measured: AxisValues {
                x: rms[0],
                y: rms[1],
                z: rms[2],
            },
            solver_time_s: percentiles(&solver_times),
            solver_status_counts,
            deadline_misses: last.map_or(0, |r| r.deadline_misses),
            late_count: last.map_or(0, |r| r.late_count),
        }
    }

    /// Pretty JSON (non-finite numbers become `null`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// A short human table (for the terminal).
    pub fn table(&self) -> String {
        let ne = &self.normalized_error;
        let mut s = format!(
            "scenario {}  controller {}  prediction {}\n\
             cycles {}  simulated {:.1} s  wall {:.1} s\n\
             J_y (27) {:.4}",
            self.scenario,
            self.controller,
            self.prediction,
            self.cycles,
            self.simulated_time_s,
            self.wall_time_s,
            self.cueing_cost_j_y
        );
        if let Some(j) = self.washout_cueing_cost_j_y {
            s += &format!("   (CWA beside: {j:.4})");
        }
        s += &format!(
            "\ne (28)    fx {:.3}  fy {:.3}  fz {:.3}  wx {:.3}  wy {:.3}  wz {:.3}",
            ne.fx, ne.fy, ne.fz, ne.wx, ne.wy, ne.wz
        );
        if let Some(d) = self.hover_score_d {
            s += &format!("\nD (29)    {d:.4} m/s");
        }
        let r = &self.rms_expected_minus_measured;
        s += &format!(
            "\nRMS(f^e - f^m)  x {:.3}  y {:.3}  z {:.3} m/s2",
            r.x, r.y, r.z
        );
        if let Some(p) = &self.solver_time_s {
            s += &format!(
                "\nsolver    p50 {:.2} ms  p99 {:.2} ms  max {:.2} ms",
                p.p50 * 1e3,
                p.p99 * 1e3,
                p.max * 1e3
            );
        }
        s += &format!(
            "\nlate {}  deadline misses {}",
            self.late_count, self.deadline_misses
        );
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_of_two_cycles_matches_a_hand_computation() {
        let mut a = CycleRecord::empty(0.0);
        a.reference = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];
        a.expected = [3.0, 4.0, 9.81, 0.0, 0.0, 0.0];
        a.measured = [3.0, 4.0, 9.81, 0.0, 0.0, 0.0];
        a.solver_time = 0.002;
        a.solver_status = "converged";
        let mut b = a;
        b.time = 0.012;
        b.expected = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];
        b.measured = [1.0, 0.0, 9.81, 0.0, 0.0, 0.0];
        b.solver_time = 0.004;
        b.solver_status = "out_of_time";
        b.deadline_misses = 1;
        let info = RunInfo {
            scenario: "t".into(),
            controller: "mpmca".into(),
            prediction: "pmp".into(),
            cycle_dt: 0.012,
            wall_time: 1.0,
            hover_score_start: 5.0,
        };
        let s = Summary::from_records(&[a, b], &info);
        // J_y: √(9 + 16) + 0 = 5 (eq. (27) with W_y's first two weights 1).
        assert!((s.cueing_cost_j_y - 5.0).abs() < 1e-12);
        // RMS x: √((0² + 1²)/2); y: √((0 + 0)/2) = 0.
        assert!((s.rms_expected_minus_measured.x - 0.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(s.rms_expected_minus_measured.y, 0.0);
        // No washout beside (NaN), no helicopter (NaN velocity): absent.
        assert_eq!(s.washout_cueing_cost_j_y, None);
        assert_eq!(s.hover_score_d, None);
        let p = s.solver_time_s.unwrap();
        assert!((p.p50 - 0.003).abs() < 1e-15 && p.max == 0.004);
        assert_eq!(s.solver_status_counts.get("out_of_time"), Some(&1));
        assert_eq!(s.deadline_misses, 1);
        let json: serde_json::Value = serde_json::from_str(&s.to_json()).unwrap();
        assert_eq!(json["cycles"], 2);
        // fx's reference energy is zero with a non-zero error: ∞, written as null.
        assert!(json["normalized_error"]["fx"].is_null());
    }
}
