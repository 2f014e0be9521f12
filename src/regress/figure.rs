//! A named figure of a regression run and the tolerance it is compared with.

use serde::{Deserialize, Serialize};

/// How far a figure may move from its golden value: it passes when
/// `|actual − golden| ≤ abs + rel · |golden|`. Stored with every golden value
/// (`fixtures/golden/<scenario>.json`), so a reviewer sees and may edit it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Absolute tolerance, in the figure's unit (≥ 0).
    pub abs: f64,
    /// Relative tolerance, fraction of |golden| (≥ 0).
    pub rel: f64,
}

impl Tolerance {
    /// Exact equality (counts, flags).
    pub const EXACT: Tolerance = Tolerance { abs: 0.0, rel: 0.0 };
    /// Emulator physics and CWA figures: lockstep runs are bit-reproducible on one machine;
    /// this absorbs libm and compiler differences between machines.
    pub const PHYSICS: Tolerance = Tolerance {
        abs: 1e-9,
        rel: 1e-6,
    };
    /// Figures that pass through the MPMCA's iterative QP solver (ADMM stops at a residual
    /// tolerance, so a last-bit change can move an iterate count and the result by ~1e-5).
    pub const SOLVER: Tolerance = Tolerance {
        abs: 1e-6,
        rel: 1e-4,
    };

    /// Whether `actual` is within this tolerance of `golden`. Two absent (non-finite) values
    /// agree; one absent value never does.
    pub fn accepts(&self, golden: Option<f64>, actual: Option<f64>) -> bool {
        match (golden, actual) {
            (None, None) => true,
            (Some(g), Some(a)) => (a - g).abs() <= self.abs + self.rel * g.abs(),
            _ => false,
        }
    }
}

/// One figure of a run: a name (`peak_velocity_ratio`), its value (`None` when not finite)
/// and the tolerance a new golden gets.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Name, unique within a scenario, quantity then qualifier; the unit is in [`Self::unit`].
    pub name: String,
    /// Value; `None` for a non-finite number (JSON has no NaN).
    pub value: Option<f64>,
    /// Unit (`1` for counts and ratios, `s`, `m`, `m/s2`).
    pub unit: &'static str,
    /// Tolerance written into a new golden.
    pub tolerance: Tolerance,
}

impl Figure {
    /// A count or flag, compared exactly.
    pub fn count(name: &str, value: u64) -> Figure {
        Figure {
            name: name.to_string(),
            value: Some(value as f64),
            unit: "1",
            tolerance: Tolerance::EXACT,
        }
    }

    /// A measured value with `unit` and `tolerance`.
    pub fn measure(name: &str, value: f64, unit: &'static str, tolerance: Tolerance) -> Figure {
        Figure {
            name: name.to_string(),
            value: value.is_finite().then_some(value),
            unit,
            tolerance,
        }
    }
}
