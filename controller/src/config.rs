//! The MPMCA configuration as plain data, with the paper's values as defaults (Table 1,
//! DESIGN.md section 5), and its validation.

use serde::{Deserialize, Serialize};

use crate::dims::N_AXES;

/// Everything that defines the MPC problem (eq. (7)–(8)) and nothing about how it is solved
/// (the solver is [`crate::SolverSettings`]). Defaults are the paper's configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MpcConfig {
    /// Nominal number of horizon steps N at `cycle_time` (Table 1 text: N = 409, Tp = 4.9 s).
    pub horizon_steps: usize,
    /// Controller cycle and first grid step (s). Default 0.012.
    pub cycle_time: f64,
    /// Time grid of the horizon (uniform by default).
    pub grid: GridConfig,
    /// Cost weights of eq. (8) (Table 1).
    pub weights: Weights,
    /// Neutral state x̂ for [q, q̇] (Table 1): rail in m, axes in rad, velocities per s.
    pub neutral: [f64; 2 * N_AXES],
    /// Axis bounds (DESIGN.md section 4 table).
    pub limits: AxisLimits,
    /// Braking ("stoppability") constraint settings.
    pub braking: BrakingSettings,
    /// Constraint on the terminal state x_N.
    pub terminal_constraint: TerminalConstraint,
    /// Oscillation model included in the prediction model (eq. (13)–(15)) or not.
    pub oscillation_model: OscillationModelConfig,
    /// What the controller does when a solve fails.
    pub fallback: FallbackSettings,
}

impl Default for MpcConfig {
    fn default() -> Self {
        Self {
            horizon_steps: 409,
            cycle_time: 0.012,
            grid: GridConfig::Uniform,
            weights: Weights::default(),
            neutral: neutral_state(),
            limits: AxisLimits::default(),
            braking: BrakingSettings::default(),
            terminal_constraint: TerminalConstraint::Free,
            oscillation_model: OscillationModelConfig::default(),
            fallback: FallbackSettings::default(),
        }
    }
}

/// The horizon's time grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum GridConfig {
    /// `horizon_steps` steps of `cycle_time` (the paper's configuration).
    Uniform,
    /// `stages` steps covering the same horizon `horizon_steps · cycle_time`: the first step is
    /// `cycle_time`, the following ones grow geometrically (fine near the start, coarse later).
    Geometric {
        /// Number of stages (2 ≤ stages ≤ horizon_steps).
        stages: usize,
    },
}

/// Weights of eq. (8), given as the vectors inside `diag(·)²` as Table 1 prints them, so
/// e.g. Wy = diag(output)². Units: inverse of the weighted quantity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Weights {
    /// Wy on [fx, fy, fz, ωx, ωy, ωz]. Default [1, 1, 0.5, 10, 10, 10].
    pub output: [f64; 6],
    /// Wu on q̈. Default [0.2, 0.5 ×6, 0.2]; every entry must be > 0.
    pub input: [f64; N_AXES],
    /// Wx on [q, q̇] − x̂ (stage washout). Default [0.012, 0, 0.02 ×6, 0 ×8].
    pub state: [f64; 2 * N_AXES],
    /// WxN on the terminal state. Default equal to `state`.
    pub terminal: [f64; 2 * N_AXES],
}

impl Default for Weights {
    fn default() -> Self {
        let mut state = [0.0; 2 * N_AXES];
        state[0] = 0.012;
        for s in state.iter_mut().take(N_AXES).skip(2) {
            *s = 0.02;
        }
        Self {
            output: [1.0, 1.0, 0.5, 10.0, 10.0, 10.0],
            input: [0.2, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.2],
            state,
            terminal: state,
        }
    }
}

/// Axis limits, SI (rail m, others rad; per s; per s²). An unlimited axis has ±infinite
/// position limits. Defaults: DESIGN.md section 4 table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AxisLimits {
    /// Lower position limit per axis.
    pub position_min: [f64; N_AXES],
    /// Upper position limit per axis.
    pub position_max: [f64; N_AXES],
    /// Symmetric velocity limit |q̇| ≤ velocity_max.
    pub velocity_max: [f64; N_AXES],
    /// Symmetric acceleration limit |q̈| ≤ acceleration_max.
    pub acceleration_max: [f64; N_AXES],
}

