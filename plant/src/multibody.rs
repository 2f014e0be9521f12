//! The rapier multibody of the CMS (URDF world, z up, gravity −z): a fixed ground, the rail
//! (prismatic) and seven revolute axes with the lumped link masses of [`BodyLayout`], and the
//! cabin body on a six-degree-of-freedom joint whose coordinates carry the mount's springs and
//! dampers. No colliders: contacts are not simulated, clearance is measured separately.
//!
//! Solver settings: one solver iteration (= one substep) per 1 ms step. The multibody has no
//! velocity constraints (servos and mount are joint springs and dampers inside the implicit
//! mass matrix), so more iterations only repeat the mass-matrix factorisation; measured with
//! rapier 0.36 in release: ~120 µs per step at 1 iteration, ~340 µs at 4.

use models::cms::N_AXES;
use nalgebra::{SMatrix, SVector};
use rapier3d_f64::prelude::*;

use crate::body_layout::{AxisJoint, BodyId, BodyLayout, BodyMass};
use crate::convert::{iso_to_pose, mat_to_glam, vec_to_glam};
use crate::hermite::AxisState;
use crate::mount::MountGains;
use crate::servo::ServoConfig;

/// Gravity in the URDF world (m/s², z up).
pub(crate) const GRAVITY_URDF: Vector = Vector::new(0.0, 0.0, -9.81);

/// Mass properties in rapier (glam) types.
#[derive(Debug, Clone, Copy)]
struct GlamMass {
    mass: f64,
    com: Vector,
    inertia: Matrix,
}

impl From<&BodyMass> for GlamMass {
    fn from(m: &BodyMass) -> Self {
        GlamMass {
            mass: m.mass,
            com: vec_to_glam(&m.com),
            inertia: mat_to_glam(&m.inertia),
        }
    }
}

/// The physics world and handles into it.
pub(crate) struct CmsMultibody {
    world: PhysicsWorld,
    axis_bodies: [RigidBodyHandle; N_AXES],
    /// Multibody link id of each axis body and of the cabin body.
    axis_links: [usize; N_AXES],
    cabin_link: usize,
    handle: MultibodyJointHandle,
    prismatic: [bool; N_AXES],
    joint_in_child: [Pose; N_AXES],
    masses: [GlamMass; N_AXES + 1],
    servo: ServoConfig,
    gains: [f64; N_AXES],
    /// Mount spring rest positions (gravity preload at the initial pose).
    mount_rest: [f64; 6],
    mount_gains: [MountGains; 6],
    /// Rotation of the mount frame in the cabin-axis bracket frame.
    mount_frame_rotation: Rotation,
    dt: f64,
}

fn dof_axis(prismatic: bool) -> usize {
    if prismatic {
        0
    } else {
        3
    }
}

