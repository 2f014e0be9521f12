//! [`Plant`]: the CMS emulator. It takes one [`AxisCommand`] (or its absence) per control cycle,
//! runs `cycle_steps` physics steps (delay line → supervisor → servo → rapier → IMU, clearance,
//! limit monitors) and returns a [`CycleReport`]. It never knows which controller drives it.
//! Deterministic: the same configuration and command sequence give bit-identical reports.

use models::cms::{frames, AxisLimits, AxisVector, Cms, OutputVector, N_AXES};
use nalgebra::Vector3;
use rapier3d_f64::math::{Pose, Rotation, Vector};

use crate::body_layout::{BodyId, BodyLayout};
use crate::clearance::ClearanceMonitor;
use crate::command::AxisCommand;
use crate::convert::{iso_to_pose, vec_to_glam};
use crate::delay_line::Knot;
use crate::error::PlantError;
use crate::imu::Imu;
use crate::mount::{discrete_gains, MountGains, MOUNT_AXIS_NAMES};
use crate::multibody::{CmsMultibody, GRAVITY_URDF};
use crate::plant_config::PlantConfig;
use crate::report::{CycleReport, MountReport, RunSummary};
use crate::status::{PlantStatus, StopEvent, StopReason};
use crate::supervisor::{Mode, Supervisor};

/// The CMS emulator.
pub struct Plant {
    cms: Cms,
    config: PlantConfig,
    layout: BodyLayout,
    multibody: CmsMultibody,
    supervisor: Supervisor,
    monitor: ClearanceMonitor,
    imu: Imu,
    limits: AxisLimits,
    mount_report: MountReport,
    cycle: u64,
    stop: Option<StopEvent>,
    summary: RunSummary,
    missing_cycles: u32,
    q: [f64; N_AXES],
    qd: [f64; N_AXES],
    qdd: [f64; N_AXES],
    imu_offset_in_cabin: Vector,
    head_rotation_in_cabin: Rotation,
    imu_velocity_prev: Vector,
    imu_output: [f64; 6],
    link_poses: Vec<nalgebra::Isometry3<f64>>,
}

impl Plant {
    /// Builds the emulator for `cms` at rest at `config.initial_position` (default x̂).
    pub fn new(cms: &Cms, config: PlantConfig) -> Result<Plant, PlantError> {
        config.validate(cms)?;
        let delay_steps = config.delay_steps()?;
        let limits = *cms.limits();
        let q0: [f64; N_AXES] = match config.initial_position {
            Some(q) => q,
            None => std::array::from_fn(|i| cms.neutral()[i]),
        };
        let layout = BodyLayout::from_cms(cms)?;
        let (mass, inertia) = layout.mount_inertia();
        let mut gains = [MountGains {
            stiffness: 0.0,
            damping: 0.0,
        }; 6];
        for a in 0..6 {
            gains[a] = discrete_gains(&config.mount.axes[a], mass[a], config.step_s, a)?;
        }
        let mut coupling = 0.0f64;
        for r in 0..3 {
            for c in 0..3 {
                if r != c {
                    let d = (inertia[(r, r)] * inertia[(c, c)]).sqrt();
                    coupling = coupling.max(inertia[(r, c)].abs() / d);
                }
            }
        }
        let mount_report = MountReport {
            modes: config.mount.axes,
            generalized_mass: mass,
            stiffness: std::array::from_fn(|a| gains[a].stiffness),
            damping: std::array::from_fn(|a| gains[a].damping),
            rotational_coupling: coupling,
        };
        let monitor = ClearanceMonitor::new(cms, &layout, &config.collision)?;
        let multibody = CmsMultibody::new(&layout, &q0, &gains, config.servo, config.step_s);
        let supervisor = Supervisor::new(
            limits,
            config.safety,
            config.step_s,
            config.cycle_steps,
            delay_steps,
            q0,
        );
        let head = iso_to_pose(&layout.head_in_cabin);
        let offset = Vector3::from(config.imu.offset_h);
        let imu_offset_in_cabin = head.transform_point(vec_to_glam(&offset));
        let head_rotation_in_cabin = head.rotation;
        // At rest: f = R_HU (−0 + g_U).
        let (cabin_pose, _, _, _) = multibody.cabin_motion();
        let r_uh = cabin_pose.rotation * head_rotation_in_cabin;
        let f0 = r_uh.inverse() * GRAVITY_URDF;
        let imu = Imu::new(config.imu, config.step_s, [f0.x, f0.y, f0.z]);
        let mut plant = Plant {
            cms: cms.clone(),
            summary: RunSummary {
                cycles: 0,
                clearance_min_m: f64::INFINITY,
                velocity_usage_max: [0.0; N_AXES],
                acceleration_usage_max: [0.0; N_AXES],
                position_excess_max: [0.0; N_AXES],
                stop: None,
            },
            config,
            layout,
            multibody,
            supervisor,
            monitor,
            imu,
            limits,
            mount_report,
            cycle: 0,
            stop: None,
            missing_cycles: 0,
            q: q0,
            qd: [0.0; N_AXES],
            qdd: [0.0; N_AXES],
            imu_offset_in_cabin,
            head_rotation_in_cabin,
            imu_velocity_prev: Vector::ZERO,
            imu_output: [f0.x, f0.y, f0.z, 0.0, 0.0, 0.0],
            link_poses: Vec::new(),
        };
        let (d, _) = plant.measure_clearance();
        plant.summary.clearance_min_m = d;
        Ok(plant)
    }

