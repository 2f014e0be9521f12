//! The compliant six-axis cabin mount: a spring and a damper on each of the six relative
//! coordinates between the cabin-axis bracket and the cabin body, [x, y, z, roll, pitch, yaw]
//! along/about the head-frame axes (x forward, y right, z down) at the cabin's centre of mass.
//! The springs and dampers are **forces** (N/m, N·s/m, N·m/rad, N·m·s/rad), integrated
//! implicitly by rapier's multibody (joint springs and joint damping), not rapier's
//! acceleration-based motors, whose gains scale with the whole multibody.
//!
//! With the mount frame at the centre of mass, the translational coordinates are decoupled from
//! the rotational ones (base held still), so each axis is a single-degree-of-freedom oscillator
//! of mass m (translations) or inertia I_ii (rotations). Stiffness and damping are chosen so that
//! the *discrete* motion rapier integrates (implicit spring and damper, symplectic position
//! update, one substep) has exactly the configured continuous-time poles s = −ζω ± iω√(1−ζ²):
//! the implicit integrator alone would add about ωΔt/2 of damping (≈ 0.012 at 24 rad/s, 1 ms).

use serde::{Deserialize, Serialize};

use crate::error::PlantError;
use models::identification::OmCoefficients;

/// Names of the six mount axes, in order.
pub const MOUNT_AXIS_NAMES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

/// One mount axis as a second-order mode: natural frequency and damping ratio (both keys
/// required in a scenario's `[plant.mount]`, no defaults per mode).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MountMode {
    /// Undamped natural frequency ω (rad/s), > 0.
    pub frequency_rad_s: f64,
    /// Damping ratio ζ (dimensionless), in [0, 1).
    pub damping_ratio: f64,
}

impl MountMode {
    /// The mount's own response in eq. (10)'s form, for one translational axis: from the
    /// specific force of the cabin-axis bracket (the rigid-body expectation f^e, H axes) to that
    /// of the cabin's centre of mass, the bracket's motion imposed and the arm rigid. The
    /// relative coordinate x obeys ẍ + 2ζωẋ + ω²x = f_b (the bracket's specific force acts as a
    /// body force in its frame) and f = f_b − ẍ, so
    /// `H(s) = (2ζωs + ω²)/(s² + 2ζωs + ω²)`: a1 = b1 = 2ζ/ω (s), a2 = 0, b2 = 1/ω² (s²). One real
    /// zero at ω/(2ζ) rad/s and no complex pair: a single spring and damper cannot give Table 2's
    /// zeros.
    ///
    /// Any passive mount (springs and dampers between bracket and cabin, any number of degrees
    /// of freedom, the IMU anywhere on the cabin) shares a1 = b1 up to gravity-tilt terms: with
    /// relative coordinates q, M q̈ + C q̇ + K q = M E f_b and f = f_b − (A q̈ + G q) (A: relative
    /// acceleration at the IMU, G: gravity seen through relative rotations), H(s) = 1 − (A s² +
    /// G)(M s² + C s + K)⁻¹ M E, so with unit DC gain (G K⁻¹ M E = 0) H′(0) = a1 − b1 =
    /// G K⁻¹ C K⁻¹ M E, of order 2ζ g (m l / I) / (ω ω_θ²) ≪ 1 ms for the cabin's modes (ω_θ a
    /// rotational mode, l a damper's lever arm). Table 2 as corrected has a1 − b1 = −8.5 ms (x),
    /// +10.0 ms (y), +10.2 ms (z): a time shift no passive structure supplies.
    pub fn specific_force_response(&self) -> OmCoefficients {
        let (w, z) = (self.frequency_rad_s, self.damping_ratio);
        OmCoefficients {
            a1: 2.0 * z / w,
            a2: 0.0,
            b1: 2.0 * z / w,
            b2: w.powi(-2),
        }
    }
}

/// Configuration of the cabin mount.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MountConfig {
    /// Modes of the six axes [x, y, z, roll, pitch, yaw] (head-frame axes at the cabin centre of
    /// mass), with the arm held still. Default: x 24.2 rad/s ζ 0.13, y 21.1 / 0.06,
    /// z 27.0 / 0.10 (the OM denominator poles of the paper's Table 2, as corrected in
    /// DESIGN.md section 4), rotations 60 rad/s ζ 0.2 (well above the translational modes so
    /// that the identified head-point OM stays second order).
    pub axes: [MountMode; 6],
}

impl Default for MountConfig {
    fn default() -> Self {
        let m = |w: f64, z: f64| MountMode {
            frequency_rad_s: w,
            damping_ratio: z,
        };
        MountConfig {
            axes: [
                m(24.2, 0.13),
                m(21.1, 0.06),
                m(27.0, 0.10),
                m(60.0, 0.2),
                m(60.0, 0.2),
                m(60.0, 0.2),
            ],
        }
    }
}

impl MountConfig {
    /// A stiff mount (every axis 400 rad/s, ζ 0.7): the cabin follows the arm almost rigidly,
    /// for comparisons with the kinematic model (`--rigid` benchmarks, rigid-body tests).
    pub fn stiff() -> MountConfig {
        MountConfig {
            axes: [MountMode {
                frequency_rad_s: 400.0,
                damping_ratio: 0.7,
            }; 6],
        }
    }
}

/// Spring stiffness and damping of one mount axis, in force units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MountGains {
    /// N/m (translations) or N·m/rad (rotations).
    pub stiffness: f64,
    /// N·s/m or N·m·s/rad.
    pub damping: f64,
}

