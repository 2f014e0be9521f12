//! The rigid bodies of the emulator, lumped from the URDF links of [`models::cms::CmsModel`]:
//! one static body (world, floor, rail beam), one body per axis (the axis joint's child link plus
//! every link fixed to it), and the cabin body (the cabin link plus the head frame) that hangs on
//! the compliant mount. All poses are in the **URDF world** (z up); the conversion to W happens
//! in `models::cms::frames` only, and the plant reports H-frame quantities, which need none.

use models::cms::{
    AxisVector, Cms, CollisionGeometry, JointKind, ModelLink, CABIN_MOUNT_JOINT, N_AXES,
};
use nalgebra::{Isometry3, Matrix3, Unit, UnitQuaternion, Vector3};

use crate::error::PlantError;

/// Which emulator body a URDF link belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyId {
    /// The ground: world, floor, rail beam.
    Static,
    /// The body moved by axis `i` (0 = rail carriage, 1..=6 = arm links, 7 = cabin-axis bracket).
    Axis(usize),
    /// The cabin (shell, seat, person) on the compliant mount.
    Cabin,
}

/// Mass properties of a lumped body, in its body frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BodyMass {
    /// kg.
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body-frame axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

/// One collision shape placed on a body.
#[derive(Debug, Clone)]
pub(crate) struct BodyShape {
    /// Body carrying the shape.
    pub body: BodyId,
    /// Name for reports: `link/collision` (e.g. `cabin/person`).
    pub name: String,
    /// URDF link index the shape came from.
    pub link: usize,
    /// Shape pose in the body frame (parry convention: cylinders and capsules along local y).
    pub pose_in_body: Isometry3<f64>,
    /// Geometry (URDF convention, as parsed).
    pub geometry: CollisionGeometry,
}

/// A movable axis joint placed between two bodies.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AxisJoint {
    /// Prismatic (rail) or revolute.
    pub prismatic: bool,
    /// Parent body.
    pub parent: BodyId,
    /// Joint frame in the parent body frame, rotated so that its x axis is the joint axis.
    pub frame_in_parent: Isometry3<f64>,
    /// The same joint frame in the child (axis) body frame.
    pub frame_in_child: Isometry3<f64>,
}

/// Every body, joint, mount frame and shape the emulator builds from a [`Cms`].
#[derive(Debug, Clone)]
pub(crate) struct BodyLayout {
    /// Mass properties of the axis bodies (index = axis).
    pub axis_mass: [BodyMass; N_AXES],
    /// Mass properties of the cabin body.
    pub cabin_mass: BodyMass,
    /// The eight axis joints in q order.
    pub axis_joints: [AxisJoint; N_AXES],
    /// Mount frame in the cabin body frame: origin at the cabin's centre of mass, axes those of
    /// the head frame H (x forward, y right, z down).
    pub mount_in_cabin: Isometry3<f64>,
    /// The same mount frame in the axis-7 (cabin-axis) body frame, at zero mount deflection.
    pub mount_in_axis7: Isometry3<f64>,
    /// Head frame H in the cabin body frame.
    pub head_in_cabin: Isometry3<f64>,
    /// Collision shapes of every body.
    pub shapes: Vec<BodyShape>,
    /// Body frame of every link body relative to the link frame: pose of link in body frame.
    pub link_in_body: Vec<Isometry3<f64>>,
}