    /// Runs one control cycle with this cycle's command (`None`: the command is missing).
    pub fn cycle(&mut self, command: Option<&AxisCommand>) -> CycleReport {
        if self.supervisor.mode() == Mode::Following {
            if command.is_none() {
                self.missing_cycles += 1;
            } else {
                self.missing_cycles = 0;
            }
            match self.supervisor.accept(command) {
                Ok(knot) => self.check_predicted_clearance(&knot),
                Err(reason) => self.begin_stop(reason),
            }
        }
        let mut clearance_cycle = f64::INFINITY;
        for _ in 0..self.config.cycle_steps {
            self.supervisor.advance();
            let reference = *self.supervisor.reference();
            self.multibody.step(&reference);
            self.measure_step();
            let (d, pair) = self.measure_clearance();
            clearance_cycle = clearance_cycle.min(d);
            self.summary.clearance_min_m = self.summary.clearance_min_m.min(d);
            if d < self.monitor.threshold() && self.supervisor.mode() == Mode::Following {
                let (cabin_shape, other_shape) = self.monitor.pair_names(pair);
                self.begin_stop(StopReason::Clearance {
                    distance_m: d,
                    cabin_shape,
                    other_shape,
                });
            }
        }
        let report = self.report(clearance_cycle);
        self.cycle += 1;
        self.summary.cycles = self.cycle;
        report
    }

    /// Starts a controlled stop now (reason [`StopReason::Requested`]); no effect if a stop is
    /// already under way.
    pub fn request_stop(&mut self) {
        self.begin_stop(StopReason::Requested);
    }

    fn begin_stop(&mut self, reason: StopReason) {
        if self.stop.is_none() {
            let event = StopEvent {
                reason,
                cycle: self.cycle,
            };
            self.stop = Some(event.clone());
            self.summary.stop = Some(event);
        }
        self.supervisor.start_stop();
    }

