//! One owner per model fact (issue 20): the axis limits live in the kinematic fixture
//! (`fixtures/cms.urdf`, `fixtures/cms_limits.toml`), x̂ in `models::cms::NEUTRAL_POSE`, Table 2
//! in `models/src/oscillation.rs`. This test reads every non-test Rust source of the workspace
//! (test files, `tests/` and `benches/` folders and everything after a file's `#[cfg(test)]` are
//! left out, as are comments) and fails if a file other than the owner writes enough of a
//! fact's numbers to be a copy of it.

use std::path::{Path, PathBuf};

/// A model fact: its distinctive numeric literals, the files allowed to write them, and how
/// many of them make a copy.
struct Fact {
    name: &'static str,
    literals: &'static [&'static str],
    owners: &'static [&'static str],
    copy_at: usize,
}

const FACTS: &[Fact] = &[
    Fact {
        name: "axis limits (DESIGN.md section 4 table)",
        literals: &[
            "2.1447", "0.7540", "1.5415", "3.0159", "0.8727", "1.1802", "0.9749", "1.2999",
            "2.0525", "1.6762", "1.1973", "2.1893", "0.5644", "1.6249", "1.3170", "1.078",
        ],
        owners: &[],
        copy_at: 3,
    },
    Fact {
        name: "neutral pose x̂ (Table 1)",
        literals: &["4.45", "-1.15", "-1.44", "1.42", "1.51", "-1.51", "1.55"],
        owners: &["models/src/cms/cms_kinematics.rs"],
        copy_at: 4,
    },
    Fact {
        name: "oscillation model (Table 2 as corrected)",
        literals: &["36.4", "58.6", "46.5", "24.2", "21.1", "0.46", "0.41"],
        owners: &["models/src/oscillation.rs"],
        copy_at: 3,
    },
];

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = e.file_name().to_string_lossy().to_string();
        if p.is_dir() {
            if !matches!(
                name.as_str(),
                "target" | "tests" | "benches" | "fuzz" | ".git" | "fixtures" | "runs"
            ) {
                sources(&p, out);
            }
        } else if name.ends_with(".rs") && name != "tests.rs" {
            out.push(p);
        }
    }
}

/// The file's code before its first `#[cfg(test)]`, without `//` comments.
fn code(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        if line.trim_start().starts_with("#[cfg(test)]") {
            break;
        }
        let code = line.split("//").next().unwrap_or("");
        out.push_str(code);
        out.push('\n');
    }
    out
}

/// Whether `literal` stands in `code` as a whole number token (not inside a longer literal).
fn has_literal(code: &str, literal: &str) -> bool {
    let bytes = code.as_bytes();
    code.match_indices(literal).any(|(i, _)| {
        let before = i.checked_sub(1).map(|j| bytes[j]);
        let after = bytes.get(i + literal.len()).copied();
        let digit = |b: Option<u8>| b.is_some_and(|b| b.is_ascii_digit() || b == b'.');
        let minus_split = literal.starts_with('-') || before != Some(b'-');
        !digit(before) && !digit(after) && minus_split
    })
}

#[test]
fn no_model_fact_is_written_twice() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    sources(root, &mut files);
    assert!(
        files.len() > 100,
        "found only {} sources under {}",
        files.len(),
        root.display()
    );
    let mut copies = Vec::new();
    for file in &files {
        let rel = file
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let code = code(&std::fs::read_to_string(file).unwrap());
        for fact in FACTS {
            if fact.owners.contains(&rel.as_str()) {
                continue;
            }
            let hits: Vec<&str> = fact
                .literals
                .iter()
                .copied()
                .filter(|l| has_literal(&code, l))
                .collect();
            if hits.len() >= fact.copy_at {
                copies.push(format!("{rel}: {} ({})", fact.name, hits.join(", ")));
            }
        }
    }
    assert!(
        copies.is_empty(),
        "model facts written outside their owner:\n{}",
        copies.join("\n")
    );
}

#[test]
fn the_detector_finds_a_copy() {
    // The check itself must be able to fail: a copy of Table 2's x axis is found, a longer
    // literal that merely contains one of its numbers is not, and comments are ignored.
    let copy = code("let x = (0.04, 36.4, 0.13, 24.2); // 58.6\n");
    assert!(has_literal(&copy, "36.4") && has_literal(&copy, "24.2"));
    assert!(!has_literal(&copy, "58.6"));
    assert!(!has_literal("136.45", "36.4"));
    assert!(!has_literal("x = -1.51", "1.51"));
    assert!(has_literal("x = -1.51", "-1.51"));
}
