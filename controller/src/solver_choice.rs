//! Which structured QP solver the real-time path uses and with which settings: the controller's
//! wiring, apart from the problem description ([`crate::MpcConfig`] knows no solver, as in
//! acados' split of the OCP from its solver options). Read from a scenario's
//! `[controller.solver]` table; the one place that builds a solver from it.

use serde::{Deserialize, Serialize};

use crate::admm_solver::{AdmmSettings, AdmmSolver};
use crate::alm_solver::{AlmSettings, AlmSolver};
use crate::config::ConfigError;
use crate::solver::QpSolver;

/// The real-time solvers by name.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverKind {
    /// Augmented Lagrangian with semismooth Newton on the Riccati recursion (the default:
    /// converges in one factorisation and a few solves from a warm start).
    #[default]
    Alm,
    /// ADMM with one Riccati factorisation per penalty (kept for comparison).
    Admm,
}

impl SolverKind {
    /// The name as in scenarios and on the command line: `alm` or `admm`.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Alm => "alm",
            SolverKind::Admm => "admm",
        }
    }
}

impl std::str::FromStr for SolverKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "alm" => Ok(SolverKind::Alm),
            "admm" => Ok(SolverKind::Admm),
            other => Err(format!("expected `alm` or `admm`, got `{other}`")),
        }
    }
}

/// The solver and its settings (`[controller.solver]`: `kind = "alm"` or `"admm"`, then any of
/// that solver's settings; omitted ones take their documented defaults). The default is the
/// ALM with [`AlmSettings::default`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SolverSettings {
    /// The augmented Lagrangian solver ([`AlmSolver`]).
    Alm(AlmSettings),
    /// The ADMM solver ([`AdmmSolver`]).
    Admm(AdmmSettings),
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self::default_for(SolverKind::default())
    }
}

impl SolverSettings {
    /// `kind` with its default settings.
    pub fn default_for(kind: SolverKind) -> Self {
        match kind {
            SolverKind::Alm => SolverSettings::Alm(AlmSettings::default()),
            SolverKind::Admm => SolverSettings::Admm(AdmmSettings::default()),
        }
    }

    /// Which solver.
    pub fn kind(&self) -> SolverKind {
        match self {
            SolverSettings::Alm(_) => SolverKind::Alm,
            SolverSettings::Admm(_) => SolverKind::Admm,
        }
    }

    /// The solver with storage for `stages` stages.
    pub fn build(&self, stages: usize) -> Box<dyn QpSolver + Send> {
        match self {
            SolverSettings::Alm(s) => Box::new(AlmSolver::new(s.clone(), stages)),
            SolverSettings::Admm(s) => Box::new(AdmmSolver::new(s.clone(), stages)),
        }
    }

    /// Range checks; the error names the field (relative to `[controller.solver]`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            SolverSettings::Alm(s) => validate_alm(s),
            SolverSettings::Admm(s) => validate_admm(s),
        }
    }
}

fn check(ok: bool, field: &str, reason: impl FnOnce() -> String) -> Result<(), ConfigError> {
    if ok {
        Ok(())
    } else {
        Err(ConfigError {
            field: field.to_string(),
            reason: reason(),
        })
    }
}

fn positive(field: &str, v: f64) -> Result<(), ConfigError> {
    check(v.is_finite() && v > 0.0, field, || {
        format!("must be finite and > 0, got {v}")
    })
}

/// Finite and ≥ `min` (`what` names the bound in the message).
fn at_least(field: &str, v: f64, min: f64, what: &str) -> Result<(), ConfigError> {
    check(v.is_finite() && v >= min, field, || {
        format!("must be finite and ≥ {what}, got {v}")
    })
}

/// In the open interval (lo, hi).
fn inside(field: &str, v: f64, (lo, hi): (f64, f64)) -> Result<(), ConfigError> {
    check(v > lo && v < hi, field, || {
        format!("must be in ({lo}, {hi}), got {v}")
    })
}

fn at_least_one(field: &str, v: usize) -> Result<(), ConfigError> {
    check(v >= 1, field, || format!("must be at least 1, got {v}"))
}

