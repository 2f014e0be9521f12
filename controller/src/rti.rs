//! The MPMCA: real-time iteration (RTI) of the nonlinear MPC (7)–(8). Each cycle: shift the last
//! plan, roll it out from the measured state through the nonlinear output model, linearise along
//! it, build the QP in place, solve it once, send the first step through the safety filter.
//! On anything but a converged solve the controller follows the shifted previous plan and, after
//! `fallback.cycles_before_braking` failed cycles in a row, brakes every axis to rest.

use std::time::Duration;

use serde::Serialize;

use crate::clock::Clock;
use crate::config::{ConfigError, MpcConfig};
use crate::dims::*;
use crate::output_model::OutputModel;
use crate::qp::{QpSolution, StageQp};
use crate::qp_builder::{LinearOutput, QpBuilder};
use crate::safety_filter::{AxisSetpoint, SafetyFilter};
use crate::solver::{QpSolver, SolveReport, SolveStatus};
use crate::wall_time::RecentWallTime;

/// What one cycle needs from outside.
#[derive(Clone, Copy, Debug)]
pub struct CycleInput<'a> {
    /// Measured axis positions q (m, rad).
    pub position: AxisVector,
    /// Measured axis velocities q̇ (m/s, rad/s).
    pub velocity: AxisVector,
    /// Current reference ŷ = [f̂; ω̂] in H (m/s², rad/s); used for stage 0.
    pub reference: OutputVector,
    /// Predicted reference ŷp: `horizon_steps` samples at t + k·cycle_time, k = 0.. (sample 0
    /// is replaced by `reference`). Interpolated linearly onto a non-uniform grid.
    pub reference_prediction: &'a [OutputVector],
}

/// Wall-time budget of one [`Mpmca::warm_up`] cycle: far beyond any solve, so in effect
/// unlimited.
pub const WARM_UP_BUDGET: Duration = Duration::from_secs(1);

/// Where the applied step came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanSource {
    /// This cycle's converged QP solution.
    Solved,
    /// This cycle's unfinished QP iterate (the solve ran out of time after at least one Newton
    /// step; only with `fallback.apply_iterate`).
    Iterate,
    /// The shifted previous plan (the solve failed).
    ShiftedPlan,
    /// The braking plan (too many failed cycles, or an unstoppable measured state).
    Braking,
}

impl PlanSource {
    /// The source as a word (snake case, as in recordings and JSON): `solved`, `iterate`,
    /// `shifted_plan`, `braking`.
    pub fn name(self) -> &'static str {
        match self {
            PlanSource::Solved => "solved",
            PlanSource::Iterate => "iterate",
            PlanSource::ShiftedPlan => "shifted_plan",
            PlanSource::Braking => "braking",
        }
    }
}

/// What one cycle produces. Vectors are allocated once.
#[derive(Clone, Debug)]
pub struct CycleOutput {
    /// The axis set-point to send (always finite and inside the limits).
    pub setpoint: AxisSetpoint,
    /// Source of the applied step.
    pub source: PlanSource,
    /// The solver's report for this cycle (status `Infeasible` without a solve when the
    /// measured state could not stop inside its limits, `NonFinite` for a non-finite input).
    pub report: SolveReport,
    /// Consecutive failed cycles including this one (0 after a converged solve).
    pub failed_cycles: usize,
    /// Axes the safety filter had to change in this set-point.
    pub filtered_axes: usize,
    /// Expected kinematic output y^e on the grid, k = 0..N−1 (H frame, m/s², rad/s).
    pub output_expected: Vec<OutputVector>,
    /// Expected output through the OM, y_o of eq. (14): what the cost tracks.
    pub output_expected_om: Vec<OutputVector>,
    /// OM state estimate after this step (propagated with the applied step).
    pub om_state: OmVector,
    /// Time of the whole cycle by the injected clock.
    pub cycle_time: Duration,
}

/// A wrong-sized input (a wiring error, not a runtime condition).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InputError {
    /// `reference_prediction` does not hold `horizon_steps` samples.
    #[error(
        "reference prediction has {got} samples, the MPC config needs horizon_steps = {expected}"
    )]
    ReferenceLength {
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
}

