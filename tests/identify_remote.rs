//! End-to-end closed-loop identification: `cuebench identify` excites the lateral axis
//! (vehicle sum of sines → MPMCA without OM → emulated plant over loopback UDP) in process, and
//! `cuebench identify --rsi-listen ADDR` does the same against the emulator served over RSI by
//! `cuebench plant --sensor ADDR` (a second process, robot-initiated as a real KRC: identify
//! binds and waits, the plant sends first). A short experiment (1.5 s period, 8 lines, one
//! lead-in + two analysed periods, 4.5 s simulated) keeps it within the test budget. Also the
//! errors when no robot sends to ADDR, and (legacy hello mode) when nothing listens at ADDR.

use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn cuebench() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cuebench"))
}

/// The short lateral experiment into run folders under `out`, plus `extra` arguments.
fn identify_command(out: &std::path::Path, extra: &[&str]) -> Command {
    let mut c = cuebench();
    c.args([
        "identify",
        "--axis",
        "y",
        "--period-s",
        "1.5",
        "--line-count",
        "8",
    ]);
    c.args(["--out", out.to_str().unwrap()]);
    c.args(extra);
    c
}

/// The short lateral experiment's JSON report.
fn identify(out: &std::path::Path, extra: &[&str]) -> Output {
    identify_command(out, extra)
        .arg("--json")
        .output()
        .expect("run cuebench identify")
}

