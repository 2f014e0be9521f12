//! The device-independent half of the gamepad pilot: raw stick axes in [−1, 1] → control
//! inputs δ = [δr, δp, δψ, δc] (scenario section `[vehicle.gamepad]`).

use models::helicopter::ControlInputs;
use serde::Deserialize;

/// A physical stick axis as a [`StickSource`](super::StickSource) reports it, index into its
/// `[f64; 4]`. Values in [−1, 1]: x positive to the right, y positive forward (away from the
/// person, "up" on a gamepad).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StickAxis {
    /// Left stick, right positive (index 0).
    LeftX,
    /// Left stick, forward positive (index 1).
    LeftY,
    /// Right stick, right positive (index 2).
    RightX,
    /// Right stick, forward positive (index 3).
    RightY,
}

impl StickAxis {
    /// Index of the axis in a source's `[f64; 4]`.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// How one stick axis drives one control input (scenario section
/// `[vehicle.gamepad.<roll|pitch|pedals|collective>]`).
///
/// With the raw value x clamped to [−1, 1], dead zone d and expo e:
/// y = sign(x)·(|x| − d)/(1 − d) outside the dead zone (0 inside, continuous at |x| = d, ±1 at
/// full deflection), then y' = (1 − e)·y + e·y³, and the control input is
/// δ = trim + sign · scale · y'.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisMapping {
    /// The stick axis read.
    pub axis: StickAxis,
    /// +1 or −1: −1 inverts the axis.
    pub sign: f64,
    /// Half-width of the dead zone around the centre, in raw units (0 ≤ d < 1).
    pub dead_zone: f64,
    /// Expo: 0 = linear, 1 = cubic; softens the centre (0 ≤ e ≤ 1).
    pub expo: f64,
    /// Control input at full deflection, control units (finite, ≥ 0).
    pub scale: f64,
    /// Control input with the stick centred, control units (deviation from hover trim; finite).
    pub trim: f64,
}

/// The `[vehicle.gamepad]` section: the device and one [`AxisMapping`] per control input.
/// Defaults (fixtures/scenarios/default.toml) are mode 2: right stick = cyclic, left stick x =
/// pedals, left stick y = collective; stick forward pitches nose down (δp sign −1).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GamepadSettings {
    /// Which connected gamepad flies: 0 = the first one the system lists.
    pub device: usize,
    /// δr, cyclic roll (positive rolls right).
    pub roll: AxisMapping,
    /// δp, cyclic pitch (positive pitches nose up).
    pub pitch: AxisMapping,
    /// δψ, pedals (positive yaws nose right).
    pub pedals: AxisMapping,
    /// δc, collective (positive climbs).
    pub collective: AxisMapping,
}

impl GamepadSettings {
    /// The four mappings in the order [δr, δp, δψ, δc], with their key names.
    pub fn mappings(&self) -> [(&'static str, &AxisMapping); 4] {
        [
            ("roll", &self.roll),
            ("pitch", &self.pitch),
            ("pedals", &self.pedals),
            ("collective", &self.collective),
        ]
    }

    /// Checks every mapping; on error returns the key path below `vehicle.gamepad` (e.g.
    /// `pitch.dead_zone`) and the reason.
    pub fn validate(&self) -> Result<(), (String, String)> {
        for (name, m) in self.mappings() {
            let field = |f: &str| format!("{name}.{f}");
            if m.sign != 1.0 && m.sign != -1.0 {
                return Err((field("sign"), format!("must be 1 or -1, got {}", m.sign)));
            }
            if !(m.dead_zone.is_finite() && (0.0..1.0).contains(&m.dead_zone)) {
                return Err((
                    field("dead_zone"),
                    format!("must be in [0, 1), got {}", m.dead_zone),
                ));
            }
            if !(m.expo.is_finite() && (0.0..=1.0).contains(&m.expo)) {
                return Err((field("expo"), format!("must be in [0, 1], got {}", m.expo)));
            }
            if !(m.scale.is_finite() && m.scale >= 0.0) {
                return Err((
                    field("scale"),
                    format!("must be finite and ≥ 0, got {}", m.scale),
                ));
            }
            if !m.trim.is_finite() {
                return Err((field("trim"), format!("must be finite, got {}", m.trim)));
            }
        }
        Ok(())
    }
}

/// Raw stick axes → control inputs, holding the last value of an axis that reads non-finite.
#[derive(Debug, Clone)]
pub struct StickMapping {
    mappings: [AxisMapping; 4],
    last: [f64; 4],
}

impl StickMapping {
    /// A mapping from validated settings (see [`GamepadSettings::validate`]); the held values
    /// start at each trim.
    pub fn new(settings: &GamepadSettings) -> Result<StickMapping, String> {
        settings
            .validate()
            .map_err(|(field, message)| format!("vehicle.gamepad.{field}: {message}"))?;
        let mappings = [
            settings.roll.clone(),
            settings.pitch.clone(),
            settings.pedals.clone(),
            settings.collective.clone(),
        ];
        let last = [
            mappings[0].trim,
            mappings[1].trim,
            mappings[2].trim,
            mappings[3].trim,
        ];
        Ok(StickMapping { mappings, last })
    }