/// The controller. `M` is the kinematic output model (the CMS, or a stand-in).
pub struct Mpmca<M: OutputModel> {
    config: MpcConfig,
    builder: QpBuilder,
    model: M,
    solver: Box<dyn QpSolver + Send>,
    safety: SafetyFilter,
    qp: StageQp,
    plan: QpSolution,
    work: QpSolution,
    /// The unfinished iterate of the last solve when it ran out of time or iterations: the
    /// next cycle's warm start and linearisation trajectory (the real-time iteration goes on
    /// across cycles), while the shifted converged plan stays the fallback that is applied.
    iterate: QpSolution,
    iterate_valid: bool,
    lin: Vec<LinearOutput>,
    /// Exact output y along `plan` when it is a fallback (shifted or braking) plan, k = 0..N−1.
    plan_y: Vec<OutputVector>,
    reference: Vec<OutputVector>,
    om_state: OmVector,
    failed_cycles: usize,
    /// The acceleration applied last (the start of a jerk-limited braking plan).
    last_acceleration: AxisVector,
    /// Wall time kept free after the solve for the rest of a budgeted step: the expected
    /// outputs (every cycle) plus a braking rollout (the solve may fail).
    post_solve_time: RecentWallTime,
    braking_rollout_time: RecentWallTime,
    /// Weight of the linearisation damping (see [`QpBuilder::damp_linearisation`]).
    linearisation_damping: f64,
    output: CycleOutput,
}

/// Default weight of the linearisation damping (see [`QpBuilder::damp_linearisation`]), in the
/// units of a squared input weight (Table 1's input weights squared are 0.04–0.25). Chosen by
/// `cuebench bench mpc` on the synthetic reference (1000 cycles, unlimited budget): 0 takes
/// 21.6 Newton steps and 7.95 factorisations per cycle with a period-two alternation of the
/// applied accelerations, 0.1 → 8.5 steps, 0.2 → 7.0 steps and 1.35 factorisations with
/// tracking within 1 % per channel, 1.0 costs 13 % of the fy tracking. Its price in the
/// lockstep regression runs: the cueing cost J_y (eq. 27) rises by 0.06–0.65 % (2.2 % on
/// `sum-of-sines-fy`).
pub const DEFAULT_LINEARISATION_DAMPING: f64 = 0.2;

/// What a rollout keeps besides the states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Rollout {
    /// The QP's linearisation trajectory only (the unfinished iterate): `lin`.
    Linearise,
    /// The fallback plan, also the linearisation trajectory (no unfinished iterate): `lin`
    /// and the exact outputs `plan_y`.
    FallbackLinearised,
    /// The fallback plan while an unfinished iterate is linearised instead: `plan_y` only
    /// (no Jacobians).
    Fallback,
    /// The braking plan (inputs replaced by the braking acceleration): `plan_y` only.
    Braking,
}

/// The post-solve estimates before the first budgeted step has measured them (s): about the
/// expected outputs and a braking rollout at N = 409 on the bench machine.
const INITIAL_POST_SOLVE_TIME: Duration = Duration::from_micros(500);
const INITIAL_BRAKING_ROLLOUT_TIME: Duration = Duration::from_micros(1000);

