//! `cuebench analyze pilot`: crossover, margins and closed-loop stability of every pilot-model
//! loop (paper section 5.2.2, Table 4), and Bode plots like the paper's Fig. 9, 10 and 12.

use std::path::PathBuf;

use cuebench::analysis::pilot_loops::analyse_pilot;
use models::pilot::LoopAnalysis;

#[derive(clap::Args)]
pub struct Args {
    /// Print the analysis as JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Folder for the Bode plots (created); default a new runs/analyze-pilot-<UTC time>/.
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let out = args.out.unwrap_or_else(|| {
        PathBuf::from("runs").join(format!(
            "analyze-pilot-{}",
            cuebench::run_folder::utc_timestamp(std::time::SystemTime::now())
        ))
    });
    let a = analyse_pilot(&out)?;
    if args.json {
        println!(
            "{}",
            cuebench::json_output::to_text(&a.report(), Some(&out))?
        );
    } else {
        print_table(&a.loops);
        let spectrum = &a.spectrum;
        println!(
            "simulated closed loop (helicopter fixture + pilot at {} s, {} states, free \
             integrators {:?} left out): spectral radius {:.9}, slowest mode {:.1} s, {}",
            spectrum.dt,
            spectrum.states,
            a.free_integrators,
            spectrum.spectral_radius,
            spectrum.slowest_time_constant_s,
            if spectrum.is_stable() {
                "stable"
            } else {
                "UNSTABLE"
            }
        );
        for p in &a.plots {
            println!("wrote {}", p.display());
        }
    }
    Ok(())
}

fn print_table(loops: &[LoopAnalysis]) {
    let opt =
        |v: Option<f64>, digits: usize| v.map_or("—".to_string(), |x| format!("{x:.digits$}"));
    println!(
        "{:<20} {:>12} {:>10} {:>12} {:>9} {:>9} {:>8}",
        "loop", "ωc [rad/s]", "PM [deg]", "ω180 [rad/s]", "GM [-]", "GM [dB]", "stable"
    );
    for a in loops {
        let m = &a.margins;
        println!(
            "{:<20} {:>12} {:>10} {:>12} {:>9} {:>9} {:>8}",
            a.name,
            opt(m.crossover_rad_s, 4),
            opt(m.phase_margin_deg, 2),
            opt(m.phase_crossover_rad_s, 4),
            opt(m.gain_margin, 3),
            opt(m.gain_margin_db, 2),
            if a.closed_loop_stable { "yes" } else { "NO" }
        );
    }
}