impl Default for AxisLimits {
    /// The limits of the kinematic fixture (`fixtures/cms.urdf` + `fixtures/cms_limits.toml`,
    /// through [`models::cms::Cms::default_fixture`]): the plant, the CWA and the MPMCA share
    /// one source.
    fn default() -> Self {
        Self::from(models::cms::Cms::default_fixture().limits())
    }
}

impl From<&models::cms::AxisLimits> for AxisLimits {
    fn from(l: &models::cms::AxisLimits) -> Self {
        Self {
            position_min: l.position_min,
            position_max: l.position_max,
            velocity_max: l.velocity_max,
            acceleration_max: l.acceleration_max,
        }
    }
}

/// x̂ of Table 1 as a state [q, q̇]: the neutral pose of `models::cms` ([`NEUTRAL_POSE`],
/// the one owner of it) at rest.
///
/// [`NEUTRAL_POSE`]: models::cms::NEUTRAL_POSE
pub fn neutral_state() -> [f64; 2 * N_AXES] {
    let mut x = [0.0; 2 * N_AXES];
    x[..N_AXES].copy_from_slice(&models::cms::NEUTRAL_POSE);
    x
}

/// The braking ("stoppability") constraint q̇² ≤ 2·a_b·(distance to the limit), a_b =
/// `acceleration_fraction`·acceleration_max, so every planned state can stop inside its limits.
/// The set it defines is convex; it is linearised as the intersection of the chords between
/// points of its boundary at the speeds 0 < s_1 < … < s_4 = velocity_max (a piecewise-linear
/// inner approximation: every state satisfying the rows satisfies the quadratic condition).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BrakingSettings {
    /// Fraction of the acceleration limit assumed for braking in the constraint (0, 1].
    /// Default 0.9 (headroom for the set-point filter and the plant's servo).
    pub acceleration_fraction: f64,
    /// Chord end speeds as fractions of velocity_max, strictly increasing, the last one 1.
    /// Default [0.125, 0.25, 0.5, 1.0].
    pub chord_speed_fractions: [f64; crate::dims::BRAKE_CHORDS],
}

impl Default for BrakingSettings {
    fn default() -> Self {
        Self {
            acceleration_fraction: 0.9,
            chord_speed_fractions: [0.125, 0.25, 0.5, 1.0],
        }
    }
}

/// Constraint on the terminal state of the horizon.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum TerminalConstraint {
    /// Every axis at rest at the end of the horizon (q̇_N = 0). Rest is invariant (stay there),
    /// so the shifted plan plus one stage at rest is feasible again: the QPs stay feasible from
    /// cycle to cycle (recursive feasibility) while the plant follows the plan. Costly for
    /// short horizons (the plan must stop within Tp).
    Rest,
    /// Only the stage bounds apply to x_N (the paper: terminal cost WxN only). Default.
    Free,
}

/// Whether the prediction model contains the oscillation model (section 4.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum OscillationModelConfig {
    /// The OM filters the expected specific force (eq. (13)–(15)).
    Included(OscillationModelParameters),
    /// No OM: the cost tracks the kinematic output y^e directly.
    Excluded,
}

impl Default for OscillationModelConfig {
    fn default() -> Self {
        Self::Included(OscillationModelParameters::default())
    }
}

/// Second-order pair of one OM axis, eq. (12): Ho = (ω²/ω̄²)(s² + 2ζ̄ω̄s + ω̄²)/(s² + 2ζωs + ω²).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OmAxis {
    /// Zero damping ratio ζ̄ (–).
    pub zero_damping: f64,
    /// Zero natural frequency ω̄ (rad/s).
    pub zero_frequency: f64,
    /// Pole damping ratio ζ (–).
    pub pole_damping: f64,
    /// Pole natural frequency ω (rad/s).
    pub pole_frequency: f64,
}

/// The OM of the three specific-force axes. Defaults: Table 2 as corrected in DESIGN.md
/// section 4.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OscillationModelParameters {
    /// [fx, fy, fz] axes.
    pub axes: [OmAxis; 3],
}