/// Stiffness and damping of a single-degree-of-freedom oscillator of generalised mass `mass`
/// such that rapier's one-substep update
///   (m + Δt c + Δt² k) (v⁺ − v) = −Δt (k (x − r) + Δt k v + c v),   x⁺ = x + Δt v⁺
/// has the discrete poles z = exp(sΔt) of s = −ζω ± iω√(1−ζ²). From det = m / (m + Δt c + Δt² k)
/// = |z|² and trace = (2m + Δt c) / (m + Δt c + Δt² k) = 2|z| cos(ω_d Δt).
pub(crate) fn discrete_gains(
    mode: &MountMode,
    mass: f64,
    dt: f64,
    axis: usize,
) -> Result<MountGains, PlantError> {
    let w = mode.frequency_rad_s;
    let zeta = mode.damping_ratio;
    let name = MOUNT_AXIS_NAMES[axis];
    if !(w.is_finite() && w > 0.0) {
        return Err(PlantError::Config {
            field: format!("mount.axes[{axis}].frequency_rad_s"),
            message: format!("({name} axis) must be finite and > 0, got {w}"),
        });
    }
    if !(zeta.is_finite() && (0.0..1.0).contains(&zeta)) {
        return Err(PlantError::Config {
            field: format!("mount.axes[{axis}].damping_ratio"),
            message: format!("({name} axis) must be in [0, 1), got {zeta}"),
        });
    }
    let wd = w * (1.0 - zeta * zeta).sqrt();
    if wd * dt >= std::f64::consts::FRAC_PI_2 {
        return Err(PlantError::Config {
            field: format!("mount.axes[{axis}].frequency_rad_s"),
            message: format!("({name} axis) {w} rad/s is too high for the {dt} s physics step"),
        });
    }
    let r = (-zeta * w * dt).exp();
    let c_dt = 2.0 * mass * ((wd * dt).cos() / r - 1.0);
    let k_dt2 = mass * (1.0 / (r * r) - 1.0) - c_dt;
    if c_dt < 0.0 || k_dt2 <= 0.0 {
        return Err(PlantError::Config {
            field: format!("mount.axes[{axis}].damping_ratio"),
            message: format!(
                "({name} axis) ζ = {zeta} at ω = {w} rad/s is below the implicit integrator's own damping \
                 (about ωΔt/2 = {:.4}); raise ζ or lower ω",
                w * dt / 2.0
            ),
        });
    }
    Ok(MountGains {
        stiffness: k_dt2 / (dt * dt),
        damping: c_dt / dt,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Simulates the discrete update of the doc comment for one oscillator and measures the
    /// decay rate and period of the free response; they must match the configured mode.
    #[test]
    fn discrete_gains_reproduce_the_configured_poles() {
        let dt = 1e-3;
        for (w, zeta) in [(24.2, 0.13), (21.1, 0.06), (27.0, 0.10), (400.0, 0.7)] {
            let mode = MountMode {
                frequency_rad_s: w,
                damping_ratio: zeta,
            };
            let m = 500.0;
            let g = discrete_gains(&mode, m, dt, 0).unwrap();
            // One step of the scheme as a 2x2 map; its eigenvalues are exp(s dt).
            let d = m + dt * g.damping + dt * dt * g.stiffness;
            let det = m / d;
            let tr = (2.0 * m + dt * g.damping) / d;
            let r = det.sqrt();
            let theta = (tr / (2.0 * r)).acos();
            let sigma = -r.ln() / dt;
            let wd = theta / dt;
            let wn = (sigma * sigma + wd * wd).sqrt();
            assert!((wn - w).abs() < 1e-9 * w, "ω {wn} vs {w}");
            assert!(
                (sigma / wn - zeta).abs() < 1e-9,
                "ζ {} vs {zeta}",
                sigma / wn
            );
            // The continuous values differ from these by about ωΔt/2 in damping.
            let zeta_naive = g.damping / (2.0 * (g.stiffness * m).sqrt());
            assert!(
                zeta_naive < zeta,
                "compensation must lower the physical damper"
            );
        }
    }

    #[test]
    fn passive_mount_response_has_no_first_order_term_unlike_table2() {
        // The configured mount's eq. (10) coefficients: a1 = b1 (H′(0) = 0), a2 = 0, unit DC
        // gain, and its one zero at ω/(2ζ) (y: 21.1/0.12 = 175.8 rad/s).
        let y = MountConfig::default().axes[1];
        let c = y.specific_force_response();
        assert_eq!(c.a1, c.b1);
        assert_eq!(c.a2, 0.0);
        let s = models::lti::Complex::new(0.0, 1e-6);
        assert!((c.eval(s) - 1.0).norm() < 1e-12);
        assert!((1.0 / c.a1 - 175.833).abs() < 1e-2);
        // Table 2 as corrected (models::oscillation): a1 − b1 = 2ζ̄/ω̄ − 2ζ/ω, by hand
        // x 0.0021978 − 0.0107438 = −8.546 ms, y 0.0156997 − 0.0056872 = +10.01 ms,
        // z 0.0176344 − 0.0074074 = +10.23 ms.
        let om = models::oscillation::OscillationModel::default();
        let lead: Vec<f64> = om
            .axes()
            .iter()
            .map(|a| {
                let c = OmCoefficients::from_axis(a);
                c.a1 - c.b1
            })
            .collect();
        for (got, want) in lead.iter().zip([-8.546e-3, 10.013e-3, 10.227e-3]) {
            assert!((got - want).abs() < 2e-6, "{lead:?}");
        }
    }

    #[test]
    fn too_little_damping_for_the_integrator_is_an_error() {
        let mode = MountMode {
            frequency_rad_s: 400.0,
            damping_ratio: 0.05,
        };
        let e = discrete_gains(&mode, 1.0, 1e-3, 2).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("`mount.axes[2].damping_ratio`") && text.contains("(z axis)"),
            "{text}"
        );
    }
}
