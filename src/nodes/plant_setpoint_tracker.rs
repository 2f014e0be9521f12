//! Which set-point the plant really follows, so the controller plans each cycle from it.
//!
//! Normally the plant takes every reply, and its newest set-point is the one the controller
//! sent for the previous cycle: the controller continues from its own set-point (exact, and
//! the servo tracks it; the measured state arrives a transport delay late). When a reply was
//! late or never sent, the plant did not take it: the real robot controller holds the last
//! correction (RSI), the emulator extrapolates the last set-point at constant velocity
//! (`plant::Plant::cycle(None)`). Planning on from the unused set-point then makes the next
//! segment rejoin a trajectory the plant never followed, which needs several times the planned
//! acceleration (the plant's supervisor stops on it). So after a late cycle the controller
//! continues from the plant's own report instead:
//!
//! - *Which cycles were late*: the state of cycle k carries `Delay D`, the late cycles among
//!   0..k−1. Between two states the controller answered, n cycles apart, D grows by n − 1 if
//!   its reply was taken (the n − 1 states it never saw are late) and by n if not.
//! - *Position*: the state's `ASPos`/`ESPos`, the set-point the plant follows after cycle k−1
//!   (absolute axis positions, decoded to SI: rail m, other axes rad; not relative to the
//!   session start as the corrections are).
//! - *Velocity*: the wire carries no set-point velocity. Every set-point after the last one the
//!   controller knows the plant had (its own taken reply, or the previous reported set-point)
//!   was extrapolated, so the velocity is the rate of the reported set-point since then:
//!   (p_k−1 − p_ref)/(m·T) over the m cycles in between. That is exact for both rules without
//!   knowing which one the plant applies: constant velocity (p_ref + m·T·v gives v) and hold
//!   (gives 0, the held set-point's rate).
//!
//! It needs a plant that reports its set-points (the emulator and a KUKA controller do): where
//! `ASPos`/`ESPos` are absent the decoder substitutes the measured positions, a transport delay
//! behind, and the rejoin after late cycles is only approximate.
//!
//! Units SI, axis order [rail, A1..A6, cabin], positive as each joint's axis.

use hil::rsi::RobMessage;
use models::cms::AxisVector;

/// An axis set-point state: absolute positions (m, rad) and velocities (m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetpointState {
    /// Axis positions, absolute (not relative to the session start).
    pub position: AxisVector,
    /// Axis velocities.
    pub velocity: AxisVector,
}

/// Where [`PlantSetpointTracker::on_state`] found the plant's set-point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetpointSource {
    /// The session's first state: at rest at the measured position.
    Start,
    /// The controller's own reply to the previous state, which the plant took.
    OwnReply,
    /// The plant's reported set-point (`ASPos`/`ESPos`), extrapolated by the plant over this
    /// many cycles since the last set-point the controller knows it had.
    Reported {
        /// Cycles extrapolated (≥ 1).
        cycles: u64,
    },
}

/// What the tracker keeps of the last state it saw.
#[derive(Debug, Clone, Copy)]
struct SeenState {
    ipoc: u64,
    delay: u64,
    setpoint: AxisVector,
}

/// Tracks the plant's newest set-point from the state messages and the replies sent.
#[derive(Debug, Clone)]
pub struct PlantSetpointTracker {
    cycle_s: f64,
    cycle_ms: u64,
    current: SetpointState,
    previous: Option<SeenState>,
    sent: Option<SetpointState>,
}

impl PlantSetpointTracker {
    /// A tracker for control cycles of `cycle_s` seconds (IPOC steps of `cycle_s` in ms).
    pub fn new(cycle_s: f64) -> Self {
        Self {
            cycle_s,
            cycle_ms: ((cycle_s * 1000.0).round() as u64).max(1),
            current: SetpointState {
                position: AxisVector::zeros(),
                velocity: AxisVector::zeros(),
            },
            previous: None,
            sent: None,
        }
    }

