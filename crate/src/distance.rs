//! Clearance: how far a point is from the nearest obstacle, and which way is away from it.
//!
//! [`DistanceField`] is the exact Euclidean distance transform (EDT) of the obstacle cells of an
//! [`OccupancyGrid`]: for every cell, the squared distance between its centre and the centre of the
//! nearest obstacle cell, in cells. It feeds the risk zones of the paper (section 2.2, Fig. 3) and
//! the obstacle terms of the timed elastic band.
//!
//! # Algorithm
//! Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions", Theory of Computing 8
//! (2012). The squared EDT is separable: `D(x, y) = min_x' ((x − x')² + G(x', y)²)`, where `G` is the
//! 1-D distance to the nearest obstacle in the same column. `G` comes from two sweeps down and up the
//! rows (done row by row, so memory is read in order); each row is then the lower envelope of the
//! parabolas `(x − x')² + G(x', y)²`, found in one left-to-right pass. Both passes are linear, so the
//! whole transform is O(width × height), with integer results (no rounding anywhere).
//!
//! The map border is *not* an obstacle: distances are measured to obstacle cells only. A map without
//! a single obstacle has no finite distance anywhere; [`DistanceField::cell_distance`] is then
//! `f64::INFINITY` and [`ClearanceField::clearance_m`] likewise (with a zero gradient).

use crate::geom::{Cell, Point, Vec2};
use crate::grid::{GridFrame, OccupancyGrid};
use std::sync::{Arc, Mutex};

/// Anything that can tell the clearance at a world point and its gradient: the grid's distance
/// field, or an analytic field in tests.
pub trait ClearanceField {
    /// Distance from `p` to the nearest obstacle.
    ///
    /// # Units
    /// Metres.
    fn clearance_m(&self, p: Point) -> f64;

    /// Gradient of [`ClearanceField::clearance_m`] at `p` (points away from the nearest obstacle).
    ///
    /// # Units
    /// Metres per metre (dimensionless).
    fn gradient(&self, p: Point) -> Vec2;

    /// [`ClearanceField::clearance_m`] and [`ClearanceField::gradient`] at `p` together. Fields
    /// whose two answers share the work (one bilinear lookup, one nearest obstacle) override it
    /// so that callers needing both, such as the TEB obstacle term, query once; the default asks
    /// for each separately.
    ///
    /// # Units
    /// Metres, and metres per metre.
    fn clearance_and_gradient(&self, p: Point) -> (f64, Vec2) {
        (self.clearance_m(p), self.gradient(p))
    }

    /// [`ClearanceField::clearance_and_gradient`] for callers that only act where the clearance
    /// is below `limit_m` (a penalty that vanishes beyond a distance): exact wherever the
    /// clearance is below `limit_m`; elsewhere it may return any clearance ≥ `limit_m` (∞
    /// included) with any finite gradient, so fields can skip obstacles farther than the limit.
    /// The default answers exactly.
    ///
    /// # Units
    /// Metres, and metres per metre.
    fn clearance_and_gradient_below(&self, p: Point, limit_m: f64) -> (f64, Vec2) {
        let _ = limit_m;
        self.clearance_and_gradient(p)
    }

    /// A lower bound of [`ClearanceField::clearance_m`] at `p` that is cheap to evaluate, for
    /// minima over many points ([`min_clearance_m`]): fields whose exact answer costs a search
    /// override it. The default is the exact clearance.
    ///
    /// # Units
    /// Metres.
    fn clearance_lower_bound_m(&self, p: Point) -> f64 {
        self.clearance_m(p)
    }

    /// [`min_clearance_m`] over `points`, for fields with a faster exact way to take a minimum
    /// over many points (one pass over a distance transform) to override. The default is that
    /// function.
    ///
    /// # Units
    /// Metres.
    fn min_clearance_over_m(&self, points: &[Point]) -> f64 {
        min_clearance_m(self, points.iter().copied())
    }
}

