//! The closed-loop excitation of `cuebench identify` (paper section 4.1): for each axis, the
//! registered scenario `sum-of-sines-f<axis>` (MPMCA without the OM, so f^e is the plain
//! kinematic output) runs vehicle + MPMCA + emulated plant in lockstep; the record of f̂
//! (reference), f^e (expected) and f^m (measured, aligned to the same motion) is cut to one
//! lead-in period plus whole periods and handed to `identify_axis` at exactly the bins the
//! vehicle's sum of sines excites.

use anyhow::{bail, Context};
use cuebench::scenario::Scenario;
use cuebench::session::{run_session, SessionParts};
use cuebench::vehicle::SumOfSines;
use models::identification::{
    identify_axis, FitSettings, IdentificationInput, IdentifiedOm, LineSelection, RecordLayout,
};
use plant::MountMode;

/// Shape of the closed-loop identification experiment. Defaults (see `cuebench identify
/// --help`): the scenario's period rounded to whole controller cycles, one lead-in period and
/// two analysed periods, the scenario's line count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoopSettings {
    /// Period of the multisine, s (None: the scenario's, 20 s); rounded to whole cycles.
    pub period_s: Option<f64>,
    /// Whole periods analysed after the one lead-in period (≥ 2, eq. (9) averages over them).
    pub periods: usize,
    /// Sines (None: the scenario's, 15).
    pub line_count: Option<usize>,
}

/// The record and result of one axis.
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
    /// The emulator's configured mount mode on this axis (the truth for the poles).
    pub mount: MountMode,
    /// Wall time of the session, s.
    pub wall_time_s: f64,
}

/// Index of a specific-force axis in [fx, fy, fz, ωx, ωy, ωz].
fn channel_index(axis: char) -> usize {
    match axis {
        'x' => 0,
        'y' => 1,
        _ => 2,
    }
}

/// The scenario for `axis` with the period rounded to `N` whole cycles and a duration of
/// (1 + periods) periods plus the measurement lag; returns it with N.
pub fn axis_scenario(
    axis: char,
    settings: &ClosedLoopSettings,
) -> anyhow::Result<(Scenario, usize)> {
    if settings.periods < models::identification::MIN_PERIODS {
        bail!(
            "--periods must be ≥ {}, got {}",
            models::identification::MIN_PERIODS,
            settings.periods
        );
    }
    let name = format!("sum-of-sines-f{axis}");
    let mut scenario = cuebench::scenario::by_name(&name)?;
    let dt = scenario.prediction.dt;
    let period = settings
        .period_s
        .unwrap_or(scenario.vehicle.sum_of_sines.period);
    if !(period.is_finite() && period > 0.0) {
        bail!("--period-s must be > 0 s, got {period}");
    }
    let n = (period / dt).round() as usize;
    if n < 8 {
        bail!("--period-s {period} s is under 8 controller cycles of {dt} s");
    }
    let s = &mut scenario.vehicle.sum_of_sines;
    s.period = n as f64 * dt;
    if let Some(c) = settings.line_count {
        s.count = c;
    }
    let base = std::f64::consts::TAU / s.period;
    let available = (s.frequency_max / base).floor() - (s.frequency_min / base).ceil().max(1.0);
    if (s.count as f64) > available + 1.0 {
        bail!(
            "{} sines do not fit on the multiples of 2π/{:.3} s = {base:.3} rad/s between {} \
             and {} rad/s; lengthen --period-s or lower --line-count",
            s.count,
            s.period,
            s.frequency_min,
            s.frequency_max
        );
    }
    // Lead-in + analysed periods, plus a few cycles for the lag-shifted (NaN) tail.
    scenario.duration = ((1 + settings.periods) * n + 8) as f64 * dt;
    Ok((scenario, n))
}