impl Default for OscillationModelParameters {
    /// Table 2 as `models::oscillation` defines it (its one owner).
    fn default() -> Self {
        Self::from(&models::oscillation::OscillationModel::default())
    }
}

impl From<&models::oscillation::OscillationAxis> for OmAxis {
    fn from(a: &models::oscillation::OscillationAxis) -> Self {
        Self {
            zero_damping: a.zeros.zeta,
            zero_frequency: a.zeros.omega,
            pole_damping: a.poles.zeta,
            pole_frequency: a.poles.omega,
        }
    }
}

impl From<&models::oscillation::OscillationModel> for OscillationModelParameters {
    fn from(m: &models::oscillation::OscillationModel) -> Self {
        Self {
            axes: m.axes().map(OmAxis::from),
        }
    }
}

/// Fallback behaviour on a failed solve (anything but converged).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FallbackSettings {
    /// Consecutive failed cycles during which the shifted previous plan is followed; after that
    /// the controller brakes every axis to rest. Default 5 (60 ms at 12 ms).
    pub cycles_before_braking: usize,
    /// Real-time-iteration semantics on a time-budget overrun: when the solve ran out of time
    /// after at least one Newton step of this cycle and left a finite iterate, apply that
    /// unfinished iterate's first step (through the safety filter, like every set-point)
    /// instead of the shifted previous plan, and follow it as the plan. Its dynamics hold
    /// exactly; its bounds hold up to the solver's current residual, and the safety filter
    /// keeps the applied step inside the limits and stoppable. A cycle that applies an iterate
    /// does not count as failed. Default true: on a budget the iterate tracks the converged
    /// controller where the shifted plan drifts into braking (`cuebench bench mpc`, issue 16's
    /// closing note); false gives the paper's fallback chain (shifted plan, then braking).
    pub apply_iterate: bool,
    /// Jerk-limited braking (s): > 0 makes the braking plan move each axis's acceleration from
    /// the one applied last towards the braking curve at a jerk of at most a_max/`braking_ramp`
    /// (so a full braking deceleration is reached in this time), and ease it back to zero as
    /// the axis comes to rest, instead of switching to the braking acceleration (0.9·a_max on
    /// every moving axis) in one cycle. The position limits still get the deceleration they
    /// need at once, and each ramped step is held inside the QP's braking chords
    /// (`SafetyFilter::inside_brake_rows`: unclamped, a ramp carried the state where the next
    /// QPs were infeasible). Default 0.5 s (a jerk of at most 2·a_max per s, far below the
    /// solved plans' own); 0: the unramped braking plan (0.9·a_max on every moving axis).
    pub braking_ramp: f64,
}

impl Default for FallbackSettings {
    fn default() -> Self {
        Self {
            cycles_before_braking: 5,
            apply_iterate: true,
            braking_ramp: 0.5,
        }
    }
}

/// A configuration field that failed validation.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("MPC config field `{field}`: {reason}")]
pub struct ConfigError {
    /// Dotted field path, e.g. `weights.input[3]`.
    pub field: String,
    /// What is wrong, with the offending value.
    pub reason: String,
}

fn err(field: impl Into<String>, reason: impl Into<String>) -> ConfigError {
    ConfigError {
        field: field.into(),
        reason: reason.into(),
    }
}

fn check_nonneg(name: &str, values: &[f64]) -> Result<(), ConfigError> {
    for (i, v) in values.iter().enumerate() {
        if !v.is_finite() || *v < 0.0 {
            return Err(err(
                format!("{name}[{i}]"),
                format!("must be finite and >= 0 (got {v})"),
            ));
        }
    }
    Ok(())
}

