//! Symmetric banded matrices and their Cholesky (LDLᵀ) factorisation, in `O(n·b²)` time and
//! `O(n·b)` space.
//!
//! Row `i` keeps the lower-triangle entries `j ∈ [i − b, i]` contiguously, so the rank-one updates
//! of the right-looking factorisation run over contiguous row slices (Golub & Van Loan, *Matrix
//! Computations*, 4th ed., §4.3.5 "band Cholesky", here in its LDLᵀ form). Written here rather than taken from a crate because the
//! whole solver is ~80 lines, allocates nothing per solve, and keeps the wasm build free of a
//! large linear-algebra dependency (faer, nalgebra-sparse) whose general sparse machinery a
//! bandwidth-10 system does not need.
//!
//! The half bandwidth of the timed elastic band (10) has its own kernels with the bandwidth a
//! compile-time constant: the factorisation takes two columns per sweep of the trailing band and
//! the back substitution two rows per pass, because at this size the loads and stores of the band,
//! not the arithmetic, bound the speed (measured: 15 µs → 6 µs per factorisation of the 413-variable
//! `dense100` system). They perform the same operations in the same order as the general loops,
//! so results do not depend on which path ran.

/// A symmetric `n × n` matrix whose non-zeros lie within `half_bandwidth` of the diagonal, stored
/// as its lower band.
#[derive(Clone, Debug, Default)]
pub struct BandedSym {
    n: usize,
    b: usize,
    data: Vec<f64>,
    /// Scratch column of the factorisation.
    col: Vec<f64>,
    /// Reciprocals of D (set by the factorisation, used by the solve).
    inv_diag: Vec<f64>,
}

impl BandedSym {
    /// A zero matrix of size `n` and half bandwidth `b` (entries `|i − j| ≤ b` may be non-zero).
    pub fn new(n: usize, b: usize) -> Self {
        let mut m = BandedSym::default();
        m.reset(n, b);
        m
    }

    /// Re-sizes to `n × n` with half bandwidth `b` and sets every entry to zero, reusing memory.
    pub fn reset(&mut self, n: usize, b: usize) {
        self.n = n;
        self.b = b;
        self.data.clear();
        self.data.resize(n * (b + 1), 0.0);
    }

    /// Sets every entry to zero, keeping the shape.
    pub fn clear(&mut self) {
        self.data.iter_mut().for_each(|v| *v = 0.0);
    }

