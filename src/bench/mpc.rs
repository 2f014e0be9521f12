//! The MPMCA's cycle-time benchmark (`cuebench bench mpc`): the controller at a given
//! configuration, closed with an ideal plant (the next measured state is the set-point), on a
//! [`ReferenceSource`], timed by the one wall clock with a step budget. Summarises cycle and
//! solve times (p50/p99/max, `metrics::percentiles`), the work per cycle (iterations,
//! factorisations, correction columns), statuses and plan sources, set-point jerk, tracking,
//! the factorisation-time gauge (one Riccati factorisation of the last QP, its FLOP count and
//! GFLOP/s) and Clarabel on a subsample of the same QPs (time ratio and agreement).

use std::collections::BTreeMap;
use std::io::Write;
use std::time::Duration;

use controller::dims::{AxisVector, OutputVector, N_AXES};
use controller::qp::QpSolution;
use controller::riccati::{factor_flops_per_stage, HessianShift, Riccati};
use controller::{
    ClarabelSolver, Clock, CycleInput, MpcConfig, Mpmca, OutputModel, PlanSource, QpSolver,
    SolverSettings, StandInModel,
};
use serde::Serialize;

use super::mpc_reference::ReferenceSource;
use crate::metrics::percentiles;
use crate::nodes::cueing_client::{InstantClock, REST_REFERENCE, WARM_UP_SOLVES};

/// The output model the benchmarked MPMCA linearises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MpcBenchModel {
    /// The URDF kinematics (`models::cms`), as sessions use.
    Cms,
    /// The analytic stand-in (`controller::StandInModel`).
    StandIn,
}

/// What one bench run does.
#[derive(Clone, Debug)]
pub struct MpcBench {
    /// The MPC problem (horizon, weights, limits, fallback; validated by [`run_mpc_bench`]).
    pub config: MpcConfig,
    /// The real-time solver and its settings.
    pub solver: SolverSettings,
    /// The output model.
    pub model: MpcBenchModel,
    /// Control cycles to run.
    pub cycles: usize,
    /// Solve every this many cycles' QP with Clarabel too (0: never).
    pub clarabel_every: usize,
    /// Wall-time budget of one control step.
    pub budget: Duration,
    /// `synthetic` or a scenario name or file whose vehicle gives the reference.
    pub reference: String,
    /// Amplitude scale of the synthetic reference.
    pub amplitude: f64,
    /// Fade-in of the synthetic reference from rest (s; 0: none), see
    /// [`super::mpc_reference::synthetic_reference`].
    pub fade_in_s: f64,
    /// Weight of the real-time iteration's linearisation damping (`None`: the controller's
    /// default, `controller::rti::DEFAULT_LINEARISATION_DAMPING`; 0 undamped).
    pub rti_damping: Option<f64>,
    /// Warm the controller up at rest before cycle 0 as a real-time session does
    /// (`CueingClient::warm_up`); `false` starts the first budgeted solve from the cold plan.
    pub warm_up: bool,
}

/// p50, p99 and max of a sample of durations, ms (NaN when there are none).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimePercentilesMs {
    /// Median, ms.
    pub p50_ms: f64,
    /// 99th percentile, ms.
    pub p99_ms: f64,
    /// Largest, ms.
    pub max_ms: f64,
}

impl TimePercentilesMs {
    /// Of durations `v` in s (`metrics::percentiles`, numpy's interpolated percentile).
    pub fn of_seconds(v: &[f64]) -> Self {
        let p = percentiles(v);
        let ms = |f: fn(&crate::metrics::Percentiles) -> f64| {
            p.as_ref().map_or(f64::NAN, |p| f(p) * 1e3)
        };
        Self {
            p50_ms: ms(|p| p.p50),
            p99_ms: ms(|p| p.p99),
            max_ms: ms(|p| p.max),
        }
    }
}

/// p50, p99, max and mean of a per-cycle count (iterations, factorisations, columns), by the
/// same percentile definition as the times (NaN when there are none).
#[derive(Clone, Copy, Debug, PartialEq)]
struct CountPercentiles {
    p50: f64,
    p99: f64,
    max: f64,
    mean: f64,
}