impl<M: OutputModel> Mpmca<M> {
    /// A controller at rest at `position` (zero velocity, OM in steady state), with an all-zero
    /// plan. Fails with the first invalid configuration field.
    pub fn new(
        config: MpcConfig,
        model: M,
        solver: Box<dyn QpSolver + Send>,
        position: AxisVector,
    ) -> Result<Self, ConfigError> {
        config.validate()?;
        let builder = QpBuilder::new(&config);
        let n = builder.stages();
        let safety = SafetyFilter::new(&config.limits)
            .with_braking_fraction(config.braking.acceleration_fraction);
        let jac = model.output_jacobians(&position, &AxisVector::zeros(), &AxisVector::zeros());
        let om_state = builder.om[0].steady_state(&jac.y.fixed_rows::<3>(0).into_owned());
        let report = SolveReport {
            status: SolveStatus::Converged,
            iterations: 0,
            factorisations: 0,
            correction_columns: 0,
            solve_time: Duration::ZERO,
            primal_residual: 0.0,
            dual_residual: 0.0,
        };
        let mut plan = QpSolution::zeros(n);
        for x in plan.x.iter_mut() {
            x.fixed_rows_mut::<N_AXES>(0).copy_from(&position);
            x.fixed_rows_mut::<N_OM>(IO).copy_from(&om_state);
        }
        let zero_lin = LinearOutput::new(&jac, &StateVector::zeros(), &InputVector::zeros());
        Ok(Self {
            builder,
            model,
            solver,
            safety,
            qp: StageQp::zeros(n),
            work: plan.clone(),
            iterate: plan.clone(),
            iterate_valid: false,
            plan,
            lin: vec![zero_lin; n],
            plan_y: vec![OutputVector::zeros(); n],
            reference: vec![OutputVector::zeros(); n],
            om_state,
            failed_cycles: 0,
            last_acceleration: AxisVector::zeros(),
            post_solve_time: RecentWallTime::new(INITIAL_POST_SOLVE_TIME),
            braking_rollout_time: RecentWallTime::new(INITIAL_BRAKING_ROLLOUT_TIME),
            linearisation_damping: DEFAULT_LINEARISATION_DAMPING,
            output: CycleOutput {
                setpoint: AxisSetpoint {
                    position: position.into(),
                    velocity: [0.0; N_AXES],
                    acceleration: [0.0; N_AXES],
                },
                source: PlanSource::Solved,
                report,
                failed_cycles: 0,
                filtered_axes: 0,
                output_expected: vec![OutputVector::zeros(); n],
                output_expected_om: vec![OutputVector::zeros(); n],
                om_state,
                cycle_time: Duration::ZERO,
            },
            config,
        })
    }

    /// Sets the weight of the linearisation damping (0: none, the undamped real-time
    /// iteration); it must be finite and ≥ 0.
    pub fn set_linearisation_damping(&mut self, weight: f64) -> Result<(), ConfigError> {
        if !(weight.is_finite() && weight >= 0.0) {
            return Err(ConfigError {
                field: "linearisation_damping".into(),
                reason: format!("must be finite and >= 0 (got {weight})"),
            });
        }
        self.linearisation_damping = weight;
        Ok(())
    }

    /// The weight of the linearisation damping.
    pub fn linearisation_damping(&self) -> f64 {
        self.linearisation_damping
    }

    /// The configuration.
    pub fn config(&self) -> &MpcConfig {
        &self.config
    }

    /// The QP builder (grid, OM per stage).
    pub fn builder(&self) -> &QpBuilder {
        &self.builder
    }

    /// The last QP built (for recording and for comparing solvers on the same problem).
    pub fn last_qp(&self) -> &StageQp {
        &self.qp
    }

    /// The plan currently followed (last converged solution, shifted on failures).
    pub fn plan(&self) -> &QpSolution {
        &self.plan
    }

    /// The OM state estimate.
    pub fn om_state(&self) -> &OmVector {
        &self.om_state
    }

    /// The kinematic model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Plan index whose interval contains time `t` (s) on the grid (last stage beyond it).
    fn stage_at(&self, t: f64, start: usize) -> usize {
        let time = &self.builder.grid.time;
        let n = self.builder.stages();
        let mut j = start;
        while j + 1 < n && time[j + 1] <= t + 1e-12 {
            j += 1;
        }
        j
    }

    /// Reference on the grid from ŷ and ŷp.
    fn fill_reference(&mut self, input: &CycleInput) {
        let grid = &self.builder.grid;
        let dt0 = self.config.cycle_time;
        let pred = input.reference_prediction;
        let last = pred.len() - 1;
        let uniform = grid.is_uniform();
        for k in 0..grid.stages() {
            self.reference[k] = if k == 0 {
                input.reference
            } else if uniform {
                pred[k.min(last)]
            } else {
                let tau = grid.time[k] / dt0;
                let i0 = (tau.floor() as usize).min(last);
                let i1 = (i0 + 1).min(last);
                let s = (tau - i0 as f64).clamp(0.0, 1.0);
                pred[i0] * (1.0 - s) + pred[i1] * s
            };
        }
    }