    /// Matrix size.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Half bandwidth.
    pub fn half_bandwidth(&self) -> usize {
        self.b
    }

    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        i * (self.b + 1) + (j + self.b - i)
    }

    /// Entry `(i, j)` (either triangle); zero outside the band or the matrix.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i >= self.n || i - j > self.b { 0.0 } else { self.data[self.idx(i, j)] }
    }

    /// Adds `v` to entries `(i, j)` and `(j, i)`; returns false (and changes nothing) when the
    /// pair lies outside the band or the matrix.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) -> bool {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i >= self.n || i - j > self.b {
            return false;
        }
        let k = self.idx(i, j);
        self.data[k] += v;
        true
    }

    /// Adds `v` to `(i, j)` and `(j, i)` for a pair already known to lie inside the band and the
    /// matrix (checked only in debug builds).
    #[inline]
    pub fn add_in_band(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        debug_assert!(i < self.n && i - j <= self.b);
        let k = self.idx(i, j);
        self.data[k] += v;
    }

    /// Adds `ja · jb` to `(a, b)` and `(b, a)` for every `(b, jb)` in `cols`, all pairs already
    /// known to lie inside the band (checked only in debug builds); faster than repeated
    /// [`BandedSym::add_in_band`] because row `a`'s offset is computed once.
    #[inline]
    pub fn add_scaled_row(&mut self, a: usize, ja: f64, cols: &[(usize, f64)]) {
        let (b, w) = (self.b, self.b + 1);
        let row_a = a * w + b - a;
        for &(c, jc) in cols {
            if c <= a {
                debug_assert!(a - c <= b);
                self.data[row_a + c] += ja * jc;
            } else {
                debug_assert!(c - a <= b && c < self.n);
                self.data[c * w + b - c + a] += ja * jc;
            }
        }
    }

    /// Adds the lower triangle of `v·vᵀ` for the sparse vector `v` given as `(index, value)`
    /// with strictly ascending indices, all pairs inside the band and the matrix (checked only in
    /// debug builds): the same sums, in the same order, as [`BandedSym::add_scaled_row`] for
    /// each entry with the entries before it, without the per-pair triangle test.
    #[inline]
    pub fn add_outer_sorted(&mut self, v: &[(usize, f64)]) {
        let (b, w) = (self.b, self.b + 1);
        for (k, &(a, va)) in v.iter().enumerate() {
            debug_assert!(a < self.n && (k == 0 || v[k - 1].0 < a) && a - v[0].0 <= b);
            let row = &mut self.data[a * w..(a + 1) * w];
            for &(c, vc) in &v[..=k] {
                row[b + c - a] += va * vc;
            }
        }
    }

    /// [`BandedSym::add_outer_sorted`] for exactly `N` entries (`idx` strictly ascending, inside
    /// the band and the matrix), with loops of constant length.
    #[inline]
    pub fn add_outer_fixed<const N: usize>(&mut self, idx: &[usize; N], v: &[f64; N]) {
        let (b, w) = (self.b, self.b + 1);
        for k in 0..N {
            let a = idx[k];
            debug_assert!(a < self.n && (k == 0 || idx[k - 1] < a) && a - idx[0] <= b);
            let row = &mut self.data[a * w..(a + 1) * w];
            for m in 0..=k {
                row[b + idx[m] - a] += v[k] * v[m];
            }
        }
    }

    /// [`BandedSym::add_outer_fixed`] for the consecutive indices `first, first + 1, …,
    /// first + N − 1` (inside the matrix, `N − 1` within the band; checked only in debug builds):
    /// the same sums in the same order. Entry `(first + k, first + m)` lies `k·b + m` after the
    /// block's first diagonal entry, so with the TEB's bandwidth every offset is a compile-time
    /// constant inside one slice (one bounds check per block instead of one per row).
    #[inline]
    pub fn add_outer_block<const N: usize>(&mut self, first: usize, v: &[f64; N]) {
        debug_assert!(N > 0 && first + N <= self.n && N - 1 <= self.b);
        if self.b == HALF_BANDWIDTH_FAST {
            add_outer_block_fixed::<HALF_BANDWIDTH_FAST, N>(&mut self.data, first, v);
        } else {
            add_outer_block_fixed_runtime::<N>(&mut self.data, self.b, first, v);
        }
    }

    /// [`BandedSym::add_outer_block`] for each of the `M` vectors `v[0], v[1], …` in turn, with
    /// the same sums in the same order: each entry of the block is loaded once, receives the
    /// `M` products in order and is stored once.
    #[inline]
    pub fn add_outer_blocks<const N: usize, const M: usize>(&mut self, first: usize, v: &[&[f64; N]; M]) {
        debug_assert!(N > 0 && first + N <= self.n && N - 1 <= self.b);
        if self.b == HALF_BANDWIDTH_FAST {
            add_outer_blocks_fixed::<HALF_BANDWIDTH_FAST, N, M>(&mut self.data, first, v);
        } else {
            let w = self.b + 1;
            for k in 0..N {
                let row = &mut self.data[(first + k) * w + self.b - k..(first + k) * w + self.b + 1];
                for (m, e) in row.iter_mut().enumerate() {
                    let mut acc = *e;
                    for r in v {
                        acc += r[k] * r[m];
                    }
                    *e = acc;
                }
            }
        }
    }

    /// Adds `v` to every diagonal entry (the damping of Levenberg–Marquardt).
    pub fn add_to_diagonal(&mut self, v: f64) {
        let (b, w) = (self.b, self.b + 1);
        for d in self.data.iter_mut().skip(b).step_by(w) {
            *d += v;
        }
    }

    /// Copies `other` into `self` (shapes become equal).
    pub fn copy_from(&mut self, other: &BandedSym) {
        self.n = other.n;
        self.b = other.b;
        self.data.clear();
        self.data.extend_from_slice(&other.data);
    }

    /// Factorises in place as `L·D·Lᵀ` (unit lower triangular `L`, diagonal `D`, Golub & Van
    /// Loan §4.1.2); afterwards [`BandedSym::solve_in_place`] solves with it. Returns false when
    /// the matrix is not (numerically) positive definite.
    ///
    /// Right-looking (outer-product) order: each column is scaled once, then its rank-one update
    /// of the trailing band runs over contiguous slices. The LDLᵀ form keeps the square root off
    /// the critical path from one column to the next (one division and two multiply-adds remain).
    pub fn cholesky_in_place(&mut self) -> bool {
        self.factor::<false>(&mut [])
    }

    /// Factorises like [`BandedSym::cholesky_in_place`] and solves `A·x = rhs` in place, with
    /// the forward substitution done column by column inside the factorisation (so `L` is read
    /// once less). The result equals factorising and then calling [`BandedSym::solve_in_place`],
    /// bit for bit. Returns false (with `x` partly overwritten) when `A` is not positive definite.
    pub fn cholesky_solve_in_place(&mut self, x: &mut [f64]) -> bool {
        if x.len() < self.n || !self.factor::<true>(x) {
            return false;
        }
        self.back_substitute(x);
        true
    }

    /// The factorisation, and with `SOLVE` the forward substitution of `x` along with it.
    fn factor<const SOLVE: bool>(&mut self, x: &mut [f64]) -> bool {
        let (n, b) = (self.n, self.b);
        self.col.clear();
        self.col.resize(b, 0.0);
        self.inv_diag.clear();
        self.inv_diag.resize(n, 0.0);
        // columns whose whole band lies inside the matrix go through a kernel with the bandwidth
        // fixed at compile time (unrolled, no bounds checks); the rest through the general loop
        let full = n.saturating_sub(b);
        let done = match b {
            HALF_BANDWIDTH_FAST => factor_full_columns::<SOLVE>(&mut self.data, &mut self.inv_diag, x, full),
            _ => Some(0),
        };
        let Some(done) = done else { return false };
        let w = b + 1;
        for j in done..n {
            let d = self.data[j * w + b];
            if !(d.is_finite() && d > 0.0) {
                return false;
            }
            let inv = 1.0 / d;
            self.inv_diag[j] = inv;
            let m = b.min(n - 1 - j);
            // entry (j + t, j) lives at (j + t)·w + b − t; keep the unscaled value (l·d) in col
            for t in 1..=m {
                let k = (j + t) * w + b - t;
                self.col[t - 1] = self.data[k];
                self.data[k] *= inv;
                if SOLVE {
                    x[j + t] -= self.data[k] * x[j];
                }
            }
            for t in 1..=m {
                let lij = self.col[t - 1] * inv;
                let base = (j + t) * w + b + 1 - t; // (j + t, j + 1)
                let row = &mut self.data[base..base + t];
                for (r, c) in row.iter_mut().zip(&self.col[..t]) {
                    *r -= lij * c;
                }
            }
        }
        true
    }

    /// Solves `L·D·Lᵀ·x = rhs` in place, after a successful [`BandedSym::cholesky_in_place`].
    ///
    /// Both substitutions run column by column ("right-looking"), so the only dependency from one
    /// unknown to the next is a single multiply-add rather than a whole dot product.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (n, b, w) = (self.n, self.b, self.b + 1);
        let full = n.saturating_sub(b);
        let done = match b {
            HALF_BANDWIDTH_FAST => forward_full_columns::<HALF_BANDWIDTH_FAST>(&self.data, x, full),
            _ => 0,
        };
        for j in done..n {
            let xj = x[j];
            for t in 1..=b.min(n - 1 - j) {
                x[j + t] -= self.data[(j + t) * w + b - t] * xj;
            }
        }
        self.back_substitute(x);
    }

    /// The diagonal and backward steps of [`BandedSym::solve_in_place`].
    fn back_substitute(&self, x: &mut [f64]) {
        let (n, b, w) = (self.n, self.b, self.b + 1);
        for (v, inv) in x.iter_mut().zip(&self.inv_diag) {
            *v *= inv;
        }
        let stop = match b {
            HALF_BANDWIDTH_FAST if n > b => backward_full_rows::<HALF_BANDWIDTH_FAST>(&self.data, x, n),
            _ => 0,
        };
        for i in (0..n - stop).rev() {
            let row = &self.data[i * w..(i + 1) * w];
            let xi = x[i];
            let lo = i.saturating_sub(b);
            for (v, l) in x[lo..i].iter_mut().zip(&row[lo + b - i..b]) {
                *v -= l * xi;
            }
        }
    }
}

