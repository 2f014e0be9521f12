//! `cuebench bench mpc`: the MPMCA's cycle time at the paper configuration, closed with an ideal
//! plant (the next measured state is the set-point), on a synthetic reference (sum of sines and
//! doublets on every channel, predicted perfectly) or on a scenario's vehicle (its reference and
//! its own prediction, e.g. the recorded hover with PMP). Prints p50/p99/max per cycle, QP iterations
//! and statuses, and Clarabel on a subsample of the same QPs (time ratio and agreement).

use std::collections::BTreeMap;
use std::io::Write;
use std::time::Duration;

use controller::config::TerminalConstraint;
use controller::dims::{AxisVector, OutputVector, N_AXES};
use controller::qp::QpSolution;
use controller::riccati::{factor_flops_per_stage, HessianShift, Riccati};
use controller::{
    AdmmSettings, AdmmSolver, AlmSettings, AlmSolver, ClarabelSolver, Clock, CycleInput, MpcConfig,
    Mpmca, QpSolver, StandInModel,
};
use cuebench::scenario::resolve;
use cuebench::vehicle::Vehicle;
use serde::Serialize;

#[derive(clap::Args)]
pub struct Args {
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// Horizon steps N (12 ms each).
    #[arg(long, default_value_t = 409)]
    pub n: usize,
    /// Control cycles to run.
    #[arg(long, default_value_t = 5000)]
    pub cycles: usize,
    /// Solve every this many cycles' QP with Clarabel too (0: never).
    #[arg(long, default_value_t = 500)]
    pub clarabel_every: usize,
    /// Time budget of one control step (ms): the solve gets what the linearisation and the QP
    /// build leave, less a reserve for the rest of the step.
    #[arg(long, default_value_t = 10.0)]
    pub budget_ms: f64,
    /// Reference: `synthetic` (sum of sines and doublets, predicted perfectly) or a scenario
    /// name or file whose vehicle drives the bench (reference and prediction as the scenario
    /// makes them; `hover-recorded` is the paper's hover). Only the vehicle part of a scenario
    /// is used: the controller keeps the paper configuration below.
    #[arg(long, default_value = "synthetic")]
    pub reference: String,
    /// Synthetic reference amplitude scale (1: moderate cues, a few m/s² and tenths of rad/s).
    #[arg(long, default_value_t = 1.0)]
    pub amplitude: f64,
    /// Terminal constraint: `free` (the default, as in the paper) or `rest` (q̇_N = 0).
    #[arg(long, default_value = "free")]
    pub terminal: String,
    /// ALM initial penalty scale (default: the solver's).
    #[arg(long)]
    pub penalty: Option<f64>,
    /// ALM tolerance on the primal residual (constraint units; default: the solver's).
    #[arg(long)]
    pub eps_abs: Option<f64>,
    /// Real-time solver: `alm` (augmented Lagrangian, semismooth Newton on Riccati) or `admm`.
    #[arg(long, default_value = "alm")]
    pub solver: String,
    /// Iteration limit per cycle (ALM: Newton steps; ADMM: iterations; default: the solver's).
    #[arg(long)]
    pub max_iterations: Option<usize>,
    /// ADMM initial penalty ρ.
    #[arg(long, default_value_t = AdmmSettings::default().rho)]
    pub rho: f64,
    /// ADMM relative tolerance.
    #[arg(long, default_value_t = AdmmSettings::default().eps_rel)]
    pub eps_rel: f64,
    /// Output model: `cms` (the URDF kinematics, models::cms) or `stand-in` (analytic).
    #[arg(long, default_value = "cms")]
    pub model: String,
    /// ADMM constraint screening fraction (≥ 1: no screening).
    #[arg(long, default_value_t = AdmmSettings::default().screen_fraction)]
    pub screen_fraction: f64,
    /// Failed cycles in a row during which the shifted previous plan is followed before the
    /// controller brakes (default: the controller's).
    #[arg(long)]
    pub cycles_before_braking: Option<usize>,
    /// On a time-budget overrun apply the unfinished iterate (safety-filtered) instead of the
    /// shifted plan (`[controller.mpmca.fallback] apply_iterate`).
    #[arg(long)]
    pub apply_iterate: bool,
    /// Jerk-limited braking plan reaching full braking in this time (s; 0: unramped;
    /// `[controller.mpmca.fallback] braking_ramp`).
    #[arg(long = "braking-ramp-s", alias = "braking-ramp")]
    pub braking_ramp: Option<f64>,
    /// Weight of the real-time iteration's linearisation damping (0: undamped; default: the
    /// controller's, `controller::rti::DEFAULT_LINEARISATION_DAMPING`).
    #[arg(long)]
    pub rti_damping: Option<f64>,
    /// Also write one CSV row per cycle (time, iterations, factorisations, status, source,
    /// primal residual).
    #[arg(long)]
    pub series: Option<std::path::PathBuf>,
}

