//! Where the fixtures that defaults name are found, whatever the working directory: a
//! relative path that does not exist from the working directory is looked up in the source
//! tree the binary was built from (`cuebench` is built from source, so that tree holds
//! `fixtures/`). Errors then name the path that was tried last.

use std::path::{Path, PathBuf};

/// The root of the source tree this binary was built from.
pub const SOURCE_ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// `path` itself if it exists or is absolute; otherwise `SOURCE_ROOT/path` if that exists;
/// otherwise `path` unchanged (so the caller's error names what the user wrote).
pub fn resolve_fixture(path: &Path) -> PathBuf {
    if path.is_absolute() || path.exists() {
        return path.to_path_buf();
    }
    let in_source = Path::new(SOURCE_ROOT).join(path);
    if in_source.exists() {
        in_source
    } else {
        path.to_path_buf()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fixture_is_found_from_any_directory() {
        // Relative to the source tree, whatever the test's working directory.
        let p = resolve_fixture(Path::new("fixtures/pilot/hover_trial_1.csv"));
        assert!(p.is_file(), "{}", p.display());
        // What exists nowhere stays as written.
        let q = Path::new("fixtures/no-such-file.csv");
        assert_eq!(resolve_fixture(q), q);
    }
}