/// The half bandwidth with compile-time kernels (the timed elastic band's,
/// `teb::problem::HALF_BANDWIDTH`); other bandwidths take the general loops, with the same
/// arithmetic in the same order, so both paths give identical results.
const HALF_BANDWIDTH_FAST: usize = 10;
// factor_full_columns spells out the rows 2..=10 of its sweep
const _: () = assert!(HALF_BANDWIDTH_FAST == 10);

/// [`BandedSym::add_outer_block`] with the bandwidth `B` a constant.
#[inline(always)]
fn add_outer_block_fixed<const B: usize, const N: usize>(data: &mut [f64], first: usize, v: &[f64; N]) {
    let base = first * (B + 1) + B;
    let blk = &mut data[base..base + (N - 1) * B + N];
    for k in 0..N {
        for m in 0..=k {
            blk[k * B + m] += v[k] * v[m];
        }
    }
}

/// [`BandedSym::add_outer_blocks`] with the bandwidth `B` a constant.
#[inline(always)]
fn add_outer_blocks_fixed<const B: usize, const N: usize, const M: usize>(
    data: &mut [f64],
    first: usize,
    v: &[&[f64; N]; M],
) {
    let base = first * (B + 1) + B;
    let blk = &mut data[base..base + (N - 1) * B + N];
    for k in 0..N {
        for m in 0..=k {
            let mut acc = blk[k * B + m];
            for r in v {
                acc += r[k] * r[m];
            }
            blk[k * B + m] = acc;
        }
    }
}