    /// The control inputs for raw axes `raw` ([`StickAxis`] order, [−1, 1]; values outside are
    /// clamped). A non-finite axis value keeps that control input at its last value.
    pub fn map(&mut self, raw: &[f64; 4]) -> ControlInputs {
        for (m, last) in self.mappings.iter().zip(self.last.iter_mut()) {
            let x = raw[m.axis.index()];
            if x.is_finite() {
                *last = m.trim + m.sign * m.scale * shape(x, m.dead_zone, m.expo);
            }
        }
        ControlInputs::from_array(self.last)
    }

    /// The control inputs last returned (the trims before the first [`map`](Self::map)).
    pub fn last(&self) -> ControlInputs {
        ControlInputs::from_array(self.last)
    }
}

/// Clamp, dead zone (rescaled to reach ±1) and expo of a finite raw value.
fn shape(x: f64, dead_zone: f64, expo: f64) -> f64 {
    let x = x.clamp(-1.0, 1.0);
    let a = x.abs();
    if a <= dead_zone {
        return 0.0;
    }
    let y = x.signum() * (a - dead_zone) / (1.0 - dead_zone);
    (1.0 - expo) * y + expo * y * y * y
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(axis: StickAxis, sign: f64, dead_zone: f64, expo: f64) -> AxisMapping {
        AxisMapping {
            axis,
            sign,
            dead_zone,
            expo,
            scale: 0.5,
            trim: 0.0,
        }
    }

    /// Roll on right x, pitch inverted on right y, pedals on left x with expo, collective on
    /// left y with trim 0.1.
    fn settings() -> GamepadSettings {
        GamepadSettings {
            device: 0,
            roll: axis(StickAxis::RightX, 1.0, 0.1, 0.0),
            pitch: axis(StickAxis::RightY, -1.0, 0.1, 0.0),
            pedals: axis(StickAxis::LeftX, 1.0, 0.0, 0.5),
            collective: AxisMapping {
                trim: 0.1,
                ..axis(StickAxis::LeftY, 1.0, 0.0, 0.0)
            },
        }
    }

    #[test]
    fn dead_zone_is_zero_inside_and_continuous_outside() {
        let mut m = StickMapping::new(&settings()).unwrap();
        // Inside |x| ≤ 0.1 the roll input is 0.
        assert_eq!(m.map(&[0.0, 0.0, 0.09, 0.0]).roll_cyclic, 0.0);
        assert_eq!(m.map(&[0.0, 0.0, -0.1, 0.0]).roll_cyclic, 0.0);
        // Outside: 0.5 · (0.55 − 0.1)/0.9 = 0.25 (hand computation).
        let r = m.map(&[0.0, 0.0, 0.55, 0.0]).roll_cyclic;
        assert!((r - 0.25).abs() < 1e-15, "{r}");
        // Just outside the edge it starts from 0: 0.5 · 1e-6/0.9.
        let r = m.map(&[0.0, 0.0, 0.100001, 0.0]).roll_cyclic;
        assert!((r - 0.5e-6 / 0.9).abs() < 1e-12, "{r}");
    }

    #[test]
    fn saturates_at_full_deflection() {
        let mut m = StickMapping::new(&settings()).unwrap();
        // Raw 1 and anything beyond give scale (0.5); −3 gives −0.5 (clamped to −1).
        assert_eq!(m.map(&[0.0, 0.0, 1.0, 0.0]).roll_cyclic, 0.5);
        assert_eq!(m.map(&[0.0, 0.0, 1.7, 0.0]).roll_cyclic, 0.5);
        assert_eq!(m.map(&[0.0, 0.0, -3.0, 0.0]).roll_cyclic, -0.5);
        // Expo keeps the end point: (1 − 0.5)·1 + 0.5·1 = 1 → 0.5.
        assert_eq!(m.map(&[1.0, 0.0, 0.0, 0.0]).pedals, 0.5);
    }

    #[test]
    fn sign_inverts_and_axes_route_to_their_inputs() {
        let mut m = StickMapping::new(&settings()).unwrap();
        // Right stick full forward: pitch = −0.5 (nose down), nothing else moves; the
        // collective sits at its trim 0.1.
        let d = m.map(&[0.0, 0.0, 0.0, 1.0]);
        assert_eq!(d.to_array(), [0.0, -0.5, 0.0, 0.1]);
        // Left stick half forward: collective = 0.1 + 0.5 · 0.5 = 0.35.
        let d = m.map(&[0.0, 0.5, 0.0, 0.0]);
        assert_eq!(d.to_array(), [0.0, 0.0, 0.0, 0.35]);
    }

    #[test]
    fn expo_softens_the_centre() {
        let mut m = StickMapping::new(&settings()).unwrap();
        // e = 0.5 at x = 0.5: 0.5 · (0.5·0.5 + 0.5·0.125) = 0.15625, below linear 0.25.
        let p = m.map(&[0.5, 0.0, 0.0, 0.0]).pedals;
        assert!((p - 0.15625).abs() < 1e-15, "{p}");
        // Odd: x = −0.5 gives −0.15625.
        let p = m.map(&[-0.5, 0.0, 0.0, 0.0]).pedals;
        assert!((p + 0.15625).abs() < 1e-15, "{p}");
    }

    #[test]
    fn non_finite_axis_holds_the_last_value() {
        let mut m = StickMapping::new(&settings()).unwrap();
        // Before any sample: the trims.
        assert_eq!(m.last().to_array(), [0.0, 0.0, 0.0, 0.1]);
        let a = m.map(&[0.5, 0.5, 1.0, 1.0]).to_array();
        // NaN on the right stick, ∞ on left x: roll, pitch and pedals keep `a`; the
        // collective follows its (finite) left y.
        let b = m.map(&[f64::INFINITY, 0.0, f64::NAN, f64::NAN]).to_array();
        assert_eq!([b[0], b[1], b[2]], [a[0], a[1], a[2]]);
        assert_eq!(b[3], 0.1);
    }

    #[test]
    fn invalid_settings_name_their_key() {
        let mut s = settings();
        s.pitch.sign = 0.5;
        let e = StickMapping::new(&s).unwrap_err();
        assert!(e.starts_with("vehicle.gamepad.pitch.sign"), "{e}");
        let mut s = settings();
        s.collective.dead_zone = 1.0;
        assert_eq!(s.validate().unwrap_err().0, "collective.dead_zone");
        let mut s = settings();
        s.roll.expo = f64::NAN;
        assert_eq!(s.validate().unwrap_err().0, "roll.expo");
        let mut s = settings();
        s.pedals.scale = -1.0;
        assert_eq!(s.validate().unwrap_err().0, "pedals.scale");
    }
}
