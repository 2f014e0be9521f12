//! Experiment I as the paper ran it (section 7.1, Fig. 17): the hover flown closed loop by a
//! pilot who feels the motion (vestibular channels and biodynamic feedthrough, BDFT), with the
//! oscillation model (OM) in the MPMCA and without it. The paper aborted the runs without the
//! OM because of violent lateral oscillations, δr and f^m_y in phase. Per run this measures the
//! lateral oscillation of the measured specific force f^m_y (head frame H, m/s²): its growth
//! rate, its dominant frequency, the phase of δr against it there, and whether the plant's
//! supervisor had to stop the motion. The BDFT gain, which the paper does not give, is swept.

use anyhow::Context;
use models::pilot::BiodynamicFeedthroughParameters;
use serde::Serialize;

use super::parallel_sessions::run_parallel;
use crate::plot::{lines, Series};
use crate::run_folder::RunFolder;
use crate::scenario::Scenario;
use crate::session::{run_session, session_cycles, SessionResult};

/// Window of the RMS envelope, s.
pub const ENVELOPE_WINDOW_S: f64 = 1.0;
/// Start of the analysis, s: the first cycles start from rest and carry the start transient.
pub const ANALYSIS_START_S: f64 = 2.0;
/// Lowest and highest frequency searched for the dominant oscillation of the whole signal,
/// rad/s (the pilot's loops lie below 3 rad/s, the Table 2 cabin modes at 21–27 rad/s).
pub const FREQUENCY_RANGE: (f64, f64) = (1.0, 60.0);
/// The cabin-mode band: f^m_y through a 4th-order high-pass (two 2nd-order sections, ζ = 0.7)
/// at this corner, rad/s, which passes the 21–27 rad/s cabin modes (gain 0.91 at 21 rad/s) and
/// takes the pilot–helicopter loops out (gain 0.03 at 5 rad/s). Searched from 10 rad/s.
pub const CABIN_BAND_CORNER: f64 = 12.0;
/// Frequencies searched in the cabin-mode band, rad/s.
pub const CABIN_BAND_RANGE: (f64, f64) = (10.0, 60.0);
/// A run "grows" when its largest window RMS exceeds this many times the first one's.
pub const GROWTH_FACTOR: f64 = 3.0;

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct LateralOscillationSettings {
    /// Session length per run, s (default 20).
    pub duration: f64,
    /// Vehicle seed of the synthetic pilot (default 1).
    pub seed: u64,
    /// BDFT gains swept, control units of δr per m/s² of f_y (default: the scenario
    /// default 0.1 and the larger 0.3, 0.7 and 1.0; docs/results/experiment-oscillation-
    /// closed-loop: the cabin mode grows without the OM from about 0.5).
    pub lateral_gains: Vec<f64>,
    /// Sessions at once.
    pub jobs: usize,
}

impl Default for LateralOscillationSettings {
    fn default() -> Self {
        Self {
            duration: 20.0,
            seed: 1,
            lateral_gains: vec![0.1, 0.3, 0.7, 1.0],
            jobs: 2,
        }
    }
}

/// One closed-loop run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LateralRun {
    /// The OM in the MPMCA.
    pub om: bool,
    /// BDFT lateral gain, control units per m/s².
    pub lateral_gain: f64,
    /// The whole lateral oscillation of f^m_y (window means removed).
    pub broadband: OscillationFigures,
    /// Its cabin-mode band ([`CABIN_BAND_CORNER`]): the mount oscillation of Fig. 17.
    pub cabin_mode: OscillationFigures,
    /// The plant supervisor's stop, in words, if it stopped the motion.
    pub supervisor_stop: Option<String>,
    /// Control cycles the session ran, and planned.
    pub cycles: usize,
    /// See `cycles`.
    pub planned_cycles: u64,
    /// The PNG of f^m_y and δr over time.
    pub plot: String,
}

