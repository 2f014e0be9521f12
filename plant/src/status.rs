//! Run status of the plant and the reasons for a controlled stop.

use serde::Serialize;

/// Why the plant started a controlled stop. Axis indices follow q: 0 = rail, 1..=6 = A1..A6,
/// 7 = cabin axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum StopReason {
    /// [`crate::Plant::request_stop`] was called.
    Requested,
    /// A command carried a NaN or infinite value.
    NonFiniteCommand {
        /// First offending axis.
        axis: usize,
    },
    /// The commanded motion would leave the position range.
    PositionLimit {
        /// Axis.
        axis: usize,
        /// Commanded (interpolated) position (m or rad).
        value: f64,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// The commanded motion would exceed the velocity limit.
    VelocityLimit {
        /// Axis.
        axis: usize,
        /// Commanded (interpolated) velocity.
        value: f64,
        /// |q̇| bound.
        limit: f64,
    },
    /// The commanded motion would exceed the acceleration limit.
    AccelerationLimit {
        /// Axis.
        axis: usize,
        /// Commanded (interpolated) acceleration.
        value: f64,
        /// |q̈| bound.
        limit: f64,
    },
    /// The commanded motion moves toward a position limit faster than a controlled stop at the
    /// braking deceleration could end before it (v² > 2 a_brake · distance).
    NotStoppable {
        /// Axis.
        axis: usize,
        /// Commanded velocity.
        velocity: f64,
        /// Distance left to the limit it moves toward.
        distance: f64,
    },
    /// Too many consecutive cycles without a command.
    MissingCommands {
        /// Consecutive missing cycles when the stop started.
        count: u32,
    },
    /// The measured clearance between the cabin and another body fell below the configured
    /// minimum.
    Clearance {
        /// Distance (m).
        distance_m: f64,
        /// The cabin shape, e.g. `cabin/cabin_shell`.
        cabin_shape: String,
        /// The other shape, e.g. `floor/floor`.
        other_shape: String,
    },
    /// A commanded pose (or the pose where braking from it would end) comes closer than the
    /// configured clearance, judged with the rigid kinematic model one transport delay ahead.
    ClearancePredicted {
        /// Distance at the commanded pose (m).
        distance_m: f64,
        /// The cabin shape.
        cabin_shape: String,
        /// The other shape.
        other_shape: String,
    },
}

/// A controlled stop: why and when it started.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StopEvent {
    /// Why.
    pub reason: StopReason,
    /// Control cycle (0-based) in which the stop started.
    pub cycle: u64,
}

/// Operating state of the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum PlantStatus {
    /// Following commands.
    Running,
    /// Braking every axis to rest after a [`StopEvent`]; commands are ignored.
    Stopping,
    /// At rest after a controlled stop; commands are ignored.
    Stopped,
}