/// The smallest [`ClearanceField::clearance_m`] over `points` (infinity for none), asking for the
/// exact clearance only at points whose [`ClearanceField::clearance_lower_bound_m`] is below the
/// best found so far (a branch and bound, visiting points from the lowest bound up).
///
/// # Units
/// Metres.
pub fn min_clearance_m<F: ClearanceField + ?Sized>(field: &F, points: impl IntoIterator<Item = Point>) -> f64 {
    let bounded: Vec<(f64, Point)> = points.into_iter().map(|p| (field.clearance_lower_bound_m(p), p)).collect();
    // The point of the lowest bound first; only points whose bound is below its clearance can
    // hold a smaller one, and only they are sorted (a handful of a long curve's samples).
    let Some(&(first_bound, first)) = bounded.iter().min_by(|a, b| a.0.total_cmp(&b.0)) else {
        return f64::INFINITY;
    };
    if first_bound >= f64::INFINITY {
        return f64::INFINITY;
    }
    let mut best = field.clearance_m(first);
    let mut rest: Vec<(f64, Point)> =
        bounded.into_iter().filter(|&(bound, _)| bound < best || bound.is_nan()).collect();
    rest.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    for (bound, p) in rest {
        if bound >= best {
            break;
        }
        best = best.min(field.clearance_m(p));
    }
    best
}

/// The squared distance stored for cells of a map that has no obstacle at all.
///
/// Every real squared distance is below it: the largest map (8192 × 8192) has squared distances of
/// at most 2 · 8191² < 2²⁸.
pub const NO_OBSTACLE: u32 = u32::MAX;

/// Column sweep value for "no obstacle in this column so far". The sweeps add 1 per row without
/// clamping, so such columns hold `FAR` to `FAR + 8192`: every value `≥ FAR` means "none", and every
/// real 1-D distance (at most 8191) is below it.
const FAR: u32 = 1 << 20;

/// The exact Euclidean distance transform of a grid's obstacle cells, placed in the world.
///
/// Built by [`DistanceField::compute`], or refreshed in place by [`DistanceField::compute_into`]
/// (the page does this on every edit, so the buffers are kept).
///
/// ```
/// use amrplan::{distance::DistanceField, geom::Cell, grid::{GridFrame, OccupancyGrid}};
/// let grid = OccupancyGrid::from_picture("
///     #....
///     .....
/// ").unwrap();
/// let field = DistanceField::compute(&grid, GridFrame::new(0.1, grid.height()));
/// assert_eq!(field.squared_cells(Cell::new(4, 1)), 4 * 4 + 1);
/// assert!((field.cell_distance(Cell::new(3, 0)) - 3.0).abs() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct DistanceField {
    width: u32,
    height: u32,
    frame: GridFrame,
    has_obstacles: bool,
    /// Row-major squared centre distances in cells, or [`NO_OBSTACLE`]; shared with the cost
    /// maps built from this field (they keep it for their clearance queries).
    sq: Arc<Vec<u32>>,
    scratch: Scratch,
    /// One work space per band of rows when the transform runs on several threads.
    bands: Vec<Scratch>,
}

/// Per-row work space of the lower-envelope pass, kept between recomputations.
#[derive(Clone, Debug, Default)]
struct Scratch {
    /// Column sweep: 1-D distance to the nearest obstacle above (then below), per column.
    col: Vec<u32>,
    /// One row's 1-D column distances, input of the lower envelope.
    row: Vec<u32>,
    /// The parabolas of the lower envelope.
    env: Vec<Parabola>,
    /// First column of each envelope parabola's stretch, plus the row's end.
    start: Vec<u32>,
    /// Banded transform only: this band's own sweep value at its edge row, per column.
    edge: Vec<u32>,
    /// Banded transform only: the sweep value carried in from the bands above (then below).
    carry: Vec<u32>,
}

impl Scratch {
    fn fit(&mut self, w: usize) {
        self.col.resize(w, FAR);
        self.row.resize(w, 0);
        self.env.resize(w, Parabola::default());
        self.start.resize(w + 1, 0);
    }
}

