//! The controller's per-cycle records (`recording.csv`'s rows) as topic messages: `/cueing`
//! (six channels), `/axes` (four axis vectors), vehicle velocity, solver, protocol counters,
//! the robot's frames from the measured axis positions, and log lines for solver-status
//! changes and new late replies or missed deadlines.

use models::cms::{AxisVector, Cms};
use serde_json::{json, Value};

use super::foxglove_schemas::{log_message, LogLevel};
use super::frame_tree::FrameTree;
use super::sample::{seconds_to_ns, Sample};
use super::scene::scene_update;
use super::topics::{topic, CUEING_CHANNELS};
use crate::json_output::per_axis;
use crate::run_folder::CycleRecord;

/// The level a solver status is logged at: converged (MPMCA) and cwa are normal; an unfinished
/// solve or a fallback plan is a warning; a braking plan or a failed problem an error.
fn status_level(status: &str) -> LogLevel {
    match status {
        "converged" | "cwa" => LogLevel::Info,
        "braking" | "infeasible" | "non_finite" => LogLevel::Error,
        _ => LogLevel::Warning,
    }
}

/// Turns records into messages; keeps what the log lines compare with.
pub struct RecordMessages {
    frames: FrameTree,
    /// The scene and fixed frames go out every this many records (≈ 1 s), so a viewer that
    /// joins late or seeks has them.
    scene_every: u64,
    count: u64,
    last_status: Option<&'static str>,
    /// Per counter (late replies, missed deadlines): the value last logged and the record
    /// count then; an increase is logged at once, then at most once per `scene_every` records
    /// (a slow lockstep run misses every deadline).
    logged: [(u64, Option<u64>); 2],
    started: String,
}

impl RecordMessages {
    /// For a session on `cms` with the IMU at `imu_offset_h` (m, H) and a cycle of `cycle_s`;
    /// `started` is the first log line (e.g. the scenario and controller).
    pub fn new(cms: Cms, imu_offset_h: [f64; 3], cycle_s: f64, started: String) -> Self {
        Self {
            frames: FrameTree::new(cms, imu_offset_h),
            scene_every: (1.0 / cycle_s).round().max(1.0) as u64,
            count: 0,
            last_status: None,
            logged: [(0, None); 2],
            started,
        }
    }

    /// Every `scene_every`-th record (from the first) also carries `/scene` and `/tf_static`.
    pub fn scene_every(&self) -> u64 {
        self.scene_every
    }

