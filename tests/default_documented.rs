//! Issue 19: the embedded `default.toml` documents every key of the typed sections
//! (`[controller.mpmca]`, `[controller.solver]`, `[plant]`), whose values it leaves to their
//! owners. Every key the complete saved scenario writes for them (every default expanded,
//! `Scenario::merged_toml`), and every setting of the solver not chosen by default, must be
//! named in the file's comments, so a key added to `MpcConfig`, `PlantConfig` or a solver's
//! settings without its documentation fails here.

use cuebench::scenario::Scenario;

/// Every key name in `value`, nested tables and arrays of tables included.
fn keys(value: &toml::Value, out: &mut Vec<String>) {
    match value {
        toml::Value::Table(t) => {
            for (k, v) in t {
                out.push(k.clone());
                keys(v, out);
            }
        }
        toml::Value::Array(a) => a.iter().for_each(|v| keys(v, out)),
        _ => {}
    }
}

#[test]
fn every_key_of_the_typed_sections_is_documented_in_default_toml() {
    let text = include_str!("../fixtures/scenarios/default.toml");
    let comments: String = text
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix('#'))
        .collect::<Vec<_>>()
        .join("\n");
    let saved: toml::Table = Scenario::default_embedded().merged_toml().parse().unwrap();
    let mut names = Vec::new();
    keys(&saved["controller"]["mpmca"], &mut names);
    keys(&saved["controller"]["solver"], &mut names);
    keys(&saved["plant"], &mut names);
    let admm = controller::SolverSettings::default_for(controller::SolverKind::Admm);
    keys(&toml::Value::try_from(&admm).unwrap(), &mut names);
    // What the expansion writes: well beyond the two keys the file sets.
    assert!(names.len() >= 30, "{names:?}");
    let undocumented: Vec<&String> = names
        .iter()
        .filter(|k| {
            !comments
                .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                .any(|w| w == k.as_str())
        })
        .collect();
    assert!(
        undocumented.is_empty(),
        "keys written by the saved scenario but not documented in default.toml: {undocumented:?}"
    );
}
