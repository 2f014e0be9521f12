//! `cuebench identify`: the oscillation model (OM) of each specific-force axis from a recorded
//! multisine experiment (paper section 4.1): eq. (9) from cross spectra, eq. (10) fitted by
//! minimising eq. (11), reported in Table 2's form, with a Bode plot like Fig. 3.
//!
//! Without `--from-csv` it excites each axis closed loop through the MPMCA (the experiment and
//! the analysis of its record in `cuebench::identify::experiment`), against the in-process emulator
//! (`cuebench::identify::closed_loop`, poles compared with the configured mount modes) or, with
//! `--rsi-listen ADDR` (legacy `--cms ADDR`), against a remote RSI endpoint
//! (`cuebench::identify::remote_session`, mount unknown); with `--from-csv` it reads a recording (format in
//! `cuebench::identify::recording_csv`). All call `models::identification::identify_axis`.

use anyhow::{bail, Context};
use cuebench::identify::ClosedLoopSettings;
use cuebench::identify::{identify_closed_loop, ClosedLoopAxis, MeasuredAlignment};
use cuebench::identify::{identify_remote, EndpointClock, Handshake, RemoteSettings};
use cuebench::identify::{read_recording, AxisRecord, AxisRequest, Recording};
use cuebench::plot::{bode, BodeCurve};
use models::identification::{
    detect_period, identify_axis, BlaLine, CoefficientUncertainty, FitSettings, FitStart,
    IdentificationInput, IdentifiedFactor, IdentifiedOm, LineSelection, LmStatus, OmCoefficients,
    RecordLayout,
};
use models::lti::{log_space, BodePoint};
use models::oscillation::{OscillationAxis, OscillationModel, SecondOrder};
use std::path::{Path, PathBuf};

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

#[derive(serde::Serialize)]
struct Report {
    file: String,
    sample_time_s: f64,
    samples: usize,
    samples_per_period: usize,
    lead_in_samples: usize,
    axes: Vec<AxisReport>,
    plots: Vec<String>,
    /// --cms: the remote endpoint the record came from.
    #[serde(skip_serializing_if = "Option::is_none")]
    endpoint: Option<EndpointReport>,
}

#[derive(serde::Serialize)]
struct EndpointReport {
    address: String,
    handshake: Handshake,
    clock: EndpointClock,
    /// Why there is no `mount` comparison.
    mount: &'static str,
}

const UNKNOWN_MOUNT: &str = "unknown here (remote endpoint): no comparison with a configured \
     mode; --truth FILE compares with a model";

#[derive(serde::Serialize)]
struct AxisReport {
    axis: String,
    /// Eq. (10) coefficients, SI (s, s²).
    coefficients: OmCoefficients,
    /// [a1, a2, b1, b2] × 10³ as Table 2 prints them.
    coefficients_x1e3: [f64; 4],
    /// The fit's own covariance of the coefficients (absent: too few lines or singular).
    uncertainty: Option<CoefficientUncertainty>,
    /// Zeros as the fit resolves them (`kind`: complex_pair [ζ̄, ω̄] as in Table 2, two_real,
    /// one_real when a2 is within 2 sd of 0, none), with standard deviations.
    zeros: IdentifiedFactor,
    /// Poles, classified as the zeros.
    poles: IdentifiedFactor,
    /// H′(0) = a1 − b1 (s): the fit's time shift at low frequency, Ho ≈ 1 + (a1 − b1)s
    /// (positive: f^m leads f^e). Any passive mount gives ≈ 0
    /// (`plant::MountMode::specific_force_response`); Table 2 as corrected has −8.5 ms (x),
    /// +10.0 ms (y), +10.2 ms (z).
    low_frequency_shift_s: f64,
    cost_eq11: f64,
    rms_log_error: f64,
    iterations: usize,
    status: LmStatus,
    start: FitStart,
    periods: usize,
    lines: Vec<BlaLine>,
    configured: Option<OscillationAxis>,
    errors: Option<AxisErrors>,
    /// Closed loop: the emulator's configured mount mode and the identified poles against it
    /// (absent against a remote endpoint).
    #[serde(skip_serializing_if = "Option::is_none")]
    mount: Option<MountComparison>,
    /// Closed loop: how f^m was aligned to the command that produced it.
    #[serde(skip_serializing_if = "Option::is_none")]
    alignment: Option<MeasuredAlignment>,
}

