//! `cuebench analyze pilot`: crossover, margins and closed-loop stability of every pilot-model
//! loop (paper section 5.2.2, Table 4), the eigenvalues of the sampled helicopter + pilot loop,
//! and Bode plots like the paper's Fig. 9, 10 and 12.

use std::path::{Path, PathBuf};

use anyhow::Context;
use models::helicopter::{default_model, HelicopterStepper, HelicopterStepperSettings};
use models::lti::{bode, log_space, Complex, LtiError};
use models::pilot::{
    closed_loop_spectrum, ClosedLoopSpectrum, LoopAnalysis, LoopAnalysisSettings, PilotLoop,
    PilotModel, PilotParameters, PilotSettings,
};

use crate::plot::{self, BodeCurve};

/// The analysis of the default pilot (Table 4) on the default helicopter fixture.
#[derive(Debug)]
pub struct PilotAnalysis {
    /// Every loop, open loop pilot × helicopter with exact delays.
    pub loops: Vec<LoopAnalysis>,
    /// The simulated closed loop (default helicopter fixture + pilot, 6 ms).
    pub spectrum: ClosedLoopSpectrum,
    /// Names of the free integrator states left out of `spectrum`.
    pub free_integrators: Vec<String>,
    /// The Bode plots written.
    pub plots: Vec<PathBuf>,
}

/// What `--json` prints.
#[derive(serde::Serialize)]
pub struct PilotReport<'a> {
    /// See [`PilotAnalysis::loops`].
    pub loops: &'a [LoopAnalysis],
    /// See [`PilotAnalysis::spectrum`].
    pub discrete_closed_loop: &'a ClosedLoopSpectrum,
    /// See [`PilotAnalysis::plots`].
    pub plots: Vec<String>,
    /// How the figures are defined.
    pub note: &'static str,
}

impl PilotAnalysis {
    /// The JSON report.
    pub fn report(&self) -> PilotReport<'_> {
        PilotReport {
            loops: &self.loops,
            discrete_closed_loop: &self.spectrum,
            plots: self.plots.iter().map(|p| p.display().to_string()).collect(),
            note: "open loop pilot × helicopter, exact delays; crossover = last 0 dB crossing; \
                   gain margin at the phase crossing nearest 0 dB (< 1: a gain reduction \
                   destabilises); stability by the Nyquist criterion",
        }
    }
}

/// Analyses the default pilot and writes the Bode plots into `out` (created).
pub fn analyse_pilot(out: &Path) -> anyhow::Result<PilotAnalysis> {
    let params = PilotParameters::default();
    let settings = LoopAnalysisSettings::default();
    let loops: Vec<LoopAnalysis> = PilotLoop::ALL
        .iter()
        .map(|l| l.analyse(&params, &settings))
        .collect::<Result<_, _>>()
        .context("analysing the pilot loops")?;
    let model = default_model()?;
    let heli = HelicopterStepper::new(&model, &HelicopterStepperSettings::default())?;
    let pilot = PilotModel::new(&params, &PilotSettings::default())?;
    let spectrum = closed_loop_spectrum(&pilot, &heli).context("closed-loop eigenvalues")?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let plots = write_plots(&params, out)?;
    let free_integrators = spectrum
        .free_integrator_states
        .iter()
        .map(|&i| model.state_names()[i].clone())
        .collect();
    Ok(PilotAnalysis {
        loops,
        spectrum,
        free_integrators,
        plots,
    })
}

/// One curve of `f(jω)` over the plot grid.
fn curve(
    name: &str,
    omegas: &[f64],
    f: impl Fn(Complex) -> Result<Complex, LtiError>,
) -> anyhow::Result<BodeCurve> {
    f(Complex::new(0.0, 1.0)).with_context(|| format!("evaluating {name}"))?;
    let points = bode(
        &|w| f(Complex::new(0.0, w)).unwrap_or(Complex::new(f64::NAN, 0.0)),
        omegas,
    );
    Ok(BodeCurve::new(name, points))
}

/// Pilot Y, helicopter H and open loop Y·H for each loop (inner and outer together for the
/// attitude channels, like Fig. 12).
fn write_plots(params: &PilotParameters, out: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let omegas = log_space(0.01, 100.0, 400);
    let loop_curves = |l: PilotLoop, label: &str| -> anyhow::Result<Vec<BodeCurve>> {
        Ok(vec![
            curve(&format!("pilot Y ({label})"), &omegas, |s| {
                l.pilot(params, s)
            })?,
            curve(&format!("helicopter H ({label})"), &omegas, |s| {
                l.plant(params, s)
            })?,
            curve(&format!("open loop Y·H ({label})"), &omegas, |s| {
                l.open_loop(params, s)
            })?,
        ])
    };
    let figures: [(&str, &str, Vec<BodeCurve>); 4] = [
        (
            "height.png",
            "Height loop (Fig. 9): collective → h",
            loop_curves(PilotLoop::Height, "h")?,
        ),
        (
            "heading.png",
            "Heading loop (Fig. 10): pedals → ψ",
            loop_curves(PilotLoop::Heading, "ψ")?,
        ),
        (
            "longitudinal.png",
            "Longitudinal loops (Fig. 12): inner θ, outer u",
            [
                loop_curves(PilotLoop::PitchInner, "θ")?,
                loop_curves(PilotLoop::LongitudinalOuter, "u")?,
            ]
            .concat(),
        ),
        (
            "lateral.png",
            "Lateral loops: inner φ, outer v (stand-in)",
            [
                loop_curves(PilotLoop::RollInner, "φ")?,
                loop_curves(PilotLoop::LateralOuter, "v")?,
            ]
            .concat(),
        ),
    ];
    let mut written = Vec::new();
    for (file, title, curves) in figures {
        let path = out.join(file);
        plot::bode(&path, title, &curves, &[])?;
        written.push(path);
    }
    Ok(written)
}
