//! The flange pose a KRC reports in `RIst`/`RSol`, from the kinematic model (`models::cms`).
//!
//! Frames, as a KRC with `$BASE` = robot base and `$TOOL` = flange (NULLFRAME) reports them:
//! the pose of the A6 flange frame (URDF link `link_6`: origin at the flange centre, x out of
//! the flange along A6) in the robot base frame (URDF link `base_link`: on the rail carriage,
//! z up, x along the arm at A1 = 0), so the rail (E1) and the cabin axis (E2) do not enter it.
//! Position X, Y, Z in m; orientation A, B, C in rad, KUKA's Z-Y-X Euler angles:
//! R_base,flange = Rz(A)·Ry(B)·Rx(C). The RSI encoder converts to mm and deg.

use models::cms::{AxisVector, Cms};
use nalgebra::Isometry3;

/// Link of the robot base frame in the URDF.
const BASE_LINK: &str = "base_link";
/// Link of the flange frame in the URDF.
const FLANGE_LINK: &str = "link_6";

/// Evaluates the flange pose at axis positions; the link-pose buffer is allocated once.
#[derive(Debug, Clone)]
pub struct FlangePose {
    cms: Cms,
    base: usize,
    flange: usize,
    poses: Vec<Isometry3<f64>>,
}

impl FlangePose {
    /// For the kinematic model `cms`; `None` if its URDF has no `base_link` or `link_6`
    /// (the pose is then reported as zero, as for a plant without Cartesian data).
    pub fn new(cms: &Cms) -> Option<Self> {
        let index = |name: &str| cms.model().links.iter().position(|l| l.name == name);
        let base = index(BASE_LINK)?;
        let flange = index(FLANGE_LINK)?;
        Some(Self {
            cms: cms.clone(),
            base,
            flange,
            poses: Vec::with_capacity(cms.model().links.len()),
        })
    }

    /// [X, Y, Z (m), A, B, C (rad)] of the flange in the robot base frame at `q`
    /// ([rail m, A1..A6 rad, cabin rad]).
    pub fn pose(&mut self, q: &AxisVector) -> [f64; 6] {
        self.cms.link_poses_urdf(q, &mut self.poses);
        let relative = self.poses[self.base].inverse() * self.poses[self.flange];
        let t = relative.translation.vector;
        // nalgebra's euler_angles: R = Rz(yaw)·Ry(pitch)·Rx(roll), i.e. A = yaw, B = pitch,
        // C = roll.
        let (roll, pitch, yaw) = relative.rotation.euler_angles();
        [t.x, t.y, t.z, yaw, pitch, roll]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// Hand-computed from fixtures/cms.urdf: with A2 = −π/2 and A3 = +π/2 (same axis, the
    /// turns cancel) the arm lies along the base x axis: the flange at x = a1 + d4 + d6 =
    /// 0.5 + 1.025 + 0.29 = 1.815 m, z = 1.045 + a2 − a3 = 1.045 + 1.3 − 0.055 = 2.29 m, axes
    /// parallel to the base's. A6 turns about −x, so A6 = 0.3 rad gives C = −0.3 rad. The rail
    /// and the cabin axis do not move the flange in the base frame.
    #[test]
    fn flange_pose_matches_the_hand_computed_pose() {
        let cms = Cms::default_fixture();
        let mut f = FlangePose::new(&cms).unwrap();
        for (rail, cabin) in [(2.0, 1.5), (7.5, 1.1)] {
            let q = AxisVector::from([rail, 0.0, -FRAC_PI_2, FRAC_PI_2, 0.0, 0.0, 0.3, cabin]);
            let p = f.pose(&q);
            let want = [1.815, 0.0, 2.29, 0.0, 0.0, -0.3];
            for k in 0..6 {
                assert!(
                    (p[k] - want[k]).abs() < 1e-12,
                    "component {k}: {} vs hand {}",
                    p[k],
                    want[k]
                );
            }
        }
    }

    /// A1 turns about −z (KUKA's sign), so A1 = +0.5 rad turns the flange by −0.5 rad about the
    /// base z: A = −0.5, position rotated likewise.
    #[test]
    fn a1_turns_the_flange_about_minus_z() {
        let cms = Cms::default_fixture();
        let mut f = FlangePose::new(&cms).unwrap();
        let q = AxisVector::from([4.0, 0.5, -FRAC_PI_2, FRAC_PI_2, 0.0, 0.0, 0.0, 1.55]);
        let p = f.pose(&q);
        let r = 1.815;
        let want = [r * 0.5f64.cos(), -r * 0.5f64.sin(), 2.29, -0.5, 0.0, 0.0];
        for k in 0..6 {
            assert!((p[k] - want[k]).abs() < 1e-12, "component {k}: {p:?}");
        }
    }
}