impl Default for DistanceField {
    /// An empty field (no cells); fill it with [`DistanceField::compute_into`].
    fn default() -> Self {
        Self {
            width: 0,
            height: 0,
            frame: GridFrame::new(1.0, 0),
            has_obstacles: false,
            sq: Arc::default(),
            scratch: Scratch::default(),
            bands: Vec::new(),
        }
    }
}

impl DistanceField {
    /// Computes the distance transform of `grid`'s obstacle cells; `frame` places it in the world
    /// for [`ClearanceField`].
    pub fn compute(grid: &OccupancyGrid, frame: GridFrame) -> Self {
        let mut field = Self::default();
        field.compute_into(grid, frame);
        field
    }

    /// Recomputes the transform for `grid` in place, reusing this field's buffers (no allocation
    /// when the map size does not grow).
    pub fn compute_into(&mut self, grid: &OccupancyGrid, frame: GridFrame) {
        self.compute_blocked(grid.width(), grid.height(), grid.blocked(), frame);
    }

    /// [`DistanceField::compute_into`] on exactly `threads` bands of rows, one thread each (1: the
    /// serial one-pass transform). `compute_into` picks the count itself (every core on maps of a
    /// million cells or more, one in the browser); this is for benchmarks that compare the two and
    /// for callers that must stay on their own thread. The result is the same for every count.
    pub fn compute_into_on_threads(&mut self, grid: &OccupancyGrid, frame: GridFrame, threads: usize) {
        self.compute_blocked_on(grid.width(), grid.height(), grid.blocked(), frame, threads.max(1));
    }

    /// The transform of a row-major slice of blocked flags (`width × height` of them), for callers
    /// that hold obstacle flags rather than an [`OccupancyGrid`] (a cost map assembled from its
    /// zones). A slice of another length is treated as a map without obstacles of that size.
    pub fn compute_from_blocked(width: u32, height: u32, blocked: &[bool], frame: GridFrame) -> Self {
        let mut field = Self::default();
        if blocked.len() == width as usize * height as usize {
            field.compute_blocked(width, height, blocked, frame);
        } else {
            field.compute_blocked(width, height, &vec![false; width as usize * height as usize], frame);
        }
        field
    }

    fn compute_blocked(&mut self, width: u32, height: u32, blocked: &[bool], frame: GridFrame) {
        let threads = threads_for(width as usize * height as usize);
        self.compute_blocked_on(width, height, blocked, frame, threads);
    }

    /// [`DistanceField::compute_blocked`] on `threads` bands of rows (1: the one-pass serial
    /// transform); the result is the same whatever the count.
    fn compute_blocked_on(&mut self, width: u32, height: u32, blocked: &[bool], frame: GridFrame, threads: usize) {
        let (w, h) = (width as usize, height as usize);
        self.width = width;
        self.height = height;
        self.frame = frame;
        // A cost map still holding the last distances keeps them: write new ones elsewhere.
        if Arc::get_mut(&mut self.sq).is_none() {
            self.sq = Arc::default();
        }
        let sq = Arc::make_mut(&mut self.sq);
        // Every element is overwritten below, so only a change of size needs filling.
        sq.resize(w * h, 0);
        self.has_obstacles = blocked.iter().any(|&b| b);
        if !self.has_obstacles {
            sq.fill(NO_OBSTACLE);
            return;
        }
        if threads > 1 && h > 1 {
            transform_in_bands(blocked, sq, w, h, threads.min(h), &mut self.bands);
            return;
        }
        let s = &mut self.scratch;
        s.col.clear();
        s.fit(w);
        // Downward sweep: distance to the nearest obstacle at or above, per column.
        for (row_blocked, row_out) in blocked.chunks_exact(w).zip(sq.chunks_exact_mut(w)) {
            for ((c, &b), out) in s.col.iter_mut().zip(row_blocked).zip(row_out.iter_mut()) {
                *c = if b { 0 } else { *c + 1 };
                *out = *c;
            }
        }
        // Upward sweep: the nearer of above and below gives the row's 1-D distances, and the row
        // is finished with its lower envelope at once, while it is still in cache.
        s.col.fill(FAR);
        for (row_blocked, row_out) in blocked.chunks_exact(w).zip(sq.chunks_exact_mut(w)).rev() {
            for (((c, &b), &down), g) in s.col.iter_mut().zip(row_blocked).zip(row_out.iter()).zip(s.row.iter_mut()) {
                *c = if b { 0 } else { *c + 1 };
                *g = down.min(*c);
            }
            lower_envelope_row(&s.row, row_out, &mut s.env, &mut s.start);
        }
    }

