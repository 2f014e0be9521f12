//! The in-process run of `cuebench identify` (paper section 4.1): the axis's experiment
//! (`identify_experiment.rs`) runs vehicle + MPMCA + emulated plant in lockstep through
//! `run_session`, which aligns f^m to the cycle whose command produced it; the record is
//! analysed by the shared `AxisExperiment::identify` and the poles compared with the emulator's
//! configured mount mode.

use super::experiment::{channel_index, AxisExperiment, ClosedLoopSettings};
use crate::session::{run_session, SessionParts};
use anyhow::Context;
use models::identification::{IdentifiedOm, RecordLayout};
use plant::MountMode;

/// The record and result of one axis (in process or against a remote endpoint).
pub struct ClosedLoopAxis {
    /// 'x', 'y' or 'z'.
    pub axis: char,
    /// Scenario that ran.
    pub scenario: String,
    /// Samples per period N and lead-in (one period).
    pub layout: RecordLayout,
    /// Controller cycle, s.
    pub sample_time_s: f64,
    /// Samples used (lead-in + analysed periods).
    pub samples: usize,
    /// The identified OM.
    pub om: IdentifiedOm,
    /// The emulator's configured mount mode on this axis (the truth for the poles); `None`
    /// against a remote endpoint, whose mount is unknown here.
    pub mount: Option<MountMode>,
    /// How f^m was aligned to f^e.
    pub alignment: MeasuredAlignment,
    /// Wall time of the session, s.
    pub wall_time_s: f64,
}

/// How the measured f^m of the record was put on the cycle of the command that produced it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MeasuredAlignment {
    /// Whole cycles by which f^m was shifted back (protocol cycle + transport delay).
    pub lag_cycles: usize,
    /// Remaining delay removed in the frequency domain before the fit, s (eq. (9)'s H̃ times
    /// e^{jωτ}); 0 when the delay is whole cycles.
    pub residual_delay_s: f64,
}

/// Runs the sum-of-sines session of `axis` in this process and identifies its OM; `progress`
/// gets the cycles done and the total.
pub fn identify_closed_loop(
    axis: char,
    settings: &ClosedLoopSettings,
    progress: Box<dyn Fn(u64, u64) + Send>,
) -> anyhow::Result<ClosedLoopAxis> {
    let experiment = AxisExperiment::new(axis, settings)?;
    let scenario = &experiment.scenario;
    let parts = SessionParts::from_scenario(scenario)?;
    let mount = parts.plant.mount.axes[channel_index(axis)];
    let total = experiment.cycles();
    let result = run_session(scenario, Some(Box::new(move |k| progress(k, total))))
        .with_context(|| format!("closed-loop session {}", scenario.name))?;
    let source = match &result.plant_summary.stop {
        None => scenario.name.clone(),
        Some(stop) => format!("{} (plant stop: {stop:?})", scenario.name),
    };
    // The session already aligned f^m to the cycle whose command produced it.
    let om = experiment.identify(&result.records, 0.0, &source)?;
    Ok(ClosedLoopAxis {
        axis,
        scenario: scenario.name.clone(),
        layout: experiment.layout,
        sample_time_s: experiment.sample_time_s(),
        samples: experiment.samples(),
        om,
        mount: Some(mount),
        alignment: MeasuredAlignment {
            lag_cycles: result.measurement_lag_cycles,
            residual_delay_s: 0.0,
        },
        wall_time_s: result.wall_time_s,
    })
}