/// The closed-loop part of Experiment I.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LateralOscillationReport {
    /// Session length, s.
    pub duration_s: f64,
    /// Pilot seed.
    pub seed: u64,
    /// Runs, per gain with the OM and without.
    pub runs: Vec<LateralRun>,
    /// Where the sweep finds the cabin-mode loop turning unstable, with the OM and without.
    pub boundaries: Vec<StabilityBoundary>,
}

/// The BDFT gain at which the lateral cabin-mode loop (pilot's arm → δr → helicopter → MPMCA →
/// plant → f^m_y → arm) turns unstable in a sweep, for one OM setting. From the cabin-mode band
/// of the runs: a run is stable when its growth rate is ≤ 0, unstable when it grows (σ > 0 and
/// its largest window RMS above [`GROWTH_FACTOR`] × the first), undecided in between.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StabilityBoundary {
    /// The OM in the MPMCA.
    pub om: bool,
    /// Largest swept gain below the smallest unstable one whose run is stable.
    pub largest_stable_gain: Option<f64>,
    /// Smallest swept gain whose run grows.
    pub smallest_unstable_gain: Option<f64>,
    /// The scenario's default gain ([`BiodynamicFeedthroughParameters::default`]).
    pub default_gain: f64,
    /// `smallest_unstable_gain / default_gain`: how many times the default arm gain the loop
    /// needs to oscillate (an upper bound of the gain margin at the default).
    pub unstable_over_default: Option<f64>,
}

impl StabilityBoundary {
    /// The boundary of the runs with `om` among `runs`.
    pub fn of_runs(runs: &[LateralRun], om: bool) -> StabilityBoundary {
        let mut own: Vec<&LateralRun> = runs.iter().filter(|r| r.om == om).collect();
        own.sort_by(|a, b| a.lateral_gain.total_cmp(&b.lateral_gain));
        let grows = |r: &LateralRun| {
            let c = &r.cabin_mode;
            matches!((c.growth_rate, c.rms_first, c.rms_max),
                (Some(s), Some(a), Some(b)) if s > 0.0 && b > GROWTH_FACTOR * a)
        };
        let stable = |r: &LateralRun| r.cabin_mode.growth_rate.is_some_and(|s| s <= 0.0);
        let unstable = own.iter().find(|r| grows(r)).map(|r| r.lateral_gain);
        let largest_stable_gain = own
            .iter()
            .filter(|r| unstable.is_none_or(|u| r.lateral_gain < u) && stable(r))
            .map(|r| r.lateral_gain)
            .next_back();
        let default_gain = BiodynamicFeedthroughParameters::default().lateral_gain;
        StabilityBoundary {
            om,
            largest_stable_gain,
            smallest_unstable_gain: unstable,
            default_gain,
            unstable_over_default: unstable.map(|u| u / default_gain),
        }
    }
}

/// The scenario of one run: the default hover (synthetic pilot, PMP, MPMCA) with motion
/// perception and BDFT on, the given gain and OM.
pub fn lateral_oscillation_scenario(
    duration: f64,
    seed: u64,
    lateral_gain: f64,
    om: bool,
) -> anyhow::Result<Scenario> {
    let om_value = if om {
        "{ included = {} }"
    } else {
        "\"excluded\""
    };
    let tag = if om { "om" } else { "no-om" };
    let text = format!(
        "name = \"oscillation-closed-loop-k{lateral_gain}-{tag}\"\n\
         description = \"hover, pilot with motion perception and BDFT, MPMCA {tag}\"\n\
         duration = {duration:?}\n\
         [vehicle]\nseed = {seed}\n\
         [vehicle.synthetic.motion_perception]\nenabled = true\n\
         [vehicle.synthetic.biodynamic_feedthrough]\nenabled = true\n\
         [vehicle.synthetic.biodynamic_feedthrough.parameters]\nlateral_gain = {lateral_gain:?}\n\
         [controller.mpmca]\noscillation_model = {om_value}\n"
    );
    let layer: toml::Table = toml::from_str(&text).context("closed-loop scenario overlay")?;
    Ok(Scenario::default_embedded().with_layer("experiment oscillation --closed-loop", layer)?)
}