#[derive(serde::Serialize)]
struct MountComparison {
    configured: plant::MountMode,
    /// The configured mount's own f/f^e in eq. (10) form (`plant::MountMode::
    /// specific_force_response`: a single spring and damper, rigid arm).
    configured_coefficients: OmCoefficients,
    /// Its zeros (one real zero at ω/(2ζ)) and poles, classified as the identified ones.
    configured_zeros: IdentifiedFactor,
    configured_poles: IdentifiedFactor,
    pole_omega_relative: Option<f64>,
    pole_zeta_absolute: Option<f64>,
    /// Identified vs configured zero frequency when both are one real zero, or both a pair.
    zero_omega_relative: Option<f64>,
    /// Poles: |Δω|/ω ≤ 5 % and |Δζ| ≤ 0.02 (issue 8's criterion).
    within_criterion: bool,
}

#[derive(serde::Serialize)]
struct AxisErrors {
    /// Identified vs configured OM (`--truth`; closed loop: Table 2 as corrected unless given).
    /// `None` where the identified factor is not a complex pair.
    pole_omega_relative: Option<f64>,
    pole_zeta_absolute: Option<f64>,
    zero_omega_relative: Option<f64>,
    zero_zeta_absolute: Option<f64>,
    /// Poles and zeros both complex pairs with |Δω|/ω ≤ 5 % and |Δζ| ≤ 0.03 (issue 18's
    /// criterion).
    within_criterion: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let Some(path) = args.from_csv.as_deref() else {
        return run_closed_loop(&args);
    };
    if args.cms.is_some() || args.rsi_listen.is_some() {
        bail!("--rsi-listen/--cms and --from-csv exclude each other");
    }
    if args.realtime {
        bail!("--realtime applies to --rsi-listen and --cms only");
    }
    if !(args.line_threshold > 0.0 && args.line_threshold < 1.0) {
        bail!(
            "--line-threshold must lie in (0, 1), got {}",
            args.line_threshold
        );
    }
    let request = match args.axis {
        AxisArg::X => AxisRequest::Only('x'),
        AxisArg::Y => AxisRequest::Only('y'),
        AxisArg::Z => AxisRequest::Only('z'),
        AxisArg::All => AxisRequest::AllPresent,
    };
    let truth = args.truth.as_deref().map(load_truth).transpose()?;
    let recording = read_recording(path, request)?;
    let layout = layout_of(&recording, path, &args)?;

    let mut axes = Vec::new();
    let mut identified = Vec::new();
    for rec in &recording.axes {
        let input = IdentificationInput {
            sample_time_s: recording.sample_time_s,
            reference: &rec.reference,
            expected: &rec.expected,
            measured: &rec.measured,
            layout,
            lines: LineSelection::Detect {
                relative_threshold: args.line_threshold,
            },
            measured_delay_s: args.measured_delay_s.unwrap_or(0.0),
            fit: FitSettings::default(),
        };
        let om = identify_axis(&input)
            .with_context(|| format!("{}: axis {}", path.display(), rec.axis))?;
        let configured = truth.as_ref().map(|t| *axis_of(t, rec.axis));
        axes.push(axis_report(rec, &om, configured));
        identified.push((rec.axis, om, configured));
    }

    let mut plots = Vec::new();
    let mut report = Report {
        file: path.display().to_string(),
        sample_time_s: recording.sample_time_s,
        samples: recording.samples,
        samples_per_period: layout.samples_per_period,
        lead_in_samples: layout.lead_in_samples,
        axes,
        plots: Vec::new(),
        endpoint: None,
    };
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        for (axis, om, configured) in &identified {
            let p = dir.join(format!("bode_{axis}.png"));
            write_bode(&p, *axis, om, configured.as_ref(), None)?;
            plots.push(p.display().to_string());
        }
        report.plots = plots;
        let json_path = dir.join("identify.json");
        std::fs::write(&json_path, serde_json::to_string_pretty(&report)?)
            .with_context(|| format!("writing {}", json_path.display()))?;
    }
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