    /// Width in cells.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in cells.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The world frame the field was computed for.
    pub fn frame(&self) -> GridFrame {
        self.frame
    }

    /// True when the map had at least one obstacle cell (otherwise every distance is infinite).
    pub fn has_obstacles(&self) -> bool {
        self.has_obstacles
    }

    /// Row-major squared centre-to-centre distances to the nearest obstacle cell, [`NO_OBSTACLE`]
    /// on a map without obstacles.
    ///
    /// # Units
    /// Cells squared.
    pub fn squared(&self) -> &[u32] {
        &self.sq
    }

    /// [`DistanceField::squared`] shared rather than copied (the cost map keeps it).
    pub(crate) fn squared_shared(&self) -> Arc<Vec<u32>> {
        Arc::clone(&self.sq)
    }

    /// Squared centre-to-centre distance from `c` to the nearest obstacle cell; 0 for cells off the
    /// map (they count as blocked, as in [`OccupancyGrid::is_blocked`]), [`NO_OBSTACLE`] on a map
    /// without obstacles.
    ///
    /// # Units
    /// Cells squared.
    pub fn squared_cells(&self, c: Cell) -> u32 {
        if self.in_bounds(c) { self.sq[c.y as usize * self.width as usize + c.x as usize] } else { 0 }
    }

    /// Distance from the centre of `c` to the centre of the nearest obstacle cell: 0 on obstacles
    /// and off the map, `f64::INFINITY` on a map without obstacles.
    ///
    /// # Units
    /// Cells.
    pub fn cell_distance(&self, c: Cell) -> f64 {
        sq_to_distance(self.squared_cells(c))
    }

    fn in_bounds(&self, c: Cell) -> bool {
        c.x >= 0 && c.y >= 0 && (c.x as u32) < self.width && (c.y as u32) < self.height
    }

    fn centre_distance(&self, x: usize, y: usize) -> f64 {
        sq_to_distance(self.sq[y * self.width as usize + x])
    }

    /// Bilinear interpolation of the centre distances at continuous grid coordinates `(u, v)`
    /// measured from the centre of cell (0, 0) (so cell centres sit at integers), with `(u, v)`
    /// already clamped into the rectangle of centres. Returns the value and its derivatives by
    /// `u` and `v`, in cells and cells per cell.
    fn bilinear(&self, u: f64, v: f64) -> (f64, f64, f64) {
        let (w, h) = (self.width as usize, self.height as usize);
        let (x0, fx) = patch(u, w);
        let (y0, fy) = patch(v, h);
        let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
        let d00 = self.centre_distance(x0, y0);
        let d10 = self.centre_distance(x1, y0);
        let d01 = self.centre_distance(x0, y1);
        let d11 = self.centre_distance(x1, y1);
        let top = d00 + fx * (d10 - d00);
        let bottom = d01 + fx * (d11 - d01);
        let value = top + fy * (bottom - top);
        let du = if x1 == x0 { 0.0 } else { (1.0 - fy) * (d10 - d00) + fy * (d11 - d01) };
        let dv = if y1 == y0 { 0.0 } else { bottom - top };
        (value, du, dv)
    }

