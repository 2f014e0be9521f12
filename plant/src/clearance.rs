//! Collision safety: the minimum distance between the cabin (shell and person) and everything
//! else (floor, rail beam, carriage, arm links), from the URDF's collision shapes, with parry3d.
//! Links adjacent to the cabin (by default the cabin-axis bracket it hangs from) are excluded.

use models::cms::{AxisVector, Cms, CollisionGeometry};
use nalgebra::Isometry3;
use parry3d_f64::math::Pose;
use parry3d_f64::shape::SharedShape;
use serde::{Deserialize, Serialize};

use crate::body_layout::{BodyId, BodyLayout};
use crate::convert::iso_to_pose;
use crate::error::PlantError;

/// Collision-safety settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CollisionConfig {
    /// A clearance below this distance (m) starts a controlled stop, measured every physics step
    /// and predicted for every arriving set-point. Default 0.25 m.
    pub clearance_stop_m: f64,
    /// URDF links whose shapes are not checked against the cabin because they are attached to
    /// it. Default `["cabin_axis", "link_6"]`: the bracket the cabin hangs from, and the flange
    /// it turns on, whose distance to the cabin depends on the cabin axis alone and stays
    /// between 0.05 m (q7 = 2.1) and 0.19 m over the whole cabin-axis range (fixture, measured
    /// with `clearance_at_pose`), i.e. below any useful stop threshold by construction.
    pub excluded_links: Vec<String>,
}

impl CollisionConfig {
    /// Checks the threshold and that every excluded link is a link of `cms`; returns the
    /// excluded links' indices in the model.
    pub(crate) fn validate(&self, cms: &Cms) -> Result<Vec<usize>, PlantError> {
        if !(self.clearance_stop_m.is_finite() && self.clearance_stop_m >= 0.0) {
            return Err(PlantError::Config {
                field: "collision.clearance_stop_m".into(),
                message: format!("must be finite and ≥ 0 m, got {}", self.clearance_stop_m),
            });
        }
        let model = cms.model();
        let mut excluded = Vec::new();
        for name in &self.excluded_links {
            match model.links.iter().position(|l| &l.name == name) {
                Some(i) => excluded.push(i),
                None => {
                    return Err(PlantError::Config {
                        field: "collision.excluded_links".into(),
                        message: format!("`{name}` is not a link of {}", model.source),
                    })
                }
            }
        }
        Ok(excluded)
    }
}

impl Default for CollisionConfig {
    fn default() -> Self {
        CollisionConfig {
            clearance_stop_m: 0.25,
            excluded_links: vec!["cabin_axis".to_string(), "link_6".to_string()],
        }
    }
}

/// The smallest distance found and between which shapes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Clearance {
    /// Minimum distance (m); 0 when shapes touch or overlap.
    pub distance_m: f64,
    /// Cabin shape (`link/collision`).
    pub cabin_shape: String,
    /// The other shape.
    pub other_shape: String,
}

/// Distances of every checked pair at one pose, for `cuebench analyze cms`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClearanceReport {
    /// The minimum over all pairs.
    pub minimum: Clearance,
    /// Every checked pair, in URDF order.
    pub pairs: Vec<Clearance>,
}

#[derive(Clone)]
struct PlacedShape {
    body: BodyId,
    name: String,
    pose_in_body: Pose,
    shape: SharedShape,
    radius: f64,
}

/// Pre-built shape pairs; measuring allocates nothing.
#[derive(Clone)]
pub(crate) struct ClearanceMonitor {
    shapes: Vec<PlacedShape>,
    pairs: Vec<(usize, usize)>,
    /// Reference link of each body in the URDF link list (Static: none).
    body_links: Vec<(BodyId, usize)>,
    threshold: f64,
}

fn parry_shape(g: &CollisionGeometry) -> (SharedShape, f64) {
    match *g {
        CollisionGeometry::Box { size } => {
            let h = size * 0.5;
            (SharedShape::cuboid(h.x, h.y, h.z), h.norm())
        }
        CollisionGeometry::Cylinder { radius, length } => (
            SharedShape::cylinder(length * 0.5, radius),
            (radius * radius + length * length * 0.25).sqrt(),
        ),
        CollisionGeometry::Capsule { radius, length } => (
            SharedShape::capsule_y(length * 0.5, radius),
            radius + length * 0.5,
        ),
        CollisionGeometry::Sphere { radius } => (SharedShape::ball(radius), radius),
    }
}

