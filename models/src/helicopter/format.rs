//! The helicopter model file format (TOML or JSON text) and its validation.
//!
//! ```toml
//! name = "R44 hover"
//! description = "free text"
//! states = ["u", "w", ...]                      # n unique, non-empty names
//! inputs = ["delta_r", "delta_p", "delta_psi", "delta_c"]   # any order
//! outputs = ["u", "v", "w", "p", "q", "r", "ax", "ay", "az", "phi", "theta", "x", "y", "h", "psi"]
//! A = [[...], ...]   # n×n, rows
//! B = [[...], ...]   # n×4
//! C = [[...], ...]   # 15×n
//! D = [[...], ...]   # 15×4
//! ```
//! Inputs and outputs must be exactly the names of [`INPUT_NAMES`] and [`OUTPUT_NAMES`] (in any
//! order); units as documented on [`super::HelicopterOutputs`].

use super::{HelicopterModel, INPUT_NAMES, OUTPUT_NAMES};
use crate::lti::StateSpace;
use nalgebra::DMatrix;

/// A bad model file: the source name (file), the field, and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{source_name}: field `{field}`: {message}")]
pub struct ModelFormatError {
    /// Where the text came from (file name given by the caller).
    pub source_name: String,
    /// The offending field (`A`, `C[3][2]`, `outputs`, … or `(syntax)`).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// The file as written (serde).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ModelFile {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub states: Vec<String>,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
    #[serde(rename = "C")]
    pub c: Vec<Vec<f64>>,
    #[serde(rename = "D")]
    pub d: Vec<Vec<f64>>,
}

fn error(source: &str, field: impl Into<String>, message: impl Into<String>) -> ModelFormatError {
    ModelFormatError {
        source_name: source.to_string(),
        field: field.into(),
        message: message.into(),
    }
}

pub(crate) fn parse_toml(text: &str, source: &str) -> Result<ModelFile, ModelFormatError> {
    toml::from_str(text).map_err(|e| error(source, "(syntax)", e.to_string().trim_end()))
}

pub(crate) fn parse_json(text: &str, source: &str) -> Result<ModelFile, ModelFormatError> {
    serde_json::from_str(text).map_err(|e| error(source, "(syntax)", e.to_string()))
}

/// Unique, non-empty names; if `allowed` is given every name must be one of them and all of
/// them must appear. Returns, for each allowed name in order, its position in `names`.
fn check_names(
    source: &str,
    field: &str,
    names: &[String],
    allowed: Option<&[&str]>,
) -> Result<Vec<usize>, ModelFormatError> {
    for (i, n) in names.iter().enumerate() {
        if n.trim().is_empty() {
            return Err(error(source, format!("{field}[{i}]"), "empty name"));
        }
        if let Some(j) = names[..i].iter().position(|m| m == n) {
            return Err(error(
                source,
                format!("{field}[{i}]"),
                format!("duplicate name `{n}` (also at index {j})"),
            ));
        }
        if let Some(allowed) = allowed {
            if !allowed.contains(&n.as_str()) {
                return Err(error(
                    source,
                    format!("{field}[{i}]"),
                    format!("unknown name `{n}`; expected one of {}", allowed.join(", ")),
                ));
            }
        }
    }
    match allowed {
        None => Ok((0..names.len()).collect()),
        Some(allowed) => allowed
            .iter()
            .map(|a| {
                names
                    .iter()
                    .position(|n| n == a)
                    .ok_or_else(|| error(source, field, format!("missing required name `{a}`")))
            })
            .collect(),
    }
}

/// A rows×cols matrix from nested rows, checking shape and finiteness.
fn matrix(
    source: &str,
    field: &str,
    rows: &[Vec<f64>],
    n_rows: usize,
    n_cols: usize,
    rows_meaning: &str,
    cols_meaning: &str,
) -> Result<DMatrix<f64>, ModelFormatError> {
    if rows.len() != n_rows {
        return Err(error(
            source,
            field,
            format!(
                "has {} rows, expected {n_rows} ({rows_meaning})",
                rows.len()
            ),
        ));
    }
    let mut m = DMatrix::zeros(n_rows, n_cols);
    for (i, row) in rows.iter().enumerate() {
        if row.len() != n_cols {
            return Err(error(
                source,
                format!("{field}[{i}]"),
                format!(
                    "has {} columns, expected {n_cols} ({cols_meaning})",
                    row.len()
                ),
            ));
        }
        for (j, &v) in row.iter().enumerate() {
            if !v.is_finite() {
                return Err(error(
                    source,
                    format!("{field}[{i}][{j}]"),
                    format!("value {v} is not finite"),
                ));
            }
            m[(i, j)] = v;
        }
    }
    Ok(m)
}