    /// Shifts the plan (or, with `from_iterate`, the unfinished iterate) into `work` (inputs
    /// and duals) for the new cycle.
    fn shift_plan(&mut self, from_iterate: bool) {
        let n = self.builder.stages();
        let dt0 = self.config.cycle_time;
        let src = if from_iterate {
            &self.iterate
        } else {
            &self.plan
        };
        let mut j = 0;
        for k in 0..n {
            j = self.stage_at(self.builder.grid.time[k] + dt0, j);
            self.work.u[k] = src.u[j];
            self.work.dual_u[k] = src.dual_u[j];
            self.work.dual_x[k + 1] = src.dual_x[(j + 1).min(n)];
            self.work.dual_brake[k + 1] = src.dual_brake[(j + 1).min(n)];
        }
    }

    /// Rolls `work.u` out from `x0` through the exact double integrator and the nonlinear
    /// output model into the OM, storing states in `work.x`; what else it keeps depends on
    /// `kind` (see [`Rollout`]).
    fn rollout(&mut self, x0: &StateVector, kind: Rollout) {
        let n = self.builder.stages();
        self.work.x[0] = *x0;
        for k in 0..n {
            let x = self.work.x[k];
            let q = x.fixed_rows::<N_AXES>(0).into_owned();
            let v = x.fixed_rows::<N_AXES>(IV).into_owned();
            let dt = self.builder.grid.dt[k];
            if kind == Rollout::Braking {
                let ramp = self.config.fallback.braking_ramp;
                self.work.u[k] = if ramp > 0.0 {
                    let prev = if k == 0 {
                        self.last_acceleration
                    } else {
                        self.work.u[k - 1]
                    };
                    let a = self.safety.braking_ramped(&q, &v, &prev, dt, ramp);
                    let rows = self.builder.brake_rows();
                    self.safety.inside_brake_rows(rows, &q, &v, &a, dt)
                } else {
                    self.safety.braking_acceleration(&q, &v, dt)
                };
            }
            let u = self.work.u[k];
            let y = match kind {
                Rollout::Linearise | Rollout::FallbackLinearised => {
                    let jac = self.model.output_jacobians(&q, &v, &u);
                    self.lin[k] = LinearOutput::new(&jac, &x, &u);
                    jac.y
                }
                Rollout::Fallback | Rollout::Braking => self.model.output(&q, &v, &u),
            };
            if kind != Rollout::Linearise {
                self.plan_y[k] = y;
            }
            let om = &self.builder.om[k];
            let o = x.fixed_rows::<N_OM>(IO).into_owned();
            let o_next = om.a * o + om.b * y.fixed_rows::<3>(0);
            let mut next = StateVector::zeros();
            for i in 0..N_AXES {
                next[i] = q[i] + dt * v[i] + 0.5 * dt * dt * u[i];
                next[IV + i] = v[i] + dt * u[i];
            }
            next.fixed_rows_mut::<N_OM>(IO).copy_from(&o_next);
            self.work.x[k + 1] = next;
        }
    }

    /// Prepare the first real-time cycle before the session starts: `solves` cycles at rest at
    /// `position` on the constant reference `reference` (typically the rest reference
    /// ŷ = [0, 0, g, 0, 0, 0]), so the first budgeted solve starts from a converged
    /// plan and multipliers, with the solver's storage touched and its timing estimates
    /// learnt, instead of from the cold initial plan (issue 21: cold first solves took 18–26
    /// ms against a 12 ms cycle and tripped the plant's missing-cycle guard). The OM estimate
    /// and the fallback state are restored afterwards; the plan is the rest plan at
    /// `position`, so a first cycle that overruns holds the start pose. Each warm-up solve has
    /// a budget of [`WARM_UP_BUDGET`] (in effect unlimited; a budget makes the step learn its
    /// post-solve time). Lockstep sessions do not call it (they stay bit-identical).
    pub fn warm_up(
        &mut self,
        position: AxisVector,
        reference: OutputVector,
        solves: usize,
        clock: &dyn Clock,
    ) -> Result<(), InputError> {
        let om_state = self.om_state;
        let prediction = vec![reference; self.config.horizon_steps];
        let input = CycleInput {
            position,
            velocity: AxisVector::zeros(),
            reference,
            reference_prediction: &prediction,
        };
        for _ in 0..solves {
            self.step(&input, clock, Some(WARM_UP_BUDGET))?;
        }
        self.om_state = om_state;
        self.failed_cycles = 0;
        self.last_acceleration = AxisVector::zeros();
        self.iterate_valid = false;
        Ok(())
    }

