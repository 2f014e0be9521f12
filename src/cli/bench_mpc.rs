//! `cuebench bench mpc`: parses the arguments into a [`MpcBench`], runs it
//! (`cuebench::bench::mpc`, where the loop, the clock and the figures live) and prints the
//! summary: p50/p99/max per cycle, the work per cycle, statuses, the factorisation-time gauge
//! and Clarabel on a subsample of the same QPs.

use std::time::Duration;

use controller::config::TerminalConstraint;
use controller::{AdmmSettings, AlmSettings, MpcConfig, SolverKind, SolverSettings};
use cuebench::bench::{run_mpc_bench, MpcBench, MpcBenchModel, TimePercentilesMs};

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
    /// Synthetic reference fade-in (s): the cues rise from rest as a raised cosine over this
    /// time, so the reference starts where the controller was warmed up (0: the full
    /// reference from cycle 0, a step away from rest).
    #[arg(
        long,
        allow_negative_numbers = true,
        default_value_t = cuebench::bench::mpc_reference::DEFAULT_FADE_IN_S
    )]
    pub fade_in_s: f64,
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
    pub solver: SolverKind,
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
    /// On a time-budget overrun apply the unfinished iterate (safety-filtered; `true`) or the
    /// shifted plan (`false`) (`[controller.mpmca.fallback] apply_iterate`; default: the
    /// controller's).
    #[arg(long, value_name = "BOOL")]
    pub apply_iterate: Option<bool>,
    /// Jerk-limited braking plan reaching full braking in this time (s; 0: unramped;
    /// `[controller.mpmca.fallback] braking_ramp`; default: the controller's).
    #[arg(long = "braking-ramp-s", alias = "braking-ramp")]
    pub braking_ramp: Option<f64>,
    /// Weight of the real-time iteration's linearisation damping (0: undamped; default: the
    /// controller's, `controller::rti::DEFAULT_LINEARISATION_DAMPING`).
    #[arg(long)]
    pub rti_damping: Option<f64>,
    /// Start the first budgeted solve from the cold plan instead of warming the controller up
    /// at rest first, as a real-time session does (`Mpmca::warm_up`).
    #[arg(long)]
    pub cold_start: bool,
    /// Also write one CSV row per cycle (time, iterations, factorisations, status, source,
    /// primal residual).
    #[arg(long)]
    pub series: Option<std::path::PathBuf>,
}

/// The solver settings the flags give: the solver's defaults with the flags that apply to it.
fn solver_settings(args: &Args) -> SolverSettings {
    match args.solver {
        SolverKind::Alm => {
            let d = AlmSettings::default();
            SolverSettings::Alm(AlmSettings {
                max_iterations: args.max_iterations.unwrap_or(d.max_iterations),
                penalty: args.penalty.unwrap_or(d.penalty),
                eps_abs: args.eps_abs.unwrap_or(d.eps_abs),
                ..d
            })
        }
        SolverKind::Admm => {
            let d = AdmmSettings::default();
            SolverSettings::Admm(AdmmSettings {
                max_iterations: args.max_iterations.unwrap_or(d.max_iterations),
                rho: args.rho,
                eps_rel: args.eps_rel,
                screen_fraction: args.screen_fraction,
                ..d
            })
        }
    }
}

/// A per-cycle count percentile (interpolated, so possibly fractional) to two decimals.
fn count(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let terminal_constraint = match args.terminal.as_str() {
        "rest" => TerminalConstraint::Rest,
        "free" => TerminalConstraint::Free,
        other => anyhow::bail!("--terminal: expected `rest` or `free`, got `{other}`"),
    };
    let model = match args.model.as_str() {
        "cms" => MpcBenchModel::Cms,
        "stand-in" => MpcBenchModel::StandIn,
        other => anyhow::bail!("--model: expected `cms` or `stand-in`, got `{other}`"),
    };
    if !(args.budget_ms.is_finite() && args.budget_ms > 0.0) {
        anyhow::bail!(
            "--budget-ms must be a positive time, got {}",
            args.budget_ms
        );
    }
    if !(args.fade_in_s.is_finite() && args.fade_in_s >= 0.0) {
        anyhow::bail!(
            "--fade-in-s must be a time of at least 0 s, got {}",
            args.fade_in_s
        );
    }
    let mut config = MpcConfig {
        horizon_steps: args.n,
        terminal_constraint,
        ..MpcConfig::default()
    };
    if let Some(c) = args.cycles_before_braking {
        config.fallback.cycles_before_braking = c;
    }
    if let Some(a) = args.apply_iterate {
        config.fallback.apply_iterate = a;
    }
    if let Some(r) = args.braking_ramp {
        config.fallback.braking_ramp = r;
    }
    let bench = MpcBench {
        config,
        solver: solver_settings(&args),
        model,
        cycles: args.cycles,
        clarabel_every: args.clarabel_every,
        budget: Duration::from_secs_f64(args.budget_ms * 1e-3),
        reference: args.reference.clone(),
        amplitude: args.amplitude,
        fade_in_s: args.fade_in_s,
        rti_damping: args.rti_damping,
        warm_up: !args.cold_start,
    };
    let summary = match &args.series {
        Some(path) => {
            let file = std::fs::File::create(path)
                .map_err(|e| anyhow::anyhow!("--series {}: {e}", path.display()))?;
            let mut w = std::io::BufWriter::new(file);
            run_mpc_bench(&bench, Some(&mut w))?
        }
        None => run_mpc_bench(&bench, None)?,
    };
    let n = summary.horizon_steps;
    let clarabel_qps = summary.clarabel_qps;
    let compared = summary.clarabel_qps_compared;
    if args.json {
        println!("{}", cuebench::json_output::to_text(&summary, None)?);
    } else {
        let p = |x: &TimePercentilesMs| {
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
            count(summary.iterations_p50),
            count(summary.iterations_p99),
            count(summary.iterations_max),
            count(summary.factorisations_p50),
            count(summary.factorisations_p99),
            count(summary.factorisations_max)
        );
        println!(
            "  work per cycle: factorisations mean {:.2}, correction columns mean {:.1}  p50 {}  \
             p99 {}  max {}",
            summary.factorisations_mean,
            summary.correction_columns_mean,
            count(summary.correction_columns_p50),
            count(summary.correction_columns_p99),
            count(summary.correction_columns_max)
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