    /// Appends the messages of record `r` to `out`.
    pub fn push(&mut self, r: &CycleRecord, out: &mut Vec<Sample>) {
        let ns = seconds_to_ns(r.time);
        if self.count == 0 {
            out.push(Sample::json(
                topic::LOG,
                ns,
                log_message(ns, LogLevel::Info, "session", &self.started),
            ));
        }
        if self.count.is_multiple_of(self.scene_every) {
            out.push(Sample::json(topic::TF_STATIC, ns, self.frames.fixed(ns)));
            out.push(Sample::json(
                topic::SCENE,
                ns,
                scene_update(self.frames.cms().model(), ns),
            ));
        }
        self.count += 1;
        if r.position_measured.iter().all(|v| v.is_finite()) {
            let q = AxisVector::from(r.position_measured);
            out.push(Sample::json(topic::TF, ns, self.frames.moving(&q, ns)));
        }
        let mut cueing = serde_json::Map::new();
        for (c, name) in CUEING_CHANNELS.iter().enumerate() {
            cueing.insert(
                (*name).into(),
                json!({
                    "reference": r.reference[c],
                    "prediction_first": r.prediction_first[c],
                    "expected": r.expected[c],
                    "measured": r.measured[c],
                    "cwa": r.washout_expected[c],
                }),
            );
        }
        out.push(Sample::json(topic::CUEING, ns, Value::Object(cueing)));
        out.push(Sample::json(
            topic::AXES,
            ns,
            json!({
                "position_setpoint": per_axis(&r.position_setpoint),
                "velocity_setpoint": per_axis(&r.velocity_setpoint),
                "acceleration_setpoint": per_axis(&r.acceleration_setpoint),
                "position_measured": per_axis(&r.position_measured),
            }),
        ));
        let [u, v, w] = r.vehicle_velocity;
        out.push(Sample::json(
            topic::VEHICLE_VELOCITY,
            ns,
            json!({"u": u, "v": v, "w": w}),
        ));
        out.push(Sample::json(
            topic::SOLVER,
            ns,
            json!({"status": r.solver_status, "time_s": r.solver_time}),
        ));
        out.push(Sample::json(
            topic::PROTOCOL,
            ns,
            json!({"late_count": r.late_count, "deadline_misses": r.deadline_misses}),
        ));
        if self.last_status != Some(r.solver_status) {
            let text = match self.last_status {
                Some(before) => format!("solver status {before} -> {}", r.solver_status),
                None => format!("solver status {}", r.solver_status),
            };
            out.push(Sample::json(
                topic::LOG,
                ns,
                log_message(ns, status_level(r.solver_status), "controller", &text),
            ));
            self.last_status = Some(r.solver_status);
        }
        let count = self.count;
        let every = self.scene_every;
        for ((label, now), (before, at)) in [
            ("late replies", r.late_count),
            ("missed deadlines", r.deadline_misses),
        ]
        .into_iter()
        .zip(self.logged.iter_mut())
        {
            let due = at.is_none_or(|c| count - c >= every);
            if now > *before && due {
                let text = format!("{label}: {now} (+{})", now - *before);
                out.push(Sample::json(
                    topic::LOG,
                    ns,
                    log_message(ns, LogLevel::Warning, "protocol", &text),
                ));
                (*before, *at) = (now, Some(count));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_gives_one_message_per_signal_topic_and_logs_changes() {
        let cms = Cms::default_fixture();
        let mut m = RecordMessages::new(cms.clone(), [-0.2, 0.2, 0.0], 0.012, "test".into());
        assert_eq!(m.scene_every(), 83); // round(1 / 0.012)
        let mut r = CycleRecord::empty(0.0);
        r.position_measured = models::cms::NEUTRAL_POSE;
        r.solver_status = "converged";
        let mut out = Vec::new();
        m.push(&r, &mut out);
        // log (start), tf_static, scene, tf, cueing, axes, vehicle, solver, protocol,
        // log (first status).
        let names: Vec<&str> = out.iter().map(|s| s.topic.def().name).collect();
        assert_eq!(names.len(), 10, "{names:?}");
        assert_eq!(names.iter().filter(|n| **n == "/log").count(), 2);
        out.clear();
        let mut r2 = CycleRecord::empty(0.012);
        r2.solver_status = "out_of_time";
        r2.late_count = 3;
        m.push(&r2, &mut out);
        // No /tf (measured positions NaN), no scene; status change and late replies logged.
        let logs: Vec<Value> = out
            .iter()
            .filter(|s| s.topic == topic::LOG)
            .map(|s| serde_json::from_slice(&s.payload).unwrap())
            .collect();
        assert_eq!(logs.len(), 2);
        assert_eq!(logs[0]["message"], "solver status converged -> out_of_time");
        assert_eq!(logs[0]["level"], 3);
        assert_eq!(logs[1]["message"], "late replies: 3 (+3)");
        assert!(out.iter().all(|s| s.topic != topic::TF));
        assert_eq!(out[0].log_time_ns, 12_000_000);
        let cueing: Value = serde_json::from_slice(
            &out.iter()
                .find(|s| s.topic == topic::CUEING)
                .unwrap()
                .payload,
        )
        .unwrap();
        assert_eq!(cueing["fx"]["reference"], Value::Null); // NaN
        assert_eq!(cueing.as_object().unwrap().len(), 6);
    }
}