    /// Clearance and its gradient in one evaluation (what [`ClearanceField`] returns separately).
    ///
    /// # Units
    /// Metres, and metres per metre.
    pub fn clearance_and_gradient(&self, p: Point) -> (f64, Vec2) {
        if !p.is_finite() || self.sq.is_empty() {
            // Conservative: an undefined position is treated as touching an obstacle.
            return (0.0, Vec2::ZERO);
        }
        if !self.has_obstacles {
            return (f64::INFINITY, Vec2::ZERO);
        }
        let res = self.frame.resolution_m;
        let g = self.frame.world_to_grid(p);
        let (u, v) = (g.x - 0.5, g.y - 0.5);
        if !(res.is_finite() && res > 0.0) || u.is_nan() || v.is_nan() {
            // An unusable frame places nothing: assume the worst.
            return (0.0, Vec2::ZERO);
        }
        if u.is_infinite() || v.is_infinite() {
            // A finite point so far away that grid coordinates overflow: no obstacle is near.
            return (f64::INFINITY, Vec2::ZERO);
        }
        let (max_u, max_v) = ((self.width - 1) as f64, (self.height - 1) as f64);
        let (cu, cv) = (u.clamp(0.0, max_u), v.clamp(0.0, max_v));
        let (centre, mut du, mut dv) = self.bilinear(cu, cv);
        // Past the outermost centres the field continues with slope 1 along the outward offset:
        // a 1-Lipschitz extension, so optimisers see neither a cliff nor a flat plateau there.
        let (ou, ov) = (u - cu, v - cv);
        let out = ou.hypot(ov);
        let mut value = centre + out;
        if out > 0.0 {
            if ou != 0.0 {
                du = ou / out;
            }
            if ov != 0.0 {
                dv = ov / out;
            }
        }
        value -= 0.5;
        if value <= 0.0 {
            return (0.0, Vec2::ZERO);
        }
        // u grows with world x; v (rows) grows against world y. The metre factors cancel.
        (value * res, Vec2::new(du, -dv))
    }
}

/// Implemented on the distance field as follows.
///
/// `clearance_m(p)` = `max(0, D(p) − ½) · resolution`, where `D` is the bilinear interpolation of the
/// exact centre-to-centre distances at the four cell centres around `p` (past the outermost centres,
/// `D` grows by the distance to the clamped point). Subtracting half a cell turns the distance to
/// the nearest obstacle *centre* into the distance to that obstacle cell's *boundary*.
///
/// # Exactness
/// - At a cell centre, `D` is exact. The true distance from the centre to the nearest obstacle
///   square lies between `D − √2/2` and `D − ½`; the returned `D − ½` equals it when the nearest
///   obstacle is straight along a row or column, and exceeds it by at most (√2 − 1)/2 ≈ 0.21 cell
///   otherwise.
/// - Between centres, `D` interpolates a 1-Lipschitz function, so it is continuous and within
///   √2/2 cell of the centre distance at `p`: overall the clearance is within (√2 − ½) cell of the
///   true distance to the obstacle squares (tested against brute force).
/// - `gradient(p)` is the exact derivative of this `clearance_m` inside each bilinear patch (cell
///   centres form the patch corners); it jumps across patch edges, and is zero where the clearance
///   is clamped to 0 (inside obstacles), on maps without obstacles, and for non-finite `p`.
/// - A non-finite `p` (or a frame with zero resolution) gives clearance 0 (treated as a collision);
///   an obstacle-free map, or a point so far off that its grid coordinates overflow, gives
///   `f64::INFINITY`. The gradient is always finite.
impl ClearanceField for DistanceField {
    fn clearance_m(&self, p: Point) -> f64 {
        self.clearance_and_gradient(p).0
    }

    fn gradient(&self, p: Point) -> Vec2 {
        self.clearance_and_gradient(p).1
    }

    fn clearance_and_gradient(&self, p: Point) -> (f64, Vec2) {
        DistanceField::clearance_and_gradient(self, p)
    }
}

fn sq_to_distance(sq: u32) -> f64 {
    if sq == NO_OBSTACLE { f64::INFINITY } else { (sq as f64).sqrt() }
}

/// The lower-left corner index and fraction of the bilinear patch holding `t ∈ [0, n − 1]`.
fn patch(t: f64, n: usize) -> (usize, f64) {
    if n < 2 {
        return (0, 0.0);
    }
    let i = (t.floor() as usize).min(n - 2);
    (i, t - i as f64)
}