/// Closed loop: one sum-of-sines session per axis, against the in-process emulator or the
/// remote endpoint of `--cms`.
fn run_closed_loop(args: &Args) -> anyhow::Result<()> {
    let remote = remote_settings(args)?;
    let axes: Vec<char> = match args.axis {
        AxisArg::X => vec!['x'],
        AxisArg::Y => vec!['y'],
        AxisArg::Z => vec!['z'],
        AxisArg::All => vec!['x', 'y', 'z'],
    };
    let settings = ClosedLoopSettings {
        period_s: args.period_s,
        periods: args.periods,
        line_count: args.line_count,
    };
    // Compared with Table 2 as corrected (DESIGN.md §4) unless --truth names another OM.
    let truth = Some(load_truth(args.truth.as_deref().unwrap_or("default"))?);
    let parent = args.out.clone().unwrap_or_else(|| PathBuf::from("runs"));
    // The parent is checked now, before the sessions run.
    std::fs::create_dir_all(&parent)
        .with_context(|| format!("cannot create run folder parent {}", parent.display()))?;
    let started = cuebench::run_folder::utc_timestamp(std::time::SystemTime::now());
    let mut results: Vec<ClosedLoopAxis> = Vec::new();
    for &axis in &axes {
        let step = std::sync::atomic::AtomicU64::new(0);
        let progress = Box::new(move |k: u64, total: u64| {
            let pct = 10 * k / total.max(1);
            if pct > step.load(std::sync::atomic::Ordering::Relaxed) {
                step.store(pct, std::sync::atomic::Ordering::Relaxed);
                eprintln!("  f{axis}: {k}/{total} cycles");
            }
        });
        let r = match &remote {
            None => {
                eprintln!(
                    "identify f{axis}: sum-of-sines session (MPMCA without OM, emulated plant)"
                );
                identify_closed_loop(axis, &settings, progress)?
            }
            Some(remote) => {
                let cycles = cuebench::identify::planned_cycles(axis, &settings, remote)?;
                let clock = match remote.clock {
                    EndpointClock::Lockstep => "lockstep",
                    EndpointClock::RealTime => "real time",
                };
                let emulator = match remote.handshake {
                    Handshake::RsiListen => format!("--sensor {}", remote.address),
                    Handshake::Hello => format!("--listen {}", remote.address),
                };
                eprintln!(
                    "identify f{axis}: sum-of-sines session, MPMCA without OM against the RSI \
                     endpoint at {} ({clock}), {cycles} cycles (a lockstep emulator: cuebench \
                     plant {emulator} --scenario sum-of-sines-f{axis} --cycles {cycles})",
                    remote.address
                );
                identify_remote(axis, &settings, remote, progress)?
            }
        };
        eprintln!(
            "  f{axis}: done in {:.1} s wall, cost(11) {:.2e}",
            r.wall_time_s, r.om.fit.cost
        );
        results.push(r);
    }
    // Created once the sessions succeeded: a failed run leaves no empty folder.
    let folder = cuebench::run_folder::RunFolder::create(&parent, "identify", &started)?;
    let first = &results[0];
    let mut report = Report {
        file: format!(
            "{}, closed loop ({})",
            remote.as_ref().map_or("emulator".to_string(), |r| format!(
                "RSI endpoint {}",
                r.address
            )),
            results
                .iter()
                .map(|r| r.scenario.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        sample_time_s: first.sample_time_s,
        samples: first.samples,
        samples_per_period: first.layout.samples_per_period,
        lead_in_samples: first.layout.lead_in_samples,
        axes: Vec::new(),
        plots: Vec::new(),
        endpoint: remote.as_ref().map(|r| EndpointReport {
            address: r.address.clone(),
            handshake: r.handshake,
            clock: r.clock,
            mount: UNKNOWN_MOUNT,
        }),
    };
    for r in &results {
        let configured = truth.as_ref().map(|t| *axis_of(t, r.axis));
        let rec = AxisRecord {
            axis: r.axis,
            reference: Vec::new(),
            expected: Vec::new(),
            measured: Vec::new(),
        };
        let mut a = axis_report(&rec, &r.om, configured);
        a.mount = r.mount.as_ref().map(|m| mount_comparison(&r.om, m));
        a.alignment = Some(r.alignment);
        report.axes.push(a);
        let p = folder.file(&format!("bode_{}.png", r.axis));
        write_bode(&p, r.axis, &r.om, configured.as_ref(), r.mount.as_ref())?;
        report.plots.push(p.display().to_string());
    }
    let json_path = folder.file("identify.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&report)?)
        .with_context(|| format!("writing {}", json_path.display()))?;
    report.plots.push(json_path.display().to_string());
    if args.json {
        println!(
            "{}",
            cuebench::json_output::to_text(&report, Some(folder.path()))?
        );
    } else {
        print_table(&report);
    }
    Ok(())
}

fn mount_comparison(om: &IdentifiedOm, mount: &plant::MountMode) -> MountComparison {
    let c = mount.specific_force_response();
    let (configured_zeros, configured_poles) = models::identification::classify_fit(&c, None);
    let (dw, dz) = match om.fit.poles().complex_pair() {
        Some((zeta, omega)) => (
            Some(omega / mount.frequency_rad_s - 1.0),
            Some(zeta - mount.damping_ratio),
        ),
        None => (None, None),
    };
    let zero_omega_relative = match (om.fit.zeros(), configured_zeros) {
        (
            IdentifiedFactor::OneReal { omega: a, .. },
            IdentifiedFactor::OneReal { omega: b, .. },
        )
        | (
            IdentifiedFactor::ComplexPair { omega: a, .. },
            IdentifiedFactor::ComplexPair { omega: b, .. },
        ) => Some(a / b - 1.0),
        _ => None,
    };
    MountComparison {
        configured: *mount,
        configured_coefficients: c,
        configured_zeros,
        configured_poles,
        pole_omega_relative: dw,
        pole_zeta_absolute: dz,
        zero_omega_relative,
        within_criterion: matches!((dw, dz), (Some(w), Some(z)) if w.abs() <= 0.05 && z.abs() <= 0.02),
    }
}

/// Identified vs configured OM; zero and pole errors only where the identified factor is a
/// complex pair (Table 2's form).
fn om_errors(om: &IdentifiedOm, t: &OscillationAxis) -> AxisErrors {
    let pair = |f: IdentifiedFactor, want: &SecondOrder| {
        f.complex_pair()
            .map(|(zeta, omega)| (omega / want.omega - 1.0, zeta - want.zeta))
    };
    let p = pair(om.fit.poles(), &t.poles);
    let z = pair(om.fit.zeros(), &t.zeros);
    let ok =
        |e: Option<(f64, f64)>| matches!(e, Some((w, d)) if w.abs() <= 0.05 && d.abs() <= 0.03);
    AxisErrors {
        pole_omega_relative: p.map(|e| e.0),
        pole_zeta_absolute: p.map(|e| e.1),
        zero_omega_relative: z.map(|e| e.0),
        zero_zeta_absolute: z.map(|e| e.1),
        within_criterion: ok(p) && ok(z),
    }
}

fn layout_of(recording: &Recording, path: &Path, args: &Args) -> anyhow::Result<RecordLayout> {
    let first = &recording.axes[0];
    let samples_per_period = match args.period_samples {
        Some(n) => n,
        None => detect_period(&first.reference, 1e-4).with_context(|| {
            format!(
                "{}: axis {}: the reference f̂ does not repeat (no two whole periods found); \
                 give --period-samples",
                path.display(),
                first.axis
            )
        })?,
    };
    Ok(RecordLayout {
        samples_per_period,
        lead_in_samples: args.lead_in_samples.unwrap_or(samples_per_period),
    })
}

fn load_truth(spec: &str) -> anyhow::Result<OscillationModel> {
    if spec == "default" {
        return Ok(OscillationModel::default());
    }
    let text = std::fs::read_to_string(spec).with_context(|| format!("reading --truth {spec}"))?;
    if spec.ends_with(".json") {
        serde_json::from_str(&text).with_context(|| format!("{spec}: not an OscillationModel"))
    } else {
        toml::from_str(&text).with_context(|| format!("{spec}: not an OscillationModel"))
    }
}

fn axis_of(model: &OscillationModel, axis: char) -> &OscillationAxis {
    match axis {
        'x' => &model.x,
        'y' => &model.y,
        _ => &model.z,
    }
}

fn axis_report(
    rec: &AxisRecord,
    om: &IdentifiedOm,
    configured: Option<OscillationAxis>,
) -> AxisReport {
    let c = om.fit.coefficients;
    AxisReport {
        axis: rec.axis.to_string(),
        coefficients: c,
        coefficients_x1e3: [c.a1 * 1e3, c.a2 * 1e3, c.b1 * 1e3, c.b2 * 1e3],
        uncertainty: om.fit.uncertainty,
        zeros: om.fit.zeros(),
        poles: om.fit.poles(),
        low_frequency_shift_s: c.a1 - c.b1,
        cost_eq11: om.fit.cost,
        rms_log_error: om.fit.rms_log_error,
        iterations: om.fit.iterations,
        status: om.fit.status,
        start: om.fit.start,
        periods: om.estimate.periods,
        lines: om.estimate.lines.clone(),
        configured,
        mount: None,
        alignment: None,
        errors: configured.map(|t| om_errors(om, &t)),
    }
}

fn print_table(r: &Report) {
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
            a.cost_eq11,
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
                if m.within_criterion {
                    "within"
                } else {
                    "outside"
                },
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
                if e.within_criterion {
                    "within"
                } else {
                    "outside"
                }
            );
        }
    }
    for p in &r.plots {
        println!("wrote {p}");
    }
}

