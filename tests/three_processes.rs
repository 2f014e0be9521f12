//! The three-process mode as the README starts it, robot-initiated: `cuebench mpmca
//! --rsi-listen A` binds and waits, `cuebench vehicle` offers its first reference, then
//! `cuebench plant --sensor A` starts the exchange. A short lockstep session (60 cycles of the default hover): every
//! cycle answered fresh, the controller's recording holds one row per state it answered.

use std::net::UdpSocket;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const CYCLES: u64 = 60;

fn cuebench() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cuebench"));
    c.stdout(Stdio::piped()).stderr(Stdio::piped());
    c
}

fn free_loopback_address() -> String {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .to_string()
}

/// Waits for `child` (a hang guard of `limit`, not a speed measurement) and returns its stdout.
fn finish(name: &str, mut child: Child, limit: Duration) -> String {
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            panic!(
                "{name} still running after {limit:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{name}: {stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

#[test]
fn mpmca_listens_vehicle_offers_plant_starts_the_exchange_in_lockstep() {
    let dir = std::env::temp_dir().join(format!("cuebench-3p-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (motion, reference) = (free_loopback_address(), free_loopback_address());
    let record = dir.join("mpmca.csv");
    let mpmca = cuebench()
        .args(["mpmca", "--rsi-listen", &motion, "--reference", &reference])
        .args(["--robot-timeout-s", "120", "--record"])
        .arg(&record)
        .spawn()
        .expect("start cuebench mpmca");
    let mut vehicle = cuebench()
        .args(["vehicle", "--mpmca", &reference])
        .spawn()
        .expect("start cuebench vehicle");
    let plant = cuebench()
        .args(["plant", "--sensor", &motion])
        .args(["--cycles", &CYCLES.to_string()])
        .spawn()
        .expect("start cuebench plant");
    let plant_out = finish("plant", plant, Duration::from_secs(600));
    let mpmca_out = finish("mpmca", mpmca, Duration::from_secs(120));
    // The vehicle waits for pulls that will not come (its patience is long, for slow
    // controller cycles); this test started it and ends it.
    let _ = vehicle.kill();
    let _ = vehicle.wait();

    assert!(
        plant_out.contains(&format!("{CYCLES} cycles, {CYCLES} fresh, 0 late, 0 stale")),
        "{plant_out}"
    );
    assert!(plant_out.contains("0 undecodable replies"), "{plant_out}");
    // The MPMCA answered every cycle's state and the last one (S=2) before leaving. Its
    // first state may have gone ahead without a reference: a debug-build vehicle process can
    // take longer to start than the MPMCA's 2 s wait for a pulled reference (a start-up
    // race of the reference channel, not of the motion channel).
    assert!(
        mpmca_out.contains(&format!("{} cycles answered;", CYCLES + 1)),
        "{mpmca_out}"
    );
    let timeouts = mpmca_out
        .split("reference timeouts ")
        .nth(1)
        .and_then(|t| t.split(';').next())
        .and_then(|t| t.trim().parse::<u64>().ok())
        .unwrap_or_else(|| panic!("{mpmca_out}"));
    assert!(timeouts <= 1, "{mpmca_out}");
    let rows = std::fs::read_to_string(&record).unwrap().lines().count() - 1;
    assert_eq!(rows as u64, CYCLES + 1, "controller recording rows");
    let _ = std::fs::remove_dir_all(&dir);
}