/// Writes one row of the squared EDT, `out[x] = min_q ((x − q)² + g[q]²)`, from the row's 1-D column
/// distances `g` (one row of the Felzenszwalb–Huttenlocher lower envelope). Columns whose `g` is
/// `FAR` or more hold no obstacle and are left out; a row where every column is so gets
/// [`NO_OBSTACLE`].
///
/// The envelope is kept as parabola roots `q` with `f = g² + q²`. Where parabola `b` drops below
/// parabola `a < b` is `s(a, b) = (f_b − f_a) / 2(b − a)`. Building the envelope compares such
/// boundaries cross-multiplied in integers (below 2⁴⁸ on the largest map, so exact); filling the row
/// needs `⌊s⌋` only where it lies on the row (|s| ≤ 8192), where a correctly rounded `f64` quotient
/// cannot cross an integer (the quotient's distance to the next integer is at least 1 / 2(b − a),
/// far above its rounding error), so that is exact too.
fn lower_envelope_row(g: &[u32], out: &mut [u32], env: &mut [Parabola], start: &mut [u32]) {
    let mut columns = g.iter().enumerate().filter(|&(_, &gq)| gq < FAR);
    let Some((first, &g0)) = columns.next() else {
        out.fill(NO_OBSTACLE);
        return;
    };
    let f = |q: usize, gq: u32| gq as i64 * gq as i64 + (q * q) as i64;
    env[0] = Parabola { q: first as i64, f: f(first, g0) };
    let mut k = 0usize; // index of the last envelope parabola
    for (q, &gq) in columns {
        let new = Parabola { q: q as i64, f: f(q, gq) };
        // Pop parabolas that the new one hides completely: s(env[k], new) ≤ s(env[k−1], env[k]).
        while k > 0 {
            let (b, a) = (env[k], env[k - 1]);
            if (new.f - b.f) * (b.q - a.q) <= (b.f - a.f) * (new.q - b.q) {
                k -= 1;
            } else {
                break;
            }
        }
        k += 1;
        env[k] = new;
    }
    let w = out.len();
    // Integer start of each parabola's stretch, dropping those that hold no whole column, so that
    // the fill below advances by at most one parabola per column and needs no inner loop.
    let mut kept = 0usize;
    let mut lo = 0usize;
    for j in 0..=k {
        let p = env[j];
        // Parabola j is the lowest from `lo` up to (not including) the first x past s(j, j + 1).
        let hi = if j == k {
            w
        } else {
            let n = env[j + 1];
            let s = ((n.f - p.f) as f64 / (2 * (n.q - p.q)) as f64).clamp(-1.0, w as f64);
            // ⌊s⌋ + 1 by truncation (`f64::floor` is a library call on baseline x86-64).
            let t = s as i64;
            let floor = if (t as f64) > s { t - 1 } else { t };
            ((floor + 1).max(0) as usize).clamp(lo, w)
        };
        env[kept] = p;
        start[kept] = lo as u32;
        kept += (hi > lo) as usize;
        lo = hi;
    }
    start[kept] = w as u32;
    let mut j = 0usize;
    for (x, o) in out.iter_mut().enumerate() {
        j += (x as u32 >= start[j + 1]) as usize;
        let (p, xi) = (env[j], x as i64);
        // g² + (x − q)² = f − 2xq + x²; at most 2 · 8191² on the largest map, well inside u32.
        *o = (p.f - 2 * xi * p.q + xi * xi) as u32;
    }
}

/// Maps of at least this many cells are transformed on several threads (native builds only):
/// below it, starting the threads costs about what they save.
const PARALLEL_MIN_CELLS: usize = 1 << 20;

/// How many threads transform a map of `cells` cells: all the cores on big maps, one in the
/// browser (the page's module has no threads) and on small maps.
fn threads_for(cells: usize) -> usize {
    if cfg!(target_arch = "wasm32") || cells < PARALLEL_MIN_CELLS {
        1
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get().min(8))
    }
}

