//! The oscillation model (OM) of the simulator cabin, paper section 4 / Table 2 as corrected in
//! DESIGN.md §4: per axis `Ho(s) = (ω²/ω̄²)(s² + 2ζ̄ω̄s + ω̄²)/(s² + 2ζωs + ω²)` (eq. (12)), from
//! the expected to the measured specific force, unit DC gain.

use crate::lti::{
    zoh, Complex, DiscreteStateSpace, LtiError, Polynomial, StateSpace, TransferFunction,
};
use nalgebra::DMatrix;

/// A second-order factor `s² + 2ζωs + ω²`: damping ratio ζ (−) and natural frequency ω (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SecondOrder {
    /// Damping ratio ζ, dimensionless.
    pub zeta: f64,
    /// Natural frequency ω, rad/s.
    pub omega: f64,
}

impl SecondOrder {
    /// `s² + 2ζωs + ω²`.
    pub fn polynomial(&self) -> Polynomial {
        Polynomial::second_order(self.zeta, self.omega)
    }
}

/// One axis of the OM: numerator pair [ζ̄, ω̄] (zeros) over denominator pair [ζ, ω] (poles).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OscillationAxis {
    /// Zeros [ζ̄, ω̄].
    pub zeros: SecondOrder,
    /// Poles [ζ, ω].
    pub poles: SecondOrder,
}

/// The OM for the three specific-force axes of the head frame (x forward, y right, z down).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OscillationModel {
    /// fx axis.
    pub x: OscillationAxis,
    /// fy axis.
    pub y: OscillationAxis,
    /// fz axis.
    pub z: OscillationAxis,
}

impl Default for OscillationModel {
    /// Table 2 as corrected in DESIGN.md §4: x [0.04, 36.4]/[0.13, 24.2],
    /// y [0.46, 58.6]/[0.06, 21.1], z [0.41, 46.5]/[0.10, 27.0].
    fn default() -> Self {
        let axis = |zz, zw, pz, pw| OscillationAxis {
            zeros: SecondOrder {
                zeta: zz,
                omega: zw,
            },
            poles: SecondOrder {
                zeta: pz,
                omega: pw,
            },
        };
        Self {
            x: axis(0.04, 36.4, 0.13, 24.2),
            y: axis(0.46, 58.6, 0.06, 21.1),
            z: axis(0.41, 46.5, 0.10, 27.0),
        }
    }
}

impl OscillationAxis {
    /// `Ho(s)` of eq. (12).
    pub fn transfer_function(&self) -> Result<TransferFunction, LtiError> {
        let k = (self.poles.omega / self.zeros.omega).powi(2);
        TransferFunction::new(self.zeros.polynomial().scale(k), self.poles.polynomial())
    }

    /// Continuous state space (controllable canonical, 2 states, biproper: D = ω²/ω̄²).
    pub fn state_space(&self) -> Result<StateSpace, LtiError> {
        StateSpace::from_transfer_function(&self.transfer_function()?)
    }

    /// Exact ZOH discretisation at `dt` s.
    pub fn discretize(&self, dt: f64) -> Result<DiscreteStateSpace, LtiError> {
        zoh(&self.state_space()?, dt)
    }

    /// Steady-state gain (1 by construction of eq. (12)).
    pub fn dc_gain(&self) -> Result<f64, LtiError> {
        Ok(self.transfer_function()?.dc_gain())
    }

    /// [ζ, ω] of the computed poles (from the roots, not echoed from the parameters).
    pub fn pole_pairs(&self) -> Result<Vec<SecondOrder>, LtiError> {
        Ok(zeta_omega(&self.transfer_function()?.poles()?))
    }

    /// [ζ̄, ω̄] of the computed zeros.
    pub fn zero_pairs(&self) -> Result<Vec<SecondOrder>, LtiError> {
        Ok(zeta_omega(&self.transfer_function()?.zeros()?))
    }
}

impl OscillationModel {
    /// The axes in order x, y, z.
    pub fn axes(&self) -> [&OscillationAxis; 3] {
        [&self.x, &self.y, &self.z]
    }

    /// All three axes as one discrete system at `dt` s: 3 inputs (expected fx, fy, fz), 3
    /// outputs (modelled measured fx, fy, fz), 6 states (two per axis, x first), block-diagonal.
    /// This is the augmentation of eq. (13)–(15).
    pub fn discretize(&self, dt: f64) -> Result<DiscreteStateSpace, LtiError> {
        let parts = self
            .axes()
            .map(|a| a.discretize(dt).map(|d| d.system().clone()));
        let mut a = DMatrix::zeros(6, 6);
        let mut b = DMatrix::zeros(6, 3);
        let mut c = DMatrix::zeros(3, 6);
        let mut d = DMatrix::zeros(3, 3);
        for (i, part) in parts.into_iter().enumerate() {
            let s = part?;
            a.view_mut((2 * i, 2 * i), (2, 2)).copy_from(s.a());
            b.view_mut((2 * i, i), (2, 1)).copy_from(s.b());
            c.view_mut((i, 2 * i), (1, 2)).copy_from(s.c());
            d[(i, i)] = s.d()[(0, 0)];
        }
        DiscreteStateSpace::new(StateSpace::new(a, b, c, d)?, dt)
    }
}

/// [ζ, ω] of roots, one per conjugate pair (upper half) or real root: `ω = |r|`,
/// `ζ = −Re r / |r|` (a real root gives ζ = ±1).
pub fn zeta_omega(roots: &[Complex]) -> Vec<SecondOrder> {
    roots
        .iter()
        .filter(|r| r.im >= 0.0)
        .map(|r| SecondOrder {
            zeta: -r.re / r.norm(),
            omega: r.norm(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_dc_gain_and_pairs_recovered_from_roots() {
        // Eq. (12) has unit DC gain by construction; the [ζ, ω] computed from the roots must give
        // back the DESIGN.md table values.
        let om = OscillationModel::default();
        for axis in om.axes() {
            assert!((axis.dc_gain().unwrap() - 1.0).abs() < 1e-14);
            let p = axis.pole_pairs().unwrap();
            let z = axis.zero_pairs().unwrap();
            assert_eq!((p.len(), z.len()), (1, 1));
            assert!((p[0].zeta - axis.poles.zeta).abs() < 1e-12);
            assert!((p[0].omega - axis.poles.omega).abs() < 1e-10);
            assert!((z[0].zeta - axis.zeros.zeta).abs() < 1e-12);
            assert!((z[0].omega - axis.zeros.omega).abs() < 1e-10);
            let d = axis.discretize(0.012).unwrap();
            assert!((d.dc_gain().unwrap()[(0, 0)] - 1.0).abs() < 1e-12);
            assert!(d.is_stable().unwrap());
        }
        // The block system passes each axis through its own filter only.
        let block = om.discretize(0.012).unwrap();
        let g = block.dc_gain().unwrap();
        assert!((g - DMatrix::identity(3, 3)).amax() < 1e-12);
    }
}
