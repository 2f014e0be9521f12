//! Benchmark of the CMS output function y = [f; ω] (eq. 6) and its exact Jacobians for one MPMCA
//! stage, and for a whole 409-stage horizon (Table 1: Tp = 4.9 s at 12 ms). Target (issue 3):
//! ≤ 5 µs per stage for y and its Jacobians. Run:
//! `cargo bench -p models --bench cms_output`; the median is in
//! `$CARGO_TARGET_DIR/criterion/<name>/new/estimates.json` (`median.point_estimate`, ns).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use models::cms::{AxisVector, Cms, N_AXES};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

const STAGES: usize = 409;

/// 409 seeded states around x̂ inside the limits (like a horizon of a plan).
fn states(cms: &Cms) -> Vec<(AxisVector, AxisVector, AxisVector)> {
    let mut rng = StdRng::seed_from_u64(409);
    let l = *cms.limits();
    let x = cms.neutral();
    (0..STAGES)
        .map(|_| {
            let mut q = x;
            let mut qd = AxisVector::zeros();
            let mut qdd = AxisVector::zeros();
            for i in 0..N_AXES {
                let span = if l.position_min[i].is_finite() {
                    0.1 * (l.position_max[i] - l.position_min[i])
                } else {
                    0.5
                };
                q[i] = (q[i] + rng.random_range(-span..span))
                    .clamp(l.position_min[i], l.position_max[i]);
                qd[i] = rng.random_range(-l.velocity_max[i]..l.velocity_max[i]);
                qdd[i] = rng.random_range(-l.acceleration_max[i]..l.acceleration_max[i]);
            }
            (q, qd, qdd)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let cms = Cms::default_fixture();
    let s = states(&cms);
    let mut k = 0;
    c.bench_function("cms_output_jacobians_stage", |b| {
        b.iter(|| {
            k = (k + 1) % STAGES;
            let (q, qd, qdd) = &s[k];
            black_box(cms.output_jacobians(black_box(q), black_box(qd), black_box(qdd)))
        })
    });
    c.bench_function("cms_output_stage", |b| {
        b.iter(|| {
            k = (k + 1) % STAGES;
            let (q, qd, qdd) = &s[k];
            black_box(cms.output(black_box(q), black_box(qd), black_box(qdd)))
        })
    });
    c.bench_function("cms_output_jacobians_horizon_409", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for (q, qd, qdd) in &s {
                acc += cms.output_jacobians(q, qd, qdd).dy_dq[(1, 2)];
            }
            black_box(acc)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