/// Wall clock for the controller's time budget (the controller never reads a clock itself).
/// Synthetic reference ŷ(t): rest value plus three sines and a doublet per channel.
fn reference(t: f64, amplitude: f64) -> OutputVector {
    let rest = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];
    let amp = [0.6, 0.8, 0.5, 0.08, 0.08, 0.1];
    OutputVector::from_fn(|j, _| {
        let jf = j as f64;
        let sines =
            (0.7 * t + jf).sin() + 0.5 * (1.9 * t + 2.0 * jf).sin() + 0.25 * (4.3 * t).sin();
        let period = 8.0 + jf;
        let tau = t % period;
        let doublet = if tau < 1.0 {
            1.0
        } else if tau < 2.0 {
            -1.0
        } else {
            0.0
        };
        rest[j] + amplitude * amp[j] * (0.5 * sines + doublet)
    })
}

/// Where the bench's reference and prediction come from.
enum ReferenceSource {
    Synthetic { amplitude: f64 },
    Vehicle(Box<Vehicle>),
}

impl ReferenceSource {
    /// The synthetic reference, or the vehicle of scenario `name`.
    fn new(name: &str, amplitude: f64) -> anyhow::Result<Self> {
        if name == "synthetic" {
            return Ok(Self::Synthetic { amplitude });
        }
        let context = |e: &dyn std::fmt::Display| anyhow::anyhow!("--reference {name}: {e}");
        let scenario = resolve(name).map_err(|e| context(&e))?;
        let vehicle = Vehicle::from_scenario(&scenario).map_err(|e| context(&e))?;
        Ok(Self::Vehicle(Box::new(vehicle)))
    }

    /// The reference prediction of cycle `cycle` (sample 0: the reference now), `prediction`
    /// holding the controller's horizon at its cycle time `dt`; a scenario whose prediction
    /// has another spacing or too few rows is an error (`name` is the scenario's).
    fn fill(
        &mut self,
        name: &str,
        cycle: usize,
        dt: f64,
        prediction: &mut [OutputVector],
    ) -> anyhow::Result<()> {
        match self {
            Self::Synthetic { amplitude } => {
                let t = cycle as f64 * dt;
                for (k, p) in prediction.iter_mut().enumerate() {
                    *p = reference(t + k as f64 * dt, *amplitude);
                }
            }
            Self::Vehicle(v) => {
                let frame = v.next_cycle();
                let n = prediction.len();
                if (frame.prediction_dt - dt).abs() > 1e-12 || frame.prediction.len() < n {
                    anyhow::bail!(
                        "--reference {name}: the scenario predicts {} rows {} s apart; the \
                         bench needs {n} rows {dt} s apart (the controller's horizon and cycle)",
                        frame.prediction.len(),
                        frame.prediction_dt
                    );
                }
                for (p, row) in prediction.iter_mut().zip(&frame.prediction) {
                    *p = OutputVector::from(*row);
                }
                prediction[0] = OutputVector::from(frame.reference);
            }
        }
        Ok(())
    }
}

#[derive(Serialize)]
struct Percentiles {
    p50_ms: f64,
    p99_ms: f64,
    max_ms: f64,
}

