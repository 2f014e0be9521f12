//! `cuebench bench rsi [--json]`: encode and decode time of one message on each channel
//! (RSI `<Rob>` and `<Sen>`, reference datagram at N = 409), median and 99th percentile
//! (`cuebench::bench::rsi`, where the cases and the timing live). Build with `--release` for
//! meaningful figures.

use std::io::Write as _;

use cuebench::bench::run_rsi_bench;

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Timed repetitions per case.
    #[arg(long, default_value_t = 20_000)]
    iterations: usize,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let results = run_rsi_bench(args.iterations)?;
    // Write through a locked handle so a closed pipe is an error, not a panic.
    let mut out = std::io::stdout().lock();
    if args.json {
        writeln!(out, "{}", cuebench::json_output::to_text(&results, None)?)?;
    } else {
        writeln!(
            out,
            "{:<24} {:>7} {:>9} {:>9} {:>9} {:>9}",
            "case", "bytes", "min µs", "p50 µs", "p99 µs", "max µs"
        )?;
        for r in &results {
            writeln!(
                out,
                "{:<24} {:>7} {:>9.2} {:>9.2} {:>9.2} {:>9.2}",
                r.case, r.bytes, r.min_us, r.p50_us, r.p99_us, r.max_us
            )?;
        }
        if cfg!(debug_assertions) {
            writeln!(out, "(debug build: run with --release for real figures)")?;
        }
    }
    Ok(())
}
