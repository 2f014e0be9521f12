//! The transport delay: set-points (knots) wait in a FIFO until their time comes. Knot j,
//! accepted in cycle j (at physics step j·S), is reached at step n_j = j·S + D, D being the
//! delay in physics steps (D ≥ S); the reference between n_{j−1} and n_j follows the Hermite
//! segment from knot j−1 to knot j. Knot −1 is the initial rest state.

use std::collections::VecDeque;

use models::cms::N_AXES;

/// One set-point: positions and velocities of the eight axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Knot {
    pub position: [f64; N_AXES],
    pub velocity: [f64; N_AXES],
}

/// FIFO of knots with their indices.
#[derive(Debug, Clone)]
pub(crate) struct DelayLine {
    knots: VecDeque<Knot>,
    /// Index j of `knots[0]`.
    front_index: i64,
    steps_per_cycle: i64,
    delay_steps: i64,
}

impl DelayLine {
    /// A line holding only knot −1 = `initial`.
    pub(crate) fn new(initial: Knot, steps_per_cycle: usize, delay_steps: usize) -> DelayLine {
        let capacity = delay_steps / steps_per_cycle + 4;
        let mut knots = VecDeque::with_capacity(capacity);
        knots.push_back(initial);
        DelayLine {
            knots,
            front_index: -1,
            steps_per_cycle: steps_per_cycle as i64,
            delay_steps: delay_steps as i64,
        }
    }

    /// The most recently accepted knot.
    pub(crate) fn last(&self) -> &Knot {
        // Never empty: `new` pushes knot −1 and `drop_before` keeps at least one knot.
        &self.knots[self.knots.len() - 1]
    }

    /// Appends the next knot.
    pub(crate) fn push(&mut self, knot: Knot) {
        self.knots.push_back(knot);
    }

    /// Step at which knot j is reached.
    fn step_of(&self, j: i64) -> i64 {
        j * self.steps_per_cycle + self.delay_steps
    }

    /// The segment containing physics step `n`: (start knot, end knot, time since the start
    /// knot in steps), or `None` while the reference still holds knot −1 (n ≤ n_{−1}).
    pub(crate) fn segment(&mut self, n: i64) -> Option<(&Knot, &Knot, i64)> {
        if n <= self.step_of(-1) {
            return None;
        }
        // Segment j: n_{j−1} < n ≤ n_j.
        let j = (n - self.delay_steps + self.steps_per_cycle - 1).div_euclid(self.steps_per_cycle);
        // Drop knots older than j−1 (no longer needed), keeping at least one.
        while self.front_index < j - 1 && self.knots.len() > 1 {
            self.knots.pop_front();
            self.front_index += 1;
        }
        let start = (j - 1 - self.front_index) as usize;
        if start + 1 >= self.knots.len() {
            return None;
        }
        let since = n - self.step_of(j - 1);
        Some((&self.knots[start], &self.knots[start + 1], since))
    }
}
