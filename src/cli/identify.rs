//! `cuebench identify`: the oscillation model (OM) of each specific-force axis from a recorded
//! multisine experiment (paper section 4.1): eq. (9) from cross spectra, eq. (10) fitted by
//! minimising eq. (11), reported in Table 2's form, with a Bode plot like Fig. 3.
//!
//! Without `--from-csv` it excites each axis closed loop through the MPMCA (the experiment and
//! the analysis of its record in `cuebench::identify::experiment`), against the in-process emulator
//! (`cuebench::identify::closed_loop`, poles compared with the configured mount modes) or, with
//! `--rsi-listen ADDR` (legacy `--cms ADDR`), against a remote RSI endpoint
//! (`cuebench::identify::remote_session`, mount unknown); with `--from-csv` it reads a recording (format in
//! `cuebench::identify::recording_csv`). All call `models::identification::identify_axis`. This
//! file parses the flags, calls `identify_closed_loop_run` or `identify_from_csv` and prints.

use std::path::PathBuf;

use anyhow::bail;
use cuebench::identify::{
    identify_closed_loop_run, identify_from_csv, AxisRequest, ClosedLoopRun, ClosedLoopSettings,
    CsvIdentification, EndpointClock, Handshake, IdentifyReport, RemoteSettings,
};
use models::oscillation::SecondOrder;

/// Axis selection of `--axis`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AxisArg {
    /// Longitudinal fx.
    X,
    /// Lateral fy.
    Y,
    /// Vertical fz.
    Z,
    /// Every axis present in the recording.
    All,
}

#[derive(clap::Args)]
pub struct Args {
    /// Recording to identify from (CSV: time, and f̂, f^e, f^m per axis; see the docs of
    /// `src/identify/recording_csv.rs`).
    #[arg(long, value_name = "FILE")]
    from_csv: Option<PathBuf>,
    /// Axis to identify.
    #[arg(long, value_enum, default_value_t = AxisArg::All)]
    axis: AxisArg,
    /// Write identify.json and bode_<axis>.png here (closed loop: into a run folder
    /// `identify-<timestamp>/` under DIR, default `runs`).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Excite the RSI endpoint that sends to ADDR (host:port, the address a real robot's RSI
    /// configuration names; our emulator: `cuebench plant --sensor ADDR`) instead of the
    /// in-process emulator: this process binds ADDR, waits for the robot's first `<Rob>` and
    /// runs the MPMCA as its controller and the vehicle. One RSI session per axis: give
    /// --axis x, y or z. Lockstep unless --realtime: every cycle waits for its solve, so
    /// against a lockstep `cuebench plant --sensor ADDR --scenario sum-of-sines-f<axis>
    /// --cycles N` (N is printed at the start) the run is deterministic and gives the
    /// in-process result. The endpoint's mount is unknown: the report has no comparison with
    /// a configured mode.
    #[arg(long, value_name = "ADDR", conflicts_with = "cms")]
    rsi_listen: Option<String>,
    /// Legacy hello mode: as --rsi-listen, but say hello to the plant at ADDR
    /// (`cuebench plant --listen ADDR`).
    #[arg(long, value_name = "ADDR")]
    cms: Option<String>,
    /// With --rsi-listen or --cms: the endpoint paces the cycles on its clock (real machine,
    /// `cuebench plant --realtime`); each solve gets 0.8 of a cycle.
    #[arg(long)]
    realtime: bool,
    /// With --rsi-listen or --cms: longest wait for the endpoint's first state, s (default
    /// 60 s listening, 5 s after the first hello).
    #[arg(long)]
    connect_timeout_s: Option<f64>,
    /// Closed loop: period of the multisine, s, rounded to whole 12 ms cycles (default: the
    /// scenario's, 20 s).
    #[arg(long)]
    period_s: Option<f64>,
    /// Closed loop: whole periods analysed after one lead-in period (≥ 2).
    #[arg(long, default_value_t = 2)]
    periods: usize,
    /// Closed loop: number of sines (default: the scenario's, 15).
    #[arg(long)]
    line_count: Option<usize>,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// Configured OM to compare with: `default` (Table 2 as corrected in DESIGN.md §4) or a
    /// JSON/TOML file holding an OscillationModel (x, y, z: zeros/poles {zeta, omega}).
    /// Closed loop: `default` when not given.
    #[arg(long, value_name = "default|FILE")]
    truth: Option<String>,
    /// Samples per period of the excitation (default: detected from the reference).
    #[arg(long)]
    period_samples: Option<usize>,
    /// Samples skipped before the first analysed period (default: one period).
    #[arg(long)]
    lead_in_samples: Option<usize>,
    /// Known delay of f^m behind f^e, s. --from-csv: in the recording, removed before the fit
    /// (default 0). --cms, --rsi-listen: the endpoint's transport delay, from a set-point's
    /// arrival to the axes reaching it (default: the scenario's [plant] transport_delay_s,
    /// 0.048 s, which `cuebench plant` emulates).
    #[arg(long)]
    measured_delay_s: Option<f64>,
    /// Lines are the bins of the reference above this power ratio to the strongest bin.
    #[arg(long, default_value_t = 1e-4)]
    line_threshold: f64,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let report = match args.from_csv.as_deref() {
        None => identify_closed_loop_run(&closed_loop_run(&args)?, |m| eprintln!("{m}"))?,
        Some(path) => {
            if args.cms.is_some() || args.rsi_listen.is_some() {
                bail!("--rsi-listen/--cms and --from-csv exclude each other");
            }
            if args.realtime {
                bail!("--realtime applies to --rsi-listen and --cms only");
            }
            identify_from_csv(&CsvIdentification {
                path: path.to_path_buf(),
                axes: match args.axis {
                    AxisArg::X => AxisRequest::Only('x'),
                    AxisArg::Y => AxisRequest::Only('y'),
                    AxisArg::Z => AxisRequest::Only('z'),
                    AxisArg::All => AxisRequest::AllPresent,
                },
                truth: args.truth.clone(),
                line_threshold: args.line_threshold,
                measured_delay_s: args.measured_delay_s.unwrap_or(0.0),
                period_samples: args.period_samples,
                lead_in_samples: args.lead_in_samples,
                out: args.out.clone(),
            })?
        }
    };
    if args.json {
        println!(
            "{}",
            cuebench::json_output::to_text(&report, args.out.as_deref())?
        );
    } else {
        print_table(&report);
    }
    Ok(())
}