    /// The set-point the plant follows as of the state `message` (the one to plan from) and
    /// where it came from. Call once per state answered, before planning; then
    /// [`Self::sent`] with the reply, if one is sent.
    pub fn on_state(&mut self, message: &RobMessage) -> (SetpointState, SetpointSource) {
        let reported = AxisVector::from_column_slice(&message.state.position_setpoint);
        let sent = self.sent.take();
        let seen = SeenState {
            ipoc: message.ipoc,
            delay: message.delay,
            setpoint: reported,
        };
        let Some(previous) = self.previous.replace(seen) else {
            self.current = SetpointState {
                position: AxisVector::from_column_slice(&message.state.position_actual),
                velocity: AxisVector::zeros(),
            };
            return (self.current, SetpointSource::Start);
        };
        // Cycles from the previous state answered to this one (IPOCs only increase: the RSI
        // client drops older states).
        let gap = message.ipoc.saturating_sub(previous.ipoc);
        let n = ((gap + self.cycle_ms / 2) / self.cycle_ms).max(1);
        // A counter that went back (a new session) says nothing: trust the report.
        let late = message.delay.checked_sub(previous.delay);
        // The last set-point known to be the plant's, and the cycles extrapolated since.
        let (anchor, cycles) = match sent {
            Some(own) if late == Some(n - 1) => {
                if n == 1 {
                    self.current = own;
                    return (own, SetpointSource::OwnReply);
                }
                (own.position, n - 1)
            }
            _ => (previous.setpoint, n),
        };
        let span = cycles as f64 * self.cycle_s;
        self.current = SetpointState {
            position: reported,
            velocity: (reported - anchor) / span,
        };
        (self.current, SetpointSource::Reported { cycles })
    }

