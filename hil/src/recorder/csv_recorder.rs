//! A CSV recorder that survives being killed: whole rows, flushed every N rows.

use std::fs::File;
use std::io::{self, Write};
use std::path::Path;

/// One column: a name and its unit (written as `name [unit]` in the header; use `1` for
/// dimensionless).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// Signal name, quantity then qualifier (`position_actual_0`).
    pub name: &'static str,
    /// Unit (`m`, `rad`, `ms`, `1`).
    pub unit: &'static str,
}

/// Settings of [`CsvRecorder`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecorderSettings {
    /// Write to the file every this many rows (1 = every row). Default 1. A killed process
    /// loses at most the rows not yet written, never half a row: each flush is one `write_all`
    /// of whole rows.
    pub flush_every: usize,
}

impl Default for RecorderSettings {
    fn default() -> Self {
        Self { flush_every: 1 }
    }
}

/// Rows of f64 values, written in shortest round-trip form (so equal runs give equal files).
pub struct CsvRecorder {
    file: File,
    pending: String,
    pending_rows: usize,
    columns: usize,
    rows: u64,
    settings: RecorderSettings,
}

impl CsvRecorder {
    /// Create (truncate) `path` and write the header.
    pub fn create(path: &Path, columns: &[Column], settings: RecorderSettings) -> io::Result<Self> {
        let mut file = File::create(path)?;
        let header: Vec<String> = columns
            .iter()
            .map(|c| format!("{} [{}]", c.name, c.unit))
            .collect();
        file.write_all(format!("{}\n", header.join(",")).as_bytes())?;
        Ok(Self {
            file,
            pending: String::with_capacity(64 * 1024),
            pending_rows: 0,
            columns: columns.len(),
            rows: 0,
            settings,
        })
    }

    /// Rows written so far (including pending ones).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Append one row; `values.len()` must equal the column count.
    pub fn row(&mut self, values: &[f64]) -> io::Result<()> {
        use std::fmt::Write as _;
        if values.len() != self.columns {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "row has {} values, the recording has {} columns",
                    values.len(),
                    self.columns
                ),
            ));
        }
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.pending.push(',');
            }
            // Writing into a String cannot fail.
            let _ = write!(self.pending, "{v}");
        }
        self.pending.push('\n');
        self.pending_rows += 1;
        self.rows += 1;
        if self.pending_rows >= self.settings.flush_every.max(1) {
            self.flush()?;
        }
        Ok(())
    }

    /// Write pending rows to the file.
    pub fn flush(&mut self) -> io::Result<()> {
        if !self.pending.is_empty() {
            self.file.write_all(self.pending.as_bytes())?;
            self.pending.clear();
            self.pending_rows = 0;
        }
        self.file.flush()
    }
}

impl Drop for CsvRecorder {
    fn drop(&mut self) {
        let _ = self.flush();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_reach_the_file_every_n_rows_whole_and_round_trip() {
        let dir = std::env::temp_dir().join(format!("hil-rec-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("r.csv");
        let cols = [
            Column {
                name: "time",
                unit: "s",
            },
            Column {
                name: "q",
                unit: "rad",
            },
        ];
        let mut r = CsvRecorder::create(&path, &cols, RecorderSettings { flush_every: 3 }).unwrap();
        let lines = |p: &Path| std::fs::read_to_string(p).unwrap().lines().count();
        r.row(&[0.0, 0.1]).unwrap();
        r.row(&[0.012, 1.0 / 3.0]).unwrap();
        // Two rows pending: only the header is on disk, as after a SIGKILL now.
        assert_eq!(lines(&path), 1);
        r.row(&[0.024, -2.5e-7]).unwrap();
        assert_eq!(lines(&path), 4);
        assert!(r.row(&[1.0]).is_err(), "wrong column count is refused");
        drop(r);
        let text = std::fs::read_to_string(&path).unwrap();
        let mut it = text.lines();
        assert_eq!(it.next(), Some("time [s],q [rad]"));
        // Shortest round-trip text: parsing gives back the exact f64.
        let third: f64 = it
            .nth(1)
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(third, 1.0 / 3.0);
    }
}
