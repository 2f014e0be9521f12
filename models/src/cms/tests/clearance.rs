use nalgebra::{Isometry3, Point3, Vector3};

use super::support::link_index;
use crate::cms::{Cms, CollisionGeometry, CABIN_LINK};

/// Surface sample points of a collision shape in its own frame (boxes: a grid on each face;
/// cylinders and capsules: rings; spheres: a latitude–longitude net), spacing about 5 cm.
fn surface_samples(g: &CollisionGeometry) -> Vec<Point3<f64>> {
    let mut pts = Vec::new();
    let steps = |len: f64| ((len / 0.05).ceil() as usize).max(1);
    match *g {
        CollisionGeometry::Box { size } => {
            let h = size / 2.0;
            for axis in 0..3 {
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                let (nu, nv) = (steps(size[u]), steps(size[v]));
                for sign in [-1.0, 1.0] {
                    for i in 0..=nu {
                        for j in 0..=nv {
                            let mut p = Vector3::zeros();
                            p[axis] = sign * h[axis];
                            p[u] = -h[u] + size[u] * i as f64 / nu as f64;
                            p[v] = -h[v] + size[v] * j as f64 / nv as f64;
                            pts.push(Point3::from(p));
                        }
                    }
                }
            }
        }
        CollisionGeometry::Cylinder { radius, length }
        | CollisionGeometry::Capsule { radius, length } => {
            let extra = if matches!(g, CollisionGeometry::Capsule { .. }) {
                radius
            } else {
                0.0
            };
            let n_phi = steps(std::f64::consts::TAU * radius);
            let n_z = steps(length + 2.0 * extra);
            for i in 0..=n_z {
                let z = -length / 2.0 - extra + (length + 2.0 * extra) * i as f64 / n_z as f64;
                for k in 0..n_phi {
                    let phi = std::f64::consts::TAU * k as f64 / n_phi as f64;
                    pts.push(Point3::new(radius * phi.cos(), radius * phi.sin(), z));
                }
            }
        }
        CollisionGeometry::Sphere { radius } => {
            let n = steps(std::f64::consts::PI * radius);
            for i in 0..=n {
                let theta = std::f64::consts::PI * i as f64 / n as f64;
                for k in 0..2 * n {
                    let phi = std::f64::consts::PI * k as f64 / n as f64;
                    pts.push(Point3::new(
                        radius * theta.sin() * phi.cos(),
                        radius * theta.sin() * phi.sin(),
                        radius * theta.cos(),
                    ));
                }
            }
        }
    }
    pts
}

/// Distance from a point (box frame) to a box centred at the origin (0 inside).
fn point_box_distance(p: &Point3<f64>, size: &Vector3<f64>) -> f64 {
    let h = size / 2.0;
    let d = Vector3::new(
        (p.x.abs() - h.x).max(0.0),
        (p.y.abs() - h.y).max(0.0),
        (p.z.abs() - h.z).max(0.0),
    );
    d.norm()
}

/// At x̂ the cabin shell keeps clear of the floor, the rail and every arm link it is not
/// mounted to (cabin axis bracket and flange/adapter are its mount): the fixture must not start
/// the plant's collision stop at the neutral pose. Distances from surface sampling (≤ 5 cm
/// spacing, so an overestimate by at most ~3 cm); the margins asserted are far larger.
#[test]
fn cabin_clears_floor_rail_and_arm_at_neutral() {
    let cms = Cms::default_fixture();
    let mut poses = Vec::new();
    cms.link_poses_urdf(&cms.neutral(), &mut poses);
    let cabin = link_index(&cms, CABIN_LINK);
    let model = cms.model();
    let shell = model.links[cabin]
        .collisions
        .iter()
        .find(|c| c.name.as_deref() == Some("cabin_shell"))
        .expect("cabin_shell");
    let CollisionGeometry::Box { size } = shell.geometry else {
        panic!("cabin shell is a box")
    };
    let shell_pose: Isometry3<f64> = poses[cabin] * shell.origin;
    let mount = ["cabin", "cabin_axis", "link_6", "head"];
    for (l, link) in model.links.iter().enumerate() {
        if mount.contains(&link.name.as_str()) {
            continue;
        }
        for c in &link.collisions {
            let to_shell = shell_pose.inverse() * poses[l] * c.origin;
            let d = surface_samples(&c.geometry)
                .iter()
                .map(|p| point_box_distance(&(to_shell * p), &size))
                .fold(f64::INFINITY, f64::min);
            println!("clearance cabin_shell – {}: {d:.3} m", link.name);
            // 0.3 m: a generous safety clearance for a plant stop threshold.
            assert!(d > 0.3, "cabin shell only {d:.3} m from {} at x̂", link.name);
        }
    }
}
