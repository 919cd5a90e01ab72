//! Exact clearance: the distance from a point, a segment or a polyline to the nearest
//! obstacle-cell centre, in time that does not grow with the emptiness of the map.
//!
//! Clearance here is the Euclidean distance to the nearest obstacle-cell *centre*, the measure of
//! the distance transform ([`crate::distance::DistanceField`]; a cell next to an obstacle has
//! clearance 1). It sits below the stages that need it: pruning (the optional minimum clearance of
//! a shortcut), the spline (its samples keep the inner width) and the metrics (minimum clearance
//! of every stage's path), so all three speak of the same number.
//!
//! Coordinates are continuous grid coordinates: columns and rows from the top, cell `(x, y)`
//! covering `[x, x+1) × [y, y+1)` ([`GridFrame::world_to_grid`]).
//!
//! # Far field from the distance transform, exact geometry near the answer
//! The cost map keeps the exact squared distance `D(c)²` from every cell centre to the nearest
//! obstacle centre ([`CostMap::obstacle_distance_sq`]). For a point `p` in (or nearest to) cell `c`
//! at `r = |p − centre(c)|`, the triangle inequality gives `D(c) − r ≤ d(p) ≤ D(c) + r`: an O(1)
//! bracket of width at most `2r ≤ √2` for points on the map. The exact answer is then found by
//! visiting only the obstacle centres in that annulus around `p`, row by row (about `2π D · √2`
//! cells, a thin ring instead of the whole disc), and the ring shrinks to the best distance found.
//! A query that only asks "is the clearance at least `limit`?" ([`clearance_below_cells`]) is
//! answered from the bracket alone unless it straddles the limit, and then only near obstacles.
//!
//! Minima over many points or over a polyline ([`polyline_clearance_cells`],
//! [`min_clearance_of_points_cells`]) are a branch and bound: every piece of the path (at most
//! [`PIECE_CELLS`] long) has its O(1) lower bound; the piece in the cell nearest to an obstacle
//! is measured exactly first, and then, in order along the path, only the pieces whose bound is
//! below the best exact value so far (two passes over the path, no list of pieces, no sort).

use crate::distance::ClearanceField;
use crate::geom::{Cell, Point, Vec2};
use crate::grid::GridFrame;
use crate::risk::{CostMap, Zone};
use crate::threads;

/// Points from which [`ObstacleClearance::min_clearance_over_m`] takes two halves side by side
/// (about 40 ns a point: a third of a millisecond).
const PARALLEL_MIN_POINTS: usize = 8_192;

/// Longest piece a polyline is cut into for the branch and bound of its minimum clearance: a
/// piece's bound is within half its length (plus the bracket) of its true clearance.
///
/// # Units
/// Cells.
pub const PIECE_CELLS: f64 = 0.5;

/// Rounding margin of the annulus bounds (distances are exact square roots of integers or plain
/// `f64` geometry; this only keeps a candidate on the edge from being skipped).
const EPS: f64 = 1e-9;

/// One piece in this many is looked at for the seed of the branch and bound.
const SEED_STRIDE: usize = 4;

/// Centre of a cell in continuous grid coordinates (columns, rows from the top; cell `(x, y)`
/// covers `[x, x+1) × [y, y+1)`, as in [`GridFrame::world_to_grid`]).
pub fn cell_point(c: Cell) -> Vec2 {
    Vec2::new(c.x as f64 + 0.5, c.y as f64 + 0.5)
}

/// Distance from `p` to the closest point of the segment `a → b` (a point when `a == b`).
///
/// # Units
/// Those of the points.
pub fn point_segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let d = b - a;
    let len2 = d.length_squared();
    let t = if len2 > 0.0 { ((p - a).dot(d) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + d * t)).length()
}