/// p50, p99 and max in ms of durations `v` in s (`metrics::percentiles`, numpy's interpolated
/// percentile; NaN when there are none).
fn percentiles(v: &[f64]) -> Percentiles {
    let p = cuebench::metrics::percentiles(v);
    let ms =
        |f: fn(&cuebench::metrics::Percentiles) -> f64| p.as_ref().map_or(f64::NAN, |p| f(p) * 1e3);
    Percentiles {
        p50_ms: ms(|p| p.p50),
        p99_ms: ms(|p| p.p99),
        max_ms: ms(|p| p.max),
    }
}

#[derive(Serialize)]
struct Summary {
    riccati_factorisation: Percentiles,
    /// Floating-point operations of one factorisation (counted from its loops, see
    /// `riccati::factor_flops_per_stage`) over its median time: the distance to the machine's
    /// limit.
    riccati_factorisation_mflop: f64,
    riccati_factorisation_gflops_at_p50: f64,
    horizon_steps: usize,
    reference: String,
    cycles: usize,
    solver: &'static str,
    cycle_time: Percentiles,
    solve_time: Percentiles,
    iterations_p50: usize,
    iterations_p99: usize,
    iterations_max: usize,
    factorisations_p50: usize,
    factorisations_p99: usize,
    factorisations_max: usize,
    factorisations_mean: f64,
    /// Low-rank correction columns (homogeneous Riccati solves) per cycle.
    correction_columns_p50: usize,
    correction_columns_p99: usize,
    correction_columns_max: usize,
    correction_columns_mean: f64,
    statuses: BTreeMap<String, usize>,
    sources: BTreeMap<String, usize>,
    filtered_setpoints: usize,
    /// Largest set-point jerk |a_k − a_{k−1}|/dt over the axes (m/s³, rad/s³; rail and
    /// cabin included), over all cycles and over the cycles that applied a braking plan.
    setpoint_jerk_max: f64,
    setpoint_jerk_max_braking: f64,
    tracking_rms_om: [f64; 6],
    clarabel_qps: usize,
    clarabel_statuses: BTreeMap<String, usize>,
    clarabel_time: Option<Percentiles>,
    clarabel_iterations_p50: Option<usize>,
    clarabel_over_structured_median_ratio: Option<f64>,
    structured_vs_clarabel_input_relative_error_max: Option<f64>,
    /// Of `clarabel_qps`, those the real-time solver converged on (the only ones compared).
    clarabel_qps_compared: usize,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    // The series buffers hold one value per cycle: at most a 24 h session of 12 ms cycles.
    cuebench::scenario::limits::check_cycles(args.cycles as u64, 0.012)
        .map_err(|m| anyhow::anyhow!("--cycles {m}"))?;
    if let Some(e) = args.eps_abs {
        if !(e.is_finite() && e > 0.0) {
            anyhow::bail!("--eps-abs must be a positive tolerance, got {e}");
        }
    }
    let terminal_constraint = match args.terminal.as_str() {
        "rest" => TerminalConstraint::Rest,
        "free" => TerminalConstraint::Free,
        other => anyhow::bail!("--terminal: expected `rest` or `free`, got `{other}`"),
    };
    let mut config = MpcConfig {
        horizon_steps: args.n,
        terminal_constraint,
        ..MpcConfig::default()
    };
    if let Some(c) = args.cycles_before_braking {
        config.fallback.cycles_before_braking = c;
    }
    config.fallback.apply_iterate |= args.apply_iterate;
    if let Some(r) = args.braking_ramp {
        config.fallback.braking_ramp = r;
    }
    config.validate()?;
    let neutral = AxisVector::from_column_slice(&config.neutral[..N_AXES]);
    match args.model.as_str() {
        "cms" => run_with(args, config, models::cms::Cms::default_fixture(), neutral),
        "stand-in" => run_with(args, config, StandInModel::new(neutral), neutral),
        other => anyhow::bail!("--model: expected `cms` or `stand-in`, got `{other}`"),
    }
}

