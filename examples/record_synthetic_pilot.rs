//! Writes the recorded-input fixture: the control inputs the default synthetic pilot applies
//! in the default scenario, every 6 ms for 60 s, at 9 significant digits.
//!
//!     cargo run --example record_synthetic_pilot -- [SEED] [OUT.csv]
//!
//! Default: seed 1 into fixtures/pilot/hover_synthetic_seed1.csv.

use cuebench::scenario::from_overlay_str;
use cuebench::vehicle::{Vehicle, RECORDED_HEADER};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let seed: u64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(1);
    let out = args
        .next()
        .unwrap_or_else(|| format!("fixtures/pilot/hover_synthetic_seed{seed}.csv"));
    let s = from_overlay_str(
        &format!("duration = 60.0\n[vehicle]\nseed = {seed}\n[prediction]\nmethod = \"edp\"\n"),
        "record_synthetic_pilot",
    )?;
    let mut v = Vehicle::from_scenario(&s)?;
    let cycles = (s.duration / s.prediction.dt).round() as usize;
    for _ in 0..cycles {
        v.next_cycle();
    }
    let mut text = String::from(RECORDED_HEADER);
    text.push('\n');
    for (k, d) in v.applied_log().iter().enumerate() {
        let a = d.to_array();
        text.push_str(&format!(
            "{:.3},{:.8e},{:.8e},{:.8e},{:.8e}\n",
            k as f64 * s.vehicle.dt,
            a[0],
            a[1],
            a[2],
            a[3]
        ));
    }
    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&out, text)?;
    println!("wrote {} samples to {out}", v.applied_log().len());
    Ok(())
}
