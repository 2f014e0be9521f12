//! A scenario: everything one run needs, parsed from the embedded default plus overlays.

use plant::PlantConfig;
use serde::de::DeserializeOwned;
use serde::Deserialize;

use super::deep_merge::deep_merge;
use super::limits::{
    check_duration, DURATION_MAX_S, HORIZON_STEPS_MAX, SINE_COUNT_MAX, STEP_MAX_S, STEP_MIN_S,
};
use super::scenario_error::ScenarioError;
use super::scenario_sections::{
    ClockSettings, ControllerSettings, PredictionMethod, PredictionSettings,
};
use crate::vehicle::{VehicleSettings, VehicleSource};

/// The embedded default scenario: every scenario is an overlay on this text.
pub const DEFAULT_SCENARIO_TOML: &str = include_str!("../../fixtures/scenarios/default.toml");
/// Name under which the embedded default appears in error messages.
pub const DEFAULT_SCENARIO_FILE: &str = "fixtures/scenarios/default.toml (embedded)";

/// One run's complete description (see `fixtures/scenarios/default.toml` for every key, its
/// unit and its default).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used in run-folder names.
    pub name: String,
    /// One line for humans.
    pub description: String,
    /// Simulated session length, s.
    pub duration: f64,
    /// The vehicle node.
    pub vehicle: VehicleSettings,
    /// The predictor.
    pub prediction: PredictionSettings,
    /// The controller.
    pub controller: ControllerSettings,
    /// The emulated plant (`[plant]`, the emulator's [`PlantConfig`]: every key optional,
    /// defaults documented on its fields and in `fixtures/scenarios/default.toml`), typed and
    /// range-checked when the scenario is loaded.
    pub plant: PlantConfig,
    /// The clock.
    pub clock: ClockSettings,
    /// Where every key came from (for error messages) and the merged table.
    #[serde(skip)]
    origins: Origins,
}

/// The layers a scenario was merged from, lowest first, and the merged result.
#[derive(Debug, Clone, Default)]
struct Origins {
    layers: Vec<(String, toml::Table)>,
    merged: toml::Table,
}

impl Origins {
    /// The file of the topmost layer that sets `path` or one of its parents to a non-table
    /// value, or that sets the key itself; the default file otherwise.
    fn file_of(&self, path: &[String]) -> &str {
        for (file, table) in self.layers.iter().rev() {
            if sets_path(table, path) {
                return file;
            }
        }
        self.layers
            .first()
            .map(|(f, _)| f.as_str())
            .unwrap_or(DEFAULT_SCENARIO_FILE)
    }
}

/// Whether `table` sets the key at `path`, or a prefix of it to a non-table value.
fn sets_path(table: &toml::Table, path: &[String]) -> bool {
    let Some((first, rest)) = path.split_first() else {
        return false;
    };
    match table.get(first) {
        None => false,
        Some(toml::Value::Table(sub)) if !rest.is_empty() => sets_path(sub, rest),
        Some(_) => true,
    }
}

/// Parses TOML text of one layer; `file` names it in errors.
pub(super) fn parse_layer(text: &str, file: &str) -> Result<toml::Table, ScenarioError> {
    toml::from_str::<toml::Table>(text).map_err(|e| ScenarioError::Syntax {
        file: file.to_string(),
        message: e.to_string().trim_end().to_string(),
    })
}

impl Scenario {
    /// Builds a scenario from layers (file name, table), lowest first, on top of the embedded
    /// default. Unknown, missing and mistyped keys and invalid values are errors naming the
    /// key path and the layer's file.
    pub fn from_layers(layers: Vec<(String, toml::Table)>) -> Result<Scenario, ScenarioError> {
        let mut all = vec![(
            DEFAULT_SCENARIO_FILE.to_string(),
            parse_layer(DEFAULT_SCENARIO_TOML, DEFAULT_SCENARIO_FILE)?,
        )];
        all.extend(layers);
        let mut merged = toml::Table::new();
        for (_, t) in &all {
            deep_merge(&mut merged, t);
        }
        let origins = Origins {
            layers: all,
            merged,
        };
        let mut scenario: Scenario =
            deserialize_at(&origins, &[], toml::Value::Table(origins.merged.clone()))?;
        scenario.origins = origins;
        scenario.validate()?;
        scenario.check_typed_sections()?;
        Ok(scenario)
    }