fn validate_alm(s: &AlmSettings) -> Result<(), ConfigError> {
    positive("penalty", s.penalty)?;
    at_least("penalty_max", s.penalty_max, s.penalty, "penalty")?;
    check(
        s.penalty_growth.is_finite() && s.penalty_growth > 1.0,
        "penalty_growth",
        || format!("must be finite and > 1, got {}", s.penalty_growth),
    )?;
    inside("residual_decrease", s.residual_decrease, (0.0, 1.0))?;
    positive("eps_abs", s.eps_abs)?;
    positive("eps_dual_rel", s.eps_dual_rel)?;
    at_least_one("max_iterations", s.max_iterations)?;
    at_least_one("max_outer_iterations", s.max_outer_iterations)
}

fn validate_admm(s: &AdmmSettings) -> Result<(), ConfigError> {
    positive("rho_min", s.rho_min)?;
    at_least("rho_max", s.rho_max, s.rho_min, "rho_min")?;
    check(s.rho >= s.rho_min && s.rho <= s.rho_max, "rho", || {
        format!(
            "must be in [rho_min, rho_max] = [{}, {}], got {}",
            s.rho_min, s.rho_max, s.rho
        )
    })?;
    at_least("sigma", s.sigma, 0.0, "0")?;
    inside("alpha", s.alpha, (0.0, 2.0))?;
    at_least("eps_abs", s.eps_abs, 0.0, "0")?;
    at_least("eps_rel", s.eps_rel, 0.0, "0")?;
    check(s.eps_abs > 0.0 || s.eps_rel > 0.0, "eps_abs", || {
        "eps_abs and eps_rel are both 0: the iteration could never converge".to_string()
    })?;
    at_least_one("max_iterations", s.max_iterations)?;
    at_least_one("check_interval", s.check_interval)?;
    at_least("rho_adapt_factor", s.rho_adapt_factor, 1.0, "1")?;
    positive("screen_fraction", s.screen_fraction)?;
    at_least("screen_margin", s.screen_margin, 0.0, "0")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_the_alm_with_its_default_settings() {
        assert_eq!(
            SolverSettings::default(),
            SolverSettings::Alm(AlmSettings::default())
        );
        assert!(SolverSettings::default().validate().is_ok());
        assert!(SolverSettings::default_for(SolverKind::Admm)
            .validate()
            .is_ok());
    }

    #[test]
    fn a_table_with_only_the_kind_takes_the_defaults_and_settings_override_them() {
        let s: SolverSettings = toml::from_str("kind = \"admm\"\nrho = 0.01\n").unwrap();
        let expected = AdmmSettings {
            rho: 0.01,
            ..AdmmSettings::default()
        };
        assert_eq!(s, SolverSettings::Admm(expected));
        let s: SolverSettings = toml::from_str("kind = \"alm\"").unwrap();
        assert_eq!(s, SolverSettings::default());
    }

    #[test]
    fn a_setting_of_the_other_solver_or_an_unknown_kind_is_rejected() {
        // `rho` is ADMM's; the ALM's settings deny unknown fields.
        let e = toml::from_str::<SolverSettings>("kind = \"alm\"\nrho = 0.01\n").unwrap_err();
        assert!(e.to_string().contains("rho"), "{e}");
        let e = toml::from_str::<SolverSettings>("kind = \"osqp\"").unwrap_err();
        assert!(e.to_string().contains("osqp"), "{e}");
    }

    #[test]
    fn out_of_range_settings_name_their_field() {
        let s = SolverSettings::Alm(AlmSettings {
            penalty_growth: 1.0,
            ..AlmSettings::default()
        });
        assert_eq!(s.validate().unwrap_err().field, "penalty_growth");
        let s = SolverSettings::Admm(AdmmSettings {
            alpha: 2.0,
            ..AdmmSettings::default()
        });
        assert_eq!(s.validate().unwrap_err().field, "alpha");
        let s = SolverSettings::Admm(AdmmSettings {
            rho: 1e7,
            ..AdmmSettings::default()
        });
        assert_eq!(s.validate().unwrap_err().field, "rho");
    }

    #[test]
    fn the_settings_round_trip_through_toml_complete() {
        let s = SolverSettings::default_for(SolverKind::Admm);
        let text = toml::to_string(&s).unwrap();
        assert!(text.contains("kind = \"admm\""), "{text}");
        assert!(text.contains("screen_margin"), "{text}");
        assert_eq!(toml::from_str::<SolverSettings>(&text).unwrap(), s);
    }

    #[test]
    fn kinds_parse_from_their_names() {
        for kind in [SolverKind::Alm, SolverKind::Admm] {
            assert_eq!(kind.name().parse::<SolverKind>(), Ok(kind));
        }
        assert!("clarabel".parse::<SolverKind>().is_err());
    }
}
