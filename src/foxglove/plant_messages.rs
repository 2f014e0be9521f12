//! The emulator's per-cycle reports as topic messages: the plant's state (with the measured
//! axis velocities), and log lines for its events: a controlled stop (with its reason: a limit, missing
//! commands, clearance, a request), coming to rest, a missing-command streak, and a measured
//! axis outside its position range or beyond its velocity limit. For `cuebench plant` alone
//! it can also publish the robot's frames from the measured positions.

use models::cms::{AxisLimits, Cms, AXIS_KEYS};
use plant::{CycleReport, PlantStatus};
use serde_json::json;

use super::foxglove_schemas::{log_message, LogLevel};
use super::frame_tree::{display_round, FrameTree};
use super::sample::{seconds_to_ns, Sample};
use super::scene::scene_update;
use super::topics::topic;
use crate::json_output::per_axis;

fn status_name(s: PlantStatus) -> &'static str {
    match s {
        PlantStatus::Running => "running",
        PlantStatus::Stopping => "stopping",
        PlantStatus::Stopped => "stopped",
    }
}

/// Turns plant reports into messages; remembers the state the events compare with.
pub struct PlantMessages {
    limits: AxisLimits,
    /// Frames and scene when this side publishes them (`cuebench plant --live`), with the
    /// number of reports between scenes.
    frames: Option<(FrameTree, u64)>,
    count: u64,
    status: PlantStatus,
    missing: bool,
    outside_position: [bool; 8],
    over_velocity: [bool; 8],
}

impl PlantMessages {
    /// For a plant on `cms`. `frames`: also `/tf`, and every ≈ 1 s (cycle `cycle_s`) `/scene`
    /// and `/tf_static`, with the IMU at `imu_offset_h` (m, H).
    pub fn new(cms: &Cms, frames: Option<([f64; 3], f64)>) -> Self {
        Self {
            limits: *cms.limits(),
            frames: frames.map(|(imu, cycle_s)| {
                (
                    FrameTree::new(cms.clone(), imu),
                    (1.0 / cycle_s).round().max(1.0) as u64,
                )
            }),
            count: 0,
            status: PlantStatus::Running,
            missing: false,
            outside_position: [false; 8],
            over_velocity: [false; 8],
        }
    }

