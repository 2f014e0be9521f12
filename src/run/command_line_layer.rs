//! The command line's overrides of a scenario (`--duration-s`, `--realtime`) as one more layer
//! named `(command line)`, so the saved `scenario.toml` is what ran.

use crate::scenario::{ClockMode, Scenario};

/// What the command line overrides (`None`: the scenario's own value).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CommandLineOverrides {
    /// Session length, s (checked by the caller against `scenario::limits::check_duration`).
    pub duration_s: Option<f64>,
    /// `[clock] mode`.
    pub clock: Option<ClockMode>,
}

/// `scenario` with `overrides` as a last layer `(command line)`; unchanged without any.
pub fn with_command_line(
    scenario: Scenario,
    overrides: CommandLineOverrides,
) -> anyhow::Result<Scenario> {
    let mut layer = toml::Table::new();
    if let Some(d) = overrides.duration_s {
        layer.insert("duration".into(), toml::Value::Float(d));
    }
    if let Some(mode) = overrides.clock {
        let word = match mode {
            ClockMode::Lockstep => "lockstep",
            ClockMode::Realtime => "realtime",
        };
        let mut clock = toml::Table::new();
        clock.insert("mode".into(), toml::Value::String(word.into()));
        layer.insert("clock".into(), toml::Value::Table(clock));
    }
    if layer.is_empty() {
        return Ok(scenario);
    }
    Ok(scenario.with_layer("(command line)", layer)?)
}

/// The scenario `name` (a registered name or a file, [`crate::scenario::resolve`]) with the
/// command line's `--realtime` as a layer on `[clock] mode` when `realtime` is set: how
/// `cuebench mpmca`, `plant` and `vehicle` read theirs, so the pacing, the reference mode and
/// the step budget of each process follow from its scenario's one clock mode.
pub fn resolve_with_realtime_flag(name: &str, realtime: bool) -> anyhow::Result<Scenario> {
    with_command_line(
        crate::scenario::resolve(name)?,
        CommandLineOverrides {
            clock: realtime.then_some(ClockMode::Realtime),
            ..CommandLineOverrides::default()
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_reach_the_scenario_and_its_saved_text() {
        let base = Scenario::default_embedded();
        assert_eq!(base.clock.mode, ClockMode::Lockstep);
        let s = with_command_line(
            base,
            CommandLineOverrides {
                duration_s: Some(1.5),
                clock: Some(ClockMode::Realtime),
            },
        )
        .unwrap();
        assert_eq!((s.duration, s.clock.mode), (1.5, ClockMode::Realtime));
        let saved = s.merged_toml();
        assert!(saved.contains("duration = 1.5"), "{saved}");
        assert!(saved.contains("mode = \"realtime\""), "{saved}");
    }

    #[test]
    fn no_override_leaves_the_scenario_as_it_was() {
        let base = Scenario::default_embedded();
        let s = with_command_line(base.clone(), CommandLineOverrides::default()).unwrap();
        assert_eq!(s.merged_toml(), base.merged_toml());
    }
}
