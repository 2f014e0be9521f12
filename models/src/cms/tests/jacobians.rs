use nalgebra::SMatrix;

use super::support::{random_state, rng};
use crate::cms::{AxisVector, Cms, OutputVector, N_AXES};

type Jac = SMatrix<f64, 6, N_AXES>;

/// Central differences of `f` around `x`, step h per coordinate (reference only; the product
/// path never differences).
fn central_difference(f: impl Fn(&AxisVector) -> OutputVector, x: &AxisVector, h: f64) -> Jac {
    let mut j = Jac::zeros();
    for k in 0..N_AXES {
        let mut xp = *x;
        let mut xm = *x;
        xp[k] += h;
        xm[k] -= h;
        j.set_column(k, &((f(&xp) - f(&xm)) / (2.0 * h)));
    }
    j
}

/// max |a − b| ≤ tol · max(1, max |a|): 1e-6 relative to the Jacobian's size (absolute below 1).
fn assert_close(name: &str, exact: &Jac, fd: &Jac, tol: f64) {
    let scale = exact.amax().max(1.0);
    let err = (exact - fd).amax();
    assert!(
        err <= tol * scale,
        "{name}: max error {err:e} > {tol:e} × {scale}\n{exact}\n{fd}"
    );
}

/// The analytic ∂y/∂q, ∂y/∂q̇, ∂y/∂q̈ agree with central differences of `output` to 1e-6
/// relative at 100 seeded random states inside the limits (issue 3 "done when").
#[test]
fn jacobians_match_central_differences() {
    let cms = Cms::default_fixture();
    let mut r = rng(2024);
    let h = 1e-5;
    for _ in 0..100 {
        let (q, qd, qdd) = random_state(&cms, &mut r);
        let jac = cms.output_jacobians(&q, &qd, &qdd);
        assert_eq!(jac.y, cms.output(&q, &qd, &qdd), "y must equal output()");
        let d_q = central_difference(|x| cms.output(x, &qd, &qdd), &q, h);
        let d_qd = central_difference(|x| cms.output(&q, x, &qdd), &qd, h);
        let d_qdd = central_difference(|x| cms.output(&q, &qd, x), &qdd, h);
        assert_close("dy/dq", &jac.dy_dq, &d_q, 1e-6);
        assert_close("dy/dqd", &jac.dy_dqd, &d_qd, 1e-6);
        assert_close("dy/dqdd", &jac.dy_dqdd, &d_qdd, 1e-6);
    }
}

/// Structural facts that hold exactly: ω does not depend on q̈; nothing depends on the rail
/// position; at rest ∂f/∂q̈_rail is −(W x in H) and ∂y/∂q̇ has no f part (it is linear in q̇).
#[test]
fn jacobian_structure_at_rest() {
    let cms = Cms::default_fixture();
    let zero = AxisVector::zeros();
    let j = cms.output_jacobians(&cms.neutral(), &zero, &zero);
    assert_eq!(j.dy_dqdd.fixed_rows::<3>(3).amax(), 0.0);
    assert_eq!(j.dy_dq.column(0).amax(), 0.0);
    assert!(j.dy_dqd.fixed_rows::<3>(0).amax() < 1e-15);
    // At x̂, W x is H y, so a rail acceleration gives ∂f/∂q̈_0 = [0, −1, 0] (DESIGN.md sec. 3).
    let c = j.dy_dqdd.column(0);
    assert!((c[0]).abs() < 1e-9 && (c[1] + 1.0).abs() < 1e-9 && c[2].abs() < 1e-9);
}
