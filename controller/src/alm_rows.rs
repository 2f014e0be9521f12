//! The constraint rows of a [`StageQp`] in the fixed layout the ALM solver works on: every
//! input bound, every state bound and every braking row, finite or not, as one flat array of
//! rows, so the per-row passes of a Newton step are plain loops over contiguous `f64` arrays
//! (no per-row dispatch, no row table). Layout for N stages:
//!
//! `[u_0 … u_{N−1} (NU rows each) | x_1 … x_N (NX rows each) | braking rows of x_1 … x_N (NB each)]`
//!
//! A row without a finite bound is inert: it is never outside its box, so it never enters the
//! Hessian, the linear terms or the line search, and its multiplier stays 0. Row values are in
//! the constraint's own units (m, rad, per s, per s², unit-norm braking rows).

// Index loops here mirror the matrix formulas and the row layout's index arithmetic.
#![allow(clippy::needless_range_loop)]

use nalgebra::SVector;

use crate::dims::*;
use crate::qp::{BrakeRow, QpSolution, StageQp};
use crate::riccati::{HessianShift, RowTerms};

/// Which constraint a row is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RowKind {
    /// Input `index` of stage `stage`.
    Input,
    /// State component `index` of stage `stage`.
    State,
    /// Braking row `index` of stage `stage`.
    Brake,
}

/// A row's place in the QP.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct RowRef {
    pub kind: RowKind,
    pub stage: usize,
    pub index: usize,
}

/// Rows per axis in a braking table grouped by axis (towards both limits).
const BRAKE_ROWS_PER_AXIS: usize = 2 * BRAKE_CHORDS;

/// Rows per chunk of the per-row passes (see [`RowLayout::chunks`]): each chunk is one
/// branch-free pass, checked once for a rare event (a changed row). A whole number of states'
/// braking rows, so a chunk of braking rows starts at a state's first one.
pub(crate) const ROW_CHUNK: usize = 256;
const _: () = assert!(ROW_CHUNK.is_multiple_of(NB));

/// The lower bound of every braking row: they are one-sided (c'x ≤ upper).
const BRAKE_LOWER: f64 = f64::NEG_INFINITY;

/// The braking rows every state x_1 … x_N shares, when they share one table (as the QP builder
/// makes them), with each row's axis the one its place in a table grouped by axis names
/// (rows `BRAKE_ROWS_PER_AXIS`·i … of axis i): their coefficients and bounds by column, so
/// evaluating a stage's rows, or writing their bounds, reads 1.5 KiB that stays in the cache
/// instead of its own 2 KiB of rows, and vectorises over each axis's rows.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SharedBrakeRows {
    coef_q: [f64; NB],
    coef_v: [f64; NB],
    upper: [f64; NB],
}

/// Whether two tables of braking rows are the same bits (so anything computed from one is
/// computed from the other), in one branch-free pass that vectorises.
#[inline(always)]
fn same_bits(a: &[BrakeRow; NB], b: &[BrakeRow; NB]) -> bool {
    let mut diff = 0_u64;
    for (x, y) in a.iter().zip(b) {
        diff |= (x.axis ^ y.axis) as u64
            | (x.coef_q.to_bits() ^ y.coef_q.to_bits())
            | (x.coef_v.to_bits() ^ y.coef_v.to_bits())
            | (x.upper.to_bits() ^ y.upper.to_bits());
    }
    diff == 0
}

impl SharedBrakeRows {
    /// The shared table of `qp`'s states 1..=N, if they share one (bit for bit) grouped by
    /// axis.
    fn of(qp: &StageQp) -> Option<Self> {
        let first = &qp.state.get(1)?.brake;
        // An unused row (no coefficient, no bound) is 0 on whichever axis its place names.
        let grouped = first
            .iter()
            .enumerate()
            .all(|(j, r)| r.axis == j / BRAKE_ROWS_PER_AXIS || *r == BrakeRow::INACTIVE);
        if !grouped || qp.state[2..].iter().any(|s| !same_bits(&s.brake, first)) {
            return None;
        }
        Some(Self {
            coef_q: std::array::from_fn(|j| first[j].coef_q),
            coef_v: std::array::from_fn(|j| first[j].coef_v),
            upper: std::array::from_fn(|j| first[j].upper),
        })
    }