    /// The set-point just sent in reply to the last state (absolute position, velocity).
    pub fn sent(&mut self, setpoint: SetpointState) {
        self.sent = Some(setpoint);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hil::rsi::RobotState;

    const T: f64 = 0.012;

    fn state(ipoc: u64, delay: u64, setpoint: &AxisVector, actual: &AxisVector) -> RobMessage {
        let mut s = RobotState::default();
        s.position_setpoint.copy_from_slice(setpoint.as_slice());
        s.position_actual.copy_from_slice(actual.as_slice());
        RobMessage {
            ipoc,
            delay,
            state: s,
            ..RobMessage::default()
        }
    }

    /// Every axis of `s.velocity` equals `vel` to rounding.
    fn assert_velocity(s: &SetpointState, vel: &AxisVector) {
        for i in 0..8 {
            assert!(
                (s.velocity[i] - vel[i]).abs() < 1e-12,
                "axis {i}: {}",
                s.velocity[i]
            );
        }
    }

    /// The pose every test starts its set-points from.
    fn start_pose() -> AxisVector {
        v([4.45, 0.0, -1.15, -1.44, 1.42, 1.51, 0.3, 1.55])
    }

    fn v(x: [f64; 8]) -> AxisVector {
        AxisVector::from(x)
    }

    /// A tracker that has answered its first state (at `p0`) with `own`.
    fn started(p0: &AxisVector, own: SetpointState) -> PlantSetpointTracker {
        let mut t = PlantSetpointTracker::new(T);
        let (s, src) = t.on_state(&state(12, 0, p0, p0));
        assert_eq!(src, SetpointSource::Start);
        assert_eq!((s.position, s.velocity), (*p0, AxisVector::zeros()));
        t.sent(own);
        t
    }

    #[test]
    fn a_taken_reply_is_continued_exactly() {
        // Delay unchanged, next IPOC: the plant took the reply; the report (rounded on a real
        // wire) is not used.
        let p0 = start_pose();
        let own = SetpointState {
            position: p0.add_scalar(1e-4),
            velocity: AxisVector::repeat(0.01),
        };
        let mut t = started(&p0, own);
        let (s, src) = t.on_state(&state(24, 0, &p0.add_scalar(1.0001e-4), &p0));
        assert_eq!(src, SetpointSource::OwnReply);
        assert_eq!(s, own);
    }

    #[test]
    fn a_late_reply_continues_from_the_extrapolated_setpoint() {
        // The reply to the state of cycle 1 was late: the emulator extrapolated its own last
        // set-point (p, v) to p + T·v with velocity v (plant/src/supervisor.rs). The tracker
        // must return exactly that state, not the unused reply.
        let p0 = start_pose();
        let vel = v([0.2, -0.1, 0.05, 0.0, 0.3, -0.2, 0.1, -0.05]);
        let own = SetpointState {
            position: p0 + vel * T,
            velocity: vel,
        };
        let mut t = started(&p0, own);
        let (s, src) = t.on_state(&state(24, 0, &own.position, &p0));
        assert_eq!(src, SetpointSource::OwnReply);
        // Reply to cycle 1 (accelerating) sent but late.
        t.sent(SetpointState {
            position: own.position + vel * T + AxisVector::repeat(0.5 * 0.5 * T * T),
            velocity: vel.add_scalar(0.5 * T),
        });
        let coasted = s.position + s.velocity * T;
        let (s, src) = t.on_state(&state(36, 1, &coasted, &p0));
        assert_eq!(src, SetpointSource::Reported { cycles: 1 });
        assert_eq!(s.position, coasted);
        assert_velocity(&s, &vel);
    }

    #[test]
    fn a_held_correction_gives_zero_velocity() {
        // A real robot controller holds the last correction: the set-point stays where the
        // last taken reply put it, at rest, for two late cycles in a row.
        let p0 = start_pose();
        let own = SetpointState {
            position: p0.add_scalar(0.003),
            velocity: AxisVector::repeat(0.25),
        };
        let mut t = started(&p0, own);
        t.on_state(&state(24, 0, &own.position, &p0));
        t.sent(SetpointState {
            position: own.position.add_scalar(0.003),
            velocity: own.velocity,
        });
        let (s, src) = t.on_state(&state(36, 1, &own.position, &p0));
        assert_eq!(src, SetpointSource::Reported { cycles: 1 });
        assert_eq!(
            (s.position, s.velocity),
            (own.position, AxisVector::zeros())
        );
        t.sent(SetpointState {
            position: own.position.add_scalar(0.006),
            velocity: own.velocity,
        });
        let (s, src) = t.on_state(&state(48, 2, &own.position, &p0));
        assert_eq!(src, SetpointSource::Reported { cycles: 1 });
        assert_eq!(s.velocity, AxisVector::zeros());
    }

    #[test]
    fn skipped_states_after_a_taken_reply_count_from_that_reply() {
        // The controller answered cycle 1 in time, then stalled: it never saw the states of
        // cycles 2 and 3 (late), and answers cycle 4. Delay grew by 2 = n − 1 with n = 3: the
        // reply to cycle 1 was taken and extrapolated twice, so the velocity is its own.
        let p0 = start_pose();
        let vel = AxisVector::repeat(-0.4);
        let mut t = started(
            &p0,
            SetpointState {
                position: p0,
                velocity: AxisVector::zeros(),
            },
        );
        t.on_state(&state(24, 0, &p0, &p0));
        let own = SetpointState {
            position: p0 + vel * T,
            velocity: vel,
        };
        t.sent(own);
        let reported = own.position + vel * T + vel * T;
        let (s, src) = t.on_state(&state(60, 2, &reported, &p0));
        assert_eq!(src, SetpointSource::Reported { cycles: 2 });
        assert_eq!(s.position, reported);
        assert_velocity(&s, &vel);
    }

    #[test]
    fn skipped_states_after_a_late_reply_count_from_the_previous_report() {
        // Same stall, but the reply to cycle 1 was late too: Delay grew by n = 3, and the
        // plant extrapolated the set-point it reported in state 1 three times.
        let p0 = start_pose();
        let vel = AxisVector::repeat(0.15);
        let own = SetpointState {
            position: p0 + vel * T,
            velocity: vel,
        };
        let mut t = started(&p0, own);
        t.on_state(&state(24, 0, &own.position, &p0));
        t.sent(SetpointState {
            position: own.position.add_scalar(1.0),
            velocity: vel,
        });
        let reported = own.position + vel * (3.0 * T);
        let (s, src) = t.on_state(&state(60, 3, &reported, &p0));
        assert_eq!(src, SetpointSource::Reported { cycles: 3 });
        assert_velocity(&s, &vel);
    }
}
