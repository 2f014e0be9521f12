//! `cuebench plant --sensor ADDR` as a drop-in KRC, driven by a client written the way the ROS
//! RSI drivers work (kuka_rsi_hw_interface, kroshu kuka_drivers, FZI kuka_rsi_driver): it
//! binds its address first and waits ("Waiting for robot!"), never sends first, checks every
//! `<Rob>` with the drivers' element and attribute rules (`hil::sim::driver_rules`) and
//! answers each with a six-axis `AK` (no `EK`), `<Stop>0</Stop>` and the echoed `IPOC`.
//! 1000 cycles in lockstep, then 1000 in real time (12 s): every state answered, the
//! recording complete, the rail and the cabin kept at their start. In lockstep every reply is
//! fresh. In real time the plant runs on its own clock: a reply the plant process reads after
//! its cycle ended (the machine stalled the plant, as on a loaded 2-core box) counts late and
//! the reply stale, so there the test requires every late cycle to have its stale reply (none
//! lost, none unanswered) and gives the session room for stalls (`--late-limit 100` and
//! `[plant.safety] missing_cycles_max = 100`, 1.2 s) instead of asserting zero late cycles.

use std::net::UdpSocket;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use hil::sim::driver_rules::check_rob;

const CYCLES: usize = 1000;

/// The driver's correction of A1 for the k-th state, deg, in the drivers' `%.6f` text: a slow
/// sine of 0.5° over 1000 cycles (12 s), well inside every limit.
fn a1_text(k: usize) -> String {
    let v = 0.5 * (2.0 * std::f64::consts::PI * k as f64 / CYCLES as f64).sin();
    format!("{v:.6}")
}

/// What the fake driver saw.
struct DriverLog {
    ipocs: Vec<u64>,
    replies: usize,
    last_stat: Option<u64>,
}

/// Serve the robot at `socket` until its last state (`Stat S="2"`), as a driver does; from the
/// `stop_from`-th state on, the replies carry `<Stop>1</Stop>`.
fn drive(socket: &UdpSocket, stop_from: Option<usize>) -> DriverLog {
    socket
        .set_read_timeout(Some(Duration::from_secs(60)))
        .unwrap();
    let mut buf = [0u8; 1024];
    let mut robot = None;
    let mut log = DriverLog {
        ipocs: Vec::new(),
        replies: 0,
        last_stat: None,
    };
    loop {
        // A driver's receive buffer is 1024 bytes: a longer datagram would arrive cut.
        let (n, from) = socket.recv_from(&mut buf).expect("a <Rob> within 60 s");
        assert!(n < buf.len(), "datagram filled the 1024-byte buffer");
        let view = check_rob(&buf[..n]).unwrap_or_else(|e| {
            panic!("{e}: {}", String::from_utf8_lossy(&buf[..n]));
        });
        assert_eq!(
            *robot.get_or_insert(from),
            from,
            "the robot's address changed"
        );
        log.ipocs.push(view.ipoc);
        log.last_stat = view.stat;
        if view.stat == Some(2) {
            return log;
        }
        let k = log.ipocs.len() - 1;
        let stop = u8::from(stop_from.is_some_and(|s| k >= s));
        let reply = format!(
            "<Sen Type=\"ImFree\"><AK A1=\"{}\" A2=\"0.000000\" A3=\"0.000000\" \
             A4=\"0.000000\" A5=\"0.000000\" A6=\"0.000000\" /><Stop>{stop}</Stop>\
             <IPOC>{}</IPOC></Sen>",
            a1_text(k),
            view.ipoc
        );
        socket.send_to(reply.as_bytes(), from).unwrap();
        log.replies += 1;
    }
}

fn column(header: &str, name: &str) -> usize {
    header
        .split(',')
        .position(|c| c.starts_with(&format!("{name} [")))
        .unwrap_or_else(|| panic!("no column {name} in {header}"))
}

/// How strictly a session is checked.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Clock {
    /// Every reply fresh.
    Lockstep,
    /// Late cycles allowed, each with its (stale) reply.
    RealTime,
}

/// The number before ` {what}` in the plant's summary line.
fn count(stdout: &str, what: &str) -> u64 {
    let at = stdout
        .find(&format!(" {what}"))
        .unwrap_or_else(|| panic!("no `{what}` in {stdout}"));
    let digits = stdout[..at].rsplit(' ').next().unwrap_or_default();
    digits
        .parse()
        .unwrap_or_else(|_| panic!("`{what}` in {stdout}"))
}

