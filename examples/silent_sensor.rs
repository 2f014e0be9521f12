//! A sensor PC that falls silent: the benchmark of the plant's clock while it brakes.
//!
//!     cargo run --release --example silent_sensor -- 127.0.0.1:49152 [ANSWERED]
//!     taskset -c 1 target/release/cuebench plant --sensor 127.0.0.1:49152 --realtime
//!
//! It binds ADDR (start it first), answers the robot's first ANSWERED states (default 333,
//! 4 s, when the motion is fastest) like a ROS driver (`AK`, `EK` for the rail, `<Stop>0</Stop>`,
//! echoed `IPOC`) with 0.5 rad·(1 − cos(πt/8)) on A1 and 1 m·(1 − cos(πt/8)) on the rail (from
//! rest; peaks 0.20 rad/s, 0.39 m/s, 0.08 rad/s², 0.15 m/s²: the emulator's interpolation of a
//! position stream needs up to four times that at the start, still inside the limits), then
//! never answers again: the plant counts the
//! late cycles, stops under control and brakes to rest, and ends with `Stat S="2"`. The
//! plant's summary gives the period (start to start) over the whole stop: `period while
//! stopping p50/p99/max`. This process prints what it saw.

use std::net::UdpSocket;
use std::time::{Duration, Instant};

fn field<'a>(text: &'a str, open: &str, close: &str) -> Option<&'a str> {
    let start = text.find(open)? + open.len();
    let end = text[start..].find(close)? + start;
    Some(&text[start..end])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let address = args.next().unwrap_or_else(|| "127.0.0.1:49152".into());
    let answered: usize = match args.next() {
        Some(n) => n.parse().map_err(|e| format!("ANSWERED `{n}`: {e}"))?,
        None => 333,
    };
    let socket =
        UdpSocket::bind(&address).map_err(|e| format!("binding the sensor at {address}: {e}"))?;
    socket.set_read_timeout(Some(Duration::from_secs(60)))?;
    eprintln!("silent_sensor: waiting for the robot on {address}");
    let mut buf = [0u8; 4096];
    let mut states = 0usize;
    let mut silent_since = None;
    loop {
        let (n, from) = socket
            .recv_from(&mut buf)
            .map_err(|e| format!("no <Rob> at {address} within 60 s: {e}"))?;
        let text = std::str::from_utf8(&buf[..n])?;
        let ipoc = field(text, "<IPOC>", "</IPOC>").ok_or("a <Rob> without IPOC")?;
        states += 1;
        if text.contains("<Stat S=\"2\"/>") {
            let stop = silent_since.map_or(0.0, |t: Instant| t.elapsed().as_secs_f64());
            println!(
                "silent_sensor: {states} states, answered {}, last state {stop:.3} s after \
                 falling silent",
                states.min(answered)
            );
            return Ok(());
        }
        if states > answered {
            silent_since.get_or_insert_with(Instant::now);
            continue;
        }
        let t = states as f64 * 0.012;
        let ramp = 1.0 - (std::f64::consts::PI / 8.0 * t).cos();
        let (a, e1) = (0.5f64.to_degrees() * ramp, 1000.0 * ramp);
        let reply = format!(
            "<Sen Type=\"ImFree\"><AK A1=\"{a:.6}\" A2=\"0.000000\" A3=\"0.000000\" \
             A4=\"0.000000\" A5=\"0.000000\" A6=\"0.000000\" /><EK E1=\"{e1:.6}\" \
             E2=\"0.000000\" /><Stop>0</Stop><IPOC>{ipoc}</IPOC></Sen>"
        );
        socket.send_to(reply.as_bytes(), from)?;
    }
}