    /// The rows' values at a finite x, as [`BrakeRow::eval`] computes each
    /// (coef_q·q_i + coef_v·q̇_i, the same operations in the same order; an unused row's 0 may
    /// differ in its sign).
    #[inline(always)]
    fn eval(&self, x: &StateVector, out: &mut [f64]) {
        const R: usize = BRAKE_ROWS_PER_AXIS;
        for i in 0..N_AXES {
            let (q, v) = (x[i], x[IV + i]);
            let rows = i * R..(i + 1) * R;
            // Every load before the first store, in fixed-size blocks: the compiler cannot
            // tell `out` from the table (both live in the solver), so row by row it would have
            // to keep each store before the next load, one row at a time.
            let cq: [f64; R] = self.coef_q[rows.clone()].try_into().expect("R rows");
            let cv: [f64; R] = self.coef_v[rows.clone()].try_into().expect("R rows");
            let values: [f64; R] = std::array::from_fn(|j| cq[j] * q + cv[j] * v);
            out[rows].copy_from_slice(&values);
        }
    }
}

/// The row layout of a problem with `n` stages (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct RowLayout {
    n: usize,
    /// The braking rows the states share, if they do (found by [`Self::of`]).
    shared_brake: Option<SharedBrakeRows>,
}

impl RowLayout {
    /// The layout of `n` stages, evaluating every state's own braking rows.
    #[cfg(test)]
    pub fn new(n: usize) -> Self {
        Self {
            n,
            shared_brake: None,
        }
    }

