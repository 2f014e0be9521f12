//! Dotted scenario keys (`"prediction.edp.alpha"`) turned into nested TOML overlay tables, the
//! form a scenario layer has.

/// Sets `value` at dotted `key` in `table`, creating the tables on the way. A prefix that
/// already holds a non-table value is an error naming the key.
pub fn set_dotted(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.trim().is_empty()) {
        return Err(format!("`{key}` is not a dotted key (empty part)"));
    }
    let (last, prefix) = parts.split_last().expect("split gives at least one part");
    let mut t = table;
    for (i, p) in prefix.iter().enumerate() {
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match entry {
            toml::Value::Table(sub) => sub,
            _ => {
                return Err(format!(
                    "`{key}`: `{}` is already set to a value that is not a table",
                    parts[..=i].join(".")
                ))
            }
        };
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// A table whose keys may be dotted (`{ "vehicle.seed" = 3, controller = { kind = "cwa" } }`)
/// as a nested overlay; later keys win.
pub fn expand_dotted(table: &toml::Table) -> Result<toml::Table, String> {
    let mut out = toml::Table::new();
    for (k, v) in table {
        let v = match v {
            toml::Value::Table(sub) => toml::Value::Table(expand_dotted(sub)?),
            other => other.clone(),
        };
        if let toml::Value::Table(sub) = &v {
            if let Some(existing) = lookup_table(&mut out, k) {
                crate::scenario::deep_merge(existing, sub);
                continue;
            }
        }
        set_dotted(&mut out, k, v)?;
    }
    Ok(out)
}

fn lookup_table<'a>(table: &'a mut toml::Table, key: &str) -> Option<&'a mut toml::Table> {
    let mut t = table;
    for p in key.split('.') {
        t = match t.get_mut(p) {
            Some(toml::Value::Table(sub)) => sub,
            _ => return None,
        };
    }
    Some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dotted_keys_nest_and_merge_with_tables() {
        let t: toml::Table =
            toml::from_str("\"prediction.edp.alpha\" = 2.5\nprediction = { method = \"edp\" }")
                .unwrap();
        let got = expand_dotted(&t).unwrap();
        // By the rule: both keys land in the one [prediction] table.
        let want: toml::Table =
            toml::from_str("[prediction]\nmethod = \"edp\"\n[prediction.edp]\nalpha = 2.5")
                .unwrap();
        assert_eq!(got, want);
    }

    #[test]
    fn a_key_below_a_scalar_is_an_error_naming_it() {
        let mut t: toml::Table = toml::from_str("duration = 3.0").unwrap();
        let e = set_dotted(&mut t, "duration.x", toml::Value::Integer(1)).unwrap_err();
        assert!(e.contains("`duration`"), "{e}");
        assert!(set_dotted(&mut t, "a..b", toml::Value::Integer(1)).is_err());
    }
}