/// The on-map cell nearest to `p`, `p`'s distance to its centre and the centre's distance to
/// the nearest obstacle, or `None` on a map without obstacles (or without cells).
fn anchor(map: &CostMap, p: Vec2) -> Option<(f64, f64)> {
    if !map.has_obstacles() || !p.is_finite() {
        return None;
    }
    let clamp = |v: f64, n: u32| (v.floor().max(0.0).min(n as f64 - 1.0)) as i32;
    let c = Cell::new(clamp(p.x, map.width()), clamp(p.y, map.height()));
    let sq = map.obstacle_distance_sq(c)?;
    Some(((p - cell_point(c)).length(), (sq as f64).sqrt()))
}

/// O(1) bounds `(lower, upper)` on the clearance of `p` from the map's distance transform:
/// `D(c) ∓ |p − centre(c)|` for the cell `c` nearest `p`. Both infinite without obstacles.
///
/// # Units
/// Cells.
pub fn clearance_bounds_cells(map: &CostMap, p: Vec2) -> (f64, f64) {
    match anchor(map, p) {
        None => (f64::INFINITY, f64::INFINITY),
        Some((r, d)) => ((d - r).max(0.0), d + r),
    }
}

/// The obstacle centre nearest to the segment `a → b` (a point when `a == b`) among those closer
/// than `cap`, with its distance; `None` when there is none (or no obstacle at all).
///
/// Visits the obstacle centres in the annulus around the segment's midpoint `m` (half-length
/// `h`) between `D(c) − |m − c| − h` and `min(cap, D(c) + |m − c|) + h`, nearest rows first, and
/// shrinks the outer radius to the best distance found. Cost: about the annulus' area, which is
/// small for short segments (`h` ≤ half a [`PIECE_CELLS`] piece in the callers below) and for
/// caps near obstacles.
fn nearest_within(map: &CostMap, a: Vec2, b: Vec2, cap: f64) -> Option<(Cell, f64)> {
    let m = (a + b) * 0.5;
    let h = 0.5 * (b - a).length();
    let (r, d) = anchor(map, m)?;
    // d(m) ≥ D − r, and every point of the segment is within h of m.
    let lo = d - r - h - EPS;
    let mut hi = cap.min(d + r) + h + EPS;
    if !hi.is_finite() || lo > hi {
        return None;
    }
    let (w, hgt) = (map.width() as i64, map.height() as i64);
    let mut best: Option<(Cell, f64)> = None;
    // Rows by increasing distance from m.y: the row of m, then alternately below and above.
    let row0 = (m.y - 0.5).round() as i64;
    let mut k = 0i64;
    loop {
        let y = if k % 2 == 0 { row0 + k / 2 } else { row0 - (k + 1) / 2 };
        k += 1;
        let dy = (y as f64 + 0.5 - m.y).abs();
        // Rows are visited in non-decreasing |dy| (up to the half-row offset of m).
        if dy > hi + 1.0 {
            break;
        }
        if y < 0 || y >= hgt || dy > hi {
            continue;
        }
        let outer = (hi * hi - dy * dy).max(0.0).sqrt();
        let x_lo = ((m.x - outer - 0.5).ceil() as i64).max(0);
        let x_hi = ((m.x + outer - 0.5).floor() as i64).min(w - 1);
        if x_lo > x_hi {
            continue;
        }
        // The disc of radius lo holds no obstacle centre: skip its chord of this row.
        let (skip_lo, skip_hi) = if lo > dy {
            let inner = (lo * lo - dy * dy).sqrt();
            ((m.x - inner - 0.5).ceil() as i64, (m.x + inner - 0.5).floor() as i64)
        } else {
            (1, 0)
        };
        let visit = |x: i64, best: &mut Option<(Cell, f64)>, hi: &mut f64| {
            let c = Cell::new(x as i32, y as i32);
            if map.zone(c) == Zone::Obstacle {
                let dist = point_segment_distance(cell_point(c), a, b);
                if dist < cap && best.is_none_or(|(_, bd)| dist < bd) {
                    *best = Some((c, dist));
                    *hi = hi.min(dist + h + EPS);
                }
            }
        };
        if skip_lo > skip_hi {
            for x in x_lo..=x_hi {
                visit(x, &mut best, &mut hi);
            }
        } else {
            for x in x_lo..=x_hi.min(skip_lo - 1) {
                visit(x, &mut best, &mut hi);
            }
            for x in x_lo.max(skip_hi + 1)..=x_hi {
                visit(x, &mut best, &mut hi);
            }
        }
    }
    best
}