    /// The layout of `qp`, which also notes whether its states share one braking table (one
    /// pass over the rows, repaid by the first evaluation that uses it).
    pub fn of(qp: &StageQp) -> Self {
        Self {
            n: qp.stages(),
            shared_brake: SharedBrakeRows::of(qp),
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.n * (NU + NX + NB)
    }

    fn state_start(&self) -> usize {
        self.n * NU
    }

    fn brake_start(&self) -> usize {
        self.n * (NU + NX)
    }

    /// The rows as (start, end) of chunks of at most [`ROW_CHUNK`] rows: the input and state
    /// rows from row 0, then the braking rows from their own start (the last chunk of each
    /// part may be shorter). Rows in order, so passes over the chunks see every row once, in
    /// order.
    #[inline(always)]
    pub fn chunks(&self) -> impl Iterator<Item = (usize, usize)> {
        let (b, m) = (self.brake_start(), self.len());
        let part = |from: usize, to: usize| {
            (from..to)
                .step_by(ROW_CHUNK)
                .map(move |start| (start, (start + ROW_CHUNK).min(to)))
        };
        part(0, b).chain(part(b, m))
    }

    /// Where row `r` is.
    pub fn decode(&self, r: usize) -> RowRef {
        let (s, b) = (self.state_start(), self.brake_start());
        if r < s {
            RowRef {
                kind: RowKind::Input,
                stage: r / NU,
                index: r % NU,
            }
        } else if r < b {
            RowRef {
                kind: RowKind::State,
                stage: 1 + (r - s) / NX,
                index: (r - s) % NX,
            }
        } else {
            RowRef {
                kind: RowKind::Brake,
                stage: 1 + (r - b) / NB,
                index: (r - b) % NB,
            }
        }
    }

    /// The bounds of every row (not checked: see [`check_bounds`]).
    #[inline(always)]
    pub fn bounds(&self, qp: &StageQp, lo: &mut [f64], hi: &mut [f64]) {
        let (s, b) = (self.state_start(), self.brake_start());
        for k in 0..self.n {
            lo[k * NU..(k + 1) * NU].copy_from_slice(qp.u_lo[k].as_slice());
            hi[k * NU..(k + 1) * NU].copy_from_slice(qp.u_hi[k].as_slice());
        }
        for k in 1..=self.n {
            let st = &qp.state[k];
            let o = s + (k - 1) * NX;
            lo[o..o + NX].copy_from_slice(st.lo.as_slice());
            hi[o..o + NX].copy_from_slice(st.hi.as_slice());
            let o = b + (k - 1) * NB;
            lo[o..o + NB].fill(BRAKE_LOWER);
            if let Some(shared) = &self.shared_brake {
                hi[o..o + NB].copy_from_slice(&shared.upper);
                continue;
            }
            for (h, row) in hi[o..o + NB].iter_mut().zip(&st.brake) {
                *h = row.upper;
            }
        }
    }

    /// c'w of every row at (x, u).
    #[inline(always)]
    pub fn eval(&self, qp: &StageQp, x: &[StateVector], u: &[InputVector], out: &mut [f64]) {
        let (s, b) = (self.state_start(), self.brake_start());
        for k in 0..self.n {
            out[k * NU..(k + 1) * NU].copy_from_slice(u[k].as_slice());
        }
        for k in 1..=self.n {
            let xk = &x[k];
            let o = s + (k - 1) * NX;
            out[o..o + NX].copy_from_slice(xk.as_slice());
            let o = b + (k - 1) * NB;
            if let Some(shared) = &self.shared_brake {
                shared.eval(xk, &mut out[o..o + NB]);
                continue;
            }
            for (row, v) in qp.state[k].brake.iter().zip(&mut out[o..o + NB]) {
                *v = row.eval(xk);
            }
        }
    }

    /// c_r'w of row `r` at (x, u).
    #[inline(always)]
    pub fn value(&self, qp: &StageQp, r: usize, x: &[StateVector], u: &[InputVector]) -> f64 {
        let row = self.decode(r);
        match row.kind {
            RowKind::Input => u[row.stage][row.index],
            RowKind::State => x[row.stage][row.index],
            RowKind::Brake => qp.state[row.stage].brake[row.index].eval(&x[row.stage]),
        }
    }

    /// Row `r` as linear terms: its stage k and c_r's parts on x_k and on u_k.
    #[inline(always)]
    pub fn row_terms(&self, qp: &StageQp, r: usize) -> RowTerms {
        let row = self.decode(r);
        let (mut x, mut u) = (StateVector::zeros(), InputVector::zeros());
        match row.kind {
            RowKind::Input => u[row.index] = 1.0,
            RowKind::State => x[row.index] = 1.0,
            RowKind::Brake => {
                let b = &qp.state[row.stage].brake[row.index];
                x[b.axis] += b.coef_q;
                x[IV + b.axis] += b.coef_v;
            }
        }
        RowTerms {
            stage: row.stage,
            lin_x: x,
            lin_u: u,
        }
    }

    /// The multipliers of `sol` in row order (non-finite entries as they are: see
    /// [`AlmSolver`](crate::alm_solver::AlmSolver)'s row set-up, which zeroes them).
    #[inline(always)]
    pub fn gather_duals(&self, sol: &QpSolution, out: &mut [f64]) {
        let (s, b) = (self.state_start(), self.brake_start());
        for k in 0..self.n {
            out[k * NU..(k + 1) * NU].copy_from_slice(sol.dual_u[k].as_slice());
        }
        for k in 1..=self.n {
            let o = s + (k - 1) * NX;
            out[o..o + NX].copy_from_slice(sol.dual_x[k].as_slice());
            let o = b + (k - 1) * NB;
            out[o..o + NB].copy_from_slice(sol.dual_brake[k].as_slice());
        }
    }

    /// The multipliers in row order back into `sol` (entry 0 of the state duals is zero).
    #[inline(always)]
    pub fn scatter_duals(&self, lambda: &[f64], sol: &mut QpSolution) {
        let (s, b) = (self.state_start(), self.brake_start());
        for k in 0..self.n {
            sol.dual_u[k] = InputVector::from_column_slice(&lambda[k * NU..(k + 1) * NU]);
        }
        sol.dual_x[0] = StateVector::zeros();
        sol.dual_brake[0] = SVector::zeros();
        for k in 1..=self.n {
            let o = s + (k - 1) * NX;
            sol.dual_x[k] = StateVector::from_column_slice(&lambda[o..o + NX]);
            let o = b + (k - 1) * NB;
            sol.dual_brake[k] = SVector::from_column_slice(&lambda[o..o + NB]);
        }
    }

    /// The per-row Hessian shifts `per_row` (μ_r of an active row, 0 elsewhere) into `shift`.
    #[inline(always)]
    pub fn scatter_shift(&self, per_row: &[f64], shift: &mut HessianShift) {
        let (s, b) = (self.state_start(), self.brake_start());
        let pick = |r: usize| per_row[r];
        for k in 0..self.n {
            shift.u_diag[k] = InputVector::from_fn(|i, _| pick(k * NU + i));
        }
        shift.x_diag[0] = StateVector::zeros();
        shift.brake_weight[0] = SVector::zeros();
        for k in 1..=self.n {
            let o = s + (k - 1) * NX;
            shift.x_diag[k] = StateVector::from_fn(|i, _| pick(o + i));
            let o = b + (k - 1) * NB;
            shift.brake_weight[k] = SVector::from_fn(|i, _| pick(o + i));
        }
    }

    /// Linear terms Σ_active (λ_r − μ_r·bound_r)·c_r (the bound on the side the row is out of).
    #[inline(always)]
    pub fn scatter_linear(
        &self,
        qp: &StageQp,
        rows: RowArrays<'_>,
        lin_x: &mut [StateVector],
        lin_u: &mut [InputVector],
    ) {
        let (s, b) = (self.state_start(), self.brake_start());
        // A select, not a branch (the per-stage loops vectorise); an inactive row's bounds may
        // be infinite, so its term is chosen away, never multiplied by zero.
        let coef = |r: usize| {
            let a = rows.active[r];
            let bound = if a > 0 { rows.hi[r] } else { rows.lo[r] };
            let c = rows.lambda[r] - rows.mu[r] * bound;
            if a != 0 {
                c
            } else {
                0.0
            }
        };
        lin_x[0] = StateVector::zeros();
        for k in 0..self.n {
            lin_u[k] = InputVector::from_fn(|i, _| coef(k * NU + i));
        }
        for k in 1..=self.n {
            let o = s + (k - 1) * NX;
            let mut lx = StateVector::from_fn(|i, _| coef(o + i));
            let o = b + (k - 1) * NB;
            // Most states have no active braking row: one vectorised test skips them.
            if rows.active[o..o + NB].iter().fold(0, |any, &a| any | a) == 0 {
                lin_x[k] = lx;
                continue;
            }
            for (j, row) in qp.state[k].brake.iter().enumerate() {
                if rows.active[o + j] != 0 {
                    let c = coef(o + j);
                    lx[row.axis] += c * row.coef_q;
                    lx[IV + row.axis] += c * row.coef_v;
                }
            }
            lin_x[k] = lx;
        }
    }
}

/// The bounds of every row (`lo`, `hi`, as [`RowLayout::bounds`] writes them) and, when the
/// states share one braking table, those of a chunk of braking rows once: the table's bounds
/// repeated over [`ROW_CHUNK`] rows. A pass over a chunk of braking rows then reads its bounds
/// from those 4 KiB, which stay in the cache, instead of 4 KiB of its own (braking rows are
/// two thirds of all rows, and the passes are bound by the data they read).
#[derive(Clone, Debug, Default)]
pub(crate) struct RowBounds {
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
    brake_start: usize,
    /// The shared table's upper bounds repeated over a chunk, if the states share one.
    shared_hi: Option<[f64; ROW_CHUNK]>,
}

/// The lower bounds of a chunk of braking rows.
const BRAKE_LOWER_CHUNK: [f64; ROW_CHUNK] = [BRAKE_LOWER; ROW_CHUNK];

impl RowBounds {
    /// The bounds of `qp`'s rows in `layout` (not checked: see [`check_bounds`]).
    #[inline(always)]
    pub fn set(&mut self, layout: &RowLayout, qp: &StageQp) {
        let m = layout.len();
        self.lo.resize(m, 0.0);
        self.hi.resize(m, 0.0);
        layout.bounds(qp, &mut self.lo, &mut self.hi);
        self.brake_start = layout.brake_start();
        self.shared_hi = layout
            .shared_brake
            .as_ref()
            .map(|table| std::array::from_fn(|j| table.upper[j % NB]));
    }