/// The FFT bins of one period of N samples that the vehicle's sum of sines excites.
pub fn excited_bins(scenario: &Scenario) -> Vec<usize> {
    let s = &scenario.vehicle.sum_of_sines;
    let base = std::f64::consts::TAU / s.period;
    SumOfSines::new(s, scenario.vehicle.seed)
        .frequencies
        .iter()
        .map(|w| (w / base).round() as usize)
        .collect()
}

/// Runs the sum-of-sines session of `axis` and identifies its OM; `progress` gets the cycles done
/// and the total.
pub fn identify_closed_loop(
    axis: char,
    settings: &ClosedLoopSettings,
    progress: Box<dyn Fn(u64, u64) + Send>,
) -> anyhow::Result<ClosedLoopAxis> {
    let (scenario, n) = axis_scenario(axis, settings)?;
    let parts = SessionParts::from_scenario(&scenario)?;
    let mount = parts.plant.mount.axes[channel_index(axis)];
    let dt = scenario.prediction.dt;
    let total = cuebench::session::session_cycles(&scenario, dt);
    let bins = excited_bins(&scenario);
    let result = run_session(&scenario, Some(Box::new(move |k| progress(k, total))))
        .with_context(|| format!("closed-loop session {}", scenario.name))?;
    let used = (1 + settings.periods) * n;
    if result.records.len() < used {
        bail!(
            "{}: the session produced {} cycles, {used} needed (plant stop: {:?})",
            scenario.name,
            result.records.len(),
            result.plant_summary.stop
        );
    }
    let c = channel_index(axis);
    let column = |f: &dyn Fn(&cuebench::run_folder::CycleRecord) -> [f64; 6]| -> Vec<f64> {
        result.records[..used].iter().map(|r| f(r)[c]).collect()
    };
    let reference = column(&|r| r.reference);
    let expected = column(&|r| r.expected);
    let measured = column(&|r| r.measured);
    for (name, v) in [
        ("reference", &reference),
        ("expected", &expected),
        ("measured", &measured),
    ] {
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            bail!(
                "{}: {name} f{axis} is not finite at cycle {k}",
                scenario.name
            );
        }
    }
    let layout = RecordLayout {
        samples_per_period: n,
        lead_in_samples: n,
    };
    let input = IdentificationInput {
        sample_time_s: dt,
        reference: &reference,
        expected: &expected,
        measured: &measured,
        layout,
        lines: LineSelection::Bins(bins),
        // The session already aligned f^m to the cycle whose command produced it.
        measured_delay_s: 0.0,
        fit: FitSettings::default(),
    };
    let om = identify_axis(&input).with_context(|| format!("{}: axis {axis}", scenario.name))?;
    Ok(ClosedLoopAxis {
        axis,
        scenario: scenario.name.clone(),
        layout,
        sample_time_s: dt,
        samples: used,
        om,
        mount,
        wall_time_s: result.wall_time_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn excited_bins_are_the_sum_of_sines_lines() {
        // Default scenario: period 20 s → 1667 cycles of 12 ms (20.004 s). The lines must be
        // 15 distinct bins whose ω = 2πk/20.004 lies in [0.3, 45] rad/s (section 4.1).
        let s = ClosedLoopSettings {
            period_s: None,
            periods: 2,
            line_count: None,
        };
        let (sc, n) = axis_scenario('y', &s).unwrap();
        assert_eq!(n, 1667);
        assert!((sc.duration - (3 * 1667 + 8) as f64 * 0.012).abs() < 1e-9);
        let bins = excited_bins(&sc);
        assert_eq!(bins.len(), 15);
        let base = std::f64::consts::TAU / (1667.0 * 0.012);
        for w in bins.windows(2) {
            assert!(w[1] > w[0]);
        }
        assert!(bins[0] as f64 * base >= 0.3 && bins[14] as f64 * base <= 45.0);
        // Too many lines for a short period is an error, not a silent overlap.
        let short = ClosedLoopSettings {
            period_s: Some(1.5),
            periods: 2,
            line_count: Some(15),
        };
        assert!(axis_scenario('y', &short).is_err());
    }
}