/// Runs every gain with and without the OM into `folder`.
pub fn run_lateral_oscillation(
    settings: &LateralOscillationSettings,
    folder: &RunFolder,
) -> anyhow::Result<LateralOscillationReport> {
    crate::scenario::limits::check_duration(settings.duration)
        .map_err(|m| anyhow::anyhow!("the closed-loop session length {m}"))?;
    let mut list = Vec::new();
    for &k in &settings.lateral_gains {
        for om in [true, false] {
            list.push((
                k,
                om,
                lateral_oscillation_scenario(settings.duration, settings.seed, k, om)?,
            ));
        }
    }
    let results = run_parallel(&list, settings.jobs, |(k, om, s)| {
        eprintln!("oscillation --closed-loop: {} ({} s)", s.name, s.duration);
        let r = run_session(s, None).with_context(|| format!("session {}", s.name))?;
        let plot = folder.file(&format!("{}.png", s.name));
        let run = analyse_run(s, *k, *om, &r, &plot)?;
        eprintln!(
            "  {}: σ = {:?} 1/s, cabin band σ = {:?} 1/s at {:?} rad/s, stop {:?}",
            s.name,
            run.broadband.growth_rate,
            run.cabin_mode.growth_rate,
            run.cabin_mode.frequency,
            run.supervisor_stop
        );
        Ok::<_, anyhow::Error>(run)
    });
    let runs = results.into_iter().collect::<anyhow::Result<Vec<_>>>()?;
    Ok(LateralOscillationReport {
        duration_s: settings.duration,
        seed: settings.seed,
        boundaries: vec![
            StabilityBoundary::of_runs(&runs, true),
            StabilityBoundary::of_runs(&runs, false),
        ],
        runs,
    })
}

/// The figures of one finished run (and its plot at `plot`).
fn analyse_run(
    s: &Scenario,
    lateral_gain: f64,
    om: bool,
    r: &SessionResult,
    plot: &std::path::Path,
) -> anyhow::Result<LateralRun> {
    let cycle = s.prediction.dt;
    // The plant's report of cycle k: IMU at the end of the cycle, t = (k + 1)·cycle.
    let fy: Vec<(f64, f64)> = r
        .plant_reports
        .iter()
        .enumerate()
        .map(|(k, p)| ((k + 1) as f64 * cycle, p.output_measured[1]))
        .collect();
    // δr at the same instants (the vehicle steps `vehicle.dt`, a divisor of the cycle).
    let per_cycle = (cycle / s.vehicle.dt).round() as usize;
    let dr: Vec<(f64, f64)> = fy
        .iter()
        .enumerate()
        .filter_map(|(k, &(t, _))| r.vehicle_inputs.get((k + 1) * per_cycle).map(|d| (t, d[0])))
        .collect();
    let broadband = oscillation_figures(&fy, &dr, cycle, FREQUENCY_RANGE);
    let fy_band = high_pass(&fy, cycle)?;
    let dr_band = high_pass(&dr, cycle)?;
    let cabin_mode = oscillation_figures(&fy_band, &dr_band, cycle, CABIN_BAND_RANGE);
    lines(
        plot,
        &format!(
            "Hover, pilot with BDFT K = {lateral_gain}, MPMCA {} OM",
            if om { "with" } else { "without" }
        ),
        "t [s]",
        "f^m_y [m/s²], δr × 10",
        &[
            Series::new("measured f^m_y", fy.clone()),
            Series::new("δr × 10", dr.iter().map(|&(t, d)| (t, 10.0 * d)).collect()),
        ],
    )?;
    Ok(LateralRun {
        om,
        lateral_gain,
        broadband,
        cabin_mode,
        supervisor_stop: r.plant_summary.stop.as_ref().map(|e| e.to_string()),
        cycles: r.records.len(),
        planned_cycles: session_cycles(s, cycle),
        plot: plot.display().to_string(),
    })
}

