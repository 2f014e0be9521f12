//! Settings of the vehicle node: what drives the reference (scenario section `[vehicle]`).

use serde::Deserialize;

use models::pilot::{BiodynamicFeedthroughParameters, MotionPerceptionParameters};

use super::stick_mapping::GamepadSettings;

/// What drives the vehicle node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VehicleSource {
    /// The helicopter flown by a synthetic pilot: the pilot model with perturbed parameters,
    /// remnant noise and gust disturbances ([`SyntheticPilotSettings`]).
    Synthetic,
    /// The helicopter driven by recorded control inputs ([`RecordedPilotSettings`]).
    Recorded,
    /// The helicopter flown by a person with a gamepad (cargo feature `gamepad`;
    /// [`GamepadSettings`]).
    Gamepad,
    /// A specific-force or angular-rate doublet as the reference, no helicopter
    /// ([`DoubletSettings`]).
    Doublet,
    /// A sum of sines as the reference, no helicopter ([`SumOfSinesSettings`]).
    SumOfSines,
}

/// One channel of the reference ŷ = [fx, fy, fz, ωx, ωy, ωz] (head frame H; m/s², rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// Specific force along H x (forward), m/s².
    Fx,
    /// Specific force along H y (right), m/s².
    Fy,
    /// Specific force along H z (down), m/s²; rest value +9.81.
    Fz,
    /// Angular rate about H x (roll), rad/s.
    Wx,
    /// Angular rate about H y (pitch), rad/s.
    Wy,
    /// Angular rate about H z (yaw), rad/s.
    Wz,
}

impl Channel {
    /// Index of the channel in ŷ (0 … 5).
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The synthetic pilot (scenario section `[vehicle.synthetic]`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SyntheticPilotSettings {
    /// Relative standard deviation of the log-normal factor on every pilot-model gain and time
    /// constant (≥ 0; default 0.15).
    pub parameter_spread: f64,
    /// RMS of the coloured remnant added to each pilot output [δr, δp, δψ, δc] (control units).
    pub remnant_rms: [f64; 4],
    /// Factor on every `remnant_rms` (≥ 0; 1 in the default hover), so a scenario can scale
    /// the remnant without restating it.
    pub remnant_scale: f64,
    /// Corner of the 2nd-order low-pass (ζ = 0.7) that colours the remnant, rad/s (default 8).
    pub remnant_bandwidth: f64,
    /// RMS of the input-equivalent gust disturbance added to the helicopter inputs
    /// [δr, δp, δψ, δc] (control units).
    pub disturbance_rms: [f64; 4],
    /// Factor on every `disturbance_rms` (≥ 0; 1 in the default hover).
    pub disturbance_scale: f64,
    /// Corner of the 2nd-order low-pass (ζ = 0.7) that colours the disturbance, rad/s (default 1).
    pub disturbance_bandwidth: f64,
    /// Vestibular motion channels on the felt motion y^m (default off).
    pub motion_perception: MotionPerceptionSettings,
    /// Biodynamic feedthrough of the cabin's specific force into the cyclic (default off).
    pub biodynamic_feedthrough: BiodynamicFeedthroughSettings,
}

impl SyntheticPilotSettings {
    /// Whether this pilot needs the motion he sits in (either element on).
    pub fn feels_motion(&self) -> bool {
        self.motion_perception.enabled || self.biodynamic_feedthrough.enabled
    }
}

/// `[vehicle.synthetic.motion_perception]`: the pilot's vestibular channels
/// (`models::pilot::MotionPerception`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionPerceptionSettings {
    /// On or off (default off: the pilot of the paper's figures sees only the visual scene).
    pub enabled: bool,
    /// The channels' parameters (defaults and sources in `models::pilot::motion_perception`).
    pub parameters: MotionPerceptionParameters,
}

/// `[vehicle.synthetic.biodynamic_feedthrough]`: the arm model
/// (`models::pilot::BiodynamicFeedthrough`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BiodynamicFeedthroughSettings {
    /// On or off (default off).
    pub enabled: bool,
    /// The arm model's parameters (defaults and sources in
    /// `models::pilot::biodynamic_feedthrough`).
    pub parameters: BiodynamicFeedthroughParameters,
}

/// Recorded control inputs (scenario section `[vehicle.recorded]`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordedPilotSettings {
    /// CSV file with header `t [s],dr [1],dp [1],dpsi [1],dc [1]`, one row per vehicle step.
    pub file: String,
}

/// A doublet on one reference channel (scenario section `[vehicle.doublet]`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DoubletSettings {
    /// Channel excited.
    pub channel: Channel,
    /// Amplitude of each half (m/s² or rad/s), added to the channel's rest value.
    pub amplitude: f64,
    /// Length of each half, s (> 0).
    pub half_period: f64,
    /// Start of the first doublet, s (≥ 0).
    pub start: f64,
    /// Repetition period, s (0 = once; otherwise ≥ 2 · half_period).
    pub repeat: f64,
}

/// A multisine on one reference channel (scenario section `[vehicle.sum_of_sines]`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SumOfSinesSettings {
    /// Channel excited.
    pub channel: Channel,
    /// Number of sines (≥ 1).
    pub count: usize,
    /// Lowest and highest frequency, rad/s (0 < min < max).
    pub frequency_min: f64,
    /// See `frequency_min`.
    pub frequency_max: f64,
    /// Period of the whole signal, s: every sine sits on an integer multiple of 2π/period.
    pub period: f64,
    /// RMS of the whole signal (m/s² or rad/s).
    pub rms: f64,
}

/// The `[vehicle]` section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSettings {
    /// Vehicle step, s (default 0.006, the paper's main simulation).
    pub dt: f64,
    /// Seed of every random draw of the vehicle.
    pub seed: u64,
    /// What drives the vehicle.
    pub source: VehicleSource,
    /// Used when `source = "synthetic"`.
    pub synthetic: SyntheticPilotSettings,
    /// Used when `source = "recorded"`.
    pub recorded: RecordedPilotSettings,
    /// Used when `source = "gamepad"`.
    pub gamepad: GamepadSettings,
    /// Used when `source = "doublet"`.
    pub doublet: DoubletSettings,
    /// Used when `source = "sum_of_sines"`.
    pub sum_of_sines: SumOfSinesSettings,
}