    /// The bounds of rows `start..end`, a chunk of [`RowLayout::chunks`] of the layout they
    /// were set for: the same values as `lo[start..end]` and `hi[start..end]`, bit for bit.
    #[inline(always)]
    pub fn chunk(&self, start: usize, end: usize) -> (&[f64], &[f64]) {
        if let Some(shared_hi) = &self.shared_hi {
            if start >= self.brake_start {
                debug_assert!((start - self.brake_start).is_multiple_of(NB));
                let len = end - start;
                return (&BRAKE_LOWER_CHUNK[..len], &shared_hi[..len]);
            }
        }
        (&self.lo[start..end], &self.hi[start..end])
    }

    /// Whether every bound pair is ordered (`lo ≤ hi`; false for an inverted or NaN pair: an
    /// empty box), and whether the bounds equal those `seen` (as [`check_bounds`] on every
    /// row finds). Where both come from a shared braking table, its rows are compared as the
    /// table: two thirds of the rows, and the comparison reads only the rest.
    #[inline(always)]
    pub fn check(&self, seen: &BoundsSeen) -> (bool, bool) {
        let same_rows = seen.lo.len() == self.lo.len();
        match (&self.shared_hi, &seen.shared_hi) {
            (Some(now), Some(was)) if same_rows => {
                let b = self.brake_start;
                let (lo, hi) = (&self.lo[..b], &self.hi[..b]);
                let (ordered, same) = check_bounds(lo, hi, &seen.lo[..b], &seen.hi[..b]);
                // The table's rows as one state's: lower bounds BRAKE_LOWER, uppers the table's.
                let lower = &BRAKE_LOWER_CHUNK[..NB];
                let (table_ordered, table_same) = check_bounds(lower, &now[..NB], lower, was);
                (ordered & table_ordered, same & table_same)
            }
            _ => check_bounds(&self.lo, &self.hi, &seen.lo, &seen.hi),
        }
    }
}

/// The bounds something was computed from (the ALM's initial penalties): every row's, and
/// the shared braking table's upper bounds when the rows came from one.
#[derive(Clone, Debug, Default)]
pub(crate) struct BoundsSeen {
    lo: Vec<f64>,
    hi: Vec<f64>,
    shared_hi: Option<[f64; NB]>,
}

impl BoundsSeen {
    /// Records `bounds` as seen.
    pub fn record(&mut self, bounds: &RowBounds) {
        self.lo.clone_from(&bounds.lo);
        self.hi.clone_from(&bounds.hi);
        self.shared_hi = bounds
            .shared_hi
            .map(|chunk| std::array::from_fn(|j| chunk[j]));
    }
}

/// Whether every bound pair is ordered (`lo ≤ hi`; false for an inverted or NaN pair: an empty
/// box), and whether the bounds equal `(was_lo, was_hi)`, in one branch-free pass.
#[inline(always)]
pub(crate) fn check_bounds(lo: &[f64], hi: &[f64], was_lo: &[f64], was_hi: &[f64]) -> (bool, bool) {
    let same_len = was_lo.len() == lo.len() && was_hi.len() == hi.len();
    let (mut ordered, mut same) = (true, same_len);
    if same_len {
        for ((&l, &h), (&wl, &wh)) in lo.iter().zip(hi).zip(was_lo.iter().zip(was_hi)) {
            // `!(lo <= hi)` also rejects NaN bounds.
            ordered &= l <= h;
            same &= (l == wl) & (h == wh);
        }
    } else {
        for (&l, &h) in lo.iter().zip(hi) {
            ordered &= l <= h;
        }
    }
    (ordered, same)
}

/// The per-row arrays that [`RowLayout::scatter_linear`] reads.
#[derive(Clone, Copy)]
pub(crate) struct RowArrays<'a> {
    pub active: &'a [i8],
    pub lambda: &'a [f64],
    pub mu: &'a [f64],
    pub lo: &'a [f64],
    pub hi: &'a [f64],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decode_inverts_the_layout() {
        // Independent check: walk the layout in its documented order.
        let n = 3;
        let layout = RowLayout::new(n);
        let mut r = 0;
        for k in 0..n {
            for i in 0..NU {
                let row = layout.decode(r);
                assert_eq!((row.kind, row.stage, row.index), (RowKind::Input, k, i));
                r += 1;
            }
        }
        for k in 1..=n {
            for i in 0..NX {
                let row = layout.decode(r);
                assert_eq!((row.kind, row.stage, row.index), (RowKind::State, k, i));
                r += 1;
            }
        }
        for k in 1..=n {
            for i in 0..NB {
                let row = layout.decode(r);
                assert_eq!((row.kind, row.stage, row.index), (RowKind::Brake, k, i));
                r += 1;
            }
        }
        assert_eq!(r, layout.len());
    }

    /// A QP of `n` stages whose states all carry the QP builder's braking rows (one table
    /// grouped by axis), otherwise zero.
    fn builder_table_qp(n: usize) -> StageQp {
        let config = crate::config::MpcConfig::default();
        let builder = crate::qp_builder::QpBuilder::new(&config);
        let mut qp = StageQp::zeros(n);
        for s in qp.state.iter_mut() {
            s.brake = *builder.brake_rows();
        }
        qp
    }

    #[test]
    fn the_bounds_check_by_table_finds_what_the_check_of_every_row_finds() {
        let n = 5;
        let mut base = builder_table_qp(n);
        for (k, s) in base.state.iter_mut().enumerate() {
            s.lo = StateVector::repeat(-1.0 - k as f64);
            s.hi = StateVector::repeat(2.0);
        }
        let bounds_of = |qp: &StageQp| {
            let mut b = RowBounds::default();
            b.set(&RowLayout::of(qp), qp);
            b
        };
        let mut seen = BoundsSeen::default();
        seen.record(&bounds_of(&base));
        assert!(seen.shared_hi.is_some());
        // Variants: the same; a table bound changed in every state (still shared); a state
        // bound changed; a NaN table bound (an empty box); one state's own table (not shared).
        let mut variants = vec![base.clone()];
        let used = (0..NB)
            .find(|&j| base.state[1].brake[j].upper.is_finite())
            .unwrap();
        let mut table = base.clone();
        for s in table.state.iter_mut() {
            s.brake[used].upper += 0.5;
        }
        variants.push(table.clone());
        let mut state = base.clone();
        state.state[3].hi[4] = 1.5;
        variants.push(state);
        let mut nan = base.clone();
        for s in nan.state.iter_mut() {
            s.brake[used].upper = f64::NAN;
        }
        variants.push(nan);
        let mut own = base.clone();
        own.state[2].brake[used].upper += 0.25;
        variants.push(own);
        let mut found = Vec::new();
        for qp in &variants {
            let b = bounds_of(qp);
            let full = check_bounds(&b.lo, &b.hi, &seen.lo, &seen.hi);
            assert_eq!(b.check(&seen), full);
            found.push(full);
        }
        let expected = [(true, true), (true, false), (true, false), (false, false)];
        assert_eq!(&found[..4], &expected);
        assert_eq!(found[4], (true, false));
        // Seen without a table, then checked with one: every row is compared.
        let mut seen_own = BoundsSeen::default();
        seen_own.record(&bounds_of(&variants[4]));
        assert!(seen_own.shared_hi.is_none());
        let b = bounds_of(&table);
        let full = check_bounds(&b.lo, &b.hi, &seen_own.lo, &seen_own.hi);
        assert_eq!(b.check(&seen_own), full);
        assert_eq!(full, (true, false));
    }

    #[test]
    fn a_shared_braking_table_evaluates_and_bounds_as_every_states_own_rows_do() {
        let n = 6;
        let mut qp = builder_table_qp(n);
        let shared = RowLayout::of(&qp);
        assert!(shared.shared_brake.is_some());
        let mut sol = QpSolution::zeros(n);
        for (k, x) in sol.x.iter_mut().enumerate() {
            *x = StateVector::from_fn(|i, _| ((k * 37 + i * 11) % 17) as f64 * 0.173 - 1.3);
        }
        let (mut fast, mut own) = (vec![0.0; shared.len()], vec![0.0; shared.len()]);
        shared.eval(&qp, &sol.x, &sol.u, &mut fast);
        RowLayout::new(n).eval(&qp, &sol.x, &sol.u, &mut own);
        // Bit for bit where a row is used (the same products and sums), and 0 where not.
        let brake_start = n * (NU + NX);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&fast[..brake_start]), bits(&own[..brake_start]));
        for (j, (a, b)) in fast[brake_start..]
            .iter()
            .zip(&own[brake_start..])
            .enumerate()
        {
            if qp.state[1].brake[j % NB].upper.is_finite() {
                assert_eq!(a.to_bits(), b.to_bits(), "braking row {j}");
            } else {
                assert!(*a == 0.0 && *b == 0.0, "unused braking row {j}");
            }
        }
        assert!(own[brake_start..].iter().any(|v| *v != 0.0));
        // The bounds from the table are every state's own, bit for bit.
        let bounds = |layout: &RowLayout| {
            let (mut lo, mut hi) = (vec![0.0; layout.len()], vec![0.0; layout.len()]);
            layout.bounds(&qp, &mut lo, &mut hi);
            (bits(&lo), bits(&hi))
        };
        let (from_table, own_bounds) = (bounds(&shared), bounds(&RowLayout::new(n)));
        assert_eq!(from_table, own_bounds);
        assert!(own_bounds.1[brake_start..]
            .iter()
            .any(|h| f64::from_bits(*h).is_finite()));
        // Per chunk as well, from the repeated table.
        let mut row_bounds = RowBounds::default();
        row_bounds.set(&shared, &qp);
        let mut seen = 0;
        for (start, end) in shared.chunks() {
            assert_eq!(start, seen, "chunks in order, none skipped");
            let (lo, hi) = row_bounds.chunk(start, end);
            assert_eq!(bits(lo), own_bounds.0[start..end]);
            assert_eq!(bits(hi), own_bounds.1[start..end]);
            seen = end;
        }
        assert_eq!(seen, shared.len());
        // One state with rows of its own: no shared table.
        qp.state[3].brake[5].upper += 1.0;
        assert!(RowLayout::of(&qp).shared_brake.is_none());
        // Nor with a coefficient one ulp off.
        qp.state[3].brake = qp.state[1].brake;
        assert!(RowLayout::of(&qp).shared_brake.is_some());
        let c = &mut qp.state[n].brake[NB - 1].coef_v;
        *c = f64::from_bits(c.to_bits() ^ 1);
        assert!(RowLayout::of(&qp).shared_brake.is_none());
    }

    #[test]
    fn eval_matches_value_and_duals_round_trip() {
        let n = 2;
        let layout = RowLayout::new(n);
        let mut qp = StageQp::zeros(n);
        qp.state[2].brake[3] = BrakeRow {
            axis: 1,
            coef_q: 0.6,
            coef_v: 0.8,
            upper: 1.0,
        };
        let mut sol = QpSolution::zeros(n);
        for (k, x) in sol.x.iter_mut().enumerate() {
            *x = StateVector::from_fn(|i, _| (k * 100 + i) as f64);
        }
        for (k, u) in sol.u.iter_mut().enumerate() {
            *u = InputVector::from_fn(|i, _| -((k * 10 + i) as f64));
        }
        let mut out = vec![0.0; layout.len()];
        layout.eval(&qp, &sol.x, &sol.u, &mut out);
        for (r, v) in out.iter().enumerate() {
            assert_eq!(*v, layout.value(&qp, r, &sol.x, &sol.u), "row {r}");
        }
        // The braking row: 0.6·q_1 + 0.8·q̇_1 of x_2 = 0.6·201 + 0.8·209.
        let r = n * (NU + NX) + NB + 3;
        assert!((out[r] - (0.6 * 201.0 + 0.8 * 209.0)).abs() < 1e-12);
        let lambda: Vec<f64> = (0..layout.len()).map(|r| r as f64 * 0.5).collect();
        layout.scatter_duals(&lambda, &mut sol);
        let mut back = vec![0.0; layout.len()];
        layout.gather_duals(&sol, &mut back);
        assert_eq!(back, lambda);
    }
}
