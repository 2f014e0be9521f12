//! Fixed-size kernels of one stage of the Riccati factorisation ([`crate::riccati`]), written
//! once over four-lane f64 vectors ([`Lanes`]): AVX2/FMA registers ([`Avx2`]) or plain arrays
//! for the baseline target ([`Portable`], separate multiply and add).
//!
//! State columns are padded from NX = 22 to [`NP`] = 24 rows (rows NX.. are zero and stay
//! zero: every kernel only combines padded columns linearly), so each one is [`NV`] = 6 whole
//! vectors. Each kernel computes two output columns at a time with their 12 partial vectors
//! held in registers while it streams the shared input columns once, so the inner loops are
//! loads and FMAs with no stores. Dynamics structure as in [`crate::riccati`]: A = T + the OM
//! rows a_om (T: q⁺ = q + dt q̇, q̇⁺ = q̇), B = [h I; dt I; b_om] with h = dt²/2.

// Index loops mirror the matrix formulas; the lane loops have constant bounds and unroll.
#![allow(clippy::needless_range_loop)]

use nalgebra::SMatrix;

use crate::dims::*;

/// Rows of a padded state column (NX rounded up to whole vectors).
pub(crate) const NP: usize = 24;
/// Vectors per padded state column.
pub(crate) const NV: usize = NP / 4;
/// Vectors per input column (NU = 8).
const NUV: usize = NU / 4;

const _: () = assert!(
    NP >= NX
        && NP.is_multiple_of(4)
        && NU.is_multiple_of(4)
        && IV.is_multiple_of(4)
        && IO.is_multiple_of(4)
);

/// `C` column-major columns of [`NP`] rows, 32-byte aligned (every column is, 192 bytes each).
#[derive(Clone, Copy)]
#[repr(C, align(32))]
pub(crate) struct Cols<const C: usize>(pub [[f64; NP]; C]);

impl<const C: usize> Cols<C> {
    pub const ZERO: Self = Self([[0.0; NP]; C]);
}

/// `C` aligned columns of NU rows.
#[derive(Clone, Copy)]
#[repr(C, align(32))]
pub(crate) struct InputCols<const C: usize>(pub [[f64; NU]; C]);

impl<const C: usize> InputCols<C> {
    pub const ZERO: Self = Self([[0.0; NU]; C]);
}

/// Four f64 lanes. All functions are `unsafe`: pointers must be valid for the lanes they touch
/// (`load`/`store`: four, 32-byte aligned; `loadu`/`storeu`: four; `load2`/`store2`: two),
/// and [`Avx2`]'s need a CPU with AVX2 and FMA.
pub(crate) trait Lanes: Copy {
    unsafe fn zero() -> Self;
    unsafe fn splat(a: f64) -> Self;
    unsafe fn load(p: *const f64) -> Self;
    unsafe fn loadu(p: *const f64) -> Self;
    /// Lanes 0 and 1 from `p`, lanes 2 and 3 zero.
    unsafe fn load2(p: *const f64) -> Self;
    unsafe fn store(self, p: *mut f64);
    unsafe fn storeu(self, p: *mut f64);
    /// Lanes 0 and 1 to `p`.
    unsafe fn store2(self, p: *mut f64);
    unsafe fn add(self, b: Self) -> Self;
    unsafe fn mul(self, b: Self) -> Self;
    /// self·b + c.
    unsafe fn mul_add(self, b: Self, c: Self) -> Self;
    /// c − self·b.
    unsafe fn neg_mul_add(self, b: Self, c: Self) -> Self;
    /// The 4×4 transpose of the rows `r` (lane j of result i is lane i of `r[j]`).
    unsafe fn transpose(r: [Self; 4]) -> [Self; 4];
}

/// Baseline-target lanes: four f64 with separate multiply and add.
#[derive(Clone, Copy)]
pub(crate) struct Portable([f64; 4]);

