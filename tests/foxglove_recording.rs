//! `recording.mcap` read back with the `mcap` crate, channel by channel, against the run's own
//! `recording.csv` and `summary.json` (issue 19): every topic is a channel with its schema,
//! every CSV row is one message on each signal topic with the same numbers bit for bit (NaN ↔
//! null), the frame tree follows the measured rail position, the file is chunked, zstd
//! compressed and smaller than the CSV. The run also opens its live view (`--live`).

use std::collections::BTreeMap;
use std::process::Command;

use cuebench::foxglove::TOPICS;
use serde_json::Value;

fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("cuebench-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The CSV's columns by header name (`name[unit]`).
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Csv {
    fn read(path: &std::path::Path) -> Csv {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        Csv { header, rows }
    }

    fn col(&self, prefix: &str) -> usize {
        self.header
            .iter()
            // `name [unit]` (docs/recordings.md).
            .position(|h| h.split(" [").next() == Some(prefix))
            .unwrap_or_else(|| panic!("no column {prefix}"))
    }

    fn num(&self, row: usize, prefix: &str) -> f64 {
        self.rows[row][self.col(prefix)].parse().unwrap()
    }
}

/// A JSON number or null as f64 (null = NaN).
fn json_num(v: &Value) -> f64 {
    match v {
        Value::Null => f64::NAN,
        v => v.as_f64().unwrap_or_else(|| panic!("not a number: {v}")),
    }
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

#[test]
fn the_mcap_recording_matches_the_csv_channel_by_channel() {
    let dir = temp_dir("mcap");
    let o = Command::new(env!("CARGO_BIN_EXE_cuebench"))
        .args([
            "run",
            "--duration",
            "3",
            "--quiet",
            "--json",
            "--live",
            "127.0.0.1:0",
        ])
        .args(["--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("live view: ws://127.0.0.1:"), "{stderr}");
    let summary: Value = serde_json::from_slice(&o.stdout).unwrap();
    let folder = std::path::PathBuf::from(summary["run_folder"].as_str().unwrap());
    let csv = Csv::read(&folder.join("recording.csv"));
    let bytes = std::fs::read(folder.join("recording.mcap")).unwrap();
    let rows = csv.rows.len();
    // 3 s at 12 ms = 250 cycles, plus the final state's row (as summary.json counts).
    assert_eq!(rows, 251);
    assert_eq!(summary["cycles"], rows);

    // Chunked, zstd, indexed; smaller than the CSV.
    let s = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a summary section");
    assert!(!s.chunk_indexes.is_empty());
    assert!(s.chunk_indexes.iter().all(|c| c.compression == "zstd"));
    let csv_len = std::fs::metadata(folder.join("recording.csv"))
        .unwrap()
        .len();
    assert!(
        (bytes.len() as u64) < csv_len,
        "mcap {} B not under the CSV's {csv_len} B",
        bytes.len()
    );

    // Every topic a channel, with its schema, JSON over JSON Schema.
    let mut channels: BTreeMap<String, u16> = BTreeMap::new();
    for c in s.channels.values() {
        let def = TOPICS
            .iter()
            .find(|t| t.name == c.topic)
            .unwrap_or_else(|| panic!("unexpected channel {}", c.topic));
        let schema = c.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.name, def.schema_name, "{}", c.topic);
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(&*schema.data, def.schema.as_bytes());
        assert_eq!(c.message_encoding, "json");
        channels.insert(c.topic.clone(), c.id);
    }
    assert_eq!(channels.len(), TOPICS.len());

    // Messages per topic, in file order.
    let mut by_topic: BTreeMap<String, Vec<(u64, Value)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        by_topic
            .entry(m.channel.topic.clone())
            .or_default()
            .push((m.log_time, v));
    }
    let stats = s.stats.as_ref().unwrap();
    let count = |t: &str| by_topic.get(t).map_or(0, |v| v.len());
    for (t, id) in &channels {
        assert_eq!(
            stats.channel_message_counts.get(id).copied().unwrap_or(0),
            count(t) as u64,
            "{t}: statistics vs messages"
        );
    }

    // Signal topics: one message per row, at the row's time, the row's numbers.
    let time_ns = |k: usize| (csv.num(k, "time") * 1e9).round() as u64;
    let mut checked = 0;
    let cueing = &by_topic["/cueing"];
    assert_eq!(cueing.len(), rows);
    for (k, (t, v)) in cueing.iter().enumerate() {
        assert_eq!(*t, time_ns(k));
        assert_eq!(v.as_object().unwrap().len(), 6);
        for name in ["fx", "fy", "fz", "wx", "wy", "wz"] {
            for (field, col) in [
                ("reference", "reference"),
                ("prediction_first", "prediction_first"),
                ("expected", "expected"),
                ("measured", "measured"),
                ("cwa", "washout_expected"),
            ] {
                let want = csv.num(k, &format!("{col}_{name}"));
                assert!(
                    same(json_num(&v[name][field]), want),
                    "/cueing row {k} {name}.{field}: {} vs CSV {want}",
                    v[name][field]
                );
                checked += 1;
            }
        }
    }
    let axes = ["rail", "a1", "a2", "a3", "a4", "a5", "a6", "cabin"];
    let axis_msgs = &by_topic["/axes"];
    assert_eq!(axis_msgs.len(), rows);
    for (k, (t, v)) in axis_msgs.iter().enumerate() {
        assert_eq!(*t, time_ns(k));
        for kind in [
            "position_setpoint",
            "velocity_setpoint",
            "acceleration_setpoint",
            "position_measured",
        ] {
            for a in axes {
                let want = csv.num(k, &format!("{kind}_{a}"));
                assert!(
                    same(json_num(&v[kind][a]), want),
                    "/axes row {k} {kind}.{a}"
                );
                checked += 1;
            }
        }
    }
    for (k, (_, v)) in by_topic["/vehicle/velocity"].iter().enumerate() {
        for c in ["u", "v", "w"] {
            assert!(same(
                json_num(&v[c]),
                csv.num(k, &format!("vehicle_velocity_{c}"))
            ));
        }
    }
    for (k, (_, v)) in by_topic["/solver"].iter().enumerate() {
        assert_eq!(v["status"], csv.rows[k][csv.col("solver_status")].as_str());
        assert!(same(json_num(&v["time_s"]), csv.num(k, "solver_time")));
    }
    for (k, (_, v)) in by_topic["/protocol"].iter().enumerate() {
        assert_eq!(v["late_count"].as_f64().unwrap(), csv.num(k, "late_count"));
        assert_eq!(
            v["deadline_misses"].as_f64().unwrap(),
            csv.num(k, "deadline_misses")
        );
    }
    assert_eq!(count("/vehicle/velocity"), rows);
    assert_eq!(count("/solver"), rows);
    assert_eq!(count("/protocol"), rows);
    assert_eq!(checked, rows * (6 * 5 + 4 * 8));

    // Frames: one /tf per row whose measured positions are known (the last `lag` rows are
    // NaN after alignment); the carriage sits at the measured rail position (joint_rail is
    // prismatic along world x from z = 0.4 m, fixtures/cms.urdf).
    let lag = summary["protocol"]["measurement_lag_cycles"]
        .as_u64()
        .unwrap() as usize;
    assert_eq!(lag, 4); // round(0.048 / 0.012): session::measurement_lag_cycles
    let tf = &by_topic["/tf"];
    assert_eq!(tf.len(), rows - lag);
    for (k, (t, v)) in tf.iter().enumerate() {
        assert_eq!(*t, time_ns(k));
        let transforms = v["transforms"].as_array().unwrap();
        assert_eq!(transforms.len(), 8, "one per axis joint");
        let carriage = transforms
            .iter()
            .find(|x| x["child_frame_id"] == "carriage")
            .unwrap();
        assert_eq!(carriage["parent_frame_id"], "world");
        let x = carriage["translation"]["x"].as_f64().unwrap();
        let rail = csv.num(k, "position_measured_rail");
        // Transforms carry 1e-9 (frame_tree::TRANSFORM_RESOLUTION).
        assert!((x - rail).abs() <= 0.5e-9 + 1e-15, "row {k}: {x} vs {rail}");
        assert_eq!(carriage["translation"]["z"].as_f64().unwrap(), 0.4);
    }
    // Scene and fixed frames every round(1/0.012) = 83 rows, from row 0: rows 0, 83, 166, 249.
    assert_eq!(count("/scene"), 4);
    assert_eq!(count("/tf_static"), 4);
    let statics = by_topic["/tf_static"][0].1["transforms"]
        .as_array()
        .unwrap()
        .clone();
    assert!(statics
        .iter()
        .any(|x| x["parent_frame_id"] == "head" && x["child_frame_id"] == "imu"));

    // The plant's state: one message per plant cycle, with all eight measured velocities.
    let plant_cycles = summary["protocol"]["plant_cycles"].as_u64().unwrap() as usize;
    assert_eq!(count("/plant/state"), plant_cycles);
    assert!(by_topic["/plant/state"]
        .iter()
        .all(|(_, v)| axes.iter().all(|a| v["velocity_measured"][a].is_number())));
    assert!(by_topic["/plant/state"]
        .iter()
        .all(|(_, v)| v["status"] == "running"));

    // Log: one start line, one line per solver-status change, one per increase of the
    // protocol counters; a plant stop only if summary.json has one.
    let logs = &by_topic["/log"];
    let from = |name: &str| logs.iter().filter(|(_, v)| v["name"] == name).count();
    let status = csv.col("solver_status");
    let changes = (0..rows)
        .filter(|&k| k == 0 || csv.rows[k][status] != csv.rows[k - 1][status])
        .count();
    // Counter lines: an increase at once, then at most one per 83 rows (record_messages.rs).
    let increases = |col: &str| {
        let (mut logged, mut at): (f64, Option<usize>) = (0.0, None);
        let mut lines = 0;
        for k in 0..rows {
            let due = at.is_none_or(|a| k - a >= 83);
            if csv.num(k, col) > logged && due {
                (logged, at) = (csv.num(k, col), Some(k));
                lines += 1;
            }
        }
        lines
    };
    assert_eq!(from("session"), 1);
    assert_eq!(from("controller"), changes);
    assert_eq!(
        from("protocol"),
        increases("late_count") + increases("deadline_misses")
    );
    let stop_lines = logs
        .iter()
        .filter(|(_, v)| {
            v["message"]
                .as_str()
                .unwrap()
                .starts_with("controlled stop")
        })
        .count();
    assert_eq!(stop_lines, usize::from(!summary["plant"]["stop"].is_null()));

    // Attachments: the scenario that ran and the URDF.
    let names: Vec<String> = s
        .attachment_indexes
        .iter()
        .map(|a| a.name.clone())
        .collect();
    assert_eq!(names, ["scenario.toml", "cms.urdf"]);
    let _ = std::fs::remove_dir_all(&dir);
}