/// [`BandedSym::add_outer_block`] for any bandwidth `b`.
#[inline(always)]
fn add_outer_block_fixed_runtime<const N: usize>(data: &mut [f64], b: usize, first: usize, v: &[f64; N]) {
    let w = b + 1;
    for k in 0..N {
        let row = &mut data[(first + k) * w + b - k..(first + k) * w + b + 1];
        for m in 0..=k {
            row[m] += v[k] * v[m];
        }
    }
}

/// Factorises columns `0..end` (each with all `B` sub-diagonal entries inside the matrix) with
/// the arithmetic of [`BandedSym::cholesky_in_place`]'s general loop, two columns per pass: the
/// second column is finished first, then one sweep applies both columns' updates to the trailing
/// triangle, so each of its entries is loaded and stored once per two columns (the
/// factorisation is bound by those memory operations, not by arithmetic). Every entry receives
/// the same operations in the same order as column by column, so the results are identical.
/// Returns the number of columns done (`end`, or `end − 1` leaving an odd last one to the
/// caller), or None at a non-positive pivot.
#[inline(never)]
#[allow(clippy::needless_range_loop)] // t indexes the band, the buffers and x at once
fn factor_full_columns<const SOLVE: bool>(
    data: &mut [f64],
    inv_diag: &mut [f64],
    x: &mut [f64],
    end: usize,
) -> Option<usize> {
    const B: usize = HALF_BANDWIDTH_FAST;
    let w = B + 1;
    let pivot_ok = |d: f64| d.is_finite() && d > 0.0;
    let mut j = 0;
    while j + 1 < end {
        // rows j..=j + B + 1, local indices: entry (r, c) at r·w + B + c − r
        let blk = &mut data[j * w..(j + B + 2) * w];
        let d0 = blk[B];
        if !pivot_ok(d0) {
            return None;
        }
        let inv0 = 1.0 / d0;
        inv_diag[j] = inv0;
        // c0[t] = unscaled (t, 0), t = 1..=B
        let mut c0 = [0.0; B2];
        for t in 1..=B {
            let k = t * w + B - t;
            c0[t] = blk[k];
            blk[k] = c0[t] * inv0;
        }
        // column 1 receives column 0's update and is scaled in the same pass (one store per
        // entry): c1[t] = unscaled (1 + t, 1) after the update, t = 1..=B; row B + 1 lies
        // beyond column 0's band
        let d1 = blk[w + B] - (c0[1] * inv0) * c0[1];
        if !pivot_ok(d1) {
            return None;
        }
        let inv1 = 1.0 / d1;
        blk[w + B] = d1;
        inv_diag[j + 1] = inv1;
        let mut c1 = [0.0; B2];
        for t in 1..B {
            let k = (1 + t) * w + B - t;
            c1[t] = blk[k] - (c0[1 + t] * inv0) * c0[1];
            blk[k] = c1[t] * inv1;
        }
        let k = (B + 1) * w;
        c1[B] = blk[k];
        blk[k] = c1[B] * inv1;
        if SOLVE {
            // both columns' forward steps, one store per unknown
            let x0 = x[j];
            let x1 = x[j + 1] - (c0[1] * inv0) * x0;
            x[j + 1] = x1;
            for t in 1..B {
                x[j + 1 + t] = (x[j + 1 + t] - (c0[1 + t] * inv0) * x0) - (c1[t] * inv1) * x1;
            }
            x[j + 1 + B] -= (c1[B] * inv1) * x1;
        }
        // rows 2..=B get both updates, row B + 1 (beyond column 0's band) only column 1's
        rank2_row::<2>(blk, &c0, &c1, inv0, inv1);
        rank2_row::<3>(blk, &c0, &c1, inv0, inv1);
        rank2_row::<4>(blk, &c0, &c1, inv0, inv1);
        rank2_row::<5>(blk, &c0, &c1, inv0, inv1);
        rank2_row::<6>(blk, &c0, &c1, inv0, inv1);
        rank2_row::<7>(blk, &c0, &c1, inv0, inv1);
        rank2_row::<8>(blk, &c0, &c1, inv0, inv1);
        rank2_row::<9>(blk, &c0, &c1, inv0, inv1);
        rank2_row::<10>(blk, &c0, &c1, inv0, inv1);
        let l1 = c1[B] * inv1;
        let base = (B + 1) * w + 1; // (B + 1, 2)
        for (r, c) in blk[base..base + B].iter_mut().zip(&c1[1..=B]) {
            *r -= l1 * c;
        }
        j += 2;
    }
    Some(j)
}