impl CountPercentiles {
    fn of(v: &[usize]) -> Self {
        let as_f64: Vec<f64> = v.iter().map(|&x| x as f64).collect();
        let p = percentiles(&as_f64);
        let get = |f: fn(&crate::metrics::Percentiles) -> f64| p.as_ref().map_or(f64::NAN, f);
        Self {
            p50: get(|p| p.p50),
            p99: get(|p| p.p99),
            max: get(|p| p.max),
            mean: as_f64.iter().sum::<f64>() / as_f64.len() as f64,
        }
    }
}

/// What `cuebench bench mpc` prints (and writes with `--json`, one field per line). New figures
/// go here as fields, filled in [`run_mpc_bench`].
#[derive(Clone, Debug, Serialize)]
pub struct MpcBenchSummary {
    /// One Riccati factorisation of the last QP, repeated 20 times (the per-QP fixed cost).
    pub riccati_factorisation: TimePercentilesMs,
    /// Floating-point operations of one factorisation (counted from its loops, see
    /// `riccati::factor_flops_per_stage`), MFLOP.
    pub riccati_factorisation_mflop: f64,
    /// Those operations over the median factorisation time: the distance to the machine's limit.
    pub riccati_factorisation_gflops_at_p50: f64,
    /// Horizon steps N of the problem.
    pub horizon_steps: usize,
    /// The reference source's name.
    pub reference: String,
    /// Cycles run.
    pub cycles: usize,
    /// The solver's report name.
    pub solver: &'static str,
    /// Whole control step per cycle (shift, linearise, build, solve, filter).
    pub cycle_time: TimePercentilesMs,
    /// The QP solve per cycle.
    pub solve_time: TimePercentilesMs,
    /// Solver iterations per cycle (ALM: Newton steps).
    pub iterations_p50: f64,
    /// See `iterations_p50`.
    pub iterations_p99: f64,
    /// See `iterations_p50`.
    pub iterations_max: f64,
    /// Matrix factorisations per cycle.
    pub factorisations_p50: f64,
    /// See `factorisations_p50`.
    pub factorisations_p99: f64,
    /// See `factorisations_p50`.
    pub factorisations_max: f64,
    /// See `factorisations_p50`.
    pub factorisations_mean: f64,
    /// Low-rank correction columns (homogeneous Riccati solves) per cycle.
    pub correction_columns_p50: f64,
    /// See `correction_columns_p50`.
    pub correction_columns_p99: f64,
    /// See `correction_columns_p50`.
    pub correction_columns_max: f64,
    /// See `correction_columns_p50`.
    pub correction_columns_mean: f64,
    /// Cycles per solve status name.
    pub statuses: BTreeMap<String, usize>,
    /// Cycles per plan source name.
    pub sources: BTreeMap<String, usize>,
    /// Cycles whose set-point the safety filter changed.
    pub filtered_setpoints: usize,
    /// Largest set-point jerk |a_k − a_{k−1}|/dt over the axes (m/s³, rad/s³; rail and
    /// cabin included), over all cycles.
    pub setpoint_jerk_max: f64,
    /// As `setpoint_jerk_max`, over the cycles that applied a braking plan.
    pub setpoint_jerk_max_braking: f64,
    /// RMS of y_o − ŷ at stage 0 per output channel (m/s², rad/s).
    pub tracking_rms_om: [f64; 6],
    /// QPs also solved by Clarabel.
    pub clarabel_qps: usize,
    /// Clarabel's statuses on them.
    pub clarabel_statuses: BTreeMap<String, usize>,
    /// Clarabel's solve times.
    pub clarabel_time: Option<TimePercentilesMs>,
    /// Clarabel's median iterations (lower middle of an even count).
    pub clarabel_iterations_p50: Option<usize>,
    /// Clarabel's median solve time over the real-time solver's.
    pub clarabel_over_structured_median_ratio: Option<f64>,
    /// Largest relative difference of the inputs from stage 1 on (stage 0 went through the
    /// safety filter), real-time solution against Clarabel's.
    pub structured_vs_clarabel_input_relative_error_max: Option<f64>,
    /// Of `clarabel_qps`, those the real-time solver converged on (the only ones compared).
    pub clarabel_qps_compared: usize,
}

