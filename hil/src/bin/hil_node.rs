//! `hil-node`: the dummy plant or dummy controller as its own process, over UDP, to exercise
//! the runtimes across process boundaries (the real nodes are `cuebench plant|mpmca|vehicle`).
//!
//! ```text
//! hil-node plant --listen 127.0.0.1:0 [--cycles 5000] [--clock lockstep|realtime]
//!                [--cycle-ms 12] [--late-limit 5] [--record FILE]
//! hil-node mpmca --cms ADDR [--stop-replying-after N]
//! ```
//! The plant prints `listening ADDR` first, then one `key=value` report line; the MPMCA prints
//! one report line.

use hil::rsi::{ClientSettings, ServerSettings};
use hil::runtime::{MpmcaNode, MpmcaNodeSettings, Pacing, PlantNode, PlantNodeSettings};
use hil::sim::{DummyController, DummyPlant};
use std::io::Write;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

fn value<'a>(args: &'a [String], flag: &str) -> Option<&'a str> {
    args.iter()
        .position(|a| a == flag)
        .and_then(|i| args.get(i + 1))
        .map(String::as_str)
}

fn parse<T: std::str::FromStr>(args: &[String], flag: &str, default: T) -> Result<T, String> {
    match value(args, flag) {
        Some(v) => v.parse().map_err(|_| format!("{flag}: cannot parse {v:?}")),
        None => Ok(default),
    }
}

fn plant(args: &[String]) -> Result<(), String> {
    let listen: SocketAddr = parse(args, "--listen", SocketAddr::from(([127, 0, 0, 1], 0)))?;
    let cycles: u64 = parse(args, "--cycles", 5000)?;
    let cycle_ms: u64 = parse(args, "--cycle-ms", 12)?;
    let late_limit: u32 = parse(args, "--late-limit", 5)?;
    let pacing = match value(args, "--clock").unwrap_or("lockstep") {
        "lockstep" => Pacing::Lockstep {
            reply_timeout: Duration::from_secs(5),
        },
        "realtime" => Pacing::RealTime,
        other => {
            return Err(format!(
                "--clock: expected lockstep or realtime, got {other:?}"
            ))
        }
    };
    let cycle = Duration::from_millis(cycle_ms);
    let node = PlantNode::bind(PlantNodeSettings {
        listen,
        server: ServerSettings {
            cycle,
            reply_deadline: cycle,
            late_limit,
            ..ServerSettings::default()
        },
        pacing,
        max_cycles: cycles,
        record: value(args, "--record").map(PathBuf::from),
        ..PlantNodeSettings::default()
    })
    .map_err(|e| e.to_string())?;
    let addr = node.local_addr().map_err(|e| e.to_string())?;
    println!("listening {addr}");
    let _ = std::io::stdout().flush();
    let mut p = DummyPlant::new(cycles);
    let r = node.run(&mut p).map_err(|e| e.to_string())?;
    println!(
        "cycles={} fresh={} late={} stale={} foreign={} stop={} jitter_p50_us={:.1} jitter_p99_us={:.1} jitter_max_us={:.1} overruns={}",
        r.cycles,
        r.server.fresh,
        r.server.late,
        r.server.stale,
        r.server.foreign,
        r.stop.map_or(-1, |(c, _)| c as i64),
        r.jitter.p50_us,
        r.jitter.p99_us,
        r.jitter.max_us,
        r.overruns
    );
    Ok(())
}

fn mpmca(args: &[String]) -> Result<(), String> {
    let cms: SocketAddr = value(args, "--cms")
        .ok_or("--cms ADDR is required")?
        .parse()
        .map_err(|_| "--cms: not an address".to_string())?;
    let limit: Option<u64> = value(args, "--stop-replying-after")
        .map(|v| {
            v.parse()
                .map_err(|_| format!("--stop-replying-after: cannot parse {v:?}"))
        })
        .transpose()?;
    let node = MpmcaNode::bind(MpmcaNodeSettings {
        client: ClientSettings {
            peer: Some(cms),
            ..ClientSettings::default()
        },
        ..MpmcaNodeSettings::default()
    })
    .map_err(|e| e.to_string())?;
    let mut c = DummyController {
        reply_limit: limit,
        ..DummyController::default()
    };
    let r = node.run(&mut c).map_err(|e| e.to_string())?;
    println!(
        "states={} replies={} duplicates={} out_of_order={} foreign={}",
        r.client.states,
        r.client.replies,
        r.client.duplicates,
        r.client.out_of_order,
        r.client.foreign
    );
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("plant") => plant(&args[1..]),
        Some("mpmca") => mpmca(&args[1..]),
        _ => Err("usage: hil-node plant|mpmca [options] (see the source header)".to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
