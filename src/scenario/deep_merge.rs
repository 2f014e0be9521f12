//! Deep merge of TOML tables: how a scenario file overrides the defaults.

/// Merges `overlay` into `base`: a key whose value is a table in both merges recursively; any
/// other value (scalar, array, or a table replacing a non-table) replaces the base value.
pub fn deep_merge(base: &mut toml::Table, overlay: &toml::Table) {
    for (key, value) in overlay {
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(base_sub)), toml::Value::Table(overlay_sub)) => {
                deep_merge(base_sub, overlay_sub)
            }
            _ => {
                base.insert(key.clone(), value.clone());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_tables_merge_and_scalars_replace() {
        let mut base: toml::Table =
            toml::from_str("a = 1\n[t]\nx = 1\ny = [1, 2]\n[t.u]\nz = 3").unwrap();
        let overlay: toml::Table = toml::from_str("[t]\ny = [5]\n[t.u]\nw = 4").unwrap();
        deep_merge(&mut base, &overlay);
        // Expected by the rule: untouched keys stay, arrays replace whole, subtables merge.
        let expected: toml::Table =
            toml::from_str("a = 1\n[t]\nx = 1\ny = [5]\n[t.u]\nz = 3\nw = 4").unwrap();
        assert_eq!(base, expected);
    }
}