/// Header of the per-cycle series `series` receives from [`run_mpc_bench`].
pub const SERIES_HEADER: &str = "cycle,cycle_time_ms,solve_time_ms,iterations,factorisations,\
status,source,primal_residual,correction_columns";

/// Runs `bench`; with `series`, one CSV row per cycle after [`SERIES_HEADER`].
pub fn run_mpc_bench(
    bench: &MpcBench,
    series: Option<&mut dyn Write>,
) -> anyhow::Result<MpcBenchSummary> {
    // The series buffers hold one value per cycle: at most a 24 h session of 12 ms cycles.
    crate::scenario::limits::check_cycles(bench.cycles as u64, 0.012)
        .map_err(|m| anyhow::anyhow!("--cycles {m}"))?;
    if bench.cycles == 0 {
        anyhow::bail!("--cycles must be at least 1");
    }
    bench.config.validate()?;
    bench
        .solver
        .validate()
        .map_err(|e| anyhow::anyhow!("solver setting {}: {}", e.field, e.reason))?;
    let neutral = AxisVector::from_column_slice(&bench.config.neutral[..N_AXES]);
    match bench.model {
        MpcBenchModel::Cms => run_with(bench, models::cms::Cms::default_fixture(), neutral, series),
        MpcBenchModel::StandIn => run_with(bench, StandInModel::new(neutral), neutral, series),
    }
}

/// Per-cycle figures gathered while the bench runs.
#[derive(Default)]
struct Samples {
    cycle_times: Vec<f64>,
    solve_times: Vec<f64>,
    iterations: Vec<usize>,
    factorisations: Vec<usize>,
    columns: Vec<usize>,
    statuses: BTreeMap<String, usize>,
    sources: BTreeMap<String, usize>,
    filtered: usize,
    jerk_max: f64,
    jerk_max_braking: f64,
    err2: [f64; 6],
    clarabel_times: Vec<f64>,
    clarabel_iterations: Vec<usize>,
    clarabel_statuses: BTreeMap<String, usize>,
    rel_err_max: f64,
    compared: usize,
}

