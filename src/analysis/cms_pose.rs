//! `cuebench analyze cms`: the CMS kinematics at one pose (default the neutral pose x̂ of
//! Table 1): head position and orientation in W, the output y = [f; ω] of eq. (6) at rest, the
//! axis limits, and the exact Jacobians of y at rest.

use anyhow::Context;
use models::cms::{AxisLimits, AxisVector, Cms, AXIS_JOINT_NAMES, N_AXES};
use nalgebra::SMatrix;

/// Everything the report shows; also the JSON schema (units in the field names' docs).
#[derive(Debug, serde::Serialize)]
pub struct CmsPoseReport {
    /// Axis joint names, in q order.
    pub axes: [&'static str; N_AXES],
    /// The pose (m, rad).
    pub q: [f64; N_AXES],
    /// Head point in W (x along the rail, z down), m.
    pub head_position_w: [f64; 3],
    /// Head point height above the floor, m (= −z_W).
    pub head_height: f64,
    /// Horizontal distance from axis 1 (vertical through the carriage) to the head point, m.
    pub axis1_to_head: f64,
    /// Orientation of H in W as roll, pitch, yaw (rad), R_WH = Rz(yaw) Ry(pitch) Rx(roll).
    pub head_roll_pitch_yaw: [f64; 3],
    /// R_WH row by row.
    pub rotation_wh: [[f64; 3]; 3],
    /// y at rest (q̇ = q̈ = 0): [fx, fy, fz (m/s²), ωx, ωy, ωz (rad/s)] in H.
    pub y_at_rest: [f64; 6],
    /// Axis limits (SI); in JSON an unlimited bound (axis 1 position, ±∞) is written as null.
    pub limits: AxisLimits,
    /// ∂y/∂q at rest, 6 rows × 8 columns.
    pub dy_dq: [[f64; N_AXES]; 6],
    /// ∂y/∂q̇ at rest.
    pub dy_dqd: [[f64; N_AXES]; 6],
    /// ∂y/∂q̈ at rest.
    pub dy_dqdd: [[f64; N_AXES]; 6],
}

/// Parses `--q`: exactly eight comma-separated finite numbers inside the position limits.
pub fn parse_pose(text: &str, limits: &AxisLimits) -> anyhow::Result<AxisVector> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != N_AXES {
        anyhow::bail!(
            "--q: expected {N_AXES} comma-separated values (rail m, A1..A6 rad, cabin rad), got {}",
            parts.len()
        );
    }
    let mut q = AxisVector::zeros();
    for (i, p) in parts.iter().enumerate() {
        let v: f64 = p.parse().with_context(|| {
            format!(
                "--q: value {i} ({}) `{p}` is not a number",
                AXIS_JOINT_NAMES[i]
            )
        })?;
        q[i] = v;
    }
    if let Some(v) = limits.position_violation(&q) {
        anyhow::bail!(
            "--q: value {} ({}) = {} is outside the axis limits [{}, {}]",
            v.axis,
            AXIS_JOINT_NAMES[v.axis],
            v.value,
            v.min,
            v.max
        );
    }
    Ok(q)
}

fn rows<const C: usize>(m: &SMatrix<f64, 6, C>) -> [[f64; C]; 6] {
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
}

/// The report of `cms` at pose `q`: head pose in W, y and its Jacobians at rest.
pub fn cms_pose_report(cms: &Cms, q: &AxisVector) -> CmsPoseReport {
    let zero = AxisVector::zeros();
    let head = cms.head_pose(q);
    let p = head.translation.vector;
    let r = head.rotation.to_rotation_matrix();
    let (roll, pitch, yaw) = r.euler_angles();
    let jac = cms.output_jacobians(q, &zero, &zero);
    CmsPoseReport {
        axes: AXIS_JOINT_NAMES,
        q: std::array::from_fn(|i| q[i]),
        head_position_w: [p.x, p.y, p.z],
        head_height: -p.z,
        axis1_to_head: ((p.x - q[0]).powi(2) + p.y.powi(2)).sqrt(),
        head_roll_pitch_yaw: [roll, pitch, yaw],
        rotation_wh: std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
        y_at_rest: std::array::from_fn(|i| jac.y[i]),
        limits: *cms.limits(),
        dy_dq: rows(&jac.dy_dq),
        dy_dqd: rows(&jac.dy_dqd),
        dy_dqdd: rows(&jac.dy_dqdd),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_parsing_accepts_x_hat_and_rejects_bad_input() {
        let cms = Cms::default_fixture();
        let l = cms.limits();
        // x̂ of Table 1, with spaces.
        let q = parse_pose("4.45, -1.15, -1.44, 1.42, 1.51, 0.30, -1.51, 1.55", l).expect("x̂");
        assert_eq!(q, cms.neutral());
        let count = parse_pose("1,2,3", l).expect_err("3 values").to_string();
        assert!(
            count.contains("expected 8") && count.contains("got 3"),
            "{count}"
        );
        let nan = format!(
            "{:#}",
            parse_pose("4.45,-1.15,x,1.42,1.51,0.30,-1.51,1.55", l).expect_err("x")
        );
        assert!(
            nan.contains("value 2") && nan.contains("joint_a2") && nan.contains("`x`"),
            "{nan}"
        );
        // A2 upper bound −0.8727 (DESIGN.md table).
        let out = parse_pose("4.45,-1.15,-0.5,1.42,1.51,0.30,-1.51,1.55", l)
            .expect_err("out")
            .to_string();
        assert!(out.contains("joint_a2") && out.contains("-0.8727"), "{out}");
        let inf = parse_pose("inf,-1.15,-1.44,1.42,1.51,0.30,-1.51,1.55", l)
            .expect_err("inf")
            .to_string();
        assert!(inf.contains("joint_rail"), "{inf}");
    }

    /// The report at x̂ carries the level head (y at rest = [0, 0, 9.81, 0, 0, 0]) facing −y_W
    /// (yaw −90°, since H x = W −y when H y = W +x; DESIGN.md section 3).
    #[test]
    fn report_at_neutral() {
        let cms = Cms::default_fixture();
        let r = cms_pose_report(&cms, &cms.neutral());
        assert!((r.y_at_rest[2] - 9.81).abs() < 1e-9 && r.y_at_rest[1].abs() < 1e-9);
        assert!((r.head_roll_pitch_yaw[2] + std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        assert!(r.head_roll_pitch_yaw[0].abs() < 1e-9 && r.head_roll_pitch_yaw[1].abs() < 1e-9);
        let json = serde_json::to_string(&r).expect("serialises");
        assert!(json.contains("\"y_at_rest\""));
    }
}