    /// Appends the messages of report `r` to `out` (log time: the end of its cycle).
    pub fn push(&mut self, r: &CycleReport, out: &mut Vec<Sample>) {
        let ns = seconds_to_ns(r.time_s);
        let log = |out: &mut Vec<Sample>, level: LogLevel, text: &str| {
            out.push(Sample::json(
                topic::LOG,
                ns,
                log_message(ns, level, "plant", text),
            ));
        };
        if let Some((tree, every)) = &mut self.frames {
            if self.count.is_multiple_of(*every) {
                out.push(Sample::json(topic::TF_STATIC, ns, tree.fixed(ns)));
                out.push(Sample::json(
                    topic::SCENE,
                    ns,
                    scene_update(tree.cms().model(), ns),
                ));
            }
            if r.position_measured.iter().all(|v| v.is_finite()) {
                out.push(Sample::json(
                    topic::TF,
                    ns,
                    tree.moving(&r.position_measured, ns),
                ));
            }
        }
        self.count += 1;
        let v: [f64; 8] = r.velocity_measured.into();
        let d = r.mount_deflection.map(display_round);
        out.push(Sample::json(
            topic::PLANT_STATE,
            ns,
            json!({
                "cycle": r.cycle,
                "status": status_name(r.status),
                "velocity_measured": per_axis(&v),
                "clearance_min_m": display_round(r.clearance_min_m),
                "missing_cycles": r.missing_cycles,
                "mount_deflection": {"x": d[0], "y": d[1], "z": d[2], "roll": d[3], "pitch": d[4], "yaw": d[5]},
            }),
        ));
        if r.status != self.status {
            match (r.status, &r.stop) {
                (PlantStatus::Stopping, Some(stop)) => log(out, LogLevel::Error, &stop.to_string()),
                (PlantStatus::Stopped, _) => {
                    log(out, LogLevel::Info, "stopped: every axis at rest")
                }
                (s, _) => log(
                    out,
                    LogLevel::Warning,
                    &format!("status {}", status_name(s)),
                ),
            }
            self.status = r.status;
        }
        let missing = r.missing_cycles > 0;
        if missing && !self.missing {
            log(
                out,
                LogLevel::Warning,
                &format!("missing command at cycle {}", r.cycle),
            );
        }
        self.missing = missing;
        let l = &self.limits;
        for (i, key) in AXIS_KEYS.iter().enumerate() {
            let (q, qd) = (r.position_measured[i], r.velocity_measured[i]);
            let (min, max, vmax) = (l.position_min[i], l.position_max[i], l.velocity_max[i]);
            let outside = q.is_nan() || q < min || q > max;
            if outside && !self.outside_position[i] {
                let text = format!("measured {key} = {q} outside its range {min} .. {max}");
                log(out, LogLevel::Error, &text);
            }
            self.outside_position[i] = outside;
            let over = qd.is_nan() || qd.abs() > vmax;
            if over && !self.over_velocity[i] {
                let text = format!("measured {key} velocity {qd} beyond its limit ±{vmax}");
                log(out, LogLevel::Error, &text);
            }
            self.over_velocity[i] = over;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use models::cms::{AxisVector, OutputVector, NEUTRAL_POSE};
    use plant::{StopEvent, StopReason};
    use serde_json::Value;

    fn report(cycle: u64) -> CycleReport {
        CycleReport {
            cycle,
            time_s: (cycle + 1) as f64 * 0.012,
            position_measured: AxisVector::from(NEUTRAL_POSE),
            velocity_measured: AxisVector::zeros(),
            acceleration_measured: AxisVector::zeros(),
            position_reference: AxisVector::from(NEUTRAL_POSE),
            output_measured: OutputVector::zeros(),
            output_expected: OutputVector::zeros(),
            output_expected_imu: OutputVector::zeros(),
            mount_deflection: [0.0; 6],
            clearance_min_m: 0.5,
            status: PlantStatus::Running,
            stop: None,
            missing_cycles: 0,
        }
    }

    fn logs(out: &[Sample]) -> Vec<Value> {
        out.iter()
            .filter(|s| s.topic == topic::LOG)
            .map(|s| serde_json::from_slice(&s.payload).unwrap())
            .collect()
    }

    #[test]
    fn a_stop_and_a_limit_are_logged_once_each() {
        let cms = Cms::default_fixture();
        let mut m = PlantMessages::new(&cms, None);
        let mut out = Vec::new();
        m.push(&report(0), &mut out);
        // plant/state only, nothing logged while running normally.
        assert_eq!(out.len(), 1);
        assert!(logs(&out).is_empty());
        // Cycle 7: A3 measured at 1.3 rad/s (limit 1.1802, fixtures/cms.urdf), the stop starts.
        let mut r = report(7);
        r.velocity_measured[3] = 1.3;
        r.status = PlantStatus::Stopping;
        r.stop = Some(StopEvent {
            reason: StopReason::MissingCommands { count: 3 },
            cycle: 7,
        });
        r.missing_cycles = 3;
        out.clear();
        m.push(&r, &mut out);
        let l = logs(&out);
        let texts: Vec<&str> = l.iter().map(|v| v["message"].as_str().unwrap()).collect();
        assert_eq!(
            texts,
            [
                "controlled stop at cycle 7: 3 consecutive cycles without a command",
                "missing command at cycle 7",
                "measured a3 velocity 1.3 beyond its limit ±1.1802",
            ]
        );
        assert_eq!(l[0]["level"], 4);
        assert_eq!(l[0]["timestamp"]["nsec"], 96_000_000);
        // The same state again: nothing new; then at rest.
        out.clear();
        m.push(&r, &mut out);
        assert!(logs(&out).is_empty());
        r.status = PlantStatus::Stopped;
        r.velocity_measured[3] = 0.0;
        out.clear();
        m.push(&r, &mut out);
        assert_eq!(logs(&out)[0]["message"], "stopped: every axis at rest");
        let state: Value = serde_json::from_slice(&out[0].payload).unwrap();
        assert_eq!(state["status"], "stopped");
        assert_eq!(state["velocity_measured"]["a3"], 0.0);
    }
}