fn run_with<M: OutputModel>(
    bench: &MpcBench,
    model: M,
    neutral: AxisVector,
    mut series: Option<&mut dyn Write>,
) -> anyhow::Result<MpcBenchSummary> {
    let config = bench.config.clone();
    let n = config.horizon_steps;
    let dt = config.cycle_time;
    let solver = bench.solver.build(n);
    let solver_name = solver.name();
    if let Some(w) = series.as_deref_mut() {
        writeln!(w, "{SERIES_HEADER}")?;
    }
    let mut mpmca = Mpmca::new(config, model, solver, neutral)?;
    if let Some(d) = bench.rti_damping {
        mpmca.set_linearisation_damping(d)?;
    }
    let clock = InstantClock::started_now();
    if bench.warm_up {
        let rest = OutputVector::from_column_slice(&REST_REFERENCE);
        mpmca
            .warm_up(neutral, rest, WARM_UP_SOLVES, &clock)
            .map_err(|e| anyhow::anyhow!("MPMCA warm-up: {e}"))?;
    }
    let budget = Some(bench.budget);
    let mut prediction = vec![OutputVector::zeros(); n];
    let (mut q, mut v) = (neutral, AxisVector::zeros());
    let mut s = Samples::default();
    let mut a_prev = AxisVector::zeros();
    let mut clarabel = ClarabelSolver::default();
    let mut source = ReferenceSource::new(&bench.reference, bench.amplitude, bench.fade_in_s)?;
    for cycle in 0..bench.cycles {
        source.fill(&bench.reference, cycle, dt, &mut prediction)?;
        let input = CycleInput {
            position: q,
            velocity: v,
            reference: prediction[0],
            reference_prediction: &prediction,
        };
        let out = mpmca.step(&input, &clock, budget)?;
        s.cycle_times.push(out.cycle_time.as_secs_f64());
        s.solve_times.push(out.report.solve_time.as_secs_f64());
        s.iterations.push(out.report.iterations);
        s.factorisations.push(out.report.factorisations);
        s.columns.push(out.report.correction_columns);
        *s.statuses
            .entry(out.report.status.name().to_string())
            .or_insert(0) += 1;
        *s.sources.entry(out.source.name().to_string()).or_insert(0) += 1;
        s.filtered += usize::from(out.filtered_axes > 0);
        let a = AxisVector::from(out.setpoint.acceleration);
        let jerk = (a - a_prev).amax() / dt;
        a_prev = a;
        s.jerk_max = s.jerk_max.max(jerk);
        if out.source == PlanSource::Braking {
            s.jerk_max_braking = s.jerk_max_braking.max(jerk);
        }
        if let Some(w) = series.as_deref_mut() {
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
        for (j, e) in s.err2.iter_mut().enumerate() {
            *e += (out.output_expected_om[0][j] - prediction[0][j]).powi(2);
        }
        q = AxisVector::from(out.setpoint.position);
        v = AxisVector::from(out.setpoint.velocity);
        let solved = out.source == PlanSource::Solved;
        if bench.clarabel_every > 0 && cycle % bench.clarabel_every == 0 {
            let qp = mpmca.last_qp().clone();
            let mut sol = QpSolution::zeros(n);
            let rep = clarabel.solve(&qp, &mut sol, &clock, None);
            *s.clarabel_statuses
                .entry(rep.status.name().to_string())
                .or_insert(0) += 1;
            s.clarabel_times.push(rep.solve_time.as_secs_f64());
            s.clarabel_iterations.push(rep.iterations);
            // Agreement of the real-time (loose-tolerance) solution, inputs from stage 1 on
            // (stage 0 went through the safety filter).
            if !solved {
                continue;
            }
            let plan = mpmca.plan();
            let (mut d, mut sq) = (0.0, 0.0);
            for k in 1..n {
                d += (plan.u[k] - sol.u[k]).norm_squared();
                sq += sol.u[k].norm_squared();
            }
            s.rel_err_max = s.rel_err_max.max((d / sq.max(1e-300)).sqrt());
            s.compared += 1;
        }
    }
    if let Some(w) = series {
        w.flush()?;
    }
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
    Ok(summarise(bench, n, solver_name, s, &factor_times))
}

fn summarise(
    bench: &MpcBench,
    n: usize,
    solver: &'static str,
    mut s: Samples,
    factor_times: &[f64],
) -> MpcBenchSummary {
    let solve_time = TimePercentilesMs::of_seconds(&s.solve_times);
    let factorisation = TimePercentilesMs::of_seconds(factor_times);
    let factor_flops = (factor_flops_per_stage() * n) as f64;
    let iterations = CountPercentiles::of(&s.iterations);
    let factorisations = CountPercentiles::of(&s.factorisations);
    let columns = CountPercentiles::of(&s.columns);
    let clarabel_qps = s.clarabel_times.len();
    let clarabel_time =
        (clarabel_qps > 0).then(|| TimePercentilesMs::of_seconds(&s.clarabel_times));
    s.clarabel_iterations.sort_unstable();
    MpcBenchSummary {
        riccati_factorisation_mflop: factor_flops * 1e-6,
        riccati_factorisation_gflops_at_p50: factor_flops / (factorisation.p50_ms * 1e6),
        riccati_factorisation: factorisation,
        horizon_steps: n,
        reference: bench.reference.clone(),
        cycles: bench.cycles,
        solver,
        cycle_time: TimePercentilesMs::of_seconds(&s.cycle_times),
        solve_time,
        iterations_p50: iterations.p50,
        iterations_p99: iterations.p99,
        iterations_max: iterations.max,
        factorisations_p50: factorisations.p50,
        factorisations_p99: factorisations.p99,
        factorisations_max: factorisations.max,
        factorisations_mean: factorisations.mean,
        correction_columns_p50: columns.p50,
        correction_columns_p99: columns.p99,
        correction_columns_max: columns.max,
        correction_columns_mean: columns.mean,
        statuses: s.statuses,
        sources: s.sources,
        filtered_setpoints: s.filtered,
        setpoint_jerk_max: s.jerk_max,
        setpoint_jerk_max_braking: s.jerk_max_braking,
        tracking_rms_om: s.err2.map(|e| (e / bench.cycles as f64).sqrt()),
        clarabel_qps,
        clarabel_statuses: s.clarabel_statuses,
        clarabel_iterations_p50: s.clarabel_iterations.get(clarabel_qps / 2).copied(),
        clarabel_over_structured_median_ratio: clarabel_time
            .as_ref()
            .map(|c| c.p50_ms / solve_time.p50_ms),
        clarabel_time,
        structured_vs_clarabel_input_relative_error_max: (s.compared > 0).then_some(s.rel_err_max),
        clarabel_qps_compared: s.compared,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn short_bench() -> MpcBench {
        MpcBench {
            config: MpcConfig {
                horizon_steps: 20,
                ..MpcConfig::default()
            },
            solver: SolverSettings::default(),
            model: MpcBenchModel::StandIn,
            cycles: 30,
            clarabel_every: 10,
            // Generous: the work counts below must not depend on the machine's speed.
            budget: Duration::from_secs(60),
            reference: "synthetic".to_string(),
            amplitude: 1.0,
            fade_in_s: crate::bench::mpc_reference::DEFAULT_FADE_IN_S,
            rti_damping: None,
            warm_up: true,
        }
    }

    #[test]
    fn counts_statuses_and_series_rows_agree_with_the_cycles_run() {
        let bench = short_bench();
        let mut csv = Vec::new();
        let s = run_mpc_bench(&bench, Some(&mut csv)).unwrap();
        assert_eq!((s.cycles, s.horizon_steps), (30, 20));
        assert_eq!(s.solver, "alm-newton-riccati");
        assert_eq!(s.statuses.values().sum::<usize>(), 30, "{:?}", s.statuses);
        assert_eq!(s.sources.values().sum::<usize>(), 30, "{:?}", s.sources);
        // Clarabel on cycles 0, 10 and 20.
        assert_eq!(s.clarabel_qps, 3);
        // A warm-started ALM solve costs at least one factorisation.
        assert!(s.factorisations_mean >= 1.0, "{}", s.factorisations_mean);
        assert!(s.iterations_p50 <= s.iterations_p99 && s.iterations_p99 <= s.iterations_max);
        // FLOP count: per stage times N, independent of timing.
        let flops = (factor_flops_per_stage() * 20) as f64 * 1e-6;
        assert_eq!(s.riccati_factorisation_mflop, flops);
        let text = String::from_utf8(csv).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 31);
        assert_eq!(lines[0], SERIES_HEADER);
        assert!(lines[1].starts_with("0,"), "{}", lines[1]);
        assert_eq!(lines[1].split(',').count(), 9);
    }

    #[test]
    fn count_percentiles_use_the_time_definition() {
        // numpy: median of [1, 2, 3, 10] is 2.5, p99 at rank 2.97 is 3 + 0.97·7 = 9.79.
        let c = CountPercentiles::of(&[3, 1, 10, 2]);
        assert_eq!((c.p50, c.max, c.mean), (2.5, 10.0, 4.0));
        assert!((c.p99 - 9.79).abs() < 1e-12, "{}", c.p99);
    }

    #[test]
    fn bad_settings_are_errors_naming_them() {
        let mut bench = short_bench();
        bench.solver = SolverSettings::Alm(controller::AlmSettings {
            eps_abs: -1.0,
            ..controller::AlmSettings::default()
        });
        let e = run_mpc_bench(&bench, None).unwrap_err().to_string();
        assert!(e.contains("eps_abs"), "{e}");
        let mut bench = short_bench();
        bench.cycles = 0;
        assert!(run_mpc_bench(&bench, None).is_err());
    }
}