/// Growth, frequency and phase of an oscillation of f^m_y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OscillationFigures {
    /// Growth rate σ, 1/s: least-squares slope of ln(RMS in 1 s windows, each window's mean
    /// removed) against time, from 2 s to the largest window if that exceeds
    /// [`GROWTH_FACTOR`] × the first, else to the end. > 0: growing.
    pub growth_rate: Option<f64>,
    /// RMS of the first window, m/s².
    pub rms_first: Option<f64>,
    /// RMS of the largest window, m/s².
    pub rms_max: Option<f64>,
    /// Dominant frequency over the fitted span, rad/s.
    pub frequency: Option<f64>,
    /// arg(δr) − arg(f^m_y) at that frequency, degrees in (−180, 180] (0: in phase).
    pub phase_deg: Option<f64>,
}

/// `x` (time, value; every `dt` s) through the cabin-band high-pass ([`CABIN_BAND_CORNER`]),
/// discretised exactly (ZOH), from rest at the first sample's value.
pub fn high_pass(x: &[(f64, f64)], dt: f64) -> anyhow::Result<Vec<(f64, f64)>> {
    use models::lti::{DelayedSiso, Polynomial, TransferFunction};
    let section = TransferFunction::new(
        Polynomial::new(vec![1.0, 0.0, 0.0]),
        Polynomial::second_order(0.7, CABIN_BAND_CORNER),
    )
    .map_err(|e| anyhow::anyhow!("cabin-band filter: {e}"))?;
    let filter = DelayedSiso::new(&section.series(&section), dt)
        .map_err(|e| anyhow::anyhow!("cabin-band filter: {e}"))?;
    let mut state = filter.zero_state();
    let x0 = x.first().map_or(0.0, |p| p.1);
    Ok(x.iter()
        .map(|&(t, v)| (t, filter.step(&mut state, v - x0)))
        .collect())
}

/// The figures of `fy` (time, value) and `dr` (same instants) sampled every `dt` s, from
/// [`ANALYSIS_START_S`] on, the dominant frequency searched in `range` (rad/s).
pub fn oscillation_figures(
    fy: &[(f64, f64)],
    dr: &[(f64, f64)],
    dt: f64,
    range: (f64, f64),
) -> OscillationFigures {
    let start = fy
        .iter()
        .position(|&(t, _)| t >= ANALYSIS_START_S)
        .unwrap_or(fy.len());
    let span = &fy[start..];
    let per_window = ((ENVELOPE_WINDOW_S / dt).round() as usize).max(2);
    let windows: Vec<(f64, f64)> = span
        .chunks_exact(per_window)
        .map(|w| {
            let mean = w.iter().map(|p| p.1).sum::<f64>() / w.len() as f64;
            let rms = (w.iter().map(|p| (p.1 - mean).powi(2)).sum::<f64>() / w.len() as f64).sqrt();
            let t = 0.5 * (w[0].0 + w[w.len() - 1].0);
            (t, rms)
        })
        .filter(|w| w.1.is_finite() && w.1 > 0.0)
        .collect();
    let none = OscillationFigures {
        growth_rate: None,
        rms_first: None,
        rms_max: None,
        frequency: None,
        phase_deg: None,
    };
    if windows.len() < 2 {
        return none;
    }
    let (imax, &(_, rms_max)) = windows
        .iter()
        .enumerate()
        .max_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
        .expect("at least two windows");
    let rms_first = windows[0].1;
    let end = if rms_max > GROWTH_FACTOR * rms_first && imax >= 1 {
        imax + 1
    } else {
        windows.len()
    };
    let growth_rate = slope(
        &windows[..end]
            .iter()
            .map(|&(t, r)| (t, r.ln()))
            .collect::<Vec<_>>(),
    );
    // Dominant frequency over the analysed span up to the growth's end, and the phase there.
    let last_t = windows[end - 1].0 + 0.5 * ENVELOPE_WINDOW_S;
    let fit: Vec<(f64, f64)> = span.iter().copied().filter(|p| p.0 <= last_t).collect();
    let mean = fit.iter().map(|p| p.1).sum::<f64>() / fit.len().max(1) as f64;
    let dft = |x: &[(f64, f64)], m: f64, w: f64| {
        x.iter().fold((0.0, 0.0), |(re, im), &(t, v)| {
            (re + (v - m) * (w * t).cos(), im - (v - m) * (w * t).sin())
        })
    };
    let mut best = (f64::NAN, 0.0);
    let mut w = range.0;
    while w <= range.1 {
        let (re, im) = dft(&fit, mean, w);
        let mag = re.hypot(im);
        if mag > best.1 {
            best = (w, mag);
        }
        w += 0.05;
    }
    let frequency = best.0.is_finite().then_some(best.0);
    let phase_deg = frequency.and_then(|w| {
        let d: Vec<(f64, f64)> = dr
            .iter()
            .copied()
            .filter(|p| p.0 >= ANALYSIS_START_S && p.0 <= last_t)
            .collect();
        if d.len() < per_window {
            return None;
        }
        let dm = d.iter().map(|p| p.1).sum::<f64>() / d.len() as f64;
        let (fr, fi) = dft(&fit, mean, w);
        let (dr_re, dr_im) = dft(&d, dm, w);
        let p = (dr_im.atan2(dr_re) - fi.atan2(fr)).to_degrees();
        Some(wrap_degrees(p))
    });
    OscillationFigures {
        growth_rate,
        rms_first: Some(rms_first),
        rms_max: Some(rms_max),
        frequency,
        phase_deg,
    }
}