impl MpcConfig {
    /// Checks every field; the first problem found is returned with its field path.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.horizon_steps < 2 || self.horizon_steps > 100_000 {
            return Err(err(
                "horizon_steps",
                format!("must be in 2..=100000 (got {})", self.horizon_steps),
            ));
        }
        if !(self.cycle_time.is_finite() && self.cycle_time > 0.0 && self.cycle_time < 1.0) {
            return Err(err(
                "cycle_time",
                format!("must be in (0, 1) s (got {})", self.cycle_time),
            ));
        }
        if let GridConfig::Geometric { stages } = self.grid {
            if stages < 2 || stages > self.horizon_steps {
                return Err(err(
                    "grid.geometric.stages",
                    format!(
                        "must be in 2..=horizon_steps ({}) (got {stages})",
                        self.horizon_steps
                    ),
                ));
            }
        }
        let w = &self.weights;
        check_nonneg("weights.output", &w.output)?;
        check_nonneg("weights.state", &w.state)?;
        check_nonneg("weights.terminal", &w.terminal)?;
        for (i, v) in w.input.iter().enumerate() {
            if !v.is_finite() || *v <= 0.0 {
                return Err(err(
                    format!("weights.input[{i}]"),
                    format!("must be finite and > 0 so the QP is strictly convex (got {v})"),
                ));
            }
        }
        let l = &self.limits;
        for i in 0..N_AXES {
            let (lo, hi) = (l.position_min[i], l.position_max[i]);
            if lo.is_nan() || hi.is_nan() || lo >= hi || lo == f64::INFINITY {
                return Err(err(
                    format!("limits.position_min[{i}]/position_max[{i}]"),
                    format!("need position_min < position_max (got {lo} .. {hi})"),
                ));
            }
            if lo.is_finite() != hi.is_finite() {
                return Err(err(
                    format!("limits.position_min[{i}]/position_max[{i}]"),
                    format!(
                        "an axis is either limited on both sides or unlimited (got {lo} .. {hi})"
                    ),
                ));
            }
            for (name, v) in [
                ("velocity_max", l.velocity_max[i]),
                ("acceleration_max", l.acceleration_max[i]),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(err(
                        format!("limits.{name}[{i}]"),
                        format!("must be finite and > 0 (got {v})"),
                    ));
                }
            }
            let n = self.neutral[i];
            if !(n.is_finite() && n > lo && n < hi) {
                return Err(err(
                    format!("neutral[{i}]"),
                    format!("must lie strictly inside the position limits {lo} .. {hi} (got {n})"),
                ));
            }
            let nv = self.neutral[N_AXES + i];
            if !(nv.is_finite() && nv.abs() < l.velocity_max[i]) {
                return Err(err(
                    format!("neutral[{}]", N_AXES + i),
                    format!(
                        "velocity must be finite and inside ±{} (got {nv})",
                        l.velocity_max[i]
                    ),
                ));
            }
        }
        let r = self.fallback.braking_ramp;
        if !(r.is_finite() && r >= 0.0) {
            return Err(err(
                "fallback.braking_ramp",
                format!("must be finite and ≥ 0 s (got {r})"),
            ));
        }
        let b = &self.braking;
        if !(b.acceleration_fraction > 0.0 && b.acceleration_fraction <= 1.0) {
            return Err(err(
                "braking.acceleration_fraction",
                format!("must be in (0, 1] (got {})", b.acceleration_fraction),
            ));
        }
        let f = &b.chord_speed_fractions;
        let increasing = f.windows(2).all(|w| w[0] < w[1]) && f[0] > 0.0;
        if !increasing || f[f.len() - 1] != 1.0 {
            return Err(err(
                "braking.chord_speed_fractions",
                format!("must increase strictly from > 0 and end at 1 (got {f:?})"),
            ));
        }
        if let OscillationModelConfig::Included(p) = &self.oscillation_model {
            for (i, a) in p.axes.iter().enumerate() {
                for (name, v) in [
                    ("zero_damping", a.zero_damping),
                    ("zero_frequency", a.zero_frequency),
                    ("pole_damping", a.pole_damping),
                    ("pole_frequency", a.pole_frequency),
                ] {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(err(
                            format!("oscillation_model.included.axes[{i}].{name}"),
                            format!("must be finite and > 0 (got {v})"),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Total horizon Tp = horizon_steps · cycle_time (s).
    pub fn horizon_time(&self) -> f64 {
        self.horizon_steps as f64 * self.cycle_time
    }
}