/// The squared EDT of `blocked` (`w × h`, with obstacles) into `sq`, in `bands` bands of rows,
/// one thread each. The column sweeps run down and then up every band on its own, starting from
/// "no obstacle"; the value a sweep would have carried in from the bands above (below) is then
/// worked out band after band from each band's edge row (one row of work per band) and folded
/// in with a `min`, because a band's own sweep value and the carried one plus the rows walked are
/// the two candidates for the nearest obstacle in that direction. Rows are then finished with
/// their lower envelope, band by band in parallel: the same integers as the serial transform.
fn transform_in_bands(blocked: &[bool], sq: &mut [u32], w: usize, h: usize, bands: usize, scratch: &mut Vec<Scratch>) {
    let rows = h.div_ceil(bands);
    let bands = h.div_ceil(rows);
    scratch.resize_with(bands, Scratch::default);
    for s in scratch.iter_mut() {
        s.fit(w);
        s.edge.resize(w, FAR);
        s.carry.resize(w, FAR);
    }
    let band_rows = |b: usize| rows.min(h - b * rows) as u32;
    // Down: each band's own sweep; its last row's values are its edge.
    let parts = sq.chunks_mut(rows * w).zip(blocked.chunks(rows * w)).zip(scratch.iter_mut());
    on_threads(parts, |((out, blk), s)| {
        s.col.fill(FAR);
        for (row_blocked, row_out) in blk.chunks_exact(w).zip(out.chunks_exact_mut(w)) {
            for ((c, &b), o) in s.col.iter_mut().zip(row_blocked).zip(row_out.iter_mut()) {
                *c = if b { 0 } else { *c + 1 };
                *o = *c;
            }
        }
        s.edge.copy_from_slice(&s.col);
    });
    // The value the downward sweep carries into each band: at the last row of the band above.
    scratch[0].carry.fill(FAR);
    for b in 1..bands {
        let (above, this) = scratch.split_at_mut(b);
        let (prev, n) = (&above[b - 1], band_rows(b - 1));
        for ((c, &e), &p) in this[0].carry.iter_mut().zip(&prev.edge).zip(&prev.carry) {
            *c = e.min(p + n);
        }
    }
    // Up, with the down values completed (own value or carried one plus the rows walked): each
    // band's own upward sweep; its first row's values are its edge.
    let parts = sq.chunks_mut(rows * w).zip(blocked.chunks(rows * w)).zip(scratch.iter_mut());
    on_threads(parts, |((out, blk), s)| {
        s.col.fill(FAR);
        for (i, (row_blocked, row_out)) in blk.chunks_exact(w).zip(out.chunks_exact_mut(w)).enumerate().rev() {
            let walked = i as u32 + 1;
            for (((c, &b), o), &carry) in s.col.iter_mut().zip(row_blocked).zip(row_out.iter_mut()).zip(&s.carry) {
                *c = if b { 0 } else { *c + 1 };
                *o = (*o).min(carry + walked).min(*c);
            }
        }
        s.edge.copy_from_slice(&s.col);
    });
    // The value the upward sweep carries into each band: at the first row of the band below.
    scratch[bands - 1].carry.fill(FAR);
    for b in (0..bands - 1).rev() {
        let (this, below) = scratch.split_at_mut(b + 1);
        let (next, n) = (&below[0], band_rows(b + 1));
        for ((c, &e), &p) in this[b].carry.iter_mut().zip(&next.edge).zip(&next.carry) {
            *c = e.min(p + n);
        }
    }
    // Every row's 1-D distances are complete with the upward carry: finish with the envelopes.
    on_threads(sq.chunks_mut(rows * w).zip(scratch.iter_mut()), |(out, s)| {
        let n = out.len() / w;
        for (i, row_out) in out.chunks_exact_mut(w).enumerate() {
            let walked = (n - i) as u32;
            for ((g, &o), &carry) in s.row.iter_mut().zip(row_out.iter()).zip(&s.carry) {
                *g = o.min(carry + walked);
            }
            lower_envelope_row(&s.row, row_out, &mut s.env, &mut s.start);
        }
    });
}