/// Validate a parsed file and build the model, with inputs and outputs reordered to
/// [`INPUT_NAMES`] / [`OUTPUT_NAMES`].
pub(crate) fn validate(file: ModelFile, source: &str) -> Result<HelicopterModel, ModelFormatError> {
    check_names(source, "states", &file.states, None)?;
    if file.states.is_empty() {
        return Err(error(source, "states", "at least one state is required"));
    }
    let input_pos = check_names(source, "inputs", &file.inputs, Some(&INPUT_NAMES))?;
    let output_pos = check_names(source, "outputs", &file.outputs, Some(&OUTPUT_NAMES))?;
    let (n, m, p) = (file.states.len(), file.inputs.len(), file.outputs.len());
    let a = matrix(
        source,
        "A",
        &file.a,
        n,
        n,
        "number of states",
        "number of states",
    )?;
    let b = matrix(
        source,
        "B",
        &file.b,
        n,
        m,
        "number of states",
        "number of inputs",
    )?;
    let c = matrix(
        source,
        "C",
        &file.c,
        p,
        n,
        "number of outputs",
        "number of states",
    )?;
    let d = matrix(
        source,
        "D",
        &file.d,
        p,
        m,
        "number of outputs",
        "number of inputs",
    )?;
    let b = DMatrix::from_fn(n, INPUT_NAMES.len(), |i, j| b[(i, input_pos[j])]);
    let c = DMatrix::from_fn(OUTPUT_NAMES.len(), n, |i, j| c[(output_pos[i], j)]);
    let d = DMatrix::from_fn(OUTPUT_NAMES.len(), INPUT_NAMES.len(), |i, j| {
        d[(output_pos[i], input_pos[j])]
    });
    let system =
        StateSpace::new(a, b, c, d).map_err(|e| error(source, "(matrices)", e.to_string()))?;
    Ok(HelicopterModel::from_parts(
        file.name,
        file.description,
        file.states,
        system,
    ))
}

/// The file form of a model (inputs/outputs in canonical order).
pub(crate) fn to_file(model: &HelicopterModel) -> ModelFile {
    let rows = |m: &DMatrix<f64>| -> Vec<Vec<f64>> {
        m.row_iter().map(|r| r.iter().copied().collect()).collect()
    };
    let s = model.system();
    ModelFile {
        name: model.name().to_string(),
        description: model.description().to_string(),
        states: model.state_names().to_vec(),
        inputs: INPUT_NAMES.iter().map(|s| s.to_string()).collect(),
        outputs: OUTPUT_NAMES.iter().map(|s| s.to_string()).collect(),
        a: rows(s.a()),
        b: rows(s.b()),
        c: rows(s.c()),
        d: rows(s.d()),
    }
}

