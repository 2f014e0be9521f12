//! `cuebench experiment oscillation`: Experiment I of the paper (Table 3, Fig. 2, 4 and 5); the
//! experiment is `cuebench::closed_loop_experiments::run_oscillation_experiment`, this file
//! parses the arguments and prints the table.

use cuebench::closed_loop_experiments::{
    run_oscillation_experiment, LateralOscillationSettings, OscillationSettings,
};
use cuebench::run_folder::{utc_timestamp, RunFolder};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Parent of the run folder `oscillation-<timestamp>/`.
    #[arg(long, value_name = "DIR", default_value = "runs")]
    out: PathBuf,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// Session length per run, s, in (0, 86400] (default: the scenarios' 30 s, three doublets).
    #[arg(long = "duration-s", alias = "duration", allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Axes to run (default all three).
    #[arg(long, value_delimiter = ',', default_value = "x,y,z")]
    axes: Vec<char>,
    /// Also fly the hover closed loop (section 7.1, Fig. 17): the synthetic pilot with motion
    /// perception and biodynamic feedthrough, MPMCA with and without the OM, per BDFT gain.
    #[arg(long)]
    closed_loop: bool,
    /// Closed loop: session length, s.
    #[arg(
        long = "closed-loop-duration-s",
        alias = "closed-loop-duration",
        default_value_t = 20.0,
        allow_negative_numbers = true
    )]
    closed_loop_duration: f64,
    /// Closed loop: BDFT lateral gains swept, δr control units per m/s² of f_y.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.1,0.3,0.7,1.0",
        allow_negative_numbers = true
    )]
    feedthrough_gains: Vec<f64>,
    /// Closed loop: the pilot's vehicle seed.
    #[arg(long, default_value_t = 1)]
    pilot_seed: u64,
    /// Closed loop: sessions run at once.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    if args.closed_loop {
        cuebench::scenario::limits::check_duration(args.closed_loop_duration)
            .map_err(|m| anyhow::anyhow!("--closed-loop-duration-s {m}"))?;
        if let Some(k) = args
            .feedthrough_gains
            .iter()
            .find(|k| !(k.is_finite() && **k >= 0.0))
        {
            anyhow::bail!("--feedthrough-gains: {k} is not a finite gain ≥ 0");
        }
        if args.jobs == 0 {
            anyhow::bail!("--jobs must be at least 1");
        }
    }
    let settings = OscillationSettings {
        axes: args.axes,
        duration: args.duration,
        closed_loop: args.closed_loop.then(|| LateralOscillationSettings {
            duration: args.closed_loop_duration,
            seed: args.pilot_seed,
            lateral_gains: args.feedthrough_gains.clone(),
            jobs: args.jobs,
        }),
    };
    // Before the run folder is made, so a bad argument leaves none behind.
    settings
        .validate()
        .map_err(|e| anyhow::anyhow!("--axes/--duration: {e}"))?;
    let folder = RunFolder::create(
        &args.out,
        "oscillation",
        &utc_timestamp(std::time::SystemTime::now()),
    )?;
    let report = run_oscillation_experiment(&settings, &folder)?;
    if args.json {
        println!(
            "{}",
            cuebench::json_output::to_text(&report, Some(folder.path()))?
        );
        return Ok(());
    }
    let duration = report.duration_s;
    println!("Table 3: RMS(f^e − f^m) [m/s²], doublets, {duration} s per run");
    println!(
        "{:<6}{:>12}{:>14}{:>10}",
        "axis", "with OM", "without OM", "ratio"
    );
    for r in &report.rows {
        println!(
            "f{:<5}{:>12.4}{:>14.4}{:>10.2}",
            r.axis, r.rms_with_om, r.rms_without_om, r.improvement
        );
    }
    println!(
        "lateral RMS halved: {}; no axis worse by > 10 %: {}",
        match report.verdict.lateral_halved {
            Some(true) => "yes",
            Some(false) => "no",
            None => "fy not run",
        },
        if report.verdict.none_worse_than_10_percent {
            "yes"
        } else {
            "no"
        }
    );
    if let Some(c) = &report.closed_loop {
        println!(
            "Closed-loop hover (Fig. 17), pilot seed {}, {} s, lateral oscillation of f^m_y:",
            c.seed, c.duration_s
        );
        println!(
            "{:>7} {:>4} | {:>8} {:>8} {:>8} {:>7} {:>6} | {:>8} {:>8} {:>8} {:>7} {:>6} | supervisor",
            "K_bdft", "OM", "σ [1/s]", "RMS 1st", "RMS max", "ω", "δr−fy", "σ [1/s]", "RMS 1st",
            "RMS max", "ω", "δr−fy"
        );
        let o = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |v| format!("{v:.p$}"));
        for r in &c.runs {
            let f = |x: &cuebench::closed_loop_experiments::OscillationFigures| {
                format!(
                    "{:>8} {:>8} {:>8} {:>7} {:>6}",
                    o(x.growth_rate, 3),
                    o(x.rms_first, 4),
                    o(x.rms_max, 4),
                    o(x.frequency, 2),
                    o(x.phase_deg, 0)
                )
            };
            println!(
                "{:>7} {:>4} | {} | {} | {}",
                r.lateral_gain,
                if r.om { "on" } else { "off" },
                f(&r.broadband),
                f(&r.cabin_mode),
                r.supervisor_stop.as_deref().unwrap_or("did not stop")
            );
        }
        println!(
            "(left: whole f^m_y; right: its cabin-mode band, high-pass at 12 rad/s; ω in rad/s, \
             δr−fy phase in degrees at ω)"
        );
        for b in &c.boundaries {
            let g = |v: Option<f64>| v.map_or("none swept".to_string(), |v| format!("{v}"));
            println!(
                "cabin-mode loop, OM {}: stable up to K = {}, grows from K = {}{} (default K = {})",
                if b.om { "on" } else { "off" },
                g(b.largest_stable_gain),
                g(b.smallest_unstable_gain),
                b.unstable_over_default
                    .map_or(String::new(), |r| format!(", {r:.1} × the default")),
                b.default_gain
            );
        }
    }
    println!("wrote {}", folder.path().display());
    Ok(())
}
