//! Shared test helpers: seeded random states inside the limits.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use crate::cms::{AxisVector, Cms, N_AXES};

/// A seeded generator (fixed seed per test for reproducibility).
pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

/// A random (q, q̇, q̈) strictly inside the position limits (axis 1: [−π, π]) and within the
/// velocity and acceleration bounds.
pub fn random_state(cms: &Cms, rng: &mut StdRng) -> (AxisVector, AxisVector, AxisVector) {
    let l = cms.limits();
    let mut q = AxisVector::zeros();
    let mut qd = AxisVector::zeros();
    let mut qdd = AxisVector::zeros();
    for i in 0..N_AXES {
        let (lo, hi) = if l.position_min[i].is_finite() {
            (l.position_min[i], l.position_max[i])
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        };
        let margin = 1e-3 * (hi - lo);
        q[i] = rng.random_range(lo + margin..hi - margin);
        qd[i] = rng.random_range(-l.velocity_max[i]..l.velocity_max[i]);
        qdd[i] = rng.random_range(-l.acceleration_max[i]..l.acceleration_max[i]);
    }
    (q, qd, qdd)
}

/// Index of a link by name in the default fixture's model.
pub fn link_index(cms: &Cms, name: &str) -> usize {
    cms.model()
        .links
        .iter()
        .position(|l| l.name == name)
        .expect("link in fixture")
}
