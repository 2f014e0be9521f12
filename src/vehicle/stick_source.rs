//! Where a person's stick deflections come from: a gamepad (cargo feature `gamepad`) or, in
//! tests, a scripted source.

/// A source of raw stick axes, polled once per vehicle step (6 ms).
pub trait StickSource: Send {
    /// The current axes in [`StickAxis`](super::StickAxis) order
    /// [left x, left y, right x, right y], each in [−1, 1] (x right, y forward positive), or
    /// `None` when there is no reading (device lost): the vehicle then holds the last inputs.
    /// Must not block.
    fn poll(&mut self) -> Option<[f64; 4]>;
}