    /// One control cycle. `budget` limits the wall time of the whole step (by `clock`): the
    /// solve gets what is left of it after the linearisation and the QP build, less the
    /// reserve the rest of the step needs. `None` (lockstep) leaves the solve unlimited.
    pub fn step(
        &mut self,
        input: &CycleInput,
        clock: &dyn Clock,
        budget: Option<Duration>,
    ) -> Result<&CycleOutput, InputError> {
        let start = clock.now();
        let n_ref = self.config.horizon_steps;
        if input.reference_prediction.len() != n_ref {
            return Err(InputError::ReferenceLength {
                expected: n_ref,
                got: input.reference_prediction.len(),
            });
        }
        let n = self.builder.stages();
        let dt0 = self.config.cycle_time;
        let measured_finite = input
            .position
            .iter()
            .chain(input.velocity.iter())
            .all(|v| v.is_finite());
        let reference_finite = input.reference.iter().all(|v| v.is_finite())
            && input
                .reference_prediction
                .iter()
                .all(|y| y.iter().all(|v| v.is_finite()));
        // Initial state: measurement and OM estimate (the plan's prediction if not finite).
        let (q0, v0) = if measured_finite {
            (input.position, input.velocity)
        } else {
            let x1 = self.plan.x[1.min(n)];
            (
                x1.fixed_rows::<N_AXES>(0).into_owned(),
                x1.fixed_rows::<N_AXES>(IV).into_owned(),
            )
        };
        let mut x0 = StateVector::zeros();
        x0.fixed_rows_mut::<N_AXES>(0).copy_from(&q0);
        x0.fixed_rows_mut::<N_AXES>(IV).copy_from(&v0);
        x0.fixed_rows_mut::<N_OM>(IO).copy_from(&self.om_state);
        let stoppable = self.safety.violation(&q0, &v0) <= 1e-9;

        let solvable = measured_finite && reference_finite && stoppable;
        // With an unfinished iterate the QP is linearised along it, so the fallback plan
        // needs only its exact outputs; otherwise one rollout serves both (and without a solve
        // nothing is linearised).
        let continue_iterate = solvable && self.iterate_valid;
        self.shift_plan(false);
        self.rollout(
            &x0,
            if solvable && !continue_iterate {
                Rollout::FallbackLinearised
            } else {
                Rollout::Fallback
            },
        );
        // The rolled-out shifted plan is the fallback whatever the solve does.
        self.plan.x.copy_from_slice(&self.work.x);
        self.plan.u.copy_from_slice(&self.work.u);
        let mut report = SolveReport::unsolved();
        if !stoppable && measured_finite {
            report.status = SolveStatus::Infeasible;
        }
        if solvable {
            if continue_iterate {
                // Continue the unfinished iterate: linearise along it and warm start from it.
                self.shift_plan(true);
                self.rollout(&x0, Rollout::Linearise);
            }
            self.fill_reference(input);
            self.builder
                .build(&mut self.qp, &x0, &self.lin, &self.reference);
            if self.linearisation_damping > 0.0 {
                // `work.u`: the inputs of the linearisation trajectory.
                self.builder.damp_linearisation(
                    &mut self.qp,
                    &self.work.u,
                    self.linearisation_damping,
                );
            }
            let solve_budget = budget.map(|b| {
                b.saturating_sub(clock.now().saturating_sub(start))
                    .saturating_sub(
                        self.post_solve_time.estimate() + self.braking_rollout_time.estimate(),
                    )
            });
            report = self
                .solver
                .solve(&self.qp, &mut self.work, clock, solve_budget);
            self.iterate_valid = matches!(
                report.status,
                SolveStatus::OutOfTime | SolveStatus::IterationLimit
            ) && self.work.is_finite()
                && self.work.duals_finite();
            if self.iterate_valid {
                self.iterate.copy_from(&self.work);
            }
        } else {
            self.iterate_valid = false;
        }
        let solved_at = clock.now();
        let mut braking_time = None;
        let converged = report.status == SolveStatus::Converged && self.work.is_finite();
        // `iterate_valid`: finite primal and duals, and the status was out of time or of
        // iterations; only a budget overrun after a step of this cycle is applied.
        let apply_iterate = self.config.fallback.apply_iterate
            && report.status == SolveStatus::OutOfTime
            && report.iterations > 0
            && self.iterate_valid;
        let source = if converged {
            self.failed_cycles = 0;
            std::mem::swap(&mut self.plan, &mut self.work);
            PlanSource::Solved
        } else if apply_iterate {
            self.failed_cycles = 0;
            std::mem::swap(&mut self.plan, &mut self.work);
            PlanSource::Iterate
        } else {
            self.failed_cycles += 1;
            if self.failed_cycles <= self.config.fallback.cycles_before_braking && stoppable {
                // `plan` holds the shifted previous plan rolled out from x0.
                PlanSource::ShiftedPlan
            } else {
                let t0 = clock.now();
                self.rollout(&x0, Rollout::Braking);
                self.plan.x.copy_from_slice(&self.work.x);
                self.plan.u.copy_from_slice(&self.work.u);
                braking_time = Some(clock.now().saturating_sub(t0));
                PlanSource::Braking
            }
        };
        if !matches!(source, PlanSource::Solved | PlanSource::Iterate) {
            // The plan's multipliers belong to no solve now (an unfinished iterate keeps its
            // own in `iterate`).
            for d in self.plan.dual_u.iter_mut() {
                *d = InputVector::zeros();
            }
            for d in self.plan.dual_x.iter_mut() {
                *d = StateVector::zeros();
            }
            for d in self.plan.dual_brake.iter_mut() {
                *d = nalgebra::SVector::zeros();
            }
        }
        // First step through the safety filter.
        let (setpoint, filtered) = self.safety.filter(&q0, &v0, &self.plan.u[0], dt0);
        let applied = AxisVector::from(setpoint.acceleration);
        self.last_acceleration = applied;
        self.plan.u[0] = applied;
        // OM estimate with the applied step and the exact output.
        let jac0 = self.model.output_jacobians(&q0, &v0, &applied);
        let om = &self.builder.om[0];
        self.om_state = om.a * self.om_state + om.b * jac0.y.fixed_rows::<3>(0);
        // Expected outputs along the plan: the QP's linearised output for a solved plan (what
        // the solve optimised), the exact output for a fallback plan.
        for k in 0..n {
            let (x, u) = (&self.plan.x[k], &self.plan.u[k]);
            let y = if k == 0 {
                jac0.y
            } else if matches!(source, PlanSource::Solved | PlanSource::Iterate) {
                self.lin[k].eval(x, u)
            } else {
                self.plan_y[k]
            };
            let omk = &self.builder.om[k];
            let o = x.fixed_rows::<N_OM>(IO);
            let f_om = omk.c * o + omk.d * y.fixed_rows::<3>(0);
            let mut y_om = y;
            y_om.fixed_rows_mut::<3>(0).copy_from(&f_om);
            self.output.output_expected[k] = y;
            self.output.output_expected_om[k] = y_om;
        }
        self.output.setpoint = setpoint;
        self.output.source = source;
        self.output.report = report;
        self.output.failed_cycles = self.failed_cycles;
        self.output.filtered_axes = filtered;
        self.output.om_state = self.om_state;
        let end = clock.now();
        if budget.is_some() {
            let post = end.saturating_sub(solved_at);
            if let Some(b) = braking_time {
                self.braking_rollout_time.observe(b);
            }
            self.post_solve_time
                .observe(post.saturating_sub(braking_time.unwrap_or_default()));
        }
        self.output.cycle_time = end.saturating_sub(start);
        Ok(&self.output)
    }
}
