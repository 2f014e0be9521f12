//! The dummy plant and the dummy controller as two processes over UDP loopback.

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};

/// Kills the child on drop (if the test fails midway), by its own handle.
struct Guard(Option<Child>);

impl Drop for Guard {
    fn drop(&mut self) {
        if let Some(c) = self.0.as_mut() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn field(line: &str, key: &str) -> i64 {
    line.split_whitespace()
        .find_map(|kv| kv.strip_prefix(&format!("{key}=")))
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or_else(|| panic!("{key} missing in {line:?}")) as i64
}

/// Run plant and MPMCA processes; returns (plant report line, mpmca report line).
fn run(plant_args: &[&str], mpmca_args: &[&str]) -> (String, String) {
    let exe = env!("CARGO_BIN_EXE_hil-node");
    let mut plant = Guard(Some(
        Command::new(exe)
            .arg("plant")
            .args(plant_args)
            .stdout(Stdio::piped())
            .spawn()
            .unwrap(),
    ));
    let stdout = plant.0.as_mut().unwrap().stdout.take().unwrap();
    let mut lines = BufReader::new(stdout).lines();
    let first = lines.next().unwrap().unwrap();
    let addr = first.strip_prefix("listening ").unwrap().to_string();
    let mpmca = Command::new(exe)
        .args(["mpmca", "--cms", &addr])
        .args(mpmca_args)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mpmca_out = mpmca.wait_with_output().unwrap();
    let report = lines.next().unwrap().unwrap();
    let status = plant.0.take().unwrap().wait().unwrap();
    assert!(status.success() && mpmca_out.status.success());
    (report, String::from_utf8(mpmca_out.stdout).unwrap())
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hil-2proc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn two_processes_lockstep_5000_cycles_twice_identical() {
    let mut files = Vec::new();
    for name in ["a.csv", "b.csv"] {
        let path = temp(name);
        let p = path.to_str().unwrap().to_string();
        let (plant, mpmca) = run(&["--cycles", "5000", "--record", &p], &[]);
        assert_eq!(field(&plant, "cycles"), 5000);
        assert_eq!(field(&plant, "fresh"), 5000);
        assert_eq!(field(&plant, "late"), 0);
        assert_eq!(field(&plant, "stop"), -1);
        assert_eq!(
            field(&mpmca, "states"),
            5001,
            "5000 cycles + the final ended state"
        );
        files.push(std::fs::read(path).unwrap());
    }
    // Header, a row per cycle, and the final state the plant sent (status 2).
    let text = String::from_utf8_lossy(&files[0]).to_string();
    assert_eq!(text.lines().count(), 5002);
    let last = text.lines().last().unwrap();
    assert_eq!(last.split(',').next_back(), Some("2"), "{last}");
    assert!(files[0] == files[1], "recordings differ");
}

#[test]
fn two_processes_real_time_and_a_silent_controller_stops_the_plant() {
    // 200 real-time cycles at 4 ms; the controller answers 50 states, then falls silent: the
    // plant must stop at the late limit (5) after the last cycle it got a fresh reply for.
    // That cycle is 49 on an idle machine; on a loaded one the plant's 4 ms clock runs on
    // while the controller lags, which skips states (it answers the newest), so the cycle is
    // read from the plant's recording instead of assumed.
    let path = temp("silent.csv");
    let p = path.to_str().unwrap().to_string();
    let (plant, mpmca) = run(
        &[
            "--cycles",
            "200",
            "--clock",
            "realtime",
            "--cycle-ms",
            "4",
            "--late-limit",
            "5",
            "--record",
            &p,
        ],
        &["--stop-replying-after", "50"],
    );
    assert_eq!(field(&plant, "cycles"), 200);
    assert_eq!(field(&plant, "fresh") + field(&plant, "late"), 200);
    assert!(field(&plant, "fresh") <= 50);
    assert!(field(&mpmca, "replies") <= 50);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let fresh = header
        .split(',')
        .position(|c| c.starts_with("reply_fresh"))
        .unwrap();
    let last_fresh = lines
        .filter(|l| l.split(',').nth(fresh) == Some("1"))
        .map(|l| l.split(',').next().unwrap().parse::<i64>().unwrap())
        .max()
        .expect("some cycle was answered");
    // Late cycles last_fresh + 1 ..= last_fresh + 5; the 5th reaches the limit.
    assert_eq!(field(&plant, "stop"), last_fresh + 5, "{plant}");
}