impl CmsMultibody {
    /// Builds the world at axis positions `q0` (at rest), with the mount in its gravity
    /// equilibrium at that pose.
    pub(crate) fn new(
        layout: &BodyLayout,
        q0: &[f64; N_AXES],
        mount: &[MountGains; 6],
        servo: ServoConfig,
        dt: f64,
    ) -> CmsMultibody {
        let mut world = PhysicsWorld::new();
        world.gravity = GRAVITY_URDF;
        world.integration_parameters.dt = dt;
        world.integration_parameters.num_solver_iterations = 1;

        let ground = world.insert_body(RigidBodyBuilder::fixed());
        let make = |m: &BodyMass| {
            RigidBodyBuilder::dynamic()
                .can_sleep(false)
                .additional_mass_properties(MassProperties::with_inertia_matrix(
                    vec_to_glam(&m.com),
                    m.mass,
                    mat_to_glam(&m.inertia),
                ))
        };
        let axis_bodies: [RigidBodyHandle; N_AXES] =
            std::array::from_fn(|i| world.insert_body(make(&layout.axis_mass[i])));
        let cabin_body = world.insert_body(make(&layout.cabin_mass));

        let mut handle = None;
        for (i, aj) in layout.axis_joints.iter().enumerate() {
            let AxisJoint {
                prismatic,
                parent,
                frame_in_parent,
                frame_in_child,
            } = *aj;
            let locked = if prismatic {
                JointAxesMask::LOCKED_PRISMATIC_AXES
            } else {
                JointAxesMask::LOCKED_REVOLUTE_AXES
            };
            let joint = GenericJointBuilder::new(locked)
                .local_frame1(iso_to_pose(&frame_in_parent))
                .local_frame2(iso_to_pose(&frame_in_child))
                .build();
            let parent_handle = match parent {
                BodyId::Axis(p) => axis_bodies[p],
                _ => ground,
            };
            handle = world
                .multibody_joints
                .insert(parent_handle, axis_bodies[i], joint, true);
        }
        let mount_joint = GenericJointBuilder::new(JointAxesMask::empty())
            .local_frame1(iso_to_pose(&layout.mount_in_axis7))
            .local_frame2(iso_to_pose(&layout.mount_in_cabin))
            .build();
        let mount_handle =
            world
                .multibody_joints
                .insert(axis_bodies[N_AXES - 1], cabin_body, mount_joint, true);
        // Insertions into a fresh set with distinct bodies cannot fail.
        let handle = mount_handle.or(handle).expect("multibody joints inserted");

        let link_of = |world: &PhysicsWorld, b: RigidBodyHandle| {
            world
                .multibody_joints
                .rigid_body_link(b)
                .map(|l| l.id)
                .unwrap_or(0)
        };
        let axis_links: [usize; N_AXES] = std::array::from_fn(|i| link_of(&world, axis_bodies[i]));
        let cabin_link = link_of(&world, cabin_body);

        let mut mb = CmsMultibody {
            world,
            axis_bodies,
            axis_links,
            cabin_link,
            handle,
            prismatic: std::array::from_fn(|i| layout.axis_joints[i].prismatic),
            joint_in_child: std::array::from_fn(|i| {
                iso_to_pose(&layout.axis_joints[i].frame_in_child)
            }),
            masses: std::array::from_fn(|i| {
                if i < N_AXES {
                    GlamMass::from(&layout.axis_mass[i])
                } else {
                    GlamMass::from(&layout.cabin_mass)
                }
            }),
            servo,
            gains: [0.0; N_AXES],
            mount_rest: [0.0; 6],
            mount_gains: *mount,
            mount_frame_rotation: iso_to_pose(&layout.mount_in_axis7).rotation,
            dt,
        };

        // Initial pose, forward kinematics (this also drops the fixed root's free dofs).
        {
            let (multibody, _) = mb.multibody_mut();
            for i in 0..N_AXES {
                if let Some(link) = multibody.link_mut(axis_links[i]) {
                    link.joint.apply_displacement(&[q0[i]]);
                }
            }
        }
        mb.forward_kinematics();

        // Mount springs with their gravity preload, and all joint damping set explicitly
        // (rapier gives every angular dof 0.1 by default).
        let cabin_pose = mb.body_pose(BodyId::Cabin);
        let mount_rot = cabin_pose.rotation * iso_to_pose(&layout.mount_in_cabin).rotation;
        let g_mount = mount_rot.inverse() * GRAVITY_URDF;
        let m_cabin = layout.cabin_mass.mass;
        for a in 0..3 {
            mb.mount_rest[a] = -m_cabin * g_mount[a] / mount[a].stiffness;
        }
        let rest = mb.mount_rest;
        let (multibody, _) = mb.multibody_mut();
        for d in multibody.damping_mut().iter_mut() {
            *d = 0.0;
        }
        if let Some(link) = multibody.link_mut(cabin_link) {
            for (a, g) in mount.iter().enumerate() {
                link.joint.set_spring(a, g.stiffness, rest[a]);
            }
        }
        let asm = multibody
            .link(cabin_link)
            .map(|l| l.assembly_id())
            .unwrap_or(0);
        for (a, g) in mount.iter().enumerate() {
            multibody.damping_mut()[asm + a] = g.damping;
        }
        mb.set_servo_gains();
        mb
    }

    fn multibody_mut(&mut self) -> (&mut Multibody, usize) {
        // The handle was returned by a successful insertion and nothing is ever removed.
        self.world
            .multibody_joints
            .get_mut(self.handle)
            .expect("the CMS multibody exists")
    }

    fn multibody(&self) -> &Multibody {
        self.world
            .multibody_joints
            .get(self.handle)
            .expect("the CMS multibody exists")
            .0
    }

    fn forward_kinematics(&mut self) {
        let handle = self.handle;
        let world = &mut self.world;
        if let Some((multibody, _)) = world.multibody_joints.get_mut(handle) {
            multibody.forward_kinematics(&world.bodies, true);
            multibody.update_rigid_bodies(&mut world.bodies, true);
        }
    }

    /// World pose (URDF frame) of a body frame.
    pub(crate) fn body_pose(&self, body: BodyId) -> Pose {
        let mb = self.multibody();
        let link = match body {
            BodyId::Static => return Pose::identity(),
            BodyId::Axis(i) => self.axis_links[i],
            BodyId::Cabin => self.cabin_link,
        };
        mb.link(link)
            .map(|l| *l.local_to_world())
            .unwrap_or(Pose::identity())
    }