    fn check_predicted_clearance(&mut self, knot: &Knot) {
        let threshold = self.monitor.threshold();
        // The commanded pose and the pose where braking from it would end.
        let ab = *self.supervisor.braking_deceleration();
        let at_knot = AxisVector::from(knot.position);
        let braked = AxisVector::from_fn(|i, _| {
            let v = knot.velocity[i];
            (knot.position[i] + v * v.abs() / (2.0 * ab[i]))
                .clamp(self.limits.position_min[i], self.limits.position_max[i])
        });
        for q in [at_knot, braked] {
            self.cms.link_poses_urdf(&q, &mut self.link_poses);
            let links = &self.link_poses;
            let (d, pair) = self
                .monitor
                .measure(|b| self.monitor.body_pose_from_links(b, links, &self.layout));
            if d < threshold {
                let (cabin_shape, other_shape) = self.monitor.pair_names(pair);
                self.begin_stop(StopReason::ClearancePredicted {
                    distance_m: d,
                    cabin_shape,
                    other_shape,
                });
                return;
            }
        }
    }

    fn measure_clearance(&self) -> (f64, usize) {
        let mb = &self.multibody;
        self.monitor.measure(|b| mb.body_pose(b))
    }

    fn measure_step(&mut self) {
        let dt = self.multibody.dt();
        let qd_prev = self.qd;
        self.multibody.read_axes(&mut self.q, &mut self.qd);
        for i in 0..N_AXES {
            self.qdd[i] = (self.qd[i] - qd_prev[i]) / dt;
            let s = &mut self.summary;
            s.velocity_usage_max[i] =
                s.velocity_usage_max[i].max(self.qd[i].abs() / self.limits.velocity_max[i]);
            s.acceleration_usage_max[i] = s.acceleration_usage_max[i]
                .max(self.qdd[i].abs() / self.limits.acceleration_max[i]);
            let excess = (self.limits.position_min[i] - self.q[i])
                .max(self.q[i] - self.limits.position_max[i])
                .max(0.0);
            s.position_excess_max[i] = s.position_excess_max[i].max(excess);
        }
        // IMU: velocity of the IMU point (fixed in the cabin), differenced over the step.
        let (pose, com, linvel, angvel): (Pose, Vector, Vector, Vector) =
            self.multibody.cabin_motion();
        let p = pose.transform_point(self.imu_offset_in_cabin);
        let v = linvel + angvel.cross(p - com);
        let a = (v - self.imu_velocity_prev) / dt;
        self.imu_velocity_prev = v;
        let r_uh = pose.rotation * self.head_rotation_in_cabin;
        let f = r_uh.inverse() * (GRAVITY_URDF - a);
        let w = r_uh.inverse() * angvel;
        let mut force = [f.x, f.y, f.z];
        let mut rate = [w.x, w.y, w.z];
        self.imu.sample(&mut force, &mut rate);
        self.imu_output = [force[0], force[1], force[2], rate[0], rate[1], rate[2]];
    }

    fn report(&self, clearance_cycle: f64) -> CycleReport {
        let q = AxisVector::from(self.q);
        let qd = AxisVector::from(self.qd);
        let qdd = AxisVector::from(self.qdd);
        let output_expected = self.cms.output(&q, &qd, &qdd);
        let offset = Vector3::from(self.config.imu.offset_h);
        let pk = self.cms.point_kinematics(&q, &qd, &qdd, &offset);
        let f_imu = pk.rotation_wh.inverse() * (frames::gravity_w() - pk.acceleration_w);
        let w = pk.angular_velocity_h;
        let output_expected_imu = OutputVector::from([f_imu.x, f_imu.y, f_imu.z, w.x, w.y, w.z]);
        let status = match self.supervisor.mode() {
            Mode::Following => PlantStatus::Running,
            Mode::Braking => PlantStatus::Stopping,
            Mode::AtRest => PlantStatus::Stopped,
        };
        CycleReport {
            cycle: self.cycle,
            time_s: (self.cycle + 1) as f64 * self.config.cycle_steps as f64 * self.config.step_s,
            position_measured: q,
            velocity_measured: qd,
            acceleration_measured: qdd,
            position_reference: AxisVector::from_fn(|i, _| self.supervisor.reference()[i].position),
            output_measured: OutputVector::from(self.imu_output),
            output_expected,
            output_expected_imu,
            mount_deflection: self.multibody.mount_deflection(),
            clearance_min_m: clearance_cycle,
            status,
            stop: self.stop.clone(),
            missing_cycles: self.missing_cycles,
        }
    }