/// One session of [`CYCLES`] against `cuebench plant --sensor`, checked.
fn session(dir: &Path, clock: Clock) {
    let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    let sensor = socket.local_addr().unwrap().to_string();
    let record = dir.join(format!("plant-{clock:?}.csv"));
    let mut command = Command::new(env!("CARGO_BIN_EXE_cuebench"));
    command
        .args(["plant", "--sensor", &sensor])
        .args(["--cycles", &CYCLES.to_string()])
        .args(["--record", record.to_str().unwrap()]);
    if clock == Clock::RealTime {
        let scenario = dir.join("stall-tolerant.toml");
        std::fs::write(&scenario, "[plant.safety]\nmissing_cycles_max = 100\n").unwrap();
        command
            .args(["--realtime", "--late-limit", "100", "--scenario"])
            .arg(&scenario);
    }
    let plant = command
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start cuebench plant");
    let log = drive(&socket, None);
    let out = plant.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );

    // Every state answered, then the last one (S=2); IPOC steps of 12 ms from 12.
    assert_eq!(log.replies, CYCLES, "{stdout}");
    assert_eq!(log.last_stat, Some(2));
    assert_eq!(log.ipocs.len(), CYCLES + 1);
    for (k, ipoc) in log.ipocs.iter().enumerate() {
        assert_eq!(*ipoc, 12 + 12 * k as u64, "state {k}");
    }
    assert_eq!(count(&stdout, "cycles,"), CYCLES as u64, "{stdout}");
    let (fresh, late) = (count(&stdout, "fresh,"), count(&stdout, "late,"));
    assert_eq!(fresh + late, CYCLES as u64, "{stdout}");
    match clock {
        Clock::Lockstep => assert_eq!(late, 0, "{stdout}"),
        // Each late cycle's reply did come, after the plant's cycle had ended.
        Clock::RealTime => assert_eq!(count(&stdout, "stale,"), late, "{stdout}"),
    }
    assert_eq!(count(&stdout, "unknown IPOC,"), 0, "{stdout}");
    assert_eq!(count(&stdout, "undecodable replies,"), 0, "{stdout}");

    // The recording: one row per cycle with the driver's correction of A1 (a late cycle holds
    // the last one taken) and zero corrections of the rail and the cabin (no EK), which stay
    // at their start.
    let text = std::fs::read_to_string(&record).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let mut rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // After the cycles, the final state as sent (issue 21): status 2, no correction applied.
    assert_eq!(rows.len(), CYCLES + 1);
    let last = rows.pop().unwrap();
    assert_eq!(last[column(header, "status")], 2.0);
    assert_eq!(last[column(header, "cycle")], CYCLES as f64);
    assert_eq!(last[column(header, "ipoc")], log.ipocs[CYCLES] as f64);
    assert!(last[column(header, "correction_1")].is_nan());
    let (fresh_column, c0, c1, c7) = (
        column(header, "reply_fresh"),
        column(header, "correction_0"),
        column(header, "correction_1"),
        column(header, "correction_7"),
    );
    let (rail, cabin) = (
        column(header, "position_actual_0"),
        column(header, "position_actual_7"),
    );
    let mut taken = None;
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[column(header, "cycle")], k as f64);
        if r[fresh_column] == 1.0 {
            taken = Some(k);
        } else {
            assert_eq!(clock, Clock::RealTime, "row {k} late in lockstep");
        }
        // The plant decodes the driver's text and converts deg → rad (hil::rsi::axis_map).
        if let Some(t) = taken {
            let a1: f64 = a1_text(t).parse().unwrap();
            assert_eq!(r[c1], a1.to_radians(), "row {k}");
            assert_eq!((r[c0], r[c7]), (0.0, 0.0), "row {k}");
        }
        assert!((r[rail] - rows[0][rail]).abs() < 1e-6, "rail moved at {k}");
        assert!(
            (r[cabin] - rows[0][cabin]).abs() < 1e-6,
            "cabin moved at {k}"
        );
    }
}

#[test]
fn plant_sensor_serves_a_driver_like_client_in_lockstep_and_real_time() {
    let dir = std::env::temp_dir().join(format!("cuebench-krc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // One after the other, so the real-time session does not share the CPU with the other.
    session(&dir, Clock::Lockstep);
    session(&dir, Clock::RealTime);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A driver's `<Stop>1</Stop>` (from state 200 on) brakes the plant to rest and ends the
/// session; the recording gives the reason code (2, `hil::runtime::STOP_SENSOR`) on the row of
/// the cycle where the stop began and nowhere else, and ends with the final state.
#[test]
fn a_driver_stop_brakes_the_plant_and_the_record_says_where_it_began() {
    let dir = std::env::temp_dir().join(format!("cuebench-krc-stop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    let sensor = socket.local_addr().unwrap().to_string();
    let record = dir.join("plant.csv");
    let plant = Command::new(env!("CARGO_BIN_EXE_cuebench"))
        .args(["plant", "--sensor", &sensor, "--cycles", "1000"])
        .args(["--record", record.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start cuebench plant");
    let log = drive(&socket, Some(200));
    let out = plant.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success(), "{stdout}");
    assert!(stdout.contains("stop requested"), "{stdout}");
    let text = std::fs::read_to_string(&record).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let (stop, status) = (column(header, "stop"), column(header, "status"));
    // States 0..=N answered, N + 1 rows of cycles and the final state.
    assert_eq!(rows.len(), log.ipocs.len());
    let stops: Vec<(usize, f64)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r[stop] != 0.0)
        .map(|(k, r)| (k, r[stop]))
        .collect();
    assert_eq!(stops, vec![(200, hil::runtime::STOP_SENSOR)]);
    // Braking A1 from at most 0.26 °/s (4.6e-3 rad/s) at 0.9 × 1.6762 rad/s² takes 3 ms:
    // the plant is at rest within the stop's cycle or the next, and the session ends with the
    // final state; any state sent in between says "stopping".
    assert_eq!(rows[200][status], 0.0);
    assert!((202..=203).contains(&rows.len()), "{} rows", rows.len());
    let (last, braking) = rows[201..].split_last().unwrap();
    assert!(braking.iter().all(|r| r[status] == 1.0));
    assert_eq!(last[status], 2.0);
    let _ = std::fs::remove_dir_all(&dir);
}
