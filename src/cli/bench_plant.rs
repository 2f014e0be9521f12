//! `cuebench bench plant [--json] [--rigid] [--duration-s S]`: speed of the CMS emulator on the
//! default fixture (`cuebench::bench::plant`, where the loop and the figures live): real-time
//! factor and wall time per physics step (median, p99, max over cycles). Build with
//! `--release`.

use cuebench::bench::{run_plant_bench, PlantBench, PlantBenchMount};

#[derive(clap::Args)]
pub struct Args {
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Make the cabin mount stiff (MountConfig::stiff) instead of the default compliant one.
    #[arg(long)]
    rigid: bool,
    /// Simulated seconds to run.
    #[arg(long = "duration-s", alias = "seconds", default_value_t = 20.0)]
    seconds: f64,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let bench = PlantBench {
        mount: if args.rigid {
            PlantBenchMount::Stiff
        } else {
            PlantBenchMount::Default
        },
        duration_s: args.seconds,
    };
    bench
        .validate()
        .map_err(|m| anyhow::anyhow!("--duration-s {m}"))?;
    let figures = run_plant_bench(&bench)?;
    if args.json {
        println!("{}", cuebench::json_output::to_text(&figures, None)?);
    } else {
        println!(
            "plant ({} mount): {:.1} s simulated in {:.2} s wall: real-time factor {:.2}",
            figures.mount, figures.simulated_s, figures.wall_s, figures.real_time_factor
        );
        println!(
            "µs per {} ms physics step: p50 {:.1}, p99 {:.1}, max {:.1} ({} cycles)",
            figures.physics_step_s * 1e3,
            figures.step_us_p50,
            figures.step_us_p99,
            figures.step_us_max,
            figures.cycles
        );
    }
    Ok(())
}
