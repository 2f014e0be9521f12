//! `cuebench analyze om`: the oscillation model per axis (paper Table 2 as corrected in
//! DESIGN.md §4): poles and zeros as [ζ, ω], DC gain, and the ZOH-discretised matrices (eq. (12)
//! at the MPMCA's cycle, as `controller::oscillation_model` uses them).

use anyhow::Context;
use models::oscillation::{OscillationModel, SecondOrder};

/// One axis of the OM, continuous and ZOH-discretised.
#[derive(Debug, serde::Serialize)]
pub struct OmAxisReport {
    /// "x", "y" or "z".
    pub axis: &'static str,
    /// Pole pairs [ζ, ω], ω in rad/s.
    pub poles: Vec<SecondOrder>,
    /// Zero pairs [ζ̄, ω̄].
    pub zeros: Vec<SecondOrder>,
    /// Continuous DC gain (1 for Table 2).
    pub dc_gain: f64,
    /// The ZOH step, s.
    pub dt_s: f64,
    /// Φ of x_{k+1} = Φ x_k + Γ u_k, row by row.
    pub phi: Vec<Vec<f64>>,
    /// Γ.
    pub gamma: Vec<Vec<f64>>,
    /// C of y_k = C x_k + D u_k.
    pub c: Vec<Vec<f64>>,
    /// D.
    pub d: Vec<Vec<f64>>,
    /// DC gain of the discrete system.
    pub discrete_dc_gain: f64,
    /// Numerator of H(z), descending powers, monic denominator.
    pub discrete_num_z: Vec<f64>,
    /// Denominator of H(z) (leading 1).
    pub discrete_den_z: Vec<f64>,
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// Every axis of the default OM (Table 2) discretised with ZOH at `dt` (s, > 0).
pub fn om_axis_reports(dt: f64) -> anyhow::Result<Vec<OmAxisReport>> {
    if !(dt.is_finite() && dt > 0.0) {
        anyhow::bail!("--dt must be a positive number of seconds, got {dt}");
    }
    let om = OscillationModel::default();
    let mut reports = Vec::new();
    for (name, axis) in [("x", &om.x), ("y", &om.y), ("z", &om.z)] {
        let d = axis
            .discretize(dt)
            .with_context(|| format!("discretising axis {name}"))?;
        let s = d.system();
        let tf = d.to_transfer_function(0, 0)?;
        let lead = tf.den().leading();
        reports.push(OmAxisReport {
            axis: name,
            poles: axis.pole_pairs()?,
            zeros: axis.zero_pairs()?,
            dc_gain: axis.dc_gain()?,
            dt_s: dt,
            phi: rows(s.a()),
            gamma: rows(s.b()),
            c: rows(s.c()),
            d: rows(s.d()),
            discrete_dc_gain: d.dc_gain()?[(0, 0)],
            discrete_num_z: tf.num().coefficients().iter().map(|c| c / lead).collect(),
            discrete_den_z: tf.den().coefficients().iter().map(|c| c / lead).collect(),
        });
    }
    Ok(reports)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_axis_keeps_unit_dc_gain_through_the_discretisation() {
        // Table 2's OM passes a constant specific force unchanged (Ho(0) = 1); ZOH keeps the
        // DC gain exactly, so both must be 1 at the MPMCA's 12 ms.
        let r = om_axis_reports(0.012).unwrap();
        assert_eq!(r.len(), 3);
        for a in &r {
            assert!((a.dc_gain - 1.0).abs() < 1e-12, "{}: {}", a.axis, a.dc_gain);
            assert!(
                (a.discrete_dc_gain - 1.0).abs() < 1e-9,
                "{}: {}",
                a.axis,
                a.discrete_dc_gain
            );
            assert_eq!(a.discrete_den_z[0], 1.0);
        }
        assert!(om_axis_reports(0.0).is_err());
    }
}