/// Runs `work` on every item, each on a thread of its own (the first on the calling thread, and
/// any whose thread cannot be started there too), and returns when all are done.
fn on_threads<T: Send>(items: impl Iterator<Item = T>, work: impl Fn(T) + Sync) {
    fn take<T>(slot: &Mutex<Option<T>>) -> Option<T> {
        slot.lock().ok().and_then(|mut s| s.take())
    }
    let slots: Vec<Mutex<Option<T>>> = items.map(|t| Mutex::new(Some(t))).collect();
    let work = &work;
    std::thread::scope(|scope| {
        for slot in slots.iter().skip(1) {
            let run = move || {
                if let Some(t) = take(slot) {
                    work(t);
                }
            };
            if std::thread::Builder::new().spawn_scoped(scope, run).is_err()
                && let Some(t) = take(slot)
            {
                work(t);
            }
        }
        if let Some(t) = slots.first().and_then(take) {
            work(t);
        }
    });
}

/// One parabola of the lower envelope: root column `q` and `f = g² + q²`.
#[derive(Clone, Copy, Debug, Default)]
struct Parabola {
    q: i64,
    f: i64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_row_envelope_matches_a_direct_minimum() {
        let g = [FAR, 3, FAR, 0, 2, FAR, FAR, 1];
        let mut out = [0u32; 8];
        let (mut env, mut start) = ([Parabola::default(); 8], [0u32; 9]);
        lower_envelope_row(&g, &mut out, &mut env, &mut start);
        for (x, &o) in out.iter().enumerate() {
            let want = (0..g.len())
                .filter(|&q| g[q] < FAR)
                .map(|q| (x.abs_diff(q) as u32).pow(2) + g[q] * g[q])
                .min()
                .unwrap();
            assert_eq!(o, want, "x = {x}");
        }
        let mut out = [7u32; 3];
        lower_envelope_row(&[FAR, FAR + 5, FAR + 8192], &mut out, &mut env, &mut start);
        assert_eq!(out, [NO_OBSTACLE; 3]);
    }

    /// The banded transform (several threads) gives the serial transform's integers on maps of
    /// every shape, with bands that hold no obstacle (so carries cross several bands) and bands of
    /// one row.
    #[test]
    fn banded_transform_equals_the_serial_one() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let frame = GridFrame::new(1.0, 1);
        for case in 0..300 {
            let w = 1 + (next() % 40) as u32;
            let h = 2 + (next() % 40) as u32;
            let density = [0.002, 0.02, 0.2, 0.6][case % 4];
            let mut blocked: Vec<bool> = (0..w * h).map(|_| (next() % 10_000) as f64 / 10_000.0 < density).collect();
            if case % 5 == 0 {
                // One obstacle only, in the first or last row: every other band carries.
                blocked.fill(false);
                let x = (next() % w as u64) as usize;
                let y = if case % 10 == 0 { 0 } else { h as usize - 1 };
                blocked[y * w as usize + x] = true;
            }
            let mut serial = DistanceField::default();
            serial.compute_blocked_on(w, h, &blocked, frame, 1);
            for threads in [2, 3, 5, h as usize] {
                let mut banded = DistanceField::default();
                banded.compute_blocked_on(w, h, &blocked, frame, threads);
                assert_eq!(banded.squared(), serial.squared(), "{w}×{h}, {threads} bands, case {case}");
            }
        }
    }

    #[test]
    fn one_cell_maps() {
        let free = OccupancyGrid::new(1, 1).unwrap();
        let f = DistanceField::compute(&free, GridFrame::new(1.0, 1));
        assert_eq!(f.cell_distance(Cell::new(0, 0)), f64::INFINITY);
        let blocked = OccupancyGrid::from_picture("#").unwrap();
        let f = DistanceField::compute(&blocked, GridFrame::new(1.0, 1));
        assert_eq!(f.squared_cells(Cell::new(0, 0)), 0);
        assert_eq!(f.clearance_m(Point::new(0.5, 0.5)), 0.0);
        // Two cells right of the obstacle's centre: 2 − ½ cell from its boundary... by the extension.
        assert!((f.clearance_m(Point::new(2.5, 0.5)) - 1.5).abs() < 1e-12);
    }
}