    /// Axis positions and velocities (rail m, m/s; others rad, rad/s).
    pub(crate) fn read_axes(&self, q: &mut [f64; N_AXES], qd: &mut [f64; N_AXES]) {
        let mb = self.multibody();
        let v = mb.generalized_velocity();
        for i in 0..N_AXES {
            if let Some(link) = mb.link(self.axis_links[i]) {
                q[i] = link.joint().coords()[dof_axis(self.prismatic[i])];
                qd[i] = v[link.assembly_id()];
            }
        }
    }

    /// Mount coordinates [x, y, z (m), roll, pitch, yaw (rad)] relative to the gravity
    /// equilibrium at the initial pose (mount frame axes = H axes).
    pub(crate) fn mount_deflection(&self) -> [f64; 6] {
        let mb = self.multibody();
        let c = mb
            .link(self.cabin_link)
            .map(|l| l.joint().coords())
            .unwrap_or_default();
        std::array::from_fn(|a| c[a])
    }

    /// Displaces mount coordinate `axis` by `amount` (m or rad) instantly, at zero velocity
    /// change: the initial condition of a free-decay experiment.
    pub(crate) fn displace_mount(&mut self, axis: usize, amount: f64) {
        let link = self.cabin_link;
        {
            let (mb, _) = self.multibody_mut();
            if let Some(l) = mb.link_mut(link) {
                let mut disp = [0.0; 6];
                disp[axis] = amount;
                // Angular coordinates: a rotation about the mount axis by `amount`.
                l.joint.apply_displacement(&disp);
            }
        }
        self.forward_kinematics();
    }

    /// Cabin body: pose, centre of mass, velocity of the centre of mass and angular velocity
    /// (world, URDF frame), all at the end of the last step. Computed from the multibody's
    /// generalised velocity and body Jacobian: rapier refreshes the link rigid bodies'
    /// velocities only at the start of the next step, so theirs lag by one step.
    pub(crate) fn cabin_motion(&self) -> (Pose, Vector, Vector, Vector) {
        let pose = self.body_pose(BodyId::Cabin);
        let com = pose.transform_point(self.masses[N_AXES].com);
        let mb = self.multibody();
        let j = mb.body_jacobian(self.cabin_link);
        let v = mb.generalized_velocity();
        let mut twist = [0.0; 6];
        for (r, t) in twist.iter_mut().enumerate() {
            for k in 0..v.len().min(j.ncols()) {
                *t += j[(r, k)] * v[k];
            }
        }
        (
            pose,
            com,
            Vector::new(twist[0], twist[1], twist[2]),
            Vector::new(twist[3], twist[4], twist[5]),
        )
    }

    /// Recomputes the servo's joint-space inertias J_i (kg or kg·m²).
    fn set_servo_gains(&mut self) {
        let (j, _, _) = self.servo_terms();
        self.gains = j;
    }

    /// Joint-space inertias J_i used by the servo at the last step (kg or kg·m²).
    pub(crate) fn joint_inertias(&self) -> [f64; N_AXES] {
        self.gains
    }

