//! The one scenario registry (name → scenario) that the CLI, the tests and the benchmarks share.

use std::path::Path;

use super::scenario::{parse_layer, Scenario};
use super::scenario_error::ScenarioError;

/// A registered scenario: a name and an overlay on the embedded default.
#[derive(Debug, Clone)]
pub struct ScenarioEntry {
    /// Registry name (`cuebench run --scenario NAME`).
    pub name: String,
    /// One line for listings.
    pub summary: String,
    /// TOML overlay on the embedded default.
    pub overlay: String,
}

const HOVER_CWA: &str = include_str!("../../fixtures/scenarios/hover-cwa.toml");
const HOVER_EDP: &str = include_str!("../../fixtures/scenarios/hover-edp.toml");
const HOVER_RECORDED: &str = include_str!("../../fixtures/scenarios/hover-recorded.toml");
const HOVER_GAMEPAD: &str = include_str!("../../fixtures/scenarios/hover-gamepad.toml");
const HOVER_GUSTS: &str = include_str!("../../fixtures/scenarios/hover-gusts.toml");

/// Reference channels excited by the doublet and sum-of-sines scenarios (Table 3: specific
/// force per axis).
const EXCITED_CHANNELS: [&str; 3] = ["fx", "fy", "fz"];

/// Every registered scenario, in listing order.
pub fn registry() -> Vec<ScenarioEntry> {
    let mut entries = vec![
        ScenarioEntry {
            name: "default".into(),
            summary: "60 s hover, synthetic pilot, PMP, MPMCA with OM, emulated plant, lockstep"
                .into(),
            overlay: String::new(),
        },
        ScenarioEntry {
            name: "hover-cwa".into(),
            summary: "the default hover with the classic washout algorithm".into(),
            overlay: HOVER_CWA.into(),
        },
        ScenarioEntry {
            name: "hover-edp".into(),
            summary: "the default hover with EDP (α = 2.5) instead of PMP".into(),
            overlay: HOVER_EDP.into(),
        },
        ScenarioEntry {
            name: "hover-recorded".into(),
            summary: "the default hover replayed from recorded control inputs".into(),
            overlay: HOVER_RECORDED.into(),
        },
        ScenarioEntry {
            name: "hover-gusts".into(),
            summary: "the default hover in strong gusts (5× disturbance, 3× remnant)".into(),
            overlay: HOVER_GUSTS.into(),
        },
        ScenarioEntry {
            name: "hover-gamepad".into(),
            summary: "the default hover flown with a gamepad in real time (feature `gamepad`)"
                .into(),
            overlay: HOVER_GAMEPAD.into(),
        },
    ];
    for ch in EXCITED_CHANNELS {
        for (suffix, om) in [("", "{ included = {} }"), ("-no-om", "\"excluded\"")] {
            entries.push(ScenarioEntry {
                name: format!("doublet-{ch}{suffix}"),
                summary: format!(
                    "1 m/s² doublets in {ch} every 10 s, MPMCA {} OM (Table 3, Fig. 4/5)",
                    if suffix.is_empty() { "with" } else { "without" }
                ),
                overlay: format!(
                    "name = \"doublet-{ch}{suffix}\"\n\
                     description = \"doublets in {ch}, preview prediction, MPMCA{suffix}\"\n\
                     duration = 30.0\n\
                     [vehicle]\nsource = \"doublet\"\n\
                     [vehicle.doublet]\nchannel = \"{ch}\"\n\
                     [prediction]\nmethod = \"preview\"\n\
                     [controller.mpmca]\noscillation_model = {om}\n"
                ),
            });
        }
        entries.push(ScenarioEntry {
            name: format!("sum-of-sines-{ch}"),
            summary: format!(
                "15 sines 0.3–45 rad/s in {ch}, 3 periods, MPMCA without OM (identification, eq. (9))"
            ),
            overlay: format!(
                "name = \"sum-of-sines-{ch}\"\n\
                 description = \"sum of sines in {ch}, preview prediction, MPMCA without OM\"\n\
                 duration = 60.0\n\
                 [vehicle]\nsource = \"sum_of_sines\"\n\
                 [vehicle.sum_of_sines]\nchannel = \"{ch}\"\n\
                 [prediction]\nmethod = \"preview\"\n\
                 [controller.mpmca]\noscillation_model = \"excluded\"\n"
            ),
        });
    }
    entries
}

/// Comma-separated registered names (for messages).
pub fn registered_names() -> String {
    registry()
        .iter()
        .map(|e| e.name.clone())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The registered scenario `name`.
pub fn by_name(name: &str) -> Result<Scenario, ScenarioError> {
    let entry = registry()
        .into_iter()
        .find(|e| e.name == name)
        .ok_or_else(|| ScenarioError::UnknownName {
            name: name.to_string(),
            known: registered_names(),
        })?;
    let file = format!("registered scenario `{name}`");
    let layer = parse_layer(&entry.overlay, &file)?;
    Scenario::from_layers(vec![(file, layer)])
}

/// A user's scenario text `text` (named `file` in errors), overlaid on the embedded default, or
/// on the registered scenario named by its top-level key `base` if it has one.
pub fn from_overlay_str(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
    let mut layer = parse_layer(text, file)?;
    let mut layers = Vec::new();
    if let Some(base) = layer.remove("base") {
        let Some(base_name) = base.as_str() else {
            return Err(ScenarioError::Key {
                file: file.to_string(),
                path: "base".into(),
                message: "must be a string naming a registered scenario".into(),
            });
        };
        let entry = registry()
            .into_iter()
            .find(|e| e.name == base_name)
            .ok_or_else(|| ScenarioError::Key {
                file: file.to_string(),
                path: "base".into(),
                message: format!(
                    "no registered scenario `{base_name}` (known: {})",
                    registered_names()
                ),
            })?;
        let base_file = format!("registered scenario `{base_name}`");
        layers.push((base_file.clone(), parse_layer(&entry.overlay, &base_file)?));
    }
    layers.push((file.to_string(), layer));
    Scenario::from_layers(layers)
}

/// A user's scenario file, overlaid as [`from_overlay_str`] does.
pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
        file: path.display().to_string(),
        source,
    })?;
    from_overlay_str(&text, &path.display().to_string())
}

/// `--scenario NAME|FILE`: a registered name, else a file path.
pub fn resolve(name_or_file: &str) -> Result<Scenario, ScenarioError> {
    if registry().iter().any(|e| e.name == name_or_file) {
        return by_name(name_or_file);
    }
    let path = Path::new(name_or_file);
    if path.is_file() {
        return from_file(path);
    }
    Err(ScenarioError::UnknownName {
        name: name_or_file.to_string(),
        known: registered_names(),
    })
}
