//! The helicopter's inputs (eq. (3)) and outputs (eq. (4) plus positions and heading).

/// File names of the four control inputs, in the order of eq. (3): cyclic roll, cyclic pitch,
/// pedals, collective.
pub const INPUT_NAMES: [&str; 4] = ["delta_r", "delta_p", "delta_psi", "delta_c"];

/// File names of the outputs, in the order of [`HelicopterOutputs::to_array`]: eq. (4)
/// `u, v, w, p, q, r, ax, ay, az, φ, θ`, then positions `x, y, h` and heading `ψ`.
pub const OUTPUT_NAMES: [&str; 15] = [
    "u", "v", "w", "p", "q", "r", "ax", "ay", "az", "phi", "theta", "x", "y", "h", "psi",
];

/// Pilot control inputs δ = [δr, δp, δψ, δc] (eq. (3)), in the units of the model's transfer
/// functions (normalised control deflections, as identified), as deviations from hover trim.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ControlInputs {
    /// δr, cyclic roll (positive rolls right wing down).
    pub roll_cyclic: f64,
    /// δp, cyclic pitch (positive pitches nose up in the default model, eq. (24)).
    pub pitch_cyclic: f64,
    /// δψ, pedals (positive yaws nose right).
    pub pedals: f64,
    /// δc, collective (positive climbs).
    pub collective: f64,
}

impl ControlInputs {
    /// `[δr, δp, δψ, δc]`.
    pub fn to_array(&self) -> [f64; 4] {
        [
            self.roll_cyclic,
            self.pitch_cyclic,
            self.pedals,
            self.collective,
        ]
    }

    /// From `[δr, δp, δψ, δc]`.
    pub fn from_array(a: [f64; 4]) -> Self {
        Self {
            roll_cyclic: a[0],
            pitch_cyclic: a[1],
            pedals: a[2],
            collective: a[3],
        }
    }
}

/// Helicopter outputs, deviations from hover trim. Body frame: x forward, y right, z down.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HelicopterOutputs {
    /// Forward velocity u, m/s.
    pub u: f64,
    /// Rightward velocity v, m/s.
    pub v: f64,
    /// Downward velocity w, m/s (w = −dh/dt).
    pub w: f64,
    /// Roll rate p, rad/s.
    pub p: f64,
    /// Pitch rate q, rad/s.
    pub q: f64,
    /// Yaw rate r, rad/s.
    pub r: f64,
    /// Kinematic acceleration along body x, m/s² (gravity not included; see eq. (6)).
    pub ax: f64,
    /// Kinematic acceleration along body y, m/s².
    pub ay: f64,
    /// Kinematic acceleration along body z (down), m/s².
    pub az: f64,
    /// Roll angle φ, rad (right wing down positive).
    pub phi: f64,
    /// Pitch angle θ, rad (nose up positive).
    pub theta: f64,
    /// Forward position x, m (heading-fixed hover frame of the linear model).
    pub x: f64,
    /// Rightward position y, m (heading-fixed hover frame).
    pub y: f64,
    /// Height h, m, **up** positive.
    pub h: f64,
    /// Heading ψ, rad (nose right positive).
    pub psi: f64,
}

impl HelicopterOutputs {
    /// Values in the order of [`OUTPUT_NAMES`].
    pub fn to_array(&self) -> [f64; 15] {
        [
            self.u, self.v, self.w, self.p, self.q, self.r, self.ax, self.ay, self.az, self.phi,
            self.theta, self.x, self.y, self.h, self.psi,
        ]
    }

    /// From values in the order of [`OUTPUT_NAMES`].
    pub fn from_array(a: &[f64; 15]) -> Self {
        Self {
            u: a[0],
            v: a[1],
            w: a[2],
            p: a[3],
            q: a[4],
            r: a[5],
            ax: a[6],
            ay: a[7],
            az: a[8],
            phi: a[9],
            theta: a[10],
            x: a[11],
            y: a[12],
            h: a[13],
            psi: a[14],
        }
    }
}