/// The closed-loop run the flags ask for (one session per axis).
fn closed_loop_run(args: &Args) -> anyhow::Result<ClosedLoopRun> {
    Ok(ClosedLoopRun {
        axes: match args.axis {
            AxisArg::X => vec!['x'],
            AxisArg::Y => vec!['y'],
            AxisArg::Z => vec!['z'],
            AxisArg::All => vec!['x', 'y', 'z'],
        },
        settings: ClosedLoopSettings {
            period_s: args.period_s,
            periods: args.periods,
            line_count: args.line_count,
        },
        // Compared with Table 2 as corrected (DESIGN.md §4) unless --truth names another OM.
        truth: args.truth.clone(),
        parent: args.out.clone().unwrap_or_else(|| PathBuf::from("runs")),
        remote: remote_settings(args)?,
    })
}

/// The remote endpoint of `--rsi-listen` or `--cms`, checked (`None`: the in-process
/// emulator).
fn remote_settings(args: &Args) -> anyhow::Result<Option<RemoteSettings>> {
    let (address, handshake) = match (&args.rsi_listen, &args.cms) {
        (Some(a), _) => (a, Handshake::RsiListen),
        (None, Some(a)) => (a, Handshake::Hello),
        (None, None) => {
            if args.realtime {
                bail!(
                    "--realtime applies to --rsi-listen and --cms only (the in-process \
                     emulator runs in lockstep)"
                );
            }
            if args.measured_delay_s.is_some() {
                bail!(
                    "--measured-delay-s applies to --rsi-listen, --cms and --from-csv only \
                     (the in-process session aligns f^m itself)"
                );
            }
            if args.connect_timeout_s.is_some() {
                bail!("--connect-timeout-s applies to --rsi-listen and --cms only");
            }
            return Ok(None);
        }
    };
    let flag = handshake.flag();
    if args.axis == AxisArg::All {
        bail!("{flag} {address}: one RSI session identifies one axis; give --axis x, y or z");
    }
    let t = args.connect_timeout_s.unwrap_or(match handshake {
        Handshake::RsiListen => 60.0,
        Handshake::Hello => 5.0,
    });
    if !(t.is_finite() && t > 0.0 && t <= 3600.0) {
        bail!("--connect-timeout-s must lie in (0, 3600] s, got {t}");
    }
    Ok(Some(RemoteSettings {
        address: address.clone(),
        handshake,
        connect_timeout: std::time::Duration::from_secs_f64(t),
        measured_delay_s: args.measured_delay_s,
        clock: if args.realtime {
            EndpointClock::RealTime
        } else {
            EndpointClock::Lockstep
        },
    }))
}