/// The nearest obstacle-cell centre to `p` (continuous grid coordinates) and its distance, or
/// `None` when the map has no obstacle cell. Only cells of the map count: the map border is not
/// an obstacle for clearance. Exact; see the module docs for the cost.
///
/// # Units
/// Cells.
pub fn nearest_obstacle(map: &CostMap, p: Vec2) -> Option<(Cell, f64)> {
    nearest_within(map, p, p, f64::INFINITY)
}

/// Distance from `p` (continuous grid coordinates) to the nearest obstacle-cell centre;
/// infinite on a map without obstacles.
///
/// # Units
/// Cells.
pub fn clearance_cells(map: &CostMap, p: Vec2) -> f64 {
    nearest_obstacle(map, p).map_or(f64::INFINITY, |(_, d)| d)
}

/// The clearance of `p` where it is below `limit`, exactly; elsewhere some value ≥ `limit`
/// (infinity without obstacles). O(1) unless the bracket of [`clearance_bounds_cells`]
/// straddles `limit`.
///
/// # Units
/// Cells.
pub fn clearance_below_cells(map: &CostMap, p: Vec2, limit: f64) -> f64 {
    let (lo, up) = clearance_bounds_cells(map, p);
    if lo >= limit {
        return lo;
    }
    if up < limit {
        return clearance_cells(map, p);
    }
    nearest_within(map, p, p, limit).map_or(limit.max(lo), |(_, d)| d)
}

/// What a minimum is taken over: the points of a polyline, or separate points.
#[derive(Clone, Copy)]
enum Pieces<'a> {
    /// Every point of the polyline through these vertices.
    Polyline(&'a [Vec2]),
    /// These points only.
    Points(&'a [Vec2]),
}

impl Pieces<'_> {
    /// Calls `f(p, q, h)` for every piece `p → q`, in order: the polyline's segments cut into
    /// pieces at most [`PIECE_CELLS`] long (`h` at least half a piece's length), or each point as
    /// a piece of length 0.
    fn for_each(self, mut f: impl FnMut(Vec2, Vec2, f64)) {
        match self {
            Pieces::Polyline(points) => for_each_piece(points, f),
            Pieces::Points(points) => points.iter().for_each(|&p| f(p, p, 0.0)),
        }
    }
}

/// Calls `f(p, q, h)` for every piece `p → q` of the polyline (at most [`PIECE_CELLS`] long
/// each, `h` at least half its length), in order.
fn for_each_piece(points: &[Vec2], mut f: impl FnMut(Vec2, Vec2, f64)) {
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b - a).length();
        let n = ((len / PIECE_CELLS).ceil() as usize).clamp(1, 1 << 24);
        // Rounding of the endpoints below moves them by far less than this margin.
        let h = 0.5 * len / n as f64 * (1.0 + 1e-12);
        if n == 1 {
            // The endpoints of the loop below for i = 0, n = 1, without its divisions.
            f(a + (b - a) * 0.0, a + (b - a) * 1.0, h);
            continue;
        }
        for i in 0..n {
            let (p, q) = (a + (b - a) * (i as f64 / n as f64), a + (b - a) * ((i + 1) as f64 / n as f64));
            f(p, q, h);
        }
    }
}

/// The cell of the distance transform that anchors the bounds of `p` (the on-map cell nearest
/// to it), or `None` for a point that is not finite.
fn anchor_cell(map: &CostMap, p: Vec2) -> Option<Cell> {
    if !p.is_finite() {
        return None;
    }
    let clamp = |v: f64, n: u32| (v.floor().max(0.0).min(n as f64 - 1.0)) as i32;
    Some(Cell::new(clamp(p.x, map.width()), clamp(p.y, map.height())))
}