/// Least-squares slope of y against t (`None` for fewer than two points).
fn slope(p: &[(f64, f64)]) -> Option<f64> {
    if p.len() < 2 {
        return None;
    }
    let n = p.len() as f64;
    let mt = p.iter().map(|q| q.0).sum::<f64>() / n;
    let my = p.iter().map(|q| q.1).sum::<f64>() / n;
    let sxy: f64 = p.iter().map(|q| (q.0 - mt) * (q.1 - my)).sum();
    let sxx: f64 = p.iter().map(|q| (q.0 - mt).powi(2)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// An angle in degrees wrapped to (−180, 180].
fn wrap_degrees(a: f64) -> f64 {
    let mut a = a % 360.0;
    if a <= -180.0 {
        a += 360.0;
    } else if a > 180.0 {
        a -= 360.0;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_of_a_growing_sine_and_a_lagging_copy() {
        // f_y = e^{0.3 t} sin(20 t) for 10 s at 12 ms; δr = the same sine 40° late. The 1 s
        // window RMS grows as e^{0.3 t} (the last window is the largest, e^{0.3·7} = 8 times
        // the first): σ = 0.3, ω = 20 rad/s within the 0.05 rad/s grid, phase −40° within a
        // degree.
        let dt = 0.012;
        let fy: Vec<(f64, f64)> = (0..834)
            .map(|k| {
                let t = k as f64 * dt;
                (t, (0.3 * t).exp() * (20.0 * t).sin())
            })
            .collect();
        let dr: Vec<(f64, f64)> = fy
            .iter()
            .map(|&(t, _)| {
                (
                    t,
                    0.1 * (0.3 * t).exp() * (20.0 * t - 40f64.to_radians()).sin(),
                )
            })
            .collect();
        let f = oscillation_figures(&fy, &dr, dt, FREQUENCY_RANGE);
        let sigma = f.growth_rate.unwrap();
        assert!((sigma - 0.3).abs() < 0.01, "σ = {sigma}");
        assert!((f.frequency.unwrap() - 20.0).abs() <= 0.05);
        let phase = f.phase_deg.unwrap();
        assert!((phase + 40.0).abs() < 1.0, "phase {phase}");
    }

    fn run(om: bool, k: f64, sigma: f64, growth: f64) -> LateralRun {
        let f = OscillationFigures {
            growth_rate: Some(sigma),
            rms_first: Some(0.01),
            rms_max: Some(0.01 * growth),
            frequency: Some(23.0),
            phase_deg: Some(-130.0),
        };
        LateralRun {
            om,
            lateral_gain: k,
            broadband: f,
            cabin_mode: f,
            supervisor_stop: None,
            cycles: 0,
            planned_cycles: 0,
            plot: String::new(),
        }
    }

    #[test]
    fn the_boundary_is_the_first_growing_gain_and_the_stable_one_below_it() {
        // OM off: 0.1 and 0.3 decay, 0.5 creeps (σ > 0, RMS ×1.7: undecided), 0.7 and 1.0
        // grow. OM on: nothing grows.
        let runs = vec![
            run(false, 0.7, 0.27, 100.0),
            run(false, 0.1, -0.005, 1.0),
            run(false, 0.5, 0.019, 1.7),
            run(false, 0.3, -0.006, 1.2),
            run(false, 1.0, 0.59, 300.0),
            run(true, 0.1, -0.005, 1.0),
            run(true, 0.7, 0.06, 2.0),
        ];
        let off = StabilityBoundary::of_runs(&runs, false);
        assert_eq!(off.smallest_unstable_gain, Some(0.7));
        assert_eq!(off.largest_stable_gain, Some(0.3));
        // Default gain 0.1 (biodynamic_feedthrough.rs): 0.7 / 0.1 = 7.
        assert!((off.unstable_over_default.unwrap() - 7.0).abs() < 1e-12);
        let on = StabilityBoundary::of_runs(&runs, true);
        assert_eq!(on.smallest_unstable_gain, None);
        assert_eq!(on.largest_stable_gain, Some(0.1));
        assert_eq!(on.unstable_over_default, None);
    }

    #[test]
    fn a_decaying_oscillation_has_a_negative_growth_rate() {
        let dt = 0.012;
        let fy: Vec<(f64, f64)> = (0..1667)
            .map(|k| {
                let t = k as f64 * dt;
                (t, (-0.2 * t).exp() * (25.0 * t).sin())
            })
            .collect();
        let f = oscillation_figures(&fy, &fy, dt, FREQUENCY_RANGE);
        assert!((f.growth_rate.unwrap() + 0.2).abs() < 0.01);
        assert!(f.phase_deg.unwrap().abs() < 1e-6);
        assert_eq!(wrap_degrees(190.0), -170.0);
        assert_eq!(wrap_degrees(-180.0), 180.0);
    }

    #[test]
    fn cabin_band_passes_the_mount_modes_and_stops_the_pilot_loops() {
        // Continuous gains of the 4th-order high-pass at 12 rad/s, ζ = 0.7 per section:
        // |H(jω)| = (ω²/|ω_c² − ω² + 2jζω_cω|)², at 21 rad/s 0.914, at 5 rad/s 0.0295. The ZOH
        // discretisation at 12 ms is exact for the held staircase of the samples, not for the
        // sine itself, so the sampled gains differ from those: the 21 rad/s gain must lie in
        // [0.9, 1.1], the 5 rad/s one below 0.05 and the ratio must be above 25.
        let dt = 0.012;
        let amplitude = |w: f64| {
            let x: Vec<(f64, f64)> = (0..5000)
                .map(|k| (k as f64 * dt, (w * k as f64 * dt).sin()))
                .collect();
            let y = high_pass(&x, dt).unwrap();
            let tail = &y[2500..];
            (2.0 * tail.iter().map(|p| p.1 * p.1).sum::<f64>() / tail.len() as f64).sqrt()
        };
        let (pass, stop) = (amplitude(21.0), amplitude(5.0));
        assert!((0.9..1.1).contains(&pass), "21 rad/s: {pass}");
        assert!(stop < 0.05, "5 rad/s: {stop}");
        assert!(pass / stop > 25.0);
    }
}