/// Length of [`factor_full_columns`]'s column buffers.
const B2: usize = HALF_BANDWIDTH_FAST + 2;

/// Row `R` (local, `2 ≤ R ≤ B`) of [`factor_full_columns`]'s trailing sweep: entries
/// `(R, 2..=R)` minus column 0's and then column 1's contribution. `R` is a constant so each row
/// compiles to straight-line code.
#[inline(always)]
fn rank2_row<const R: usize>(blk: &mut [f64], c0: &[f64; B2], c1: &[f64; B2], inv0: f64, inv1: f64) {
    const B: usize = HALF_BANDWIDTH_FAST;
    let (l0, l1) = (c0[R] * inv0, c1[R - 1] * inv1);
    let base = R * (B + 1) + B + 2 - R; // (R, 2)
    let row = &mut blk[base..base + R - 1];
    for (s, r) in row.iter_mut().enumerate() {
        *r = (*r - l0 * c0[2 + s]) - l1 * c1[1 + s];
    }
}

/// Forward substitution `L·y = x` over columns `0..end` (each with its full band); returns `end`.
#[inline(never)]
fn forward_full_columns<const B: usize>(data: &[f64], x: &mut [f64], end: usize) -> usize {
    let w = B + 1;
    for j in 0..end {
        let blk = &data[j * w..(j + B + 1) * w];
        let xs = &mut x[j..j + B + 1];
        let xj = xs[0];
        for t in 1..=B {
            xs[t] -= blk[t * w + B - t] * xj;
        }
    }
    end
}

