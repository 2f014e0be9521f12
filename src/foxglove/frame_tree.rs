//! The CMS as a Foxglove frame tree: one transform per URDF joint (parent link → child link),
//! plus the IMU under the head frame. Frames are the URDF links (`world` z up, floor at z = 0;
//! `head` is H: x forward, y right, z down) and `imu` (H's axes, at the plant's
//! `imu.offset_h` from the head point). Poses come from `models::cms` forward kinematics.

use models::cms::{AxisVector, Cms, JointKind};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use serde_json::{json, Value};

use super::sample::foxglove_time;

/// Name of the IMU frame (child of `head`).
pub const IMU_FRAME: &str = "imu";

/// Frame transforms of the CMS at given axis positions.
pub struct FrameTree {
    cms: Cms,
    imu_offset_h: [f64; 3],
}

/// Display resolution of the published transforms: 1e-9 (nm, and about 2e-9 rad in the
/// quaternion), so the round-off of the chain's products (1e-17) prints as 0; the messages'
/// seven significant digits (`sample::SIGNIFICANT_DIGITS`) apply on top.
pub const TRANSFORM_RESOLUTION: f64 = 1e-9;

/// `x` rounded to [`TRANSFORM_RESOLUTION`].
pub fn display_round(x: f64) -> f64 {
    (x / TRANSFORM_RESOLUTION).round() * TRANSFORM_RESOLUTION
}

fn transform(ns: u64, parent: &str, child: &str, t: &Isometry3<f64>) -> Value {
    let p = t.translation.vector.map(display_round);
    let q = t.rotation.quaternion().coords.map(display_round);
    json!({
        "timestamp": foxglove_time(ns),
        "parent_frame_id": parent,
        "child_frame_id": child,
        "translation": {"x": p.x, "y": p.y, "z": p.z},
        "rotation": {"x": q[0], "y": q[1], "z": q[2], "w": q[3]},
    })
}

impl FrameTree {
    /// The tree of `cms`, with the IMU at `imu_offset_h` (m, in H) from the head point.
    pub fn new(cms: Cms, imu_offset_h: [f64; 3]) -> FrameTree {
        FrameTree { cms, imu_offset_h }
    }

    /// The kinematic model.
    pub fn cms(&self) -> &Cms {
        &self.cms
    }

    /// Child link in parent link of joint `j` at joint value `q`: the URDF origin, then the
    /// joint's motion about (revolute) or along (prismatic) its axis. Composed directly, not
    /// from world poses, so constant parts stay exact (short in JSON, and they compress).
    fn joint_transform(&self, j: usize, q: f64, ns: u64) -> Value {
        let model = self.cms.model();
        let joint = &model.joints[j];
        let motion = match joint.kind {
            JointKind::Fixed => Isometry3::identity(),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(joint.axis.into_inner() * q),
                UnitQuaternion::identity(),
            ),
            JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&joint.axis, q),
            ),
        };
        transform(
            ns,
            &model.links[joint.parent].name,
            &model.links[joint.child].name,
            &(joint.origin * motion),
        )
    }

    /// `foxglove.FrameTransforms` of the eight axis joints at positions `q` (rail m, others
    /// rad), log time `ns`.
    pub fn moving(&self, q: &AxisVector, ns: u64) -> Value {
        let axes = self.cms.model().axis_joints;
        let list: Vec<Value> = axes
            .iter()
            .enumerate()
            .map(|(i, &j)| self.joint_transform(j, q[i], ns))
            .collect();
        json!({ "transforms": list })
    }

    /// `foxglove.FrameTransforms` of the fixed joints (the same at every pose) and head → IMU.
    pub fn fixed(&self, ns: u64) -> Value {
        let model = self.cms.model();
        let mut list: Vec<Value> = (0..model.joints.len())
            .filter(|&j| model.joints[j].kind == JointKind::Fixed)
            .map(|j| self.joint_transform(j, 0.0, ns))
            .collect();
        let o = self.imu_offset_h;
        let imu = Isometry3::from_parts(
            Translation3::new(o[0], o[1], o[2]),
            UnitQuaternion::identity(),
        );
        list.push(transform(
            ns,
            &model.links[model.head_link].name,
            IMU_FRAME,
            &imu,
        ));
        json!({ "transforms": list })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Composes the published transforms from `world` down to `frame`.
    fn world_pose(transforms: &[Value], frame: &str) -> Isometry3<f64> {
        let mut pose = Isometry3::identity();
        let mut current = frame.to_string();
        while current != "world" {
            let t = transforms
                .iter()
                .find(|t| t["child_frame_id"] == current.as_str())
                .unwrap_or_else(|| panic!("no transform to {current}"));
            let v = |k: &str, c: &str| t[k][c].as_f64().unwrap();
            let local = Isometry3::from_parts(
                Translation3::new(
                    v("translation", "x"),
                    v("translation", "y"),
                    v("translation", "z"),
                ),
                UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    v("rotation", "w"),
                    v("rotation", "x"),
                    v("rotation", "y"),
                    v("rotation", "z"),
                )),
            );
            pose = local * pose;
            current = t["parent_frame_id"].as_str().unwrap().to_string();
        }
        pose
    }

    #[test]
    fn the_published_tree_composes_to_the_kinematic_head_pose() {
        // Expected: Cms::head_pose (W frame) at a pose away from x̂, turned back to the URDF
        // world with models::cms::frames (W is the URDF world turned by π about x).
        let cms = Cms::default_fixture();
        let tree = FrameTree::new(cms.clone(), [-0.2, 0.2, 0.0]);
        let mut q = cms.neutral();
        q[0] += 1.3;
        q[2] += 0.2;
        q[7] -= 0.3;
        let mut all: Vec<Value> = tree.moving(&q, 12_000_000)["transforms"]
            .as_array()
            .unwrap()
            .clone();
        assert_eq!(all.len(), 8);
        all.extend(
            tree.fixed(0)["transforms"]
                .as_array()
                .unwrap()
                .iter()
                .cloned(),
        );
        let head_u = world_pose(&all, "head");
        let head_w = models::cms::frames::isometry_w_from_urdf() * head_u;
        let expected = cms.head_pose(&q);
        // Each of the 15 transforms is rounded to 1e-9 (TRANSFORM_RESOLUTION); over arms of
        // a few metres that is within 1e-7 m and rad.
        assert!(
            (head_w.translation.vector - expected.translation.vector).norm() < 1e-7,
            "{head_w} vs {expected}"
        );
        assert!(head_w.rotation.angle_to(&expected.rotation) < 1e-7);
        // The IMU is 0.2 m behind and 0.2 m right of the head point, in H.
        let imu = world_pose(&all, IMU_FRAME);
        let offset = head_u.inverse() * imu;
        assert!((offset.translation.vector - nalgebra::Vector3::new(-0.2, 0.2, 0.0)).norm() < 1e-7);
        assert_eq!(all[0]["timestamp"]["nsec"], 12_000_000);
    }
}