/// The smallest exact clearance over the pieces of a polyline (points when `h` is 0): a branch
/// and bound in two passes and no sort.
///
/// The first pass finds, among every [`SEED_STRIDE`]-th piece, the one in the cell nearest to an
/// obstacle (no square root: the squared distances are integers) and measures it exactly: a
/// value close to the minimum. The
/// second visits every piece in order and measures only those whose O(1) lower bound
/// `D(c) − |m − centre(c)| − h` is below the best value so far, comparing squares (and the
/// square root of `D(c)²` only when the cell changes). Bounds are lower bounds and the exact
/// queries exact, so the result is the exact minimum whatever the order of the visits.
fn min_over_pieces(map: &CostMap, pieces: Pieces<'_>) -> f64 {
    let mut seed: Option<(u32, Vec2, Vec2)> = None;
    let mut count = 0usize;
    pieces.for_each(|p, q, _| {
        // Every fourth piece is enough for a seed near the minimum (a curve's minimum spans many
        // consecutive pieces); the seed only saves work, the result does not depend on it.
        count += 1;
        if (count - 1) % SEED_STRIDE != 0 {
            return;
        }
        let m = (p + q) * 0.5;
        if let Some(sq) = anchor_cell(map, m).and_then(|c| map.obstacle_distance_sq(c))
            && seed.is_none_or(|(best, _, _)| sq < best)
        {
            seed = Some((sq, p, q));
        }
    });
    // Without a seed (no finite piece among those looked at) every piece is measured.
    let mut best =
        seed.and_then(|(_, p, q)| nearest_within(map, p, q, f64::INFINITY)).map_or(f64::INFINITY, |(_, d)| d);
    let mut last: Option<(Cell, f64)> = None;
    pieces.for_each(|p, q, h| {
        let m = (p + q) * 0.5;
        let Some(c) = anchor_cell(map, m) else {
            return;
        };
        let d = match last {
            Some((lc, d)) if lc == c => d,
            _ => {
                let Some(sq) = map.obstacle_distance_sq(c) else {
                    return;
                };
                let d = (sq as f64).sqrt();
                last = Some((c, d));
                d
            }
        };
        // Is max(d − r, 0) − h < best (with a margin for rounding)? With t = best + h:
        // always when t > d, never when t ≤ 0, else exactly when r > d − t.
        let t = best + h + EPS;
        let visit = if t > d {
            true
        } else if t <= 0.0 {
            false
        } else {
            let r2 = (m - cell_point(c)).length_squared();
            r2 > (d - t) * (d - t)
        };
        if visit && let Some((_, dist)) = nearest_within(map, p, q, best) {
            best = dist;
        }
    });
    best
}

/// Minimum over the segment `a → b` (continuous grid coordinates) of the distance to the nearest
/// obstacle-cell centre; infinite on a map without obstacles. Exact.
///
/// # Units
/// Cells.
pub fn segment_clearance_cells(map: &CostMap, a: Vec2, b: Vec2) -> f64 {
    polyline_clearance_cells(map, &[a, b])
}

/// Minimum clearance of a polyline given in continuous grid coordinates (every point of it, not
/// only its vertices); a single point gives its own clearance, no point gives infinity. Exact.
///
/// # Units
/// Cells.
pub fn polyline_clearance_cells(map: &CostMap, points: &[Vec2]) -> f64 {
    if !map.has_obstacles() {
        return f64::INFINITY;
    }
    match points {
        [] => f64::INFINITY,
        [p] => clearance_cells(map, *p),
        _ => min_over_pieces(map, Pieces::Polyline(points)),
    }
}

/// Minimum clearance over a set of points (curve samples), exact; infinity for none.
///
/// # Units
/// Cells.
pub fn min_clearance_of_points_cells(map: &CostMap, points: &[Vec2]) -> f64 {
    if !map.has_obstacles() {
        return f64::INFINITY;
    }
    min_over_pieces(map, Pieces::Points(points))
}