/// Back substitution `Lᵀ·y = x` over rows `n − 1` down to `B` (each with its full band), for
/// `n > B`; returns the number of rows done, `n − B`. Rows go in pairs so that each unknown they
/// update is loaded and stored once per pair, with the same operations in the same order as row
/// by row.
#[inline(never)]
fn backward_full_rows<const B: usize>(data: &[f64], x: &mut [f64], n: usize) -> usize {
    let w = B + 1;
    let mut i = n - 1;
    while i > B {
        // rows i and h = i − 1; xs[m] is x[i − 1 − B + m]
        let (row_i, row_h) = (&data[i * w..i * w + B], &data[(i - 1) * w..(i - 1) * w + B]);
        let xs = &mut x[i - 1 - B..=i];
        let xi = xs[B + 1];
        let xh = xs[B] - row_i[B - 1] * xi;
        xs[B] = xh;
        xs[0] -= row_h[0] * xh;
        for m in 1..B {
            xs[m] = (xs[m] - row_i[m - 1] * xi) - row_h[m] * xh;
        }
        i -= 2;
    }
    if i == B {
        let row = &data[i * w..i * w + B];
        let xi = x[i];
        for (v, l) in x[i - B..i].iter_mut().zip(row) {
            *v -= l * xi;
        }
    }
    n - B
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // dense oracles read clearest with explicit indices
mod tests {
    use super::*;

    /// Dense Gaussian elimination as the oracle.
    fn dense_solve(a: &[Vec<f64>], rhs: &[f64]) -> Vec<f64> {
        let n = rhs.len();
        let mut m: Vec<Vec<f64>> = a.iter().zip(rhs).map(|(r, &v)| r.iter().copied().chain([v]).collect()).collect();
        for c in 0..n {
            let p = (c..n).max_by(|&x, &y| m[x][c].abs().total_cmp(&m[y][c].abs())).unwrap();
            m.swap(c, p);
            for r in 0..n {
                if r != c {
                    let f = m[r][c] / m[c][c];
                    for k in c..=n {
                        m[r][k] -= f * m[c][k];
                    }
                }
            }
        }
        (0..n).map(|r| m[r][n] / m[r][r]).collect()
    }

    #[test]
    fn matches_dense_solve() {
        // b = 10 takes the fixed-bandwidth kernels: odd and even numbers of full columns, and none
        for &(n, b) in &[(1, 0), (5, 1), (17, 3), (40, 10), (6, 10), (11, 10), (12, 10), (13, 10), (200, 10), (201, 10)]
        {
            let mut m = BandedSym::new(n, b);
            let mut dense = vec![vec![0.0; n]; n];
            let mut seed = 12345u64;
            let mut rnd = || {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((seed >> 33) as f64 / (1u64 << 31) as f64) - 0.5
            };
            for i in 0..n {
                for j in i.saturating_sub(b)..=i {
                    let v = if i == j { 2.0 * b as f64 + 1.0 + rnd() } else { rnd() };
                    assert!(m.add(i, j, v));
                    dense[i][j] += v;
                    if i != j {
                        dense[j][i] += v;
                    }
                }
            }
            assert!(!m.add(n + b + 1, 0, 1.0));
            let rhs: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
            let want = dense_solve(&dense, &rhs);
            assert!(m.cholesky_in_place());
            let mut x = rhs.clone();
            m.solve_in_place(&mut x);
            for (a, w) in x.iter().zip(&want) {
                assert!((a - w).abs() < 1e-10, "n={n} b={b}: {a} vs {w}");
            }
        }
    }

    #[test]
    fn fused_solve_equals_factor_then_solve_bit_for_bit() {
        for &(n, b) in &[(1, 0), (9, 2), (7, 10), (30, 10), (31, 10), (64, 5)] {
            let mut m = BandedSym::new(n, b);
            for i in 0..n {
                for j in i.saturating_sub(b)..=i {
                    let v = if i == j { 3.0 * b as f64 + 2.0 } else { ((i * 31 + j * 17) % 13) as f64 / 13.0 - 0.5 };
                    m.add(i, j, v);
                }
            }
            let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos()).collect();
            let mut separate = m.clone();
            assert!(separate.cholesky_in_place());
            let mut want = rhs.clone();
            separate.solve_in_place(&mut want);
            let mut fused = m.clone();
            let mut got = rhs.clone();
            assert!(fused.cholesky_solve_in_place(&mut got));
            assert_eq!(got, want, "n={n} b={b}");
            assert_eq!(fused.data, separate.data);
        }
        assert!(!BandedSym::new(3, 1).cholesky_solve_in_place(&mut [1.0, 2.0, 3.0]));
        assert!(!BandedSym::new(3, 1).cholesky_solve_in_place(&mut [1.0]));
    }

    #[test]
    fn diagonal_shift_touches_only_the_diagonal() {
        let mut m = BandedSym::new(7, 3);
        for i in 0..7usize {
            for j in i.saturating_sub(3)..=i {
                m.add(i, j, (i * 10 + j) as f64);
            }
        }
        let before = m.clone();
        m.add_to_diagonal(0.5);
        for i in 0..7 {
            for j in 0..7 {
                let want = before.get(i, j) + if i == j { 0.5 } else { 0.0 };
                assert_eq!(m.get(i, j), want, "({i}, {j})");
            }
        }
    }

    #[test]
    fn rejects_indefinite() {
        let mut m = BandedSym::new(2, 1);
        m.add(0, 0, 1.0);
        m.add(1, 1, 1.0);
        m.add(1, 0, 2.0);
        assert!(!m.cholesky_in_place());
    }
}
