//! A controller that misbehaves on purpose: the real controller behind
//! [`hil::runtime::MotionClient`], with its replies corrupted from a chosen state on.

use hil::reference::Reference;
use hil::rsi::{Correction, RobMessage};
use hil::runtime::MotionClient;

/// How the replies are corrupted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClientFault {
    /// From state `from` on, axis `axis` of every correction is NaN (it cannot be encoded:
    /// the controller node sends nothing and the plant sees missing commands).
    NaN {
        /// First corrupted state (0-based count of states answered).
        from: u64,
        /// Axis index [rail, A1..A6, cabin].
        axis: usize,
    },
    /// At state `at` only, `offset` (m or rad) is added to axis `axis`: a jump far outside
    /// the limits, which encodes fine and reaches the plant's supervisor.
    Jump {
        /// The corrupted state.
        at: u64,
        /// Axis index.
        axis: usize,
        /// Added to the correction, m or rad.
        offset: f64,
    },
}

/// The wrapper.
pub struct FaultyClient<C> {
    inner: C,
    fault: ClientFault,
    states: u64,
    corrupted: u64,
}

impl<C> FaultyClient<C> {
    /// Wraps `inner`.
    pub fn new(inner: C, fault: ClientFault) -> Self {
        Self {
            inner,
            fault,
            states: 0,
            corrupted: 0,
        }
    }

    /// Replies corrupted so far.
    pub fn corrupted(&self) -> u64 {
        self.corrupted
    }

    /// The wrapped controller.
    pub fn into_inner(self) -> C {
        self.inner
    }
}

impl<C: MotionClient> MotionClient for FaultyClient<C> {
    fn on_state(
        &mut self,
        message: &RobMessage,
        reference: Option<&Reference>,
    ) -> Option<Correction> {
        let k = self.states;
        self.states += 1;
        let mut c = self.inner.on_state(message, reference)?;
        match self.fault {
            ClientFault::NaN { from, axis } if k >= from => {
                c.position[axis] = f64::NAN;
                self.corrupted += 1;
            }
            ClientFault::Jump { at, axis, offset } if k == at => {
                c.position[axis] += offset;
                self.corrupted += 1;
            }
            _ => {}
        }
        Some(c)
    }

    fn requests_stop(&self) -> bool {
        self.inner.requests_stop()
    }
}