/// Rotation taking the x axis onto `axis` (for rapier's joints, whose free axis is local x).
fn rotation_x_to(axis: &Unit<Vector3<f64>>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        // Antiparallel: turn by π about z (x → −x).
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// One link's mass contribution: mass, centre of mass and inertia about it, in a body frame.
type MassPart = (f64, Vector3<f64>, Matrix3<f64>);

fn add_mass(acc: &mut Vec<MassPart>, link: &ModelLink, link_in_body: &Isometry3<f64>) {
    if link.mass <= 0.0 {
        return;
    }
    let inertial = link_in_body * link.inertial_origin;
    let r = inertial.rotation.to_rotation_matrix();
    let inertia = r.matrix() * link.inertia * r.matrix().transpose();
    acc.push((link.mass, inertial.translation.vector, inertia));
}

/// Lumps point masses with inertia tensors (all in one frame) into one body (parallel axis).
fn lump(parts: &[MassPart]) -> BodyMass {
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    if mass <= 0.0 {
        return BodyMass {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        };
    }
    let com = parts.iter().map(|p| p.0 * p.1).sum::<Vector3<f64>>() / mass;
    let mut inertia = Matrix3::zeros();
    for (m, c, i) in parts {
        let d = c - com;
        inertia += i + *m * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    }
    BodyMass { mass, com, inertia }
}

impl BodyLayout {
    /// Lumps the links of `cms` into bodies and places joints, mount and shapes.
    pub(crate) fn from_cms(cms: &Cms) -> Result<BodyLayout, PlantError> {
        let model = cms.model();
        let source = model.source.clone();
        let err = |message: String| PlantError::Model {
            file: source.clone(),
            message,
        };
        let mount_joint = model
            .joints
            .iter()
            .position(|j| j.name == CABIN_MOUNT_JOINT)
            .ok_or_else(|| err(format!("no joint `{CABIN_MOUNT_JOINT}` (the cabin mount)")))?;
        if model.joints[mount_joint].kind != JointKind::Fixed {
            return Err(err(format!("`{CABIN_MOUNT_JOINT}` must be a fixed joint")));
        }
        if model.joints[mount_joint].child != model.cabin_link {
            return Err(err(format!(
                "`{CABIN_MOUNT_JOINT}` must have the cabin link as its child"
            )));
        }

        // Body of every link: walk up to the first axis joint or the mount joint.
        let n_links = model.links.len();
        let mut link_body = vec![BodyId::Static; n_links];
        for (l, body) in link_body.iter_mut().enumerate() {
            let mut current = l;
            for _ in 0..=model.joints.len() {
                let Some(j) = model.parent_joint(current) else {
                    break;
                };
                if j == mount_joint {
                    *body = BodyId::Cabin;
                    break;
                }
                if let Some(axis) = model.axis_joints.iter().position(|&a| a == j) {
                    *body = BodyId::Axis(axis);
                    break;
                }
                current = model.joints[j].parent;
            }
        }
        if link_body[model.cabin_link] != BodyId::Cabin
            || link_body[model.head_link] != BodyId::Cabin
        {
            return Err(err("the head link must be fixed to the cabin link".into()));
        }

        // Poses at the neutral pose; every relative pose used below is q-independent.
        let q: AxisVector = cms.neutral();
        let mut poses = Vec::new();
        cms.link_poses_urdf(&q, &mut poses);
        let body_pose = |b: BodyId| -> Isometry3<f64> {
            match b {
                BodyId::Static => Isometry3::identity(),
                BodyId::Axis(i) => poses[model.joints[model.axis_joints[i]].child],
                BodyId::Cabin => poses[model.cabin_link],
            }
        };
        let link_in_body: Vec<Isometry3<f64>> = (0..n_links)
            .map(|l| body_pose(link_body[l]).inverse() * poses[l])
            .collect();

        let mut axis_parts: [Vec<MassPart>; N_AXES] = Default::default();
        let mut cabin_parts = Vec::new();
        let mut shapes = Vec::new();
        for (l, link) in model.links.iter().enumerate() {
            match link_body[l] {
                BodyId::Static => {}
                BodyId::Axis(i) => add_mass(&mut axis_parts[i], link, &link_in_body[l]),
                BodyId::Cabin => add_mass(&mut cabin_parts, link, &link_in_body[l]),
            }
            for (k, c) in link.collisions.iter().enumerate() {
                let name = match &c.name {
                    Some(n) => format!("{}/{}", link.name, n),
                    None => format!("{}/{}", link.name, k),
                };
                // parry's cylinders and capsules run along local y; URDF's along z.
                let to_parry = match c.geometry {
                    CollisionGeometry::Cylinder { .. } | CollisionGeometry::Capsule { .. } => {
                        UnitQuaternion::from_axis_angle(
                            &Vector3::x_axis(),
                            std::f64::consts::FRAC_PI_2,
                        )
                    }
                    _ => UnitQuaternion::identity(),
                };
                let pose_in_body = link_in_body[l]
                    * c.origin
                    * Isometry3::from_parts(Default::default(), to_parry);
                shapes.push(BodyShape {
                    body: link_body[l],
                    name,
                    link: l,
                    pose_in_body,
                    geometry: c.geometry,
                });
            }
        }
        let axis_mass: [BodyMass; N_AXES] = std::array::from_fn(|i| lump(&axis_parts[i]));
        let cabin_mass = lump(&cabin_parts);
        for (i, m) in axis_mass.iter().enumerate() {
            if m.mass <= 0.0 {
                return Err(err(format!(
                    "the body moved by axis {i} (`{}`) has no mass",
                    model.joints[model.axis_joints[i]].name
                )));
            }
        }
        if cabin_mass.mass <= 0.0 {
            return Err(err("the cabin body has no mass".into()));
        }

        let axis_joints: [AxisJoint; N_AXES] = std::array::from_fn(|i| {
            let j = &model.joints[model.axis_joints[i]];
            let parent = link_body[j.parent];
            let rot = Isometry3::from_parts(Default::default(), rotation_x_to(&j.axis));
            AxisJoint {
                prismatic: j.kind == JointKind::Prismatic,
                parent,
                frame_in_parent: link_in_body[j.parent] * j.origin * rot,
                frame_in_child: rot,
            }
        });
        for (i, aj) in axis_joints.iter().enumerate() {
            let expected = if i == 0 {
                BodyId::Static
            } else {
                BodyId::Axis(i - 1)
            };
            if aj.parent != expected {
                return Err(err(format!(
                    "axis {i} must be mounted on {expected:?}, found {:?}",
                    aj.parent
                )));
            }
        }

        let head_in_cabin = link_in_body[model.head_link];
        let mount_in_cabin = Isometry3::from_parts(
            nalgebra::Translation3::from(cabin_mass.com),
            head_in_cabin.rotation,
        );
        let mount_in_axis7 =
            body_pose(BodyId::Axis(7)).inverse() * body_pose(BodyId::Cabin) * mount_in_cabin;
        Ok(BodyLayout {
            axis_mass,
            cabin_mass,
            axis_joints,
            mount_in_cabin,
            mount_in_axis7,
            head_in_cabin,
            shapes,
            link_in_body,
        })
    }

    /// Mass properties of the cabin resolved in the mount frame: the generalised mass of each of
    /// the six mount coordinates [x, y, z, roll, pitch, yaw] with the base held still
    /// (kg for translations, kg·m² for rotations), and the full rotational inertia in mount axes.
    pub(crate) fn mount_inertia(&self) -> ([f64; 6], Matrix3<f64>) {
        let r = self.mount_in_cabin.rotation.to_rotation_matrix();
        let i_m = r.matrix().transpose() * self.cabin_mass.inertia * r.matrix();
        let m = self.cabin_mass.mass;
        ([m, m, m, i_m[(0, 0)], i_m[(1, 1)], i_m[(2, 2)]], i_m)
    }
}