/// Calls `f` for every cell whose centre may lie within `radius` of the segment `a → b`
/// (continuous grid coordinates), column by column, clipped to the map.
fn cells_near_segment(map: &CostMap, a: Vec2, b: Vec2, radius: f64, mut f: impl FnMut(Cell)) {
    let (w, h) = (map.width() as i64, map.height() as i64);
    let x_lo = ((a.x.min(b.x) - radius - 0.5).floor() as i64).max(0);
    let x_hi = ((a.x.max(b.x) + radius - 0.5).ceil() as i64).min(w - 1);
    for x in x_lo..=x_hi {
        // The part of the segment whose x lies within `radius` of this column's centre line.
        let xc = x as f64 + 0.5;
        let (lo, hi) = (xc - radius, xc + radius);
        let d = b - a;
        let (t0, t1) = if d.x.abs() < 1e-15 {
            if a.x < lo || a.x > hi { continue } else { (0.0, 1.0) }
        } else {
            let (ta, tb) = ((lo - a.x) / d.x, (hi - a.x) / d.x);
            (ta.min(tb).max(0.0), ta.max(tb).min(1.0))
        };
        if t0 > t1 {
            continue;
        }
        let (y0, y1) = (a.y + d.y * t0, a.y + d.y * t1);
        let y_lo = ((y0.min(y1) - radius - 0.5).floor() as i64).max(0);
        let y_hi = ((y0.max(y1) + radius - 0.5).ceil() as i64).min(h - 1);
        for y in y_lo..=y_hi {
            f(Cell::new(x as i32, y as i32));
        }
    }
}

/// True when every point of the segment `a → b` (continuous grid coordinates) keeps at least
/// `min_cells` from every obstacle-cell centre. Cost: the cells within `min_cells` of the segment.
///
/// # Units
/// `min_cells` in cells.
pub fn segment_keeps(map: &CostMap, a: Vec2, b: Vec2, min_cells: f64) -> bool {
    let mut ok = true;
    cells_near_segment(map, a, b, min_cells, |c| {
        if ok && map.zone(c) == Zone::Obstacle && point_segment_distance(cell_point(c), a, b) < min_cells {
            ok = false;
        }
    });
    ok
}

/// [`segment_keeps`] for the segment between the centres of cells `a` and `b`.
///
/// # Units
/// `min_cells` in cells.
pub fn segment_keeps_clearance(map: &CostMap, a: Cell, b: Cell, min_cells: f64) -> bool {
    segment_keeps(map, cell_point(a), cell_point(b), min_cells)
}

/// The exact clearance of a cost map's obstacle cells as a [`ClearanceField`] in metres: the
/// distance from a world point to the nearest obstacle-cell centre, the measure the metrics and
/// the spline stage agree on. Queries use the map's distance transform for the far field (see
/// the module docs), so their cost does not grow with the distance to the nearest obstacle when
/// only a bound is needed ([`ClearanceField::clearance_and_gradient_below`],
/// [`ClearanceField::clearance_lower_bound_m`]).
#[derive(Clone, Copy, Debug)]
pub struct ObstacleClearance<'a> {
    /// The map whose [`Zone::Obstacle`] cells count.
    pub map: &'a CostMap,
    /// Where the map sits in the world.
    pub frame: GridFrame,
}

impl ObstacleClearance<'_> {
    fn away(&self, p: Point, nearest: Option<(Cell, f64)>) -> Vec2 {
        match nearest {
            Some((c, d)) if d > 0.0 => (p - self.frame.cell_center(c)) / (p - self.frame.cell_center(c)).length(),
            _ => Vec2::ZERO,
        }
    }
}