/// Fig. 3: H̃o at the lines (markers) and the fitted Ho (line), plus the configured OM
/// (`--truth`; closed loop: Table 2 as corrected by default) and, against the emulator, its
/// configured mount's own response.
fn write_bode(
    path: &Path,
    axis: char,
    om: &IdentifiedOm,
    configured: Option<&OscillationAxis>,
    mount: Option<&plant::MountMode>,
) -> anyhow::Result<()> {
    let fit = om.fit.coefficients;
    let dense = log_space(0.1, 100.0, 300);
    let mut curves = vec![BodeCurve::new(
        "fit Ho, eq. (10)",
        models::lti::bode(&|w| fit.frequency_response(w), &dense),
    )];
    if let Some(t) = configured {
        let c = OmCoefficients::from_axis(t);
        let label = if *t == *axis_of(&OscillationModel::default(), axis) {
            "Table 2 (corrected)"
        } else {
            "configured OM"
        };
        curves.push(BodeCurve::new(
            label,
            models::lti::bode(&|w| c.frequency_response(w), &dense),
        ));
    }
    if let Some(m) = mount {
        let c = m.specific_force_response();
        curves.push(BodeCurve::new(
            "emulator mount (configured)",
            models::lti::bode(&|w| c.frequency_response(w), &dense),
        ));
    }
    // Measured phases placed on the same branch as the fit at each line.
    let omegas: Vec<f64> = om.estimate.lines.iter().map(|l| l.omega_rad_s).collect();
    let fit_at_lines = models::lti::bode(&|w| fit.frequency_response(w), &omegas);
    let measured: Vec<BodePoint> = om
        .estimate
        .lines
        .iter()
        .zip(&fit_at_lines)
        .map(|(l, f)| {
            let h = l.response();
            let phase = h.arg().to_degrees();
            BodePoint {
                omega: l.omega_rad_s,
                magnitude: h.norm(),
                phase_deg: phase + 360.0 * ((f.phase_deg - phase) / 360.0).round(),
            }
        })
        .collect();
    bode(
        path,
        &format!("Oscillation model f{axis}: estimate eq. (9) and fit eq. (10)"),
        &curves,
        &[BodeCurve::new("H̃o, eq. (9)", measured)],
    )
}
