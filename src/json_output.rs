//! The envelope of every `--json` the command line prints: the command's own object with
//! `format_version` ([`JSON_FORMAT_VERSION`]) and, where the command wrote one, `run_folder`
//! (the path as given on the command line). `summary.json` has its own version
//! (`run::SUMMARY_FORMAT_VERSION`) since it is also a file.

use std::path::Path;

use serde_json::Value;

/// Version of the `--json` layouts (raised when a key changes meaning or goes away).
pub const JSON_FORMAT_VERSION: u32 = 1;

/// `value` with `format_version` and `run_folder` (or `null`) added; a value that is not an
/// object (an array of results) goes under `results`.
pub fn envelope(value: Value, folder: Option<&Path>) -> Value {
    let mut object = match value {
        Value::Object(m) => m,
        other => {
            let mut m = serde_json::Map::new();
            m.insert("results".into(), other);
            m
        }
    };
    object.insert("format_version".into(), JSON_FORMAT_VERSION.into());
    object.insert(
        "run_folder".into(),
        folder.map_or(Value::Null, |p| p.display().to_string().into()),
    );
    Value::Object(object)
}

/// Per-axis values as an object keyed by axis (`models::cms::AXIS_KEYS`: `rail`, `a1`…`a6`,
/// `cabin`), the one layout of axis vectors in JSON (`summary.json`, `recording.mcap`'s
/// `cuebench.AxisVector`); NaN becomes `null`.
pub fn per_axis(values: &[f64]) -> Value {
    models::cms::AXIS_KEYS
        .iter()
        .zip(values)
        .map(|(k, v)| ((*k).to_string(), serde_json::json!(v)))
        .collect::<serde_json::Map<_, _>>()
        .into()
}

/// `value` serialised, in the envelope, pretty-printed: what a `--json` prints.
pub fn to_text<T: serde::Serialize>(value: &T, folder: Option<&Path>) -> anyhow::Result<String> {
    Ok(serde_json::to_string_pretty(&envelope(
        serde_json::to_value(value)?,
        folder,
    ))?)
}

/// As [`envelope`], on JSON text (pretty-printed back).
pub fn envelope_text(text: &str, folder: Option<&Path>) -> anyhow::Result<String> {
    let value: Value = serde_json::from_str(text)?;
    Ok(serde_json::to_string_pretty(&envelope(value, folder))?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objects_gain_the_two_keys_and_arrays_are_wrapped() {
        let v = envelope(serde_json::json!({"a": 1}), Some(Path::new("runs/x")));
        assert_eq!(v["a"], 1);
        assert_eq!(v["format_version"], JSON_FORMAT_VERSION);
        assert_eq!(v["run_folder"], "runs/x");
        let w = envelope(serde_json::json!([1, 2]), None);
        assert_eq!(w["results"][1], 2);
        assert!(w["run_folder"].is_null());
    }
}
