//! A run folder: `runs/<scenario>-<UTC timestamp>/` with the recording, the summary, the merged
//! scenario and the plots.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use anyhow::Context;

use super::recording_csv::RecordingWriter;
use super::summary::Summary;

/// File names inside a run folder.
pub const RECORDING_FILE: &str = "recording.csv";
/// See [`RECORDING_FILE`].
pub const SUMMARY_FILE: &str = "summary.json";
/// The merged scenario that ran, as TOML (rerunnable with `--scenario`).
pub const SCENARIO_FILE: &str = "scenario.toml";

/// A created run folder.
#[derive(Debug, Clone)]
pub struct RunFolder {
    path: PathBuf,
}

/// `YYYYMMDDTHHMMSSZ` of `time` (UTC), from the civil-from-days algorithm.
pub fn utc_timestamp(time: SystemTime) -> String {
    let secs = time
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Howard Hinnant's days_from_civil inverse.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}{month:02}{day:02}T{:02}{:02}{:02}Z",
        rem / 3600,
        (rem / 60) % 60,
        rem % 60
    )
}

impl RunFolder {
    /// Creates `<parent>/<name>-<timestamp>/` (with `-2`, `-3`, … appended if it exists).
    pub fn create(parent: &Path, name: &str, timestamp: &str) -> anyhow::Result<RunFolder> {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("cannot create run folder parent {}", parent.display()))?;
        let safe: String = name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let base = format!("{safe}-{timestamp}");
        for n in 1.. {
            let candidate = if n == 1 {
                parent.join(&base)
            } else {
                parent.join(format!("{base}-{n}"))
            };
            match std::fs::create_dir(&candidate) {
                Ok(()) => return Ok(RunFolder { path: candidate }),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => {
                    return Err(e).with_context(|| format!("cannot create {}", candidate.display()))
                }
            }
        }
        unreachable!("the loop returns")
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Removes the folder and everything in it, best effort (a run that recorded nothing
    /// leaves no half-made folder behind).
    pub fn discard(&self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }

    /// A file inside the folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// Opens `recording.csv` and writes its header.
    pub fn recording(&self) -> anyhow::Result<RecordingWriter<BufWriter<File>>> {
        let p = self.file(RECORDING_FILE);
        let f = File::create(&p).with_context(|| format!("cannot create {}", p.display()))?;
        RecordingWriter::new(BufWriter::new(f))
            .with_context(|| format!("cannot write {}", p.display()))
    }

    /// Writes `summary.json`.
    pub fn write_summary(&self, summary: &Summary) -> anyhow::Result<()> {
        let p = self.file(SUMMARY_FILE);
        std::fs::write(&p, summary.to_json() + "\n")
            .with_context(|| format!("cannot write {}", p.display()))
    }

    /// Writes `scenario.toml` (the merged scenario that ran).
    pub fn write_scenario(&self, merged_toml: &str) -> anyhow::Result<()> {
        let p = self.file(SCENARIO_FILE);
        std::fs::write(&p, merged_toml).with_context(|| format!("cannot write {}", p.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn utc_timestamp_matches_known_dates() {
        // 0 → 1970-01-01; 951_782_400 = 2000-02-29 00:00:00 UTC (leap day);
        // 1_797_218_130 = 2026-12-14 03:15:30 UTC (date -u -d @1797218130).
        assert_eq!(utc_timestamp(UNIX_EPOCH), "19700101T000000Z");
        let t = |s| UNIX_EPOCH + Duration::from_secs(s);
        assert_eq!(utc_timestamp(t(951_782_400)), "20000229T000000Z");
        assert_eq!(utc_timestamp(t(1_797_218_130)), "20261214T031530Z");
    }

    #[test]
    fn folders_do_not_collide() {
        let parent = std::env::temp_dir().join(format!("cuebench-runs-{}", std::process::id()));
        let a = RunFolder::create(&parent, "hover cwa", "20260101T000000Z").unwrap();
        let b = RunFolder::create(&parent, "hover cwa", "20260101T000000Z").unwrap();
        assert!(a.path().ends_with("hover_cwa-20260101T000000Z"));
        assert!(b.path().ends_with("hover_cwa-20260101T000000Z-2"));
        std::fs::remove_dir_all(&parent).unwrap();
    }
}