impl ClearanceField for ObstacleClearance<'_> {
    fn clearance_m(&self, p: Point) -> f64 {
        clearance_cells(self.map, self.frame.world_to_grid(p)) * self.frame.resolution_m
    }

    fn gradient(&self, p: Point) -> Vec2 {
        self.away(p, nearest_obstacle(self.map, self.frame.world_to_grid(p)))
    }

    fn clearance_and_gradient(&self, p: Point) -> (f64, Vec2) {
        let nearest = nearest_obstacle(self.map, self.frame.world_to_grid(p));
        (nearest.map_or(f64::INFINITY, |(_, d)| d * self.frame.resolution_m), self.away(p, nearest))
    }

    fn clearance_and_gradient_below(&self, p: Point, limit_m: f64) -> (f64, Vec2) {
        let res = self.frame.resolution_m;
        let q = self.frame.world_to_grid(p);
        let limit = limit_m / res;
        let (lo, _) = clearance_bounds_cells(self.map, q);
        if lo >= limit {
            return (lo * res, Vec2::ZERO);
        }
        match nearest_within(self.map, q, q, limit) {
            Some(n) => (n.1 * res, self.away(p, Some(n))),
            None => (limit_m.max(lo * res), Vec2::ZERO),
        }
    }

    fn clearance_lower_bound_m(&self, p: Point) -> f64 {
        clearance_bounds_cells(self.map, self.frame.world_to_grid(p)).0 * self.frame.resolution_m
    }

    /// [`min_clearance_of_points_cells`] of the points in grid coordinates, in metres: the same
    /// exact minimum as the generic branch and bound (scaling by the resolution keeps the order
    /// of the values), in one pass over the distance transform.
    ///
    /// A long curve's points (a maze's kilometre of spline samples) are taken in two halves side
    /// by side (on another thread, natively): a minimum is the same however the points are split.
    fn min_clearance_over_m(&self, points: &[Point]) -> f64 {
        let min_cells = |part: &[Point]| {
            let grid: Vec<Vec2> = part.iter().map(|&p| self.frame.world_to_grid(p)).collect();
            min_clearance_of_points_cells(self.map, &grid)
        };
        let cells = if points.len() < PARALLEL_MIN_POINTS {
            min_cells(points)
        } else {
            let (a, b) = points.split_at(points.len() / 2);
            let (ca, cb) = threads::join(|| min_cells(a), || min_cells(b));
            ca.min(cb)
        };
        cells * self.frame.resolution_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::OccupancyGrid;

    fn map(picture: &str) -> CostMap {
        CostMap::uniform(&OccupancyGrid::from_picture(picture).unwrap())
    }

    /// The branch and bound as first written: every piece with its bound in a list, visited
    /// from the lowest bound up (the oracle of the two-pass version).
    fn min_over_sorted_pieces(map: &CostMap, pieces: Pieces<'_>) -> f64 {
        let mut list: Vec<(f64, Vec2, Vec2)> = Vec::new();
        pieces.for_each(|p, q, _| {
            let bound = clearance_bounds_cells(map, (p + q) * 0.5).0 - 0.5 * (q - p).length();
            list.push((bound, p, q));
        });
        let Some(&(first, a, b)) = list.iter().min_by(|x, y| x.0.total_cmp(&y.0)) else {
            return f64::INFINITY;
        };
        let mut best = f64::INFINITY;
        if first >= best {
            return best;
        }
        if let Some((_, d)) = nearest_within(map, a, b, best) {
            best = d;
        }
        let mut rest: Vec<_> = list.into_iter().filter(|p| p.0 < best || p.0.is_nan()).collect();
        rest.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
        for (bound, a, b) in rest {
            if bound >= best {
                break;
            }
            if let Some((_, d)) = nearest_within(map, a, b, best) {
                best = d;
            }
        }
        best
    }

    #[test]
    fn a_long_curve_taken_in_halves_has_the_minimum_of_the_whole() {
        // More points than the split threshold, wandering over a map of scattered obstacles so
        // that the nearest point falls in either half: the minimum is the oracle's, bit for bit.
        let mut next = crate::prune::test_maps::unit_stream(0x6a09_e667_f3bc_c909u64);
        for round in 0..6 {
            let (w, h) = (120u32, 90u32);
            let mut grid = OccupancyGrid::new(w, h).unwrap();
            for y in 0..h as i32 {
                for x in 0..w as i32 {
                    if next() < 0.01 {
                        grid.set_blocked(Cell::new(x, y), true);
                    }
                }
            }
            let map = CostMap::uniform(&grid);
            let frame = GridFrame::new(0.05, h);
            let mut p = Vec2::new(60.0, 45.0);
            let mut heading = next() * std::f64::consts::TAU;
            let mut pts = Vec::new();
            for _ in 0..PARALLEL_MIN_POINTS + 3000 {
                heading += (next() - 0.5) * 0.3;
                p += Vec2::new(heading.cos(), heading.sin()) * 0.05;
                p = Vec2::new(p.x.clamp(1.0, w as f64 - 1.0), p.y.clamp(1.0, h as f64 - 1.0));
                pts.push(p);
            }
            let world: Vec<Point> = pts.iter().map(|q| frame.grid_to_world(q.x, q.y)).collect();
            let got = ObstacleClearance { map: &map, frame }.min_clearance_over_m(&world);
            let back: Vec<Vec2> = world.iter().map(|&q| frame.world_to_grid(q)).collect();
            let want = min_over_sorted_pieces(&map, Pieces::Points(&back)) * frame.resolution_m;
            assert_eq!(got.to_bits(), want.to_bits(), "round {round}: {got} vs {want}");
        }
    }

    #[test]
    fn two_pass_minimum_equals_the_sorted_branch_and_bound() {
        // Random maps (blobs and walls), curve-like polylines (fine steps, wandering) and long
        // segments, and point sets: the same exact minimum, bit for bit.
        let mut next = crate::prune::test_maps::unit_stream(0x2545_f491_4f6c_dd1du64);
        for round in 0..300 {
            let (w, h) = (2 + (next() * 60.0) as u32, 2 + (next() * 60.0) as u32);
            let density = [0.0, 0.01, 0.05, 0.3][round % 4];
            let mut grid = OccupancyGrid::new(w, h).unwrap();
            for y in 0..h as i32 {
                for x in 0..w as i32 {
                    if next() < density || (round % 5 == 0 && y == h as i32 / 2 && x > 2) {
                        grid.set_blocked(Cell::new(x, y), true);
                    }
                }
            }
            let map = CostMap::uniform(&grid);
            let steps = [0.05, 0.2, 0.7, 3.0][(round / 4) % 4];
            let mut p = Vec2::new(next() * w as f64, next() * h as f64);
            let mut heading = next() * std::f64::consts::TAU;
            let mut pts = vec![p];
            for _ in 0..(next() * 200.0) as usize {
                heading += (next() - 0.5) * 0.6;
                p += Vec2::new(heading.cos(), heading.sin()) * steps;
                pts.push(p);
            }
            if round % 7 == 3 {
                pts.push(Vec2::new(-3.0, (h + 2) as f64));
            }
            if round % 11 == 5 {
                // A point that is not finite first: its pieces count for nothing.
                pts.insert(0, Vec2::new(f64::NAN, 0.0));
            }
            for pieces in [Pieces::Polyline(&pts), Pieces::Points(&pts)] {
                let (got, want) = (min_over_pieces(&map, pieces), min_over_sorted_pieces(&map, pieces));
                assert_eq!(got.to_bits(), want.to_bits(), "round {round}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn exact_clearance_against_brute_force() {
        let m = map("
            .....
            .#...
            .....
            ...#.
        ");
        let obstacles = [Vec2::new(1.5, 1.5), Vec2::new(3.5, 3.5)];
        for p in [Vec2::new(0.2, 0.3), Vec2::new(4.9, 0.1), Vec2::new(2.5, 2.5), Vec2::new(-3.0, 7.0)] {
            let brute = obstacles.iter().map(|o| (*o - p).length()).fold(f64::INFINITY, f64::min);
            assert!((clearance_cells(&m, p) - brute).abs() < 1e-12, "{p:?}");
        }
        let (a, b) = (Vec2::new(0.5, 3.5), Vec2::new(4.5, 0.5));
        let brute = obstacles.iter().map(|o| point_segment_distance(*o, a, b)).fold(f64::INFINITY, f64::min);
        assert!((segment_clearance_cells(&m, a, b) - brute).abs() < 1e-12);
        assert_eq!(clearance_cells(&map("..\n.."), Vec2::new(0.5, 0.5)), f64::INFINITY);
    }
}