    /// Terms of the servo law at the current state:
    /// - `jii`: joint-space inertia of every axis with the others held and the cabin taken as
    ///   rigid (diagonal of the mass matrix; kg or kg·m²), which scales the PD gains;
    /// - `m_arm`: the joint-space mass matrix of the arm bodies alone (without the cabin);
    /// - `bias`: generalised forces acting on the axes besides the motors: gravity on the arm
    ///   bodies and the wrench the mount's springs and dampers exert on the cabin-axis bracket.
    ///   Velocity-product (Coriolis) terms are left to the PD loop.
    fn servo_terms(&self) -> ([f64; N_AXES], SMatrix<f64, N_AXES, N_AXES>, [f64; N_AXES]) {
        let mut com = [Vector::ZERO; N_AXES + 1];
        let mut inertia = [Matrix::ZERO; N_AXES + 1];
        for b in 0..=N_AXES {
            let pose = if b < N_AXES {
                self.body_pose(BodyId::Axis(b))
            } else {
                self.body_pose(BodyId::Cabin)
            };
            let m = &self.masses[b];
            com[b] = pose.transform_point(m.com);
            let r = Matrix::from_quat(pose.rotation);
            inertia[b] = r * m.inertia * r.transpose();
        }
        let mut axis = [Vector::ZERO; N_AXES];
        let mut anchor = [Vector::ZERO; N_AXES];
        for i in 0..N_AXES {
            let frame = self.body_pose(BodyId::Axis(i)) * self.joint_in_child[i];
            axis[i] = frame.rotation * Vector::X;
            anchor[i] = frame.translation;
        }
        // Body Jacobian columns: COM velocity and angular velocity of body b per unit q̇_j.
        let column = |j: usize, b: usize| -> (Vector, Vector) {
            if self.prismatic[j] {
                (axis[j], Vector::ZERO)
            } else {
                (axis[j].cross(com[b] - anchor[j]), axis[j])
            }
        };
        let mut jii = [0.0; N_AXES];
        let mut m_arm = SMatrix::<f64, N_AXES, N_AXES>::zeros();
        let mut bias = [0.0; N_AXES];
        for b in 0..=N_AXES {
            let m = self.masses[b].mass;
            // Body b < 8 moves with joints 0..=b; the cabin (b = 8) with all eight.
            let last = b.min(N_AXES - 1);
            for i in 0..=last {
                let (vi, wi) = column(i, b);
                jii[i] += m * vi.length_squared() + wi.dot(inertia[b] * wi);
                if b < N_AXES {
                    for j in 0..=last {
                        let (vj, wj) = column(j, b);
                        m_arm[(i, j)] += m * vi.dot(vj) + wi.dot(inertia[b] * wj);
                    }
                    bias[i] += vi.dot(m * GRAVITY_URDF);
                }
            }
        }
        // Mount wrench on the cabin (spring + damper generalised forces along/about the mount
        // frame axes, which are fixed in the bracket); the bracket receives the opposite.
        let mb = self.multibody();
        if let Some(link) = mb.link(self.cabin_link) {
            let x = link.joint().coords();
            let v = mb.generalized_velocity();
            let asm = link.assembly_id();
            let f: [f64; 6] = std::array::from_fn(|a| {
                -self.mount_gains[a].stiffness * (x[a] - self.mount_rest[a])
                    - self.mount_gains[a].damping * v[asm + a]
            });
            let rot = self.body_pose(BodyId::Axis(N_AXES - 1)).rotation * self.mount_frame_rotation;
            let force = rot * Vector::new(f[0], f[1], f[2]);
            let torque = rot * Vector::new(f[3], f[4], f[5]);
            let point = com[N_AXES];
            for i in 0..N_AXES {
                bias[i] += if self.prismatic[i] {
                    axis[i].dot(-force)
                } else {
                    axis[i].dot((point - anchor[i]).cross(-force) - torque)
                };
            }
        }
        (jii, m_arm, bias)
    }

    /// One physics step toward `reference` (the state each axis should have at the end of the
    /// step): PD on the reference (implicit, as joint springs and dampers) plus the
    /// feed-forward M_arm q̈_ref − bias + J c q̇_ref (explicit, as body force pairs).
    pub(crate) fn step(&mut self, reference: &[AxisState; N_AXES]) {
        let (jii, m_arm, bias) = self.servo_terms();
        self.gains = jii;
        let k = self.servo.stiffness;
        let c = self.servo.damping;
        let ff = self.servo.feedforward;
        for &b in self.axis_bodies.iter() {
            let rb = &mut self.world.bodies[b];
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        let qdd = SVector::<f64, N_AXES>::from_fn(|i, _| reference[i].acceleration);
        let inertial = m_arm * qdd;
        let mut tau = [0.0; N_AXES];
        for i in 0..N_AXES {
            tau[i] = jii[i] * c * reference[i].velocity + ff * (inertial[i] - bias[i]);
        }
        // As force/torque pairs on child and parent, so that each acts on its own axis only.
        for i in 0..N_AXES {
            let frame = self.body_pose(BodyId::Axis(i)) * self.joint_in_child[i];
            let axis = frame.rotation * Vector::X;
            if self.prismatic[i] {
                let p = frame.translation;
                self.world.bodies[self.axis_bodies[i]].add_force_at_point(tau[i] * axis, p, false);
                if i > 0 {
                    self.world.bodies[self.axis_bodies[i - 1]].add_force_at_point(
                        -tau[i] * axis,
                        p,
                        false,
                    );
                }
            } else {
                self.world.bodies[self.axis_bodies[i]].add_torque(tau[i] * axis, false);
                if i > 0 {
                    self.world.bodies[self.axis_bodies[i - 1]].add_torque(-tau[i] * axis, false);
                }
            }
        }
        let links = self.axis_links;
        let prismatic = self.prismatic;
        let (mb, _) = self.multibody_mut();
        for i in 0..N_AXES {
            let asm = match mb.link_mut(links[i]) {
                Some(link) => {
                    link.joint.set_spring(
                        dof_axis(prismatic[i]),
                        jii[i] * k,
                        reference[i].position,
                    );
                    link.assembly_id()
                }
                None => continue,
            };
            mb.damping_mut()[asm] = jii[i] * c;
        }
        self.world.step();
    }

    /// Physics step length (s).
    pub(crate) fn dt(&self) -> f64 {
        self.dt
    }

    /// Mount spring rest positions (the gravity preload), for reports.
    pub(crate) fn mount_rest(&self) -> [f64; 6] {
        self.mount_rest
    }
}