impl ClearanceMonitor {
    pub(crate) fn new(
        cms: &Cms,
        layout: &BodyLayout,
        config: &CollisionConfig,
    ) -> Result<ClearanceMonitor, PlantError> {
        let model = cms.model();
        let excluded = config.validate(cms)?;
        let shapes: Vec<PlacedShape> = layout
            .shapes
            .iter()
            .map(|s| {
                let (shape, radius) = parry_shape(&s.geometry);
                PlacedShape {
                    body: s.body,
                    name: s.name.clone(),
                    pose_in_body: iso_to_pose(&s.pose_in_body),
                    shape,
                    radius,
                }
            })
            .collect();
        let mut pairs = Vec::new();
        for (a, sa) in shapes.iter().enumerate() {
            if sa.body != BodyId::Cabin {
                continue;
            }
            for (b, (sb, src)) in shapes.iter().zip(layout.shapes.iter()).enumerate() {
                if sb.body != BodyId::Cabin && !excluded.contains(&src.link) {
                    pairs.push((a, b));
                }
            }
        }
        if pairs.is_empty() {
            return Err(PlantError::Model {
                file: model.source.clone(),
                message: "no collision shape pairs between the cabin and other bodies".into(),
            });
        }
        let mut body_links = vec![(BodyId::Cabin, model.cabin_link)];
        for i in 0..models::cms::N_AXES {
            body_links.push((BodyId::Axis(i), model.joints[model.axis_joints[i]].child));
        }
        Ok(ClearanceMonitor {
            shapes,
            pairs,
            body_links,
            threshold: config.clearance_stop_m,
        })
    }

    /// The configured stop threshold (m).
    pub(crate) fn threshold(&self) -> f64 {
        self.threshold
    }

    /// Minimum distance over all pairs with bodies placed by `body_pose`; returns the distance
    /// and the pair index. Pairs whose bounding spheres are farther apart than the best distance
    /// so far are skipped (the result is still the exact minimum).
    pub(crate) fn measure(&self, body_pose: impl Fn(BodyId) -> Pose) -> (f64, usize) {
        let mut best = f64::INFINITY;
        let mut best_pair = 0;
        let mut cached: Option<(BodyId, Pose)> = None;
        for (k, &(a, b)) in self.pairs.iter().enumerate() {
            let sa = &self.shapes[a];
            let sb = &self.shapes[b];
            let pa = match cached {
                Some((body, p)) if body == sa.body => p,
                _ => {
                    let p = body_pose(sa.body);
                    cached = Some((sa.body, p));
                    p
                }
            } * sa.pose_in_body;
            let pb = body_pose(sb.body) * sb.pose_in_body;
            let lower = (pa.translation - pb.translation).length() - sa.radius - sb.radius;
            if lower >= best {
                continue;
            }
            let d = parry3d_f64::query::distance(&pa, sa.shape.as_ref(), &pb, sb.shape.as_ref())
                .map(|d| d.distance)
                // Every shape kind used here is supported; treat the impossible as contact.
                .unwrap_or(0.0);
            if d < best {
                best = d;
                best_pair = k;
            }
        }
        (best, best_pair)
    }

    /// Body poses from URDF link poses (as `Cms::link_poses_urdf` returns them).
    pub(crate) fn body_pose_from_links(
        &self,
        body: BodyId,
        links: &[Isometry3<f64>],
        layout: &BodyLayout,
    ) -> Pose {
        match body {
            BodyId::Static => Pose::identity(),
            _ => {
                let (_, l) = self
                    .body_links
                    .iter()
                    .find(|(b, _)| *b == body)
                    .copied()
                    .unwrap_or((body, 0));
                // Body frame = link frame · (link in body)⁻¹.
                iso_to_pose(&(links[l] * layout.link_in_body[l].inverse()))
            }
        }
    }

    /// Names of the two shapes of pair `k`.
    pub(crate) fn pair_names(&self, k: usize) -> (String, String) {
        let (a, b) = self.pairs[k];
        (self.shapes[a].name.clone(), self.shapes[b].name.clone())
    }

    /// Every pair's distance (allocates; for reports).
    pub(crate) fn all_pairs(&self, body_pose: impl Fn(BodyId) -> Pose) -> Vec<Clearance> {
        self.pairs
            .iter()
            .map(|&(a, b)| {
                let sa = &self.shapes[a];
                let sb = &self.shapes[b];
                let pa = body_pose(sa.body) * sa.pose_in_body;
                let pb = body_pose(sb.body) * sb.pose_in_body;
                let d =
                    parry3d_f64::query::distance(&pa, sa.shape.as_ref(), &pb, sb.shape.as_ref())
                        .map(|d| d.distance)
                        .unwrap_or(0.0);
                Clearance {
                    distance_m: d,
                    cabin_shape: sa.name.clone(),
                    other_shape: sb.name.clone(),
                }
            })
            .collect()
    }
}

/// Clearance of the cabin at axis pose `q` with the rigid kinematic model (mount undeflected):
/// every checked pair and the minimum. For `cuebench analyze cms`.
pub fn clearance_at_pose(
    cms: &Cms,
    q: &AxisVector,
    config: &CollisionConfig,
) -> Result<ClearanceReport, PlantError> {
    let layout = BodyLayout::from_cms(cms)?;
    let monitor = ClearanceMonitor::new(cms, &layout, config)?;
    let mut links = Vec::new();
    cms.link_poses_urdf(q, &mut links);
    let pairs = monitor.all_pairs(|b| monitor.body_pose_from_links(b, &links, &layout));
    let minimum = pairs
        .iter()
        .min_by(|a, b| a.distance_m.total_cmp(&b.distance_m))
        .cloned()
        .unwrap_or(Clearance {
            distance_m: f64::INFINITY,
            cabin_shape: String::new(),
            other_shape: String::new(),
        });
    Ok(ClearanceReport { minimum, pairs })
}