/// TOML text of a file, one matrix row per line (readable diffs). Floats use Rust's shortest
/// round-trip form, so parsing gives back the same bits.
pub(crate) fn to_toml_text(file: &ModelFile) -> String {
    let quote = |s: &str| toml::Value::String(s.to_string()).to_string();
    let names = |v: &[String]| {
        let items: Vec<String> = v.iter().map(|s| quote(s)).collect();
        format!("[{}]", items.join(", "))
    };
    let matrix = |m: &[Vec<f64>]| {
        let rows: Vec<String> = m
            .iter()
            .map(|r| {
                let items: Vec<String> = r.iter().map(|v| format!("{v:?}")).collect();
                format!("  [{}],", items.join(", "))
            })
            .collect();
        format!("[\n{}\n]", rows.join("\n"))
    };
    format!(
        "name = {}\ndescription = {}\nstates = {}\ninputs = {}\noutputs = {}\n\
         A = {}\nB = {}\nC = {}\nD = {}\n",
        quote(&file.name),
        quote(&file.description),
        names(&file.states),
        names(&file.inputs),
        names(&file.outputs),
        matrix(&file.a),
        matrix(&file.b),
        matrix(&file.c),
        matrix(&file.d),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helicopter::{DEFAULT_FIXTURE_NAME, DEFAULT_FIXTURE_TOML};

    fn load_err(text: &str) -> ModelFormatError {
        HelicopterModel::from_toml_str(text, "bad.toml").unwrap_err()
    }

    fn edit(from: &str, to: &str) -> String {
        assert!(DEFAULT_FIXTURE_TOML.contains(from), "fixture lacks {from}");
        DEFAULT_FIXTURE_TOML.replacen(from, to, 1)
    }

    #[test]
    fn wrong_dimensions_name_the_field() {
        // Drop the first entry of C's first row (the u row starts with −33.51312).
        let text = edit("C = [\n  [-33.51312, ", "C = [\n  [");
        let e = load_err(&text);
        assert_eq!(
            (e.source_name.as_str(), e.field.as_str()),
            ("bad.toml", "C[0]")
        );
        assert!(e.message.contains("14 columns, expected 15"), "{e}");
        // Remove a whole row of D.
        let e = load_err(&edit("D = [\n  [0.0, 0.0, 0.0, 0.0],\n", "D = [\n"));
        assert_eq!(e.field, "D");
        assert!(
            e.to_string()
                .starts_with("bad.toml: field `D`: has 14 rows, expected 15"),
            "{e}"
        );
    }

    #[test]
    fn non_finite_values_name_the_entry() {
        let e = load_err(&edit("A = [\n  [0.0, 1.0", "A = [\n  [0.0, nan"));
        assert_eq!(e.field, "A[0][1]");
        assert!(e.message.contains("not finite"));
        let e = load_err(&edit("B = [\n  [0.0, 0.0", "B = [\n  [0.0, inf"));
        assert_eq!(e.field, "B[0][1]");
    }

    #[test]
    fn unknown_duplicate_and_missing_names() {
        let e = load_err(&edit("\"ax\"", "\"acc_x\""));
        assert_eq!(e.field, "outputs[6]");
        assert!(e.message.contains("unknown name `acc_x`"), "{e}");
        let e = load_err(&edit("\"lon_xi1\"", "\"lon_xi0\""));
        assert_eq!(e.field, "states[1]");
        assert!(e.message.contains("duplicate name `lon_xi0`"), "{e}");
        let e = load_err(&edit("\"delta_c\"]", "\"delta_c\", \"delta_x\"]"));
        assert_eq!(e.field, "inputs[4]");
        let e = load_err(&edit("name = ", "colour = \"red\"\nname = "));
        assert_eq!(e.field, "(syntax)");
        assert!(e.message.contains("colour"), "{e}");
    }

    #[test]
    fn json_and_reordered_files_load_to_the_same_model() {
        let model =
            HelicopterModel::from_toml_str(DEFAULT_FIXTURE_TOML, DEFAULT_FIXTURE_NAME).unwrap();
        let mut file = to_file(&model);
        // Swap two inputs and two outputs (with their columns/rows): canonical order is restored.
        file.inputs.swap(0, 3);
        for row in file.b.iter_mut().chain(file.d.iter_mut()) {
            row.swap(0, 3);
        }
        file.outputs.swap(1, 13);
        file.c.swap(1, 13);
        file.d.swap(1, 13);
        let json = serde_json::to_string(&file).unwrap();
        let back = HelicopterModel::from_str_by_extension(&json, "model.json").unwrap();
        assert_eq!(back, model);
        let toml_back = HelicopterModel::from_toml_str(&model.to_toml_string(), "x.toml").unwrap();
        assert_eq!(toml_back, model);
        let e = HelicopterModel::from_json_str("{\"name\": 3}", "m.json").unwrap_err();
        assert!(e.to_string().starts_with("m.json: field `(syntax)`"), "{e}");
    }
}