    /// The embedded default scenario.
    pub fn default_embedded() -> Scenario {
        // The embedded text is checked by a test; a failure here is a build defect.
        Self::from_layers(Vec::new()).expect("embedded default scenario is valid")
    }

    /// Short label of the controller: "mpmca" or "cwa".
    pub fn controller_label(&self) -> &'static str {
        match self.controller.kind {
            super::scenario_sections::ControllerKind::Mpmca => "mpmca",
            super::scenario_sections::ControllerKind::Cwa => "cwa",
        }
    }

    /// Short label of the predictor: "pmp", "edp α=2.5" or "preview".
    pub fn prediction_label(&self) -> String {
        match self.prediction.method {
            PredictionMethod::Pmp => "pmp".into(),
            PredictionMethod::Edp => format!("edp α={}", self.prediction.edp.alpha),
            PredictionMethod::Preview => "preview".into(),
        }
    }

    /// The scenario that runs, as TOML, complete: the merged layers (the embedded default
    /// sets every key of the sections without serde defaults) with the typed
    /// `[controller.mpmca]`, `[controller.solver]` and `[plant]` written back from their values,
    /// every default expanded. Loading this text again gives the same scenario (the run
    /// folder's `scenario.toml`; tests `tests/scenario_round_trip.rs` and
    /// `scenario::tests`).
    pub fn merged_toml(&self) -> String {
        let mut merged = self.origins.merged.clone();
        let typed = |v: Result<toml::Value, toml::ser::Error>| v.ok();
        if let Some(toml::Value::Table(c)) = merged.get_mut("controller") {
            if let Some(v) = typed(toml::Value::try_from(&self.controller.mpmca)) {
                c.insert("mpmca".to_string(), v);
            }
            if let Some(v) = typed(toml::Value::try_from(&self.controller.solver)) {
                c.insert("solver".to_string(), v);
            }
        }
        if let Some(v) = typed(toml::Value::try_from(&self.plant)) {
            merged.insert("plant".to_string(), v);
        }
        toml::to_string(&merged).unwrap_or_default()
    }

    /// This scenario with one more layer on top (e.g. the command line's overrides, named
    /// `file` in errors), merged and validated like a file: the saved scenario then records
    /// the override, and a bad value is an error naming its key.
    pub fn with_layer(&self, file: &str, layer: toml::Table) -> Result<Scenario, ScenarioError> {
        let mut layers: Vec<(String, toml::Table)> =
            self.origins.layers.iter().skip(1).cloned().collect();
        layers.push((file.to_string(), layer));
        Scenario::from_layers(layers)
    }

    /// The file of the topmost layer that sets the key at dotted `path` (`remnant_rms[1]` is
    /// set by the layer that sets `remnant_rms`); the embedded default otherwise.
    pub(super) fn file_of_key(&self, path: &str) -> &str {
        let keys: Vec<String> = path
            .split('.')
            .map(|k| k.split('[').next().unwrap_or(k).to_string())
            .collect();
        self.origins.file_of(&keys)
    }

    /// An error about the key at dotted `path`, attributed to the layer that set it.
    pub fn key_error(&self, path: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Key {
            file: self.file_of_key(path).to_string(),
            path: path.to_string(),
            message: message.into(),
        }
    }

    /// Range and consistency checks that types alone cannot express.
    fn validate(&self) -> Result<(), ScenarioError> {
        let positive = |path: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(self.key_error(path, format!("must be finite and > 0, got {v}")))
            }
        };
        let non_negative = |path: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(self.key_error(path, format!("must be finite and ≥ 0, got {v}")))
            }
        };
        let step = |path: &str, v: f64| {
            if (STEP_MIN_S..=STEP_MAX_S).contains(&v) {
                Ok(())
            } else {
                Err(self.key_error(
                    path,
                    format!("must be seconds in [{STEP_MIN_S}, {STEP_MAX_S}], got {v:?}"),
                ))
            }
        };
        // Times within a session: finite, ≥ 0 and at most the longest session.
        let session_time = |path: &str, v: f64| {
            if v.is_finite() && (0.0..=DURATION_MAX_S).contains(&v) {
                Ok(())
            } else {
                Err(self.key_error(
                    path,
                    format!("must be seconds in [0, {DURATION_MAX_S}], got {v:?}"),
                ))
            }
        };
        check_duration(self.duration).map_err(|m| self.key_error("duration", m))?;
        let v = &self.vehicle;
        step("vehicle.dt", v.dt)?;
        let s = &v.synthetic;
        non_negative("vehicle.synthetic.parameter_spread", s.parameter_spread)?;
        for (i, x) in s.remnant_rms.iter().enumerate() {
            non_negative(&format!("vehicle.synthetic.remnant_rms[{i}]"), *x)?;
        }
        for (i, x) in s.disturbance_rms.iter().enumerate() {
            non_negative(&format!("vehicle.synthetic.disturbance_rms[{i}]"), *x)?;
        }
        non_negative("vehicle.synthetic.remnant_scale", s.remnant_scale)?;
        non_negative("vehicle.synthetic.disturbance_scale", s.disturbance_scale)?;
        positive("vehicle.synthetic.remnant_bandwidth", s.remnant_bandwidth)?;
        positive(
            "vehicle.synthetic.disturbance_bandwidth",
            s.disturbance_bandwidth,
        )?;
        let lti_key = |section: &str, e: models::lti::LtiError| match e {
            models::lti::LtiError::InvalidParameter { name, reason } => {
                self.key_error(&format!("{section}.parameters.{name}"), reason)
            }
            other => self.key_error(section, other.to_string()),
        };
        let perception = "vehicle.synthetic.motion_perception";
        s.motion_perception
            .parameters
            .validate()
            .map_err(|e| lti_key(perception, e))?;
        let feedthrough = "vehicle.synthetic.biodynamic_feedthrough";
        s.biodynamic_feedthrough
            .parameters
            .validate()
            .map_err(|e| lti_key(feedthrough, e))?;
        if s.feels_motion() && v.source != VehicleSource::Synthetic {
            let key = if s.motion_perception.enabled {
                perception
            } else {
                feedthrough
            };
            return Err(self.key_error(
                &format!("{key}.enabled"),
                "only the synthetic pilot (vehicle.source = \"synthetic\") feels the motion",
            ));
        }
        let d = &v.doublet;
        positive("vehicle.doublet.half_period", d.half_period)?;
        session_time("vehicle.doublet.half_period", d.half_period)?;
        session_time("vehicle.doublet.start", d.start)?;
        if !(d.amplitude.is_finite()) {
            return Err(self.key_error("vehicle.doublet.amplitude", "must be finite"));
        }
        if d.repeat != 0.0 && !(d.repeat.is_finite() && d.repeat >= 2.0 * d.half_period) {
            return Err(self.key_error(
                "vehicle.doublet.repeat",
                format!(
                    "must be 0 (once) or ≥ 2 · half_period = {}, got {}",
                    2.0 * d.half_period,
                    d.repeat
                ),
            ));
        }
        let m = &v.sum_of_sines;
        positive("vehicle.sum_of_sines.frequency_min", m.frequency_min)?;
        positive("vehicle.sum_of_sines.period", m.period)?;
        session_time("vehicle.sum_of_sines.period", m.period)?;
        non_negative("vehicle.sum_of_sines.rms", m.rms)?;
        if !(m.frequency_max.is_finite() && m.frequency_max > m.frequency_min) {
            return Err(self.key_error(
                "vehicle.sum_of_sines.frequency_max",
                format!("must be > frequency_min = {}", m.frequency_min),
            ));
        }
        let base = 2.0 * std::f64::consts::PI / m.period;
        let available = (m.frequency_max / base).floor() - (m.frequency_min / base).ceil() + 1.0;
        let available = available.min(SINE_COUNT_MAX as f64);
        if m.count == 0 || (m.count as f64) > available {
            return Err(self.key_error(
                "vehicle.sum_of_sines.count",
                format!(
                    "must be ≥ 1 and ≤ {available} (the multiples of 2π/period in the band, \
                     at most {SINE_COUNT_MAX}), got {}",
                    m.count
                ),
            ));
        }
        if let Err((field, message)) = v.gamepad.validate() {
            return Err(self.key_error(&format!("vehicle.gamepad.{field}"), message));
        }
        let p = &self.prediction;
        step("prediction.dt", p.dt)?;
        let ratio = p.dt / v.dt;
        if (ratio - ratio.round()).abs() > 1e-9 || ratio.round() < 1.0 {
            return Err(self.key_error(
                "prediction.dt",
                format!(
                    "must be an integer multiple of vehicle.dt = {} s, got {} s",
                    v.dt, p.dt
                ),
            ));
        }
        if !(1..=HORIZON_STEPS_MAX).contains(&p.horizon_steps) {
            return Err(self.key_error(
                "prediction.horizon_steps",
                format!(
                    "must be in 1..={HORIZON_STEPS_MAX} (the rows one reference datagram \
                     carries), got {}",
                    p.horizon_steps
                ),
            ));
        }
        non_negative("prediction.edp.alpha", p.edp.alpha)?;
        let helicopter = matches!(
            v.source,
            VehicleSource::Synthetic | VehicleSource::Recorded | VehicleSource::Gamepad
        );
        match p.method {
            PredictionMethod::Pmp if !helicopter => {
                return Err(self.key_error(
                    "prediction.method",
                    "\"pmp\" needs a helicopter source (synthetic, recorded or gamepad)",
                ))
            }
            PredictionMethod::Preview if helicopter => {
                return Err(self.key_error(
                    "prediction.method",
                    "\"preview\" needs a doublet or sum_of_sines source (a helicopter's future is unknown)",
                ))
            }
            _ => {}
        }
        let c = &self.clock;
        let within = |path: &str, v: f64, lo: f64, hi: f64| {
            if (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(self.key_error(path, format!("must be seconds in [{lo}, {hi}], got {v:?}")))
            }
        };
        within("clock.vehicle_silence", c.vehicle_silence, 0.05, 60.0)?;
        within("clock.vehicle_wait", c.vehicle_wait, 0.05, 600.0)?;
        within("clock.washout", c.washout, 0.0, 60.0)?;
        if let Err((field, message)) = self.controller.cwa.validate() {
            return Err(self.key_error(&format!("controller.cwa.{field}"), message));
        }
        Ok(())
    }
}

/// Deserialises `value` found at key path `prefix` with full-path error reporting.
fn deserialize_at<T: DeserializeOwned>(
    origins: &Origins,
    prefix: &[String],
    value: toml::Value,
) -> Result<T, ScenarioError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let mut keys: Vec<String> = prefix.to_vec();
        let mut shown: Vec<String> = prefix.to_vec();
        for seg in e.path().iter() {
            match seg {
                serde_path_to_error::Segment::Map { key } => {
                    keys.push(key.clone());
                    shown.push(key.clone());
                }
                serde_path_to_error::Segment::Seq { index } => {
                    if let Some(last) = shown.last_mut() {
                        last.push_str(&format!("[{index}]"));
                    }
                }
                _ => {}
            }
        }
        let message = e.inner().message().to_string();
        ScenarioError::Key {
            file: origins.file_of(&keys).to_string(),
            path: if shown.is_empty() {
                "(top level)".to_string()
            } else {
                shown.join(".")
            },
            message,
        }
    })
}
