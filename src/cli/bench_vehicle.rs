//! `cuebench bench vehicle`: time per control cycle of the vehicle node (two 6 ms helicopter
//! steps with the synthetic pilot, plus the predictor: PMP with N = 409 steps, or EDP) and of
//! one CWA cycle, on the default scenario (`cuebench::bench::vehicle`, where the loops live).
//! Prints median, p99 and max.

use cuebench::bench::{check_vehicle_bench_cycles, run_vehicle_bench};

#[derive(clap::Args)]
pub struct Args {
    /// Control cycles timed per case (after 100 warm-up cycles).
    #[arg(long, default_value_t = 2000)]
    cycles: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    check_vehicle_bench_cycles(args.cycles).map_err(|m| anyhow::anyhow!("--cycles {m}"))?;
    let cases = run_vehicle_bench(args.cycles)?;
    if args.json {
        println!("{}", cuebench::json_output::to_text(&cases, None)?);
    } else {
        for c in &cases {
            println!(
                "{:<62} p50 {:8.1} µs  p99 {:8.1} µs  max {:8.1} µs  ({} cycles)",
                c.case,
                c.time_s.p50 * 1e6,
                c.time_s.p99 * 1e6,
                c.time_s.max * 1e6,
                c.cycles
            );
        }
    }
    Ok(())
}
