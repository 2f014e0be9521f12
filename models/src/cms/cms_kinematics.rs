//! [`Cms`]: the kinematic model of the CyberMotion-style simulator (rail + six-axis arm +
//! cabin axis), built once from a URDF and an acceleration-limit sidecar, evaluated without
//! allocation.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::chain::KinematicChain;
use super::error::CmsError;
use super::forward_kinematics::{chain_state, link_poses_urdf};
use super::jacobians::{jacobians_from_motion, OutputJacobians};
use super::limits::{parse_acceleration_sidecar, AxisLimits};
use super::model::{CmsModel, N_AXES};
use super::output::output_from_motion;
use super::point_kinematics::{point_kinematics, point_motion, PointKinematics};
use super::urdf_loader::load_model;
use super::{AxisVector, OutputVector};

/// The default fixture's URDF text (fixtures/cms.urdf).
pub const DEFAULT_URDF: &str = include_str!("../../../fixtures/cms.urdf");
/// The default fixture's acceleration sidecar text (fixtures/cms_limits.toml).
pub const DEFAULT_LIMITS: &str = include_str!("../../../fixtures/cms_limits.toml");

/// Neutral (washout) pose x̂ of the paper's Table 1, q part:
/// [rail 4.45 m, A1..A6 = −1.15, −1.44, 1.42, 1.51, 0.30, −1.51 rad, cabin 1.55 rad].
pub const NEUTRAL_POSE: [f64; N_AXES] = [4.45, -1.15, -1.44, 1.42, 1.51, 0.30, -1.51, 1.55];

// The contract (CMS_API.md): Cms is Clone + Debug + Send + Sync.
const _: fn() = || {
    fn contract<T: Clone + std::fmt::Debug + Send + Sync>() {}
    contract::<Cms>();
};

/// The CMS kinematic model. Frames per DESIGN.md section 3: W world (x along the rail, z down),
/// H head (x forward, y right, z down); q = [rail (m), A1..A6 (rad), cabin (rad)].
#[derive(Debug, Clone)]
pub struct Cms {
    model: CmsModel,
    chain: KinematicChain,
    limits: AxisLimits,
}

impl Cms {
    /// Parses URDF text plus the acceleration-limit sidecar (TOML, `[acceleration_max]` keyed by
    /// axis joint name); `source` and `sidecar_source` name the files in errors.
    pub fn from_urdf_str(
        urdf: &str,
        source: &str,
        accel_sidecar: &str,
        sidecar_source: &str,
    ) -> Result<Cms, CmsError> {
        let model = load_model(urdf, source)?;
        let acceleration_max = parse_acceleration_sidecar(accel_sidecar, sidecar_source)?;
        let mut limits = AxisLimits {
            position_min: [0.0; N_AXES],
            position_max: [0.0; N_AXES],
            velocity_max: [0.0; N_AXES],
            acceleration_max,
        };
        for (i, &k) in model.axis_joints.iter().enumerate() {
            // Validated: every axis joint is movable and carries a limit.
            let Some(l) = model.joints[k].limit else {
                return Err(CmsError::Chain {
                    file: source.to_string(),
                    message: format!("joint `{}` has no limit", model.joints[k].name),
                });
            };
            limits.position_min[i] = l.lower;
            limits.position_max[i] = l.upper;
            limits.velocity_max[i] = l.velocity;
        }
        let chain = KinematicChain::from_model(&model);
        Ok(Cms {
            model,
            chain,
            limits,
        })
    }

    /// The default fixture (fixtures/cms.urdf + fixtures/cms_limits.toml, embedded at build time).
    /// Parsed once per process, then cloned: configuration defaults (the MPMCA's limits) read
    /// it often.
    pub fn default_fixture() -> Cms {
        static FIXTURE: std::sync::OnceLock<Cms> = std::sync::OnceLock::new();
        FIXTURE
            .get_or_init(|| {
                // The embedded fixture is checked by the test suite (`default_fixture_loads`);
                // a failure here is a build defect, not user input.
                Cms::from_urdf_str(
                    DEFAULT_URDF,
                    "fixtures/cms.urdf",
                    DEFAULT_LIMITS,
                    "fixtures/cms_limits.toml",
                )
                .expect("the embedded fixtures/cms.urdf is valid")
            })
            .clone()
    }

    /// Axis limits (position and velocity from the URDF, acceleration from the sidecar).
    pub fn limits(&self) -> &AxisLimits {
        &self.limits
    }

    /// Neutral pose x̂ of Table 1 (q part): [4.45, −1.15, −1.44, 1.42, 1.51, 0.30, −1.51, 1.55].
    pub fn neutral(&self) -> AxisVector {
        AxisVector::from(NEUTRAL_POSE)
    }

    /// Head frame pose in W: rotation R_WH (H → W) and the head point's position in W (m).
    pub fn head_pose(&self, q: &AxisVector) -> Isometry3<f64> {
        let s = chain_state(&self.chain, q);
        let rot = nalgebra::Rotation3::from_matrix_unchecked(s.head.r);
        Isometry3::from_parts(
            Translation3::from(s.head.t),
            UnitQuaternion::from_rotation_matrix(&rot),
        )
    }

    /// Kinematics of the point fixed in H at `offset_h` (H coordinates, m) from the head point:
    /// position, velocity, acceleration in W, R_WH, and the head angular velocity in H.
    pub fn point_kinematics(
        &self,
        q: &AxisVector,
        qd: &AxisVector,
        qdd: &AxisVector,
        offset_h: &Vector3<f64>,
    ) -> PointKinematics {
        let s = chain_state(&self.chain, q);
        point_kinematics(&s, qd, qdd, offset_h)
    }

    /// y = [f; ω] of eq. (6) at the head point, resolved in H: f = −a_H + R_HW g_W with
    /// g_W = [0, 0, +9.81] m/s² (at rest f = [0, 0, 9.81] when level), ω in rad/s.
    pub fn output(&self, q: &AxisVector, qd: &AxisVector, qdd: &AxisVector) -> OutputVector {
        let s = chain_state(&self.chain, q);
        let m = point_motion(&s, &s.head.t, qd, qdd);
        output_from_motion(&m, &s.head.r)
    }

    /// y and its exact Jacobians ∂y/∂q, ∂y/∂q̇, ∂y/∂q̈ (analytic, no finite differences).
    pub fn output_jacobians(
        &self,
        q: &AxisVector,
        qd: &AxisVector,
        qdd: &AxisVector,
    ) -> OutputJacobians {
        let s = chain_state(&self.chain, q);
        let m = point_motion(&s, &s.head.t, qd, qdd);
        jacobians_from_motion(&m, &s.w, &s.head.r)
    }

    /// The parsed model (links with mass, inertia and collision shapes; joints with origins,
    /// axes and limits), in URDF conventions, for the plant builder.
    pub fn model(&self) -> &CmsModel {
        &self.model
    }

    /// Poses of every link (indexed as `model().links`) in the **URDF world** frame (z up) at q,
    /// written into `out` (resized once). Convert to W with `frames::isometry_w_from_urdf`.
    pub fn link_poses_urdf(&self, q: &AxisVector, out: &mut Vec<Isometry3<f64>>) {
        link_poses_urdf(&self.model, q, out);
    }
}