impl Lanes for Portable {
    #[inline(always)]
    unsafe fn zero() -> Self {
        Self([0.0; 4])
    }
    #[inline(always)]
    unsafe fn splat(a: f64) -> Self {
        Self([a; 4])
    }
    #[inline(always)]
    unsafe fn load(p: *const f64) -> Self {
        Self(unsafe { *(p as *const [f64; 4]) })
    }
    #[inline(always)]
    unsafe fn loadu(p: *const f64) -> Self {
        Self(unsafe { (p as *const [f64; 4]).read_unaligned() })
    }
    #[inline(always)]
    unsafe fn load2(p: *const f64) -> Self {
        unsafe { Self([*p, *p.add(1), 0.0, 0.0]) }
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        unsafe { *(p as *mut [f64; 4]) = self.0 }
    }
    #[inline(always)]
    unsafe fn storeu(self, p: *mut f64) {
        unsafe { (p as *mut [f64; 4]).write_unaligned(self.0) }
    }
    #[inline(always)]
    unsafe fn store2(self, p: *mut f64) {
        unsafe {
            *p = self.0[0];
            *p.add(1) = self.0[1];
        }
    }
    #[inline(always)]
    unsafe fn add(self, b: Self) -> Self {
        Self(std::array::from_fn(|i| self.0[i] + b.0[i]))
    }
    #[inline(always)]
    unsafe fn mul(self, b: Self) -> Self {
        Self(std::array::from_fn(|i| self.0[i] * b.0[i]))
    }
    #[inline(always)]
    unsafe fn mul_add(self, b: Self, c: Self) -> Self {
        Self(std::array::from_fn(|i| self.0[i] * b.0[i] + c.0[i]))
    }
    #[inline(always)]
    unsafe fn neg_mul_add(self, b: Self, c: Self) -> Self {
        Self(std::array::from_fn(|i| c.0[i] - self.0[i] * b.0[i]))
    }
    #[inline(always)]
    unsafe fn transpose(r: [Self; 4]) -> [Self; 4] {
        std::array::from_fn(|i| Self(std::array::from_fn(|j| r[j].0[i])))
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::Avx2;

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::Lanes;
    use std::arch::x86_64::*;

    /// AVX2/FMA lanes: one ymm register.
    #[derive(Clone, Copy)]
    pub(crate) struct Avx2(__m256d);

    impl Lanes for Avx2 {
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn zero() -> Self {
            Self(_mm256_setzero_pd())
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn splat(a: f64) -> Self {
            Self(_mm256_set1_pd(a))
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn load(p: *const f64) -> Self {
            Self(unsafe { _mm256_load_pd(p) })
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn loadu(p: *const f64) -> Self {
            Self(unsafe { _mm256_loadu_pd(p) })
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn load2(p: *const f64) -> Self {
            Self(_mm256_zextpd128_pd256(unsafe { _mm_loadu_pd(p) }))
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn store(self, p: *mut f64) {
            unsafe { _mm256_store_pd(p, self.0) }
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn storeu(self, p: *mut f64) {
            unsafe { _mm256_storeu_pd(p, self.0) }
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn store2(self, p: *mut f64) {
            unsafe { _mm_storeu_pd(p, _mm256_castpd256_pd128(self.0)) }
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn add(self, b: Self) -> Self {
            Self(_mm256_add_pd(self.0, b.0))
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn mul(self, b: Self) -> Self {
            Self(_mm256_mul_pd(self.0, b.0))
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn mul_add(self, b: Self, c: Self) -> Self {
            Self(_mm256_fmadd_pd(self.0, b.0, c.0))
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn neg_mul_add(self, b: Self, c: Self) -> Self {
            Self(_mm256_fnmadd_pd(self.0, b.0, c.0))
        }
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn transpose(r: [Self; 4]) -> [Self; 4] {
            let t0 = _mm256_unpacklo_pd(r[0].0, r[1].0);
            let t1 = _mm256_unpackhi_pd(r[0].0, r[1].0);
            let t2 = _mm256_unpacklo_pd(r[2].0, r[3].0);
            let t3 = _mm256_unpackhi_pd(r[2].0, r[3].0);
            [
                Self(_mm256_permute2f128_pd::<0x20>(t0, t2)),
                Self(_mm256_permute2f128_pd::<0x20>(t1, t3)),
                Self(_mm256_permute2f128_pd::<0x31>(t0, t2)),
                Self(_mm256_permute2f128_pd::<0x31>(t1, t3)),
            ]
        }
    }
}

/// Pointer to vector `v` (rows 4v..4v+4) of a column.
#[inline(always)]
fn at(col: &[f64; NP], v: usize) -> *const f64 {
    col[4 * v..].as_ptr()
}

#[inline(always)]
fn at_mut(col: &mut [f64; NP], v: usize) -> *mut f64 {
    col[4 * v..].as_mut_ptr()
}

/// Vector `v` of a 22-row column of an nalgebra matrix (`col`: its first entry), the rows past
/// NX zero.
#[inline(always)]
unsafe fn load_state<V: Lanes>(col: *const f64, v: usize) -> V {
    unsafe {
        if 4 * v + 4 <= NX {
            V::loadu(col.add(4 * v))
        } else {
            V::load2(col.add(4 * v))
        }
    }
}

/// Stores vector `v` of a padded column into a 22-row nalgebra column (rows past NX dropped).
#[inline(always)]
unsafe fn store_state<V: Lanes>(x: V, col: *mut f64, v: usize) {
    unsafe {
        if 4 * v + 4 <= NX {
            x.storeu(col.add(4 * v))
        } else {
            x.store2(col.add(4 * v))
        }
    }
}

/// The OM rows of A as padded columns (`out[l]` = a_om[l, :]') and of B (`bt[l]` = b_om[l, :]'),
/// by 4×4 register transposes of four columns at a time (rows 0..4, then rows 4..6).
#[inline(always)]
pub(crate) unsafe fn transpose_om<V: Lanes>(
    a_om: &SMatrix<f64, N_OM, NX>,
    b_om: &SMatrix<f64, N_OM, NU>,
    at: &mut Cols<N_OM>,
    bt: &mut InputCols<N_OM>,
) {
    const { assert!(N_OM == 6) };
    unsafe {
        let a = a_om.as_slice().as_ptr();
        for jb in 0..NV {
            // Columns 4jb.. of a_om (the last block has NX − 4jb < 4; its padding lanes stay 0).
            let cols = (NX - 4 * jb).min(4);
            let top: [V; 4] = std::array::from_fn(|t| {
                if t < cols {
                    V::loadu(a.add((4 * jb + t) * N_OM))
                } else {
                    V::zero()
                }
            });
            let bottom: [V; 4] = std::array::from_fn(|t| {
                if t < cols {
                    V::load2(a.add((4 * jb + t) * N_OM + 4))
                } else {
                    V::zero()
                }
            });
            let top = V::transpose(top);
            let bottom = V::transpose(bottom);
            for l in 0..4 {
                top[l].store(at_mut(&mut at.0[l], jb));
            }
            for l in 0..2 {
                bottom[l].store(at_mut(&mut at.0[4 + l], jb));
            }
        }
        let b = b_om.as_slice().as_ptr();
        for ib in 0..NUV {
            let top: [V; 4] = std::array::from_fn(|t| V::loadu(b.add((4 * ib + t) * N_OM)));
            let bottom: [V; 4] = std::array::from_fn(|t| V::load2(b.add((4 * ib + t) * N_OM + 4)));
            let top = V::transpose(top);
            let bottom = V::transpose(bottom);
            for l in 0..4 {
                top[l].store(bt.0[l][4 * ib..].as_mut_ptr());
            }
            for l in 0..2 {
                bottom[l].store(bt.0[4 + l][4 * ib..].as_mut_ptr());
            }
        }
    }
}

/// Columns per call of the column kernels: one column's six partial vectors stay in
/// registers with room to spare (two columns' twelve made the compiler spill).
const W: usize = 1;

/// The `W` columns j.. of F = P A (`KIND`: 0 for position columns, T[:, j] = e_j; 1 for
/// velocity columns, T[:, j] = e_j + dt e_{j−IV}; 2 for OM columns, no T part).
#[inline(always)]
unsafe fn pa_cols<V: Lanes, const KIND: u8>(
    p: &Cols<NX>,
    a_om: &SMatrix<f64, N_OM, NX>,
    dt: V,
    j: usize,
    f: &mut Cols<NX>,
) {
    unsafe {
        let mut x = [[V::zero(); NV]; W];
        for w in 0..W {
            for v in 0..NV {
                match KIND {
                    0 => x[w][v] = V::load(at(&p.0[j + w], v)),
                    1 => {
                        let pv = V::load(at(&p.0[j + w], v));
                        x[w][v] = dt.mul_add(V::load(at(&p.0[j + w - IV], v)), pv);
                    }
                    _ => {}
                }
            }
        }
        let a = &a_om.data.0;
        for l in 0..N_OM {
            let s: [V; W] = std::array::from_fn(|w| V::splat(a[j + w][l]));
            let col = &p.0[IO + l];
            for v in 0..NV {
                let pv = V::load(at(col, v));
                for w in 0..W {
                    x[w][v] = s[w].mul_add(pv, x[w][v]);
                }
            }
        }
        for w in 0..W {
            for v in 0..NV {
                x[w][v].store(at_mut(&mut f.0[j + w], v));
            }
        }
    }
}

/// Column pairs of F = P A, the work units of [`pa_unit`].
pub(crate) const PA_UNITS: usize = NX / 2;

/// Columns 2u, 2u + 1 of F = P A (P: the full symmetric P_{k+1}), u < [`PA_UNITS`].
#[inline(always)]
pub(crate) unsafe fn pa_unit<V: Lanes>(
    p: &Cols<NX>,
    a_om: &SMatrix<f64, N_OM, NX>,
    dt: f64,
    u: usize,
    f: &mut Cols<NX>,
) {
    unsafe {
        let dt = V::splat(dt);
        for j in (2 * u..2 * u + 2).step_by(W) {
            if j < IV {
                pa_cols::<V, 0>(p, a_om, dt, j, f);
            } else if j < IO {
                pa_cols::<V, 1>(p, a_om, dt, j, f);
            } else {
                pa_cols::<V, 2>(p, a_om, dt, j, f);
            }
        }
    }
}

/// G = P B: column i is h P[:, i] + dt P[:, IV + i] + Σ_l b_om[l, i] P[:, IO + l].
#[inline(always)]
pub(crate) unsafe fn pb<V: Lanes>(
    p: &Cols<NX>,
    b_om: &SMatrix<f64, N_OM, NU>,
    dt: f64,
    g: &mut Cols<NU>,
) {
    unsafe {
        let (h, dt) = (V::splat(0.5 * dt * dt), V::splat(dt));
        let b = &b_om.data.0;
        for i in (0..NU).step_by(W) {
            let mut x = [[V::zero(); NV]; W];
            for w in 0..W {
                for v in 0..NV {
                    x[w][v] = h.mul(V::load(at(&p.0[i + w], v)));
                    x[w][v] = dt.mul_add(V::load(at(&p.0[IV + i + w], v)), x[w][v]);
                }
            }
            for l in 0..N_OM {
                let s: [V; W] = std::array::from_fn(|w| V::splat(b[i + w][l]));
                let col = &p.0[IO + l];
                for v in 0..NV {
                    let pv = V::load(at(col, v));
                    for w in 0..W {
                        x[w][v] = s[w].mul_add(pv, x[w][v]);
                    }
                }
            }
            for w in 0..W {
                for v in 0..NV {
                    x[w][v].store(at_mut(&mut g.0[i + w], v));
                }
            }
        }
    }
}

/// H_uu = R + B'G, not yet symmetrised (column i: R[:, i] + h G[0..NU, i] + dt G[IV.., i] +
/// Σ_l G[IO + l, i] b_om[l, :]').
#[inline(always)]
pub(crate) unsafe fn huu<V: Lanes>(
    g: &Cols<NU>,
    r: &SMatrix<f64, NU, NU>,
    bt: &InputCols<N_OM>,
    dt: f64,
) -> [[f64; NU]; NU] {
    unsafe {
        let (h, dt) = (V::splat(0.5 * dt * dt), V::splat(dt));
        let mut out = [[0.0; NU]; NU];
        for i in 0..NU {
            let gi = &g.0[i];
            let mut x = [V::zero(); NUV];
            for v in 0..NUV {
                x[v] = V::loadu(r.data.0[i][4 * v..].as_ptr());
                x[v] = h.mul_add(V::load(at(gi, v)), x[v]);
                x[v] = dt.mul_add(V::load(at(gi, IV / 4 + v)), x[v]);
            }
            for l in 0..N_OM {
                let s = V::splat(gi[IO + l]);
                for v in 0..NUV {
                    x[v] = s.mul_add(V::load(bt.0[l][4 * v..].as_ptr()), x[v]);
                }
            }
            for v in 0..NUV {
                x[v].storeu(out[i][4 * v..].as_mut_ptr());
            }
        }
        out
    }
}

/// Adds T'w (rows 0..IV: w[r]; rows IV..IO: w[r] + dt w[r − IV]) to vector `v` of a column.
#[inline(always)]
unsafe fn add_tt<V: Lanes>(x: V, w: &[f64; NP], v: usize, dt: V) -> V {
    unsafe {
        if 4 * v < IV {
            x.add(V::load(at(w, v)))
        } else if 4 * v < IO {
            dt.mul_add(V::load(at(w, v - IV / 4)), x.add(V::load(at(w, v))))
        } else {
            x
        }
    }
}

/// Column pairs of H_ux', the work units of [`hux_t_unit`].
pub(crate) const HUX_UNITS: usize = NU / 2;

/// Columns 2u, 2u + 1 (u < [`HUX_UNITS`]) of H_ux' = S + A'G, as the padded columns `hut[i]`
/// (= row i of H_ux): column i is S[:, i] + T'G[:, i] + Σ_l G[IO + l, i] a_om[l, :]'.
#[inline(always)]
pub(crate) unsafe fn hux_t_unit<V: Lanes>(
    g: &Cols<NU>,
    s: &SMatrix<f64, NX, NU>,
    at_om: &Cols<N_OM>,
    dt: f64,
    u: usize,
    hut: &mut Cols<NU>,
) {
    unsafe {
        let dt = V::splat(dt);
        for i in (2 * u..2 * u + 2).step_by(W) {
            let mut x = [[V::zero(); NV]; W];
            for w in 0..W {
                for v in 0..NV {
                    x[w][v] = add_tt(load_state(s.data.0[i + w].as_ptr(), v), &g.0[i + w], v, dt);
                }
            }
            for l in 0..N_OM {
                let c: [V; W] = std::array::from_fn(|w| V::splat(g.0[i + w][IO + l]));
                let col = &at_om.0[l];
                for v in 0..NV {
                    let av = V::load(at(col, v));
                    for w in 0..W {
                        x[w][v] = c[w].mul_add(av, x[w][v]);
                    }
                }
            }
            for w in 0..W {
                for v in 0..NV {
                    x[w][v].store(at_mut(&mut hut.0[i + w], v));
                }
            }
        }
    }
}

/// The NU×NU identity as rows (the right-hand sides of [`inverse_factor_row`]).
const IDENTITY: InputCols<NU> = {
    let mut e = InputCols::<NU>::ZERO;
    let mut i = 0;
    while i < NU {
        e.0[i][i] = 1.0;
        i += 1;
    }
    e
};

/// Row i of X = L⁻¹ for H_uu = L L' (`l[c][r]` = L_rc, `inv_diag[i]` = 1/L_ii), lower
/// triangular, as rows (`x.0[i][j]` = X_ij): (e_i − Σ_{k<i} L_ik X_k)/L_ii. Needs rows 0..i of
/// X and columns 0..=i of L.
#[inline(always)]
pub(crate) unsafe fn inverse_factor_row<V: Lanes>(
    l: &[[f64; NU]; NU],
    inv_diag: &[f64; NU],
    i: usize,
    x: &mut InputCols<NU>,
) {
    unsafe {
        let mut a = [V::zero(); NUV];
        for v in 0..NUV {
            a[v] = V::load(IDENTITY.0[i][4 * v..].as_ptr());
        }
        for k in 0..i {
            let s = V::splat(l[k][i]);
            for v in 0..NUV {
                a[v] = s.neg_mul_add(V::load(x.0[k][4 * v..].as_ptr()), a[v]);
            }
        }
        let inv = V::splat(inv_diag[i]);
        for v in 0..NUV {
            a[v].mul(inv).store(x.0[i][4 * v..].as_mut_ptr());
        }
    }
}

/// Row i of M = X H_ux = L⁻¹H_ux (X from [`inverse_factor_row`], rows 0..=i of H_ux in `hut`):
/// Σ_{j≤i} X_ij H_ux,j.
#[inline(always)]
pub(crate) unsafe fn m_row<V: Lanes>(
    hut: &Cols<NU>,
    x: &InputCols<NU>,
    i: usize,
    m: &mut Cols<NU>,
) {
    unsafe {
        let xi = &x.0[i];
        let mut a = [V::zero(); NV];
        let s = V::splat(xi[0]);
        for v in 0..NV {
            a[v] = s.mul(V::load(at(&hut.0[0], v)));
        }
        for j in 1..=i {
            let s = V::splat(xi[j]);
            for v in 0..NV {
                a[v] = s.mul_add(V::load(at(&hut.0[j], v)), a[v]);
            }
        }
        for v in 0..NV {
            a[v].store(at_mut(&mut m.0[i], v));
        }
    }
}

/// K = −X'M = −H_uu⁻¹H_ux (X, M from [`inverse_factor_row`] and [`m_row`]) into the
/// column-major NU×NX `gain` and as rows into `rows`, four columns at a time (each row of K an
/// independent sum). Returns whether every entry of K is finite.
#[inline(always)]
pub(crate) unsafe fn gain<V: Lanes>(
    m: &Cols<NU>,
    x: &InputCols<NU>,
    gain: &mut SMatrix<f64, NU, NX>,
    rows: &mut [[f64; NX]; NU],
) -> bool {
    unsafe {
        let out = gain.as_mut_slice().as_mut_ptr();
        let x = &x.0;
        // z·0 is 0 iff z is finite; summed per lane (the padding rows are finite zeros).
        let mut check = V::zero();
        let zero = V::zero();
        for v in 0..NV {
            let mut t = [V::zero(); NU];
            for i in 0..NU {
                t[i] = V::load(at(&m.0[i], v));
            }
            // K_i = −Σ_{j≥i} X_ji M_j, from the first row (M_i is not needed after K_i).
            for i in 0..NU {
                let mut a = V::splat(-x[NU - 1][i]).mul(t[NU - 1]);
                for j in (i..NU - 1).rev() {
                    a = V::splat(x[j][i]).neg_mul_add(t[j], a);
                }
                t[i] = a;
                check = zero.mul_add(a, check);
                store_state(a, rows[i].as_mut_ptr(), v);
            }
            let lo = V::transpose([t[0], t[1], t[2], t[3]]);
            let hi = V::transpose([t[4], t[5], t[6], t[7]]);
            let cols = (NX - 4 * v).min(4);
            for c in 0..cols {
                let col = 4 * v + c;
                lo[c].storeu(out.add(col * NU));
                hi[c].storeu(out.add(col * NU + 4));
            }
        }
        let mut lanes = [0.0; 4];
        check.storeu(lanes.as_mut_ptr());
        lanes == [0.0; 4]
    }
}

/// Rows from vector `VS` on of the `W` columns c.. of P = H_xx − M'M with H_xx = Q + A'F
/// (column c: Q[:, c] + T'F[:, c] + Σ_l F[IO + l, c] a_om[l, :]' − Σ_i M[i, c] M[i, :]').
#[inline(always)]
unsafe fn p_cols<V: Lanes, const VS: usize>(
    f: &Cols<NX>,
    q: &SMatrix<f64, NX, NX>,
    at_om: &Cols<N_OM>,
    m: &Cols<NU>,
    dt: V,
    c: usize,
    p: &mut Cols<NX>,
) {
    unsafe {
        let mut x = [[V::zero(); NV]; W];
        for w in 0..W {
            for v in VS..NV {
                x[w][v] = add_tt(load_state(q.data.0[c + w].as_ptr(), v), &f.0[c + w], v, dt);
            }
        }
        for l in 0..N_OM {
            let s: [V; W] = std::array::from_fn(|w| V::splat(f.0[c + w][IO + l]));
            let col = &at_om.0[l];
            for v in VS..NV {
                let av = V::load(at(col, v));
                for w in 0..W {
                    x[w][v] = s[w].mul_add(av, x[w][v]);
                }
            }
        }
        for i in 0..NU {
            let mi = &m.0[i];
            let s: [V; W] = std::array::from_fn(|w| V::splat(mi[c + w]));
            for v in VS..NV {
                let mv = V::load(at(mi, v));
                for w in 0..W {
                    x[w][v] = s[w].neg_mul_add(mv, x[w][v]);
                }
            }
        }
        for w in 0..W {
            for v in VS..NV {
                x[w][v].store(at_mut(&mut p.0[c + w], v));
            }
        }
    }
}

/// P = Q + A'F − M'M on and below the block diagonal (column c from the first row of its
/// block: q, q̇ or OM states); the rows above are left for [`mirror_upper`].
#[inline(always)]
pub(crate) unsafe fn p_lower<V: Lanes>(
    f: &Cols<NX>,
    q: &SMatrix<f64, NX, NX>,
    at_om: &Cols<N_OM>,
    m: &Cols<NU>,
    dt: f64,
    p: &mut Cols<NX>,
) {
    unsafe {
        let dt = V::splat(dt);
        for c in (0..IV).step_by(W) {
            p_cols::<V, 0>(f, q, at_om, m, dt, c, p);
        }
        for c in (IV..IO).step_by(W) {
            p_cols::<V, { IV / 4 }>(f, q, at_om, m, dt, c, p);
        }
        for c in (IO..NX).step_by(W) {
            p_cols::<V, { IO / 4 }>(f, q, at_om, m, dt, c, p);
        }
    }
}

/// Rows r (4rv..4rv + 4) of the columns 4cv..4cv + 4 of the symmetric `p`, transposed into
/// rows 4cv.. of the columns 4rv.. (those below NX).
#[inline(always)]
unsafe fn mirror_tile<V: Lanes>(p: &mut Cols<NX>, rv: usize, cv: usize) {
    unsafe {
        let src = std::array::from_fn(|t| V::load(at(&p.0[4 * cv + t], rv)));
        let dst = V::transpose(src);
        for t in 0..(NX - 4 * rv).min(4) {
            dst[t].store(at_mut(&mut p.0[4 * rv + t], cv));
        }
    }
}

/// The rows above each column's block (left out by [`p_lower`]) from the columns computed in
/// full there: P stays exactly symmetric.
#[inline(always)]
pub(crate) unsafe fn mirror_upper<V: Lanes>(p: &mut Cols<NX>) {
    unsafe {
        for rv in IV / 4..NV {
            for cv in 0..IV / 4 {
                mirror_tile::<V>(p, rv, cv);
            }
        }
        for rv in IO / 4..NV {
            for cv in IV / 4..IO / 4 {
                mirror_tile::<V>(p, rv, cv);
            }
        }
    }
}

/// P c for the OM affine term c (only the OM rows of c_k are nonzero): Σ_l c_om[l] P[:, IO + l],
/// into the 22-row `out`.
#[inline(always)]
pub(crate) unsafe fn p_times_c<V: Lanes>(p: &Cols<NX>, c_om: &[f64; N_OM], out: &mut [f64; NX]) {
    unsafe {
        let mut x = [V::zero(); NV];
        for l in 0..N_OM {
            let s = V::splat(c_om[l]);
            for v in 0..NV {
                x[v] = s.mul_add(V::load(at(&p.0[IO + l], v)), x[v]);
            }
        }
        for v in 0..NV {
            store_state(x[v], out.as_mut_ptr(), v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A padded column-major matrix with distinct entries below each column's block start (the
    /// part [`p_lower`] writes) and NaN above it (the part [`mirror_upper`] must overwrite).
    fn lower_blocks() -> Cols<NX> {
        let mut p = Cols::<NX>::ZERO;
        for c in 0..NX {
            let start = if c < IV {
                0
            } else if c < IO {
                IV
            } else {
                IO
            };
            for r in 0..NX {
                p.0[c][r] = if r >= start {
                    // Entry (r, c) of a symmetric matrix: the same number at (c, r).
                    let (a, b) = (r.max(c), r.min(c));
                    1.0 + (a * NX + b) as f64
                } else {
                    f64::NAN
                };
            }
        }
        p
    }

    fn check_mirror<V: Lanes>() {
        let mut p = lower_blocks();
        // SAFETY: the pointers stay in `p`; the callers check the CPU for `Avx2`.
        unsafe { mirror_upper::<V>(&mut p) };
        for c in 0..NX {
            for r in 0..NX {
                assert_eq!(p.0[c][r], p.0[r][c], "({r}, {c})");
                assert_eq!(p.0[c][r], 1.0 + (r.max(c) * NX + r.min(c)) as f64);
            }
            // The padding rows are not touched.
            assert_eq!(p.0[c][NX..], [0.0; NP - NX]);
        }
    }

    fn check_transpose_om<V: Lanes>() {
        let a = SMatrix::<f64, N_OM, NX>::from_fn(|l, j| (l * 100 + j) as f64 + 0.5);
        let b = SMatrix::<f64, N_OM, NU>::from_fn(|l, i| -((l * 100 + i) as f64) - 0.25);
        let mut at = Cols::<N_OM>::ZERO;
        let mut bt = InputCols::<N_OM>::ZERO;
        // SAFETY: the pointers stay in the matrices; the callers check the CPU for `Avx2`.
        unsafe { transpose_om::<V>(&a, &b, &mut at, &mut bt) };
        for l in 0..N_OM {
            for j in 0..NX {
                assert_eq!(at.0[l][j], a[(l, j)], "a_om ({l}, {j})");
            }
            assert_eq!(at.0[l][NX..], [0.0; NP - NX], "padding of row {l}");
            for i in 0..NU {
                assert_eq!(bt.0[l][i], b[(l, i)], "b_om ({l}, {i})");
            }
        }
    }

    #[test]
    fn the_om_rows_are_transposed_into_padded_columns() {
        check_transpose_om::<Portable>();
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            check_transpose_om::<Avx2>();
        }
    }

    #[test]
    fn the_mirror_fills_the_upper_blocks_from_the_lower_ones() {
        check_mirror::<Portable>();
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            check_mirror::<Avx2>();
        }
    }
}
