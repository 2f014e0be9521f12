//! A pure delay of a whole number of samples, as a ring buffer.

/// Delays a scalar signal by a fixed number of samples: after [`DelayLine::push`] of `x[k]`,
/// [`DelayLine::delayed`]`(j)` returns `x[k − j]` for `j ≤ capacity − 1` (zero before the first
/// push, the initial rest state). Its contents are part of the discrete state: cloning copies them.
#[derive(Debug, Clone, PartialEq)]
pub struct DelayLine {
    buffer: Vec<f64>,
    newest: usize,
}

impl DelayLine {
    /// A line that remembers the current and the previous `max_delay` samples, all zero.
    pub fn new(max_delay: usize) -> Self {
        Self {
            buffer: vec![0.0; max_delay + 1],
            newest: 0,
        }
    }

    /// Longest delay it can return, samples.
    pub fn max_delay(&self) -> usize {
        self.buffer.len() - 1
    }

    /// Stores the current sample `x[k]` (the previous ones age by one sample).
    pub fn push(&mut self, x: f64) {
        self.newest = (self.newest + 1) % self.buffer.len();
        self.buffer[self.newest] = x;
    }

    /// `x[k − samples]`, clamped to the longest delay.
    pub fn delayed(&self, samples: usize) -> f64 {
        let n = self.buffer.len();
        let j = samples.min(n - 1);
        self.buffer[(self.newest + n - j) % n]
    }

    /// Sets every stored sample to `value` (a steady history).
    pub fn fill(&mut self, value: f64) {
        self.buffer.iter_mut().for_each(|v| *v = value);
    }

    /// Stored samples, newest first (`x[k], x[k−1], …`), `max_delay + 1` of them.
    pub fn history(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.buffer.len()).map(|j| self.delayed(j))
    }

    /// Overwrites the stored samples, newest first (the inverse of [`Self::history`]); missing
    /// values become 0, extra values are ignored.
    pub fn set_history(&mut self, newest_first: impl IntoIterator<Item = f64>) {
        let n = self.buffer.len();
        let mut it = newest_first.into_iter();
        self.newest = 0;
        for j in 0..n {
            self.buffer[(n - j) % n] = it.next().unwrap_or(0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_by_exactly_n_samples() {
        // Output at k must be input at k − 7, bit for bit, and 0 before the signal arrives.
        let mut line = DelayLine::new(7);
        for k in 0..50 {
            let x = (k as f64 * 0.37).sin() + k as f64;
            line.push(x);
            let expected = if k >= 7 {
                ((k - 7) as f64 * 0.37).sin() + (k - 7) as f64
            } else {
                0.0
            };
            assert_eq!(line.delayed(7), expected, "k = {k}");
            assert_eq!(line.delayed(0), x);
        }
        // history/set_history round-trip.
        let h: Vec<f64> = line.history().collect();
        let mut other = DelayLine::new(7);
        other.set_history(h.iter().copied());
        assert_eq!(other.history().collect::<Vec<_>>(), h);
        assert_eq!(other.delayed(3), line.delayed(3));
    }
}