fn run_with<M: controller::OutputModel>(
    args: Args,
    config: MpcConfig,
    model: M,
    neutral: AxisVector,
) -> anyhow::Result<()> {
    let n = args.n;
    let dt = config.cycle_time;
    let solver: Box<dyn QpSolver + Send> = match args.solver.as_str() {
        "alm" => {
            let d = AlmSettings::default();
            Box::new(AlmSolver::new(
                AlmSettings {
                    max_iterations: args.max_iterations.unwrap_or(d.max_iterations),
                    penalty: args.penalty.unwrap_or(d.penalty),
                    eps_abs: args.eps_abs.unwrap_or(d.eps_abs),
                    ..d
                },
                n,
            ))
        }
        "admm" => {
            let d = AdmmSettings::default();
            Box::new(AdmmSolver::new(
                AdmmSettings {
                    max_iterations: args.max_iterations.unwrap_or(d.max_iterations),
                    rho: args.rho,
                    eps_rel: args.eps_rel,
                    screen_fraction: args.screen_fraction,
                    ..d
                },
                n,
            ))
        }
        other => anyhow::bail!("--solver: expected `alm` or `admm`, got `{other}`"),
    };
    let solver_name = solver.name();
    let mut series = match &args.series {
        Some(path) => {
            let file = std::fs::File::create(path)
                .map_err(|e| anyhow::anyhow!("--series {}: {e}", path.display()))?;
            let mut w = std::io::BufWriter::new(file);
            writeln!(
                w,
                "cycle,cycle_time_ms,solve_time_ms,iterations,factorisations,status,source,primal_residual,correction_columns"
            )?;
            Some(w)
        }
        None => None,
    };
    let mut mpmca = Mpmca::new(config, model, solver, neutral)?;
    if let Some(d) = args.rti_damping {
        mpmca.set_linearisation_damping(d)?;
    }
    let clock = cuebench::nodes::cueing_client::InstantClock::started_now();
    let budget = Some(Duration::from_secs_f64(args.budget_ms * 1e-3));
    let mut prediction = vec![OutputVector::zeros(); n];
    let (mut q, mut v) = (neutral, AxisVector::zeros());
    let mut cycle_times = Vec::with_capacity(args.cycles);
    let mut solve_times = Vec::with_capacity(args.cycles);
    let mut iterations = Vec::with_capacity(args.cycles);
    let mut factorisations = Vec::with_capacity(args.cycles);
    let mut columns = Vec::with_capacity(args.cycles);
    let mut statuses = BTreeMap::new();
    let mut sources = BTreeMap::new();
    let mut filtered = 0;
    let (mut jerk_max, mut jerk_max_braking) = (0.0_f64, 0.0_f64);
    let mut a_prev = AxisVector::zeros();
    let mut err2 = [0.0; 6];
    let mut clarabel_times = Vec::new();
    let mut clarabel_iterations = Vec::new();
    let mut clarabel_statuses = BTreeMap::new();
    let mut rel_err_max: f64 = 0.0;
    // QPs compared (only those the real-time solver converged on).
    let mut compared = 0;
    let mut clarabel = ClarabelSolver::default();
    let mut source = ReferenceSource::new(&args.reference, args.amplitude)?;
    for cycle in 0..args.cycles {
        source.fill(&args.reference, cycle, dt, &mut prediction)?;
        let input = CycleInput {
            position: q,
            velocity: v,
            reference: prediction[0],
            reference_prediction: &prediction,
        };
        let out = mpmca.step(&input, &clock, budget)?;
        cycle_times.push(out.cycle_time.as_secs_f64());
        solve_times.push(out.report.solve_time.as_secs_f64());
        iterations.push(out.report.iterations);
        factorisations.push(out.report.factorisations);
        columns.push(out.report.correction_columns);
        *statuses
            .entry(out.report.status.name().to_string())
            .or_insert(0) += 1;
        *sources.entry(out.source.name().to_string()).or_insert(0) += 1;
        filtered += usize::from(out.filtered_axes > 0);
        let a = AxisVector::from(out.setpoint.acceleration);
        let jerk = (a - a_prev).amax() / dt;
        a_prev = a;
        jerk_max = jerk_max.max(jerk);
        if out.source == controller::PlanSource::Braking {
            jerk_max_braking = jerk_max_braking.max(jerk);
        }
        if let Some(w) = &mut series {
            writeln!(
                w,
                "{cycle},{:.4},{:.4},{},{},{},{},{:e},{}",
                out.cycle_time.as_secs_f64() * 1e3,
                out.report.solve_time.as_secs_f64() * 1e3,
                out.report.iterations,
                out.report.factorisations,
                out.report.status.name(),
                out.source.name(),
                out.report.primal_residual,
                out.report.correction_columns
            )?;
        }
        for (j, e) in err2.iter_mut().enumerate() {
            *e += (out.output_expected_om[0][j] - prediction[0][j]).powi(2);
        }
        q = AxisVector::from(out.setpoint.position);
        v = AxisVector::from(out.setpoint.velocity);
        let solved = out.source == controller::PlanSource::Solved;
        if args.clarabel_every > 0 && cycle % args.clarabel_every == 0 {
            let qp = mpmca.last_qp().clone();
            let mut sol = QpSolution::zeros(n);
            let rep = clarabel.solve(&qp, &mut sol, &clock, None);
            *clarabel_statuses
                .entry(rep.status.name().to_string())
                .or_insert(0) += 1;
            clarabel_times.push(rep.solve_time.as_secs_f64());
            clarabel_iterations.push(rep.iterations);
            // Agreement of the real-time (loose-tolerance) solution, inputs from stage 1 on
            // (stage 0 went through the safety filter).
            if !solved {
                continue;
            }
            let plan = mpmca.plan();
            let (mut d, mut s) = (0.0, 0.0);
            for k in 1..n {
                d += (plan.u[k] - sol.u[k]).norm_squared();
                s += sol.u[k].norm_squared();
            }
            rel_err_max = rel_err_max.max((d / s.max(1e-300)).sqrt());
            compared += 1;
        }
    }
    if let Some(mut w) = series {
        w.flush()?;
    }
    let solve_median = percentiles(&solve_times).p50_ms;
    // One structured Riccati factorisation of the last QP, repeated (the per-QP fixed cost).
    let mut factor_times = Vec::new();
    {
        let qp = mpmca.last_qp();
        let mut riccati = Riccati::new(n);
        let shift = HessianShift::zeros(n);
        for _ in 0..20 {
            let t0 = clock.now();
            riccati
                .factor(qp, &shift)
                .map_err(|e| anyhow::anyhow!("{e}"))?;
            factor_times.push((clock.now() - t0).as_secs_f64());
        }
    }
    iterations.sort_unstable();
    factorisations.sort_unstable();
    columns.sort_unstable();
    let mean = |v: &[usize]| v.iter().sum::<usize>() as f64 / v.len() as f64;
    let factorisation = percentiles(&factor_times);
    let factor_flops = (factor_flops_per_stage() * n) as f64;
    let tracking_rms_om = err2.map(|e| (e / args.cycles as f64).sqrt());
    let clarabel_qps = clarabel_times.len();
    let clarabel_time = (clarabel_qps > 0).then(|| percentiles(&clarabel_times));
    clarabel_iterations.sort_unstable();
    let summary = Summary {
        riccati_factorisation_mflop: factor_flops * 1e-6,
        riccati_factorisation_gflops_at_p50: factor_flops / (factorisation.p50_ms * 1e6),
        riccati_factorisation: factorisation,
        horizon_steps: n,
        reference: args.reference.clone(),
        cycles: args.cycles,
        solver: solver_name,
        cycle_time: percentiles(&cycle_times),
        solve_time: percentiles(&solve_times),
        iterations_p50: iterations[iterations.len() / 2],
        iterations_p99: iterations[(iterations.len() - 1) * 99 / 100],
        iterations_max: *iterations.last().unwrap_or(&0),
        factorisations_p50: factorisations[factorisations.len() / 2],
        factorisations_p99: factorisations[(factorisations.len() - 1) * 99 / 100],
        factorisations_max: *factorisations.last().unwrap_or(&0),
        factorisations_mean: mean(&factorisations),
        correction_columns_p50: columns[columns.len() / 2],
        correction_columns_p99: columns[(columns.len() - 1) * 99 / 100],
        correction_columns_max: *columns.last().unwrap_or(&0),
        correction_columns_mean: mean(&columns),
        statuses,
        sources,
        filtered_setpoints: filtered,
        setpoint_jerk_max: jerk_max,
        setpoint_jerk_max_braking: jerk_max_braking,
        tracking_rms_om,
        clarabel_qps,
        clarabel_statuses,
        clarabel_iterations_p50: clarabel_iterations.get(clarabel_qps / 2).copied(),
        clarabel_over_structured_median_ratio: clarabel_time
            .as_ref()
            .map(|c| c.p50_ms / solve_median),
        clarabel_time,
        structured_vs_clarabel_input_relative_error_max: (compared > 0).then_some(rel_err_max),
        clarabel_qps_compared: compared,
    };
    if args.json {
        println!("{}", cuebench::json_output::to_text(&summary, None)?);
    } else {
        let p = |x: &Percentiles| {
            format!(
                "p50 {:.3} ms  p99 {:.3} ms  max {:.3} ms",
                x.p50_ms, x.p99_ms, x.max_ms
            )
        };
        println!(
            "MPMCA bench: N = {n}, {} cycles, reference {}, solver {}",
            args.cycles, summary.reference, summary.solver
        );
        println!("  cycle time  {}", p(&summary.cycle_time));
        println!("  solve time  {}", p(&summary.solve_time));
        println!(
            "  iterations  p50 {}  p99 {}  max {}   factorisations p50 {}  p99 {}  max {}",
            summary.iterations_p50,
            summary.iterations_p99,
            summary.iterations_max,
            summary.factorisations_p50,
            summary.factorisations_p99,
            summary.factorisations_max
        );
        println!(
            "  work per cycle: factorisations mean {:.2}, correction columns mean {:.1}  p50 {}  \
             p99 {}  max {}",
            summary.factorisations_mean,
            summary.correction_columns_mean,
            summary.correction_columns_p50,
            summary.correction_columns_p99,
            summary.correction_columns_max
        );
        println!(
            "  one Riccati factorisation (N = {n}) {}  ({:.2} MFLOP: {:.2} GFLOP/s at p50)",
            p(&summary.riccati_factorisation),
            summary.riccati_factorisation_mflop,
            summary.riccati_factorisation_gflops_at_p50
        );
        println!("  statuses    {:?}", summary.statuses);
        println!("  sources     {:?}", summary.sources);
        println!("  filtered set-points {}", summary.filtered_setpoints);
        println!(
            "  set-point jerk max {:.1} (braking cycles {:.1}) per s³",
            summary.setpoint_jerk_max, summary.setpoint_jerk_max_braking
        );
        println!(
            "  tracking rms (y_o - ŷ) {:?}",
            summary.tracking_rms_om.map(|e| (e * 1e4).round() / 1e4)
        );
        if let Some(c) = &summary.clarabel_time {
            println!(
                "  clarabel    {} on {} QPs ({:?}), iterations p50 {:?}",
                p(c),
                clarabel_qps,
                summary.clarabel_statuses,
                summary.clarabel_iterations_p50
            );
            println!(
                "  clarabel / structured median solve time: {:.1}",
                summary
                    .clarabel_over_structured_median_ratio
                    .unwrap_or(f64::NAN)
            );
            match summary.structured_vs_clarabel_input_relative_error_max {
                Some(e) => println!(
                    "  max relative input difference (real-time tolerance vs Clarabel): {e:.2e} \
                     on the {compared} QPs the real-time solver converged on"
                ),
                None => println!(
                    "  max relative input difference: none compared (the real-time solver \
                     converged on none of these QPs)"
                ),
            }
        }
    }
    Ok(())
}