/// Checks the report of the short lateral experiment and returns its axis.
fn assert_lateral_fit(v: &serde_json::Value) -> &serde_json::Value {
    let a = &v["axes"][0];
    assert_eq!(a["axis"], "y");
    // 8 lines averaged over 2 periods of 125 cycles (the settings of `identify_command`).
    assert_eq!(a["lines"].as_array().unwrap().len(), 8);
    assert_eq!(a["periods"], 2);
    assert_eq!(v["samples_per_period"], 125);
    // Truth: the emulator's lateral mount mode, 21.1 rad/s, ζ 0.06 (plant MountConfig default,
    // DESIGN.md §4; `cuebench plant --scenario sum-of-sines-fy` keeps it). Loose bounds for
    // the short record: ω within 5 %, ζ within 0.03.
    let w = a["poles"]["omega"].as_f64().unwrap();
    let z = a["poles"]["zeta"].as_f64().unwrap();
    eprintln!("ω = {w} rad/s, ζ = {z}");
    assert!((w / 21.1 - 1.0).abs() < 0.05, "ω = {w}");
    assert!((z - 0.06).abs() < 0.03, "ζ = {z}");
    // The run folder holds the JSON and the Bode plot.
    let plots: Vec<&str> = v["plots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_str().unwrap())
        .collect();
    assert!(plots.iter().any(|p| p.ends_with("bode_y.png")));
    assert!(plots.iter().any(|p| p.ends_with("identify.json")));
    for p in &plots {
        assert!(std::path::Path::new(p).is_file(), "{p} missing");
    }
    a
}

/// A loopback address that was bound and released: free, nothing sends from or to it.
fn free_loopback_address() -> String {
    std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .to_string()
}

/// `cuebench plant --sensor ADDR` (robot-initiated, lockstep: it repeats its first state
/// until the sensor at ADDR answers).
fn start_plant(sensor: &str, cycles: u64) -> Child {
    let mut plant = cuebench()
        .args(["plant", "--sensor", sensor, "--scenario", "sum-of-sines-fy"])
        .args(["--cycles", &cycles.to_string()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start cuebench plant");
    let mut stderr = plant.stderr.take().unwrap();
    // Keep reading, so a message on the plant's stderr never meets a closed pipe.
    std::thread::spawn(move || std::io::copy(&mut stderr, &mut std::io::sink()));
    plant
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON report")
}

#[test]
fn lateral_identification_finds_the_mount_mode_in_process_and_remotely_alike() {
    let dir = std::env::temp_dir().join(format!("cuebench-idrm-{}", std::process::id()));
    // 3 × 125 analysed cycles + the 8-cycle margin for f^m's lag (what identify prints and
    // asks for; src/identify/remote_session.rs `remote_cycles`). identify binds first, as a sensor PC
    // does; the plant then sends to it.
    let addr = free_loopback_address();
    let remote = identify_command(&dir.join("remote"), &["--rsi-listen", &addr])
        .arg("--json")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run cuebench identify --rsi-listen");
    let plant = start_plant(&addr, 383);
    let remote = remote.wait_with_output().unwrap();
    let plant = plant.wait_with_output().unwrap();
    let v = json(&remote);
    let plant_out = String::from_utf8_lossy(&plant.stdout);
    assert!(plant.status.success(), "{plant_out}");
    // Lockstep: the plant got a fresh reply every cycle.
    assert!(
        plant_out.contains("383 cycles, 383 fresh, 0 late"),
        "{plant_out}"
    );
    let a = assert_lateral_fit(&v);
    // The endpoint's mount is unknown to identify: no comparison, and the report says so.
    assert!(a.get("mount").is_none(), "{a}");
    assert_eq!(v["endpoint"]["address"], addr.as_str());
    assert_eq!(v["endpoint"]["handshake"], "rsi_listen");
    assert_eq!(v["endpoint"]["clock"], "lockstep");
    assert!(v["endpoint"]["mount"].as_str().unwrap().contains("unknown"));
    // f^m shifted by the 48 ms / 12 ms of transport delay, as run_session does
    // (session::measurement_lag_cycles; tests/measured_alignment.rs checks the timing).
    assert_eq!(a["alignment"]["lag_cycles"], 4);
    assert_eq!(a["alignment"]["residual_delay_s"], 0.0);

    // Lockstep against our plant is the in-process session over two processes: the same
    // record, so the same fit to the last bit (independent computation: the in-process path).
    let local = json(&identify(&dir.join("local"), &[]));
    let b = assert_lateral_fit(&local);
    // In process the mount is known: the report compares against it.
    assert_eq!(b["mount"]["configured"]["frequency_rad_s"], 21.1);
    // The configured spring and damper's own zero: one real at ω/(2ζ) = 21.1/0.12 = 175.83
    // rad/s, no complex pair (plant::MountMode::specific_force_response).
    assert_eq!(b["mount"]["configured_zeros"]["kind"], "one_real");
    let zc = b["mount"]["configured_zeros"]["omega"].as_f64().unwrap();
    assert!((zc - 175.833).abs() < 0.01, "{zc}");
    // The identified numerator of this mount has a2 within two of its standard deviations of
    // 0: reported as one real zero with its uncertainty (issue 18: eq. (12) alone printed
    // ζ̄ = 1.8e44, ω̄ = 1.5e46 for such a fit), not as a pair.
    assert_eq!(b["zeros"]["kind"], "one_real", "{}", b["zeros"]);
    assert!(b["zeros"]["omega_sd"].as_f64().unwrap() > 0.0);
    for key in ["coefficients", "poles", "zeros", "cost_eq11", "lines"] {
        assert_eq!(
            a[key], b[key],
            "{key} differs between --rsi-listen and in process"
        );
    }
    assert_eq!(b["alignment"], a["alignment"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs `identify` with `extra` until it exits (a hang guard of 60 s, not a speed
/// measurement) and returns its stderr, checking it failed without a panic and left no run
/// folder.
fn failing_identify(name: &str, extra: &[&str]) -> String {
    let dir = std::env::temp_dir().join(format!("cuebench-idrm-{name}-{}", std::process::id()));
    let mut child = identify_command(&dir, extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run cuebench identify");
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("identify {extra:?} still waiting after 60 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!err.contains("panicked"), "{err}");
    let left: Vec<_> = std::fs::read_dir(&dir).map_or(Vec::new(), |d| d.collect());
    assert!(left.is_empty(), "{left:?}");
    let _ = std::fs::remove_dir_all(&dir);
    err
}

#[test]
fn no_robot_sending_to_the_listen_address_is_a_clear_error_within_the_timeout() {
    let addr = free_loopback_address();
    let err = failing_identify(
        "norobot",
        &["--rsi-listen", &addr, "--connect-timeout-s", "1"],
    );
    // The message names the flag, the address, the wait and what to start.
    assert!(
        err.contains(&format!("--rsi-listen {addr}"))
            && err.contains("no <Rob> from a robot within 1.0 s")
            && err.contains("cuebench plant --sensor"),
        "{err}"
    );
}

#[test]
fn nothing_listening_at_the_address_is_a_clear_error_within_the_connect_timeout() {
    // Legacy hello mode. A loopback port that was bound and released: nothing answers there.
    // The default connect timeout after the first hello is 5 s; before it existed the MPMCA
    // node said hello forever.
    let addr = free_loopback_address();
    let err = failing_identify("none", &["--cms", &addr]);
    assert!(
        err.contains(&format!("--cms {addr}"))
            && err.contains("no RSI state from the endpoint within 5.0 s"),
        "{err}"
    );
}
