//! Progress of long CLI work, on stderr: an indicatif bar on a terminal; without one (CI logs,
//! output redirected to a file) a plain line every 5 % of the total, since the bar would draw
//! nothing there; nothing at all when quiet.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

/// Progress over `total` units (control cycles). Cheap to clone; clones share the count, so
/// parallel sessions can report through one.
#[derive(Clone)]
pub struct CycleProgress {
    bar: ProgressBar,
    plain: Option<Arc<PlainLines>>,
}

/// The plain-line reporter: `label: n/total cycles (p %), s s`.
struct PlainLines {
    label: String,
    total: u64,
    step: u64,
    position: AtomicU64,
    next: AtomicU64,
    started: Instant,
}

impl PlainLines {
    fn report(&self, n: u64) {
        let due = self.next.load(Ordering::Relaxed);
        let after = (n / self.step + 1) * self.step;
        // One line per 5 % step even when several threads cross it at once.
        if n >= due
            && self
                .next
                .compare_exchange(due, after, Ordering::Relaxed, Ordering::Relaxed)
                .is_ok()
        {
            eprintln!(
                "{}: {n}/{} cycles ({:.0} %), {:.0} s",
                self.label,
                self.total,
                100.0 * n as f64 / self.total.max(1) as f64,
                self.started.elapsed().as_secs_f64()
            );
        }
    }
}

impl CycleProgress {
    /// A bar drawn with the indicatif `template` on a terminal, plain lines labelled `label`
    /// otherwise, nothing when `quiet`.
    pub fn new(label: &str, total: u64, template: &str, quiet: bool) -> Self {
        if quiet {
            return Self {
                bar: ProgressBar::hidden(),
                plain: None,
            };
        }
        if !std::io::stderr().is_terminal() {
            let step = (total / 20).max(1);
            return Self {
                bar: ProgressBar::hidden(),
                plain: Some(Arc::new(PlainLines {
                    label: label.to_string(),
                    total,
                    step,
                    position: AtomicU64::new(0),
                    next: AtomicU64::new(step),
                    started: Instant::now(),
                })),
            };
        }
        let bar = ProgressBar::new(total);
        bar.set_style(
            ProgressStyle::with_template(template)
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        Self { bar, plain: None }
    }

    /// `n` units done.
    pub fn set_position(&self, n: u64) {
        self.bar.set_position(n);
        if let Some(p) = &self.plain {
            p.position.store(n, Ordering::Relaxed);
            p.report(n);
        }
    }

    /// A callback for parallel sessions that sets the position to the cycles they report.
    pub fn shared(&self) -> cuebench::closed_loop_experiments::SharedProgress {
        let p = self.clone();
        Arc::new(move |n| p.set_position(n))
    }

    /// `delta` more units done.
    pub fn inc(&self, delta: u64) {
        self.bar.inc(delta);
        if let Some(p) = &self.plain {
            let n = p.position.fetch_add(delta, Ordering::Relaxed) + delta;
            p.report(n);
        }
    }

    /// The bar's `{prefix}` (plain lines keep their label).
    pub fn set_prefix(&self, prefix: String) {
        self.bar.set_prefix(prefix);
    }

    /// A message above the bar (or a line of its own without a terminal); nothing when quiet.
    pub fn println(&self, line: &str) {
        if self.plain.is_some() {
            eprintln!("{line}");
        } else {
            self.bar.println(line);
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