/// "within" or "outside" a criterion, for the table.
fn verdict(within: bool) -> &'static str {
    if within {
        "within"
    } else {
        "outside"
    }
}

fn print_table(r: &IdentifyReport) {
    println!(
        "{}: dt {} s, {} samples, period {} samples ({:.2} s), lead-in {} samples",
        r.file,
        r.sample_time_s,
        r.samples,
        r.samples_per_period,
        r.samples_per_period as f64 * r.sample_time_s,
        r.lead_in_samples
    );
    println!(
        "Table 2 form (a1, a2, b1, b2 × 10³; Ho = [ζ̄, ω̄]/[ζ, ω], ω in rad/s; ± one standard \
         deviation of the fit):"
    );
    println!(
        "{:<5}{:>8}{:>8}{:>8}{:>8}{:>10}{:>7}{:>8}",
        "axis", "a1", "a2", "b1", "b2", "cost(11)", "lines", "periods"
    );
    let form = |z: &SecondOrder, p: &SecondOrder| {
        format!(
            "[{:.3}, {:.2}]/[{:.3}, {:.2}]",
            z.zeta, z.omega, p.zeta, p.omega
        )
    };
    let pct = |v: Option<f64>| v.map_or("n/a".to_string(), |v| format!("{:+.2} %", 100.0 * v));
    let abs = |v: Option<f64>| v.map_or("n/a".to_string(), |v| format!("{v:+.4}"));
    for a in &r.axes {
        let k = a.coefficients_x1e3;
        println!(
            "f{:<4}{:>8.3}{:>8.3}{:>8.3}{:>8.3}{:>10.2e}{:>7}{:>8}",
            a.axis,
            k[0],
            k[1],
            k[2],
            k[3],
            a.fit.cost_eq11,
            a.lines.len(),
            a.periods
        );
        println!("     zeros {}", a.zeros.describe());
        println!("     poles {}", a.poles.describe());
        println!(
            "     low-frequency shift a1 − b1 = {:+.1} ms (f^m ahead of f^e if positive)",
            1e3 * a.low_frequency_shift_s
        );
        if let (None, Some(e)) = (&a.mount, &r.endpoint) {
            println!("     endpoint mount {}", e.mount);
        }
        if let Some(m) = &a.mount {
            println!(
                "     emulator mount: ω {:.2} rad/s, ζ {:.3}, zeros {}; identified poles ω {}, \
                 ζ {} ({} the 5 % / 0.02 criterion), zero ω {}",
                m.configured.frequency_rad_s,
                m.configured.damping_ratio,
                m.configured_zeros.describe(),
                pct(m.pole_omega_relative),
                abs(m.pole_zeta_absolute),
                verdict(m.within_criterion),
                pct(m.zero_omega_relative)
            );
        }
        if let (Some(t), Some(e)) = (&a.configured, &a.errors) {
            println!(
                "     configured {}: ω {}, ζ {}; ω̄ {}, ζ̄ {} ({} the 5 % / 0.03 criterion)",
                form(&t.zeros, &t.poles),
                pct(e.pole_omega_relative),
                abs(e.pole_zeta_absolute),
                pct(e.zero_omega_relative),
                abs(e.zero_zeta_absolute),
                verdict(e.within_criterion)
            );
        }
    }
    for p in &r.plots {
        println!("wrote {p}");
    }
}