    /// Operating state.
    pub fn status(&self) -> PlantStatus {
        match self.supervisor.mode() {
            Mode::Following => PlantStatus::Running,
            Mode::Braking => PlantStatus::Stopping,
            Mode::AtRest => PlantStatus::Stopped,
        }
    }

    /// The controlled stop, if one has started.
    pub fn stop_event(&self) -> Option<&StopEvent> {
        self.stop.as_ref()
    }

    /// Extremes over the run so far (clearance, limit usage, stop).
    pub fn summary(&self) -> &RunSummary {
        &self.summary
    }

    /// The mount as built: modes, generalised masses, spring and damper values.
    pub fn mount_report(&self) -> &MountReport {
        &self.mount_report
    }

    /// The configuration the plant was built with.
    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// The kinematic model.
    pub fn cms(&self) -> &Cms {
        &self.cms
    }

    /// Index of the next cycle to run.
    pub fn cycle_index(&self) -> u64 {
        self.cycle
    }

    /// Measured axis positions now.
    pub fn position(&self) -> AxisVector {
        AxisVector::from(self.q)
    }

    /// The axis set-point the emulator follows now, absolute axis positions (rail m, others
    /// rad, order [rail, A1..A6, cabin]): the newest knot while running, including the
    /// constant-velocity extrapolation of a missing command (what a robot controller reports as
    /// its set-point, RSI `ASPos`/`ESPos`); the braking reference during a controlled stop.
    /// The servo reaches it one transport delay later.
    pub fn position_setpoint(&self) -> AxisVector {
        AxisVector::from(self.supervisor.setpoint_position())
    }

    /// Mount deflection now: [x, y, z (m), roll, pitch, yaw (rad)], H axes at the cabin
    /// centre of mass, from the gravity equilibrium at the initial pose.
    pub fn mount_deflection(&self) -> [f64; 6] {
        self.multibody.mount_deflection()
    }

    /// Displaces mount coordinate `axis` (0..6 = x, y, z, roll, pitch, yaw) by `amount` (m or
    /// rad) instantly: the initial condition of a free-decay experiment (a tap on the cabin).
    pub fn displace_mount(&mut self, axis: usize, amount: f64) -> Result<(), PlantError> {
        if axis >= 6 {
            return Err(PlantError::Config {
                field: "displace_mount.axis".into(),
                message: format!("must be 0..6 ({MOUNT_AXIS_NAMES:?}), got {axis}"),
            });
        }
        if !(amount.is_finite() && amount.abs() <= 0.1) {
            return Err(PlantError::Config {
                field: "displace_mount.amount".into(),
                message: format!("must be finite with |amount| ≤ 0.1, got {amount}"),
            });
        }
        self.multibody.displace_mount(axis, amount);
        // Restart the IMU's difference quotient from the displaced pose (no velocity change).
        let (pose, com, linvel, angvel) = self.multibody.cabin_motion();
        let p = pose.transform_point(self.imu_offset_in_cabin);
        self.imu_velocity_prev = linvel + angvel.cross(p - com);
        Ok(())
    }

    /// Joint-space inertias J_i the servo used at the last step (kg for the rail, kg·m²).
    pub fn joint_inertias(&self) -> [f64; N_AXES] {
        self.multibody.joint_inertias()
    }

    /// World (URDF) pose of a body, for diagnostics.
    #[allow(dead_code)]
    pub(crate) fn body_pose(&self, body: BodyId) -> nalgebra::Isometry3<f64> {
        crate::convert::pose_to_iso(&self.multibody.body_pose(body))
    }

    /// Mount spring preload (rest positions), m / rad.
    pub fn mount_preload(&self) -> [f64; 6] {
        self.multibody.mount_rest()
    }
}
