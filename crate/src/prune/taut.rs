//! Corner pulling: the pruned path pulled taut around the corners of the blocked region.
//!
//! Redundant-point removal ([`los::prune`]) and its refinement ([`super::refine::refine`]) keep every vertex
//! at a cell centre. Two things then keep the path above the shortest any-angle path (measured in
//! `tests/anyangle.rs`: up to 13 % on maps of scattered obstacles):
//! - a vertex at a cell centre bends half a cell or more away from the corner it goes around;
//! - the grid search may pick a corridor whose straight-line length is longer than a neighbouring
//!   one (octile and Euclidean lengths rank corridors differently), and shortcuts cannot change
//!   which side of an obstacle the path passes.
//!
//! The shortest path among polygonal obstacles bends only at their convex corners (Lozano-Pérez &
//! Wesley, 1979). So this stage searches a visibility graph whose nodes are the convex corners of
//! the blocked cells (obstacles and inner zone) within [`PruneConfig::corridor_cells`] of the
//! pruned path, plus its own vertices, with A* and the Euclidean heuristic. Each corner is moved
//! [`PruneConfig::corner_margin_cells`] (in x and in y) into the free cell diagonally opposite
//! the blocked one, so the path never touches a blocked cell; a segment is usable when it
//! touches no blocked cell. Only segments tangent to the blocked cell at both of their corners
//! are tested (the reduced visibility graph: a shortest path uses no other). Within the
//! corridor the search may pass an obstacle on the other side than the grid path did, which is
//! what post-smoothing alone cannot do (Nash et al., "Theta*", AAAI 2007).
//!
//! The result is never longer than the input, and with [`PruneConfig::keep_outer_cost`] it is
//! only taken when it enters no more outer-zone cost than the input. The visibility search is
//! quadratic in its nodes, so a route whose corridor holds more than [`MAX_CANDIDATES`] of them
//! is pulled in pieces of about [`PIECE_NODES`], cut at its own vertices in one pass while the
//! corners are collected, and each cut is pulled again in a window around it (see [`pull`]):
//! linear in the route's length. A piece is compared with the part of the route it replaces
//! alone, so it can neither find a bend that would need a wider stretch nor pay for a dearer
//! piece with a cheaper one elsewhere: on long routes the result can be a little longer than one
//! search over the whole corridor would give (`pull_reference`; the tests bound the ratio).

use super::los;
use super::{MAX_CORRIDOR_CELLS, PruneConfig};
use crate::clearance::{self, cell_point};
use crate::geom::{Cell, Vec2, polyline_length};
use crate::risk::CostMap;
use crate::threads;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The default of [`PruneConfig::corner_margin_cells`]: a hair, so that the path never touches
/// a blocked cell but loses no length to speak of.
///
/// # Units
/// Cells.
pub const CORNER_MARGIN_CELLS: f64 = 0.01;

/// The most nodes one visibility search over a whole route may take; routes with more are pulled
/// in pieces of [`PIECE_NODES`].
pub const MAX_CANDIDATES: usize = 500;

/// Distance below which a segment counts as touching a cell (rounding, not geometry).
const TOUCH_TOL: f64 = 1e-9;

/// `v.floor()` as an integer without the libm call `f64::floor` compiles to on baseline x86-64
/// (a third of the line-of-sight time); `v` is a map coordinate, far inside `i64`.
fn floor(v: f64) -> i64 {
    let t = v as i64;
    if (t as f64) > v { t - 1 } else { t }
}

/// Calls `f` for every cell whose closed square the segment `a → b` (continuous grid
/// coordinates) touches, column by column; stops and returns false when `f` does.
pub fn touched_cells(a: Vec2, b: Vec2, mut f: impl FnMut(Cell) -> bool) -> bool {
    let (x_lo, x_hi) = (a.x.min(b.x), a.x.max(b.x));
    let d = b - a;
    for cx in floor(x_lo - TOUCH_TOL)..=floor(x_hi + TOUCH_TOL) {
        let (sa, sb) = ((cx as f64 - TOUCH_TOL).max(x_lo), (cx as f64 + 1.0 + TOUCH_TOL).min(x_hi));
        if sa > sb {
            continue;
        }
        let (y_lo, y_hi) = if d.x.abs() < 1e-12 {
            (a.y.min(b.y), a.y.max(b.y))
        } else {
            let (ya, yb) = (a.y + d.y * (sa - a.x) / d.x, a.y + d.y * (sb - a.x) / d.x);
            (ya.min(yb), ya.max(yb))
        };
        for cy in floor(y_lo - TOUCH_TOL)..=floor(y_hi + TOUCH_TOL) {
            if !f(Cell::new(cx as i32, cy as i32)) {
                return false;
            }
        }
    }
    true
}

/// True when the segment `a → b` (continuous grid coordinates) touches no blocked cell: no
/// obstacle, no inner zone, nothing off the map, not even at a corner.
///
/// ```
/// use amrplan::{geom::{Cell, Vec2}, grid::OccupancyGrid, risk::CostMap, prune::taut::segment_clear};
/// let map = CostMap::uniform(&OccupancyGrid::from_picture("
///     ...
///     .#.
///     ...
/// ").unwrap());
/// assert!(!segment_clear(&map, Vec2::new(0.5, 1.5), Vec2::new(2.5, 1.5)));
/// // Exactly through the obstacle's corner touches it; a hair outside does not.
/// assert!(!segment_clear(&map, Vec2::new(0.5, 0.5), Vec2::new(1.0, 1.0)));
/// assert!(segment_clear(&map, Vec2::new(0.5, 0.5), Vec2::new(0.99, 0.99)));
/// ```
pub fn segment_clear(map: &CostMap, a: Vec2, b: Vec2) -> bool {
    // Most segments the visibility search asks about cross a wall somewhere in their middle:
    // a few probes find it without walking from one end. Each probe's cell is one
    // [`touched_cells`] visits (the probe lies on the segment to within rounding, far inside
    // its 1e-9 margin), so a blocked probe means a blocked segment and the answer is the walk's.
    let d = b - a;
    for t in [0.5, 0.25, 0.75] {
        let p = a + d * t;
        if map.is_blocked(Cell::new(floor(p.x) as i32, floor(p.y) as i32)) {
            return false;
        }
    }
    segment_clear_walk(map, a, b)
}

/// [`segment_clear`] by the walk over every touched cell alone.
fn segment_clear_walk(map: &CostMap, a: Vec2, b: Vec2) -> bool {
    touched_cells(a, b, |c| !map.is_blocked(c))
}

/// True when the segment `a → b` runs through the open interior of cell `c` (not only along its
/// edge or through its corner): the cell is entered, in the sense of [`los::segment_risk_cost`].
fn enters(a: Vec2, b: Vec2, c: Cell) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, dp, lo) in [(a.x, d.x, c.x as f64), (a.y, d.y, c.y as f64)] {
        if dp.abs() < 1e-15 {
            if p <= lo || p >= lo + 1.0 {
                return false;
            }
            continue;
        }
        let (ta, tb) = ((lo - p) / dp, (lo + 1.0 - p) / dp);
        t0 = t0.max(ta.min(tb));
        t1 = t1.min(ta.max(tb));
    }
    // A positive stretch inside the closed square whose middle is inside the open one.
    if t1 - t0 <= 1e-12 {
        return false;
    }
    let m = a + d * (0.5 * (t0 + t1));
    let e = 1e-12;
    m.x > c.x as f64 + e && m.x < c.x as f64 + 1.0 - e && m.y > c.y as f64 + e && m.y < c.y as f64 + 1.0 - e
}

/// True when `a` and `b` lie in the same cell, both farther than a micro-cell from its edges:
/// [`touched_cells`] then visits that cell only (its 1e-9 margin and rounding are far smaller).
fn within_one_cell(a: Vec2, b: Vec2) -> bool {
    const MARGIN: f64 = 1e-6;
    let inside = |v: f64, c: i64| v - c as f64 > MARGIN && (c + 1) as f64 - v > MARGIN;
    let (cx, cy) = (floor(a.x), floor(a.y));
    inside(a.x, cx) && inside(b.x, cx) && inside(a.y, cy) && inside(b.y, cy)
}

/// The cell `b` is the centre of when `a → b` is a move to one of the 8 neighbours between
/// cell centres.
fn grid_move_target(a: Vec2, b: Vec2) -> Option<Cell> {
    let centre = |v: f64| v - floor(v) as f64 == 0.5;
    let step = |d: f64| d == 0.0 || d.abs() == 1.0;
    let d = b - a;
    (centre(a.x) && centre(a.y) && centre(b.x) && centre(b.y) && step(d.x) && step(d.y) && d != Vec2::ZERO)
        .then(|| Cell::new(floor(b.x) as i32, floor(b.y) as i32))
}

/// Σ k(m) over the cells a polyline (continuous grid coordinates) enters, segment by segment,
/// each segment's first cell excluded: the measure the search minimises (Eq. 4) and
/// [`PruneConfig::keep_outer_cost`] compares. On segments between cell centres it equals the sum
/// of [`los::segment_risk_cost`].
///
/// # Units
/// Cells of path length.
pub fn polyline_risk_cost(map: &CostMap, points: &[Vec2]) -> f64 {
    let mut sum = 0.0;
    for w in points.windows(2) {
        // A segment well inside one cell (most of a finely sampled curve's) touches that cell
        // alone, which is its first and so not counted: nothing to walk.
        if within_one_cell(w[0], w[1]) {
            continue;
        }
        // A grid move between cell centres (a search path's every segment) enters the cell it
        // goes to alone: the cells beside a straight move share only an edge with it, those
        // beside a diagonal one only a corner.
        if let Some(c) = grid_move_target(w[0], w[1]) {
            sum += map.k(c);
            continue;
        }
        let (x0, y0) = (floor(w[0].x), floor(w[0].y));
        touched_cells(w[0], w[1], |c| {
            if (c.x as i64, c.y as i64) != (x0, y0) && enters(w[0], w[1], c) {
                sum += map.k(c);
            }
            true
        });
    }
    sum
}

/// The risk cost of a polyline (continuous grid coordinates): its length plus
/// [`polyline_risk_cost`], the measure the search minimises (Eq. 4) and that
/// [`PruneConfig::keep_outer_cost`] keeps from rising. On a grid path it equals the search's cost.
///
/// # Units
/// Cells of path length.
pub fn path_risk_cost(map: &CostMap, points: &[Vec2]) -> f64 {
    polyline_length(points) + polyline_risk_cost(map, points)
}

/// Pulls a cell-centre path taut (see the module docs). The result starts and ends at the
/// centres of the first and last cell, every segment is [`segment_clear`] (or, where the input's
/// own segment was kept, in [`los::line_of_sight`] as before), and it is never longer than the
/// input. `cfg.corridor_cells == 0` returns the cell centres unchanged.
///
/// A route whose corridor holds at most [`MAX_CANDIDATES`] nodes is searched whole. A longer
/// one is pulled in pieces of about [`PIECE_NODES`] nodes, whose boundaries are decided
/// in one pass while the corners are collected (from 1024 vertices, in two
/// halves cut at the middle vertex, side by side), then once more around each boundary, in a
/// window from three quarters into the piece before it to a quarter into the piece after it,
/// so that no first-pass boundary (a vertex of the input, not pulled) stays where it was when
/// pulling it shortens the path.
pub fn pull(map: &CostMap, cells: &[Cell], cfg: &PruneConfig) -> Vec<Vec2> {
    let route: Vec<Vec2> = cells.iter().map(|&c| cell_point(c)).collect();
    // A single segment in sight is already the shortest path between its ends.
    if cfg.corridor_cells == 0 || route.len() <= 2 {
        return route;
    }
    let mut seen = SeenPoints::new(map);
    let r = cfg.corridor_cells.min(MAX_CORRIDOR_CELLS) as i32;
    // A route whose corridor holds few enough nodes is searched whole: the shortest path over
    // all of them, and one risk-cost comparison for the whole route.
    if let Some(nodes) = corridor_candidates(map, &route, r, cfg.corner_margin_cells, &mut seen) {
        let mut out = vec![route[0]];
        take_better(map, &route, &nodes, cfg, &mut out);
        return out;
    }
    // First pass: the pieces are decided in a sequential sweep (the corner collection marks
    // grid points as it goes), then searched independently, on two threads on native builds. A
    // long route is swept in two halves cut at its middle vertex, side by side: the cut is one
    // more first-pass boundary, pulled again in its window like the others.
    let pieces = if route.len() >= SPLIT_SWEEP_VERTICES {
        let mid = route.len() / 2;
        let (mut left, right) = threads::join(
            || pieces_of(map, &route[..=mid], r, &mut seen),
            || pieces_of(map, &route[mid..], r, &mut SeenPoints::new(map)),
        );
        left.extend(right.into_iter().map(|p| Piece { from: p.from + mid, to: p.to + mid, ..p }));
        left
    } else {
        pieces_of(map, &route, r, &mut seen)
    };
    let pulled = threads::map_halves(
        &pieces,
        || (),
        |_, piece| {
            let mut out = Vec::new();
            pull_collected(map, &route[piece.from..=piece.to], &piece.corners, cfg, &mut out);
            out
        },
    );
    let mut first = vec![route[0]];
    let mut starts = Vec::with_capacity(pieces.len());
    for part in pulled {
        starts.push(first.len() - 1);
        first.extend(part);
    }
    if starts.len() < 2 {
        return first;
    }
    // Piece k of the first pass is first[starts[k]..=starts[k + 1]] (the last one ends at the
    // end). Each boundary between two is pulled again in a window from three quarters into the
    // piece before it to a quarter into the piece after it; the rest is already taut. The
    // windows do not overlap, so they too are pulled independently.
    let ends: Vec<usize> = starts.iter().copied().chain(std::iter::once(first.len() - 1)).collect();
    let windows: Vec<(usize, usize)> = (1..starts.len())
        .map(|k| {
            let (a, b, c) = (ends[k - 1], ends[k], ends[k + 1]);
            (a + 3 * (b - a) / 4, b + (c - b) / 4)
        })
        .collect();
    let repulled = threads::map_halves(
        &windows,
        || SeenPoints::new(map),
        |seen, &(lo, hi)| {
            let mut out = Vec::new();
            pull_piece(map, &first[lo..=hi], cfg, seen, &mut out);
            out
        },
    );
    let mut out = vec![first[0]];
    let mut copied = 0;
    for (&(lo, hi), part) in windows.iter().zip(repulled) {
        out.extend_from_slice(&first[copied + 1..=lo]);
        out.extend(part);
        copied = hi;
    }
    out.extend_from_slice(&first[copied + 1..]);
    out
}

/// The number of nodes (ends, vertices, corners) at which [`pull`]'s first pass closes a piece.
/// The visibility search is quadratic in a piece's nodes and the pieces' count is linear in
/// them, so the whole pass is linear in this; smaller pieces leave more first-pass boundaries
/// for the second pass to pull.
pub const PIECE_NODES: usize = 64;

/// Route vertices from which [`pull`]'s first pass sweeps the route in two halves (a route this
/// long has many pieces, so one more boundary changes little).
const SPLIT_SWEEP_VERTICES: usize = 1024;

/// One piece of [`pull`]'s first pass: the route's vertices `from..=to` and the corridor's
/// corners around them.
struct Piece {
    from: usize,
    to: usize,
    corners: Vec<(i32, i32, usize)>,
}

/// [`pull`]'s first pass: cuts `route` into pieces of about [`PIECE_NODES`] nodes, decided while
/// the corners are collected.
#[inline(never)] // three call sites in `pull`, one copy in the page's module
fn pieces_of(map: &CostMap, route: &[Vec2], r: i32, seen: &mut SeenPoints) -> Vec<Piece> {
    let mut pieces = Vec::new();
    let mut corners: Vec<(i32, i32, usize)> = Vec::new();
    let mut start = 0;
    let mut i = 0;
    while i + 1 < route.len() {
        let mark = corners.len();
        collect_corners(map, route[i], route[i + 1], r, seen, &mut corners);
        let segments = i + 1 - start;
        let nodes = segments + 1 + corners.len();
        if (segments >= 3 && nodes > PIECE_NODES) || (segments == 2 && nodes > MAX_CANDIDATES) {
            // Close the piece before segment i (at vertex i; when it is a single segment, as it
            // is), and start the next one there: segment i's corners are collected again, since
            // some were already marked as the previous piece's.
            corners.truncate(mark);
            pieces.push(Piece { from: start, to: i, corners: std::mem::take(&mut corners) });
            seen.clear();
            start = i;
            continue;
        }
        i += 1;
    }
    seen.clear();
    pieces.push(Piece { from: start, to: route.len() - 1, corners });
    pieces
}

/// Collects the convex corners (`(y, x, which cell is blocked)`, see [`convex_corner`]) within
/// `r` cells of the cells the segment `a → b` touches that `seen` has not marked yet, and marks
/// them.
fn collect_corners(
    map: &CostMap,
    a: Vec2,
    b: Vec2,
    r: i32,
    seen: &mut SeenPoints,
    corners: &mut Vec<(i32, i32, usize)>,
) {
    touched_cells(a, b, |c| {
        for y in c.y - r..=c.y + r + 1 {
            seen.mark_run(y, c.x - r, c.x + r + 1, |x| {
                if let Some(k) = convex_corner(map, x, y) {
                    corners.push((y, x, k));
                }
                true
            });
        }
        true
    });
}

/// Appends the pulled version of `route` (without its first point) to `out`, searching the
/// route's own vertices and the corridor's `corners` (as [`collect_corners`] found them).
fn pull_collected(
    map: &CostMap,
    route: &[Vec2],
    corners: &[(i32, i32, usize)],
    cfg: &PruneConfig,
    out: &mut Vec<Vec2>,
) {
    if route.len() <= 2 {
        out.extend_from_slice(&route[1..]);
        return;
    }
    let mut sorted = corners.to_vec();
    sorted.sort_unstable();
    let nodes = search_nodes(route, &sorted, cfg.corner_margin_cells);
    take_better(map, route, &nodes, cfg, out);
}

/// Appends to `out` (without its first point) the visibility search's path over `nodes` when it
/// is shorter than `route` and, with [`PruneConfig::keep_outer_cost`], costs no more; else `route`.
fn take_better(map: &CostMap, route: &[Vec2], nodes: &[Node], cfg: &PruneConfig, out: &mut Vec<Vec2>) {
    let old_len = polyline_length(route);
    let better = visibility_search(map, nodes, old_len, cfg).filter(|p| {
        polyline_length(p) < old_len - 1e-9
            && (!cfg.keep_outer_cost || path_risk_cost(map, p) <= path_risk_cost(map, route) + los::COST_TOL)
    });
    out.extend_from_slice(&better.as_deref().unwrap_or(route)[1..]);
}

/// [`pull`] as it was before the pieces were decided in one pass: the whole route in one search
/// when its corridor has at most [`MAX_CANDIDATES`] nodes, else split at its middle vertex and
/// each half collected again. The reference the benches and tests compare [`pull`] with.
#[doc(hidden)]
pub fn pull_reference(map: &CostMap, cells: &[Cell], cfg: &PruneConfig) -> Vec<Vec2> {
    let route: Vec<Vec2> = cells.iter().map(|&c| cell_point(c)).collect();
    if cfg.corridor_cells == 0 || route.len() < 2 {
        return route;
    }
    let mut out = vec![route[0]];
    let mut seen = SeenPoints::new(map);
    pull_piece(map, &route, cfg, &mut seen, &mut out);
    out
}

/// Appends the pulled version of `route` (without its first point) to `out`: in one search when
/// its corridor has at most [`MAX_CANDIDATES`] nodes, else in two halves split at its middle
/// vertex, recursively.
fn pull_piece(map: &CostMap, route: &[Vec2], cfg: &PruneConfig, seen: &mut SeenPoints, out: &mut Vec<Vec2>) {
    if route.len() <= 2 {
        // A single segment in sight is already the shortest path between its ends.
        out.extend_from_slice(&route[1..]);
        return;
    }
    let r = cfg.corridor_cells.min(MAX_CORRIDOR_CELLS) as i32;
    let Some(candidates) = corridor_candidates(map, route, r, cfg.corner_margin_cells, seen) else {
        let mid = route.len() / 2;
        pull_piece(map, &route[..=mid], cfg, seen, out);
        pull_piece(map, &route[mid..], cfg, seen, out);
        return;
    };
    take_better(map, route, &candidates, cfg, out);
}

/// A node of the visibility search: a point and, for a corner, which lines through it are
/// tangent to its blocked cell.
#[derive(Clone, Copy, Debug)]
struct Node {
    at: Vec2,
    /// +1: the blocked cell lies up-left or down-right of the corner, so a line through it is
    /// tangent only when `dx·dy ≤ 0`; −1: up-right or down-left, tangent when `dx·dy ≥ 0`;
    /// 0: not a corner (an end or a vertex of the input), any direction.
    tangent: f64,
}

impl Node {
    /// True when the line along `d` through this node does not cut into its blocked cell. A
    /// shortest path among polygons uses only segments tangent at both ends (the reduced
    /// visibility graph), so the others need no line-of-sight test.
    fn tangent_along(&self, d: Vec2) -> bool {
        self.tangent * d.x * d.y <= 0.0
    }
}

/// The grid points (cell corners) of the map already looked at while one piece's corridor is
/// collected: one bit per point, rows padded to whole words, cleared word by word afterwards.
struct SeenPoints {
    bits: Vec<u64>,
    /// Words per row of grid points.
    stride: usize,
    /// Grid-point rows (`height + 1`) and columns (`width + 1`).
    rows: i32,
    cols: i32,
    /// Indices of the words set since the last [`SeenPoints::clear`].
    dirty: Vec<usize>,
}

impl SeenPoints {
    fn new(map: &CostMap) -> Self {
        let cols = map.width() as usize + 1;
        let rows = map.height() as usize + 1;
        let stride = cols.div_ceil(64);
        SeenPoints { bits: vec![0; stride * rows], stride, rows: rows as i32, cols: cols as i32, dirty: Vec::new() }
    }

    /// Marks the grid points `x0..=x1` of row `y` (clipped to the map's grid points) and calls
    /// `f` with every one that was not marked yet; stops early and returns false when `f` does.
    fn mark_run(&mut self, y: i32, x0: i32, x1: i32, mut f: impl FnMut(i32) -> bool) -> bool {
        let (x0, x1) = (x0.max(0), x1.min(self.cols - 1));
        if y < 0 || y >= self.rows || x0 > x1 {
            return true;
        }
        let row = y as usize * self.stride;
        let (w0, w1) = (x0 as usize / 64, x1 as usize / 64);
        for wi in w0..=w1 {
            let lo = if wi == w0 { x0 as usize % 64 } else { 0 };
            let hi = if wi == w1 { x1 as usize % 64 } else { 63 };
            let mask = (u64::MAX >> (63 - hi)) & (u64::MAX << lo);
            let word = &mut self.bits[row + wi];
            let mut fresh = mask & !*word;
            if fresh == 0 {
                continue;
            }
            if *word == 0 {
                self.dirty.push(row + wi);
            }
            *word |= mask;
            while fresh != 0 {
                let bit = fresh.trailing_zeros() as usize;
                fresh &= fresh - 1;
                if !f((wi * 64 + bit) as i32) {
                    return false;
                }
            }
        }
        true
    }

    /// Unmarks everything marked since the last call.
    fn clear(&mut self) {
        for &i in &self.dirty {
            self.bits[i] = 0;
        }
        self.dirty.clear();
    }
}

/// The search's nodes: the piece's two ends first, then its interior vertices, then the corners
/// in row-major order (so that the search, and so the result, never depends on the order of
/// discovery); `None` as soon as there would be more than [`MAX_CANDIDATES`] of them.
fn corridor_candidates(map: &CostMap, route: &[Vec2], r: i32, margin: f64, seen: &mut SeenPoints) -> Option<Vec<Node>> {
    if route.len() > MAX_CANDIDATES {
        return None;
    }
    // The corners of the corridor's cells: cell (x, y) within r of a touched cell has corners
    // x..=x+1 on grid rows y and y+1. Each grid point is looked at once (the corridors of
    // neighbouring cells overlap almost entirely), and the collection stops at the cap.
    let mut corners: Vec<(i32, i32, usize)> = Vec::new();
    let room = MAX_CANDIDATES - route.len();
    let mut within = true;
    for w in route.windows(2) {
        within = touched_cells(w[0], w[1], |c| {
            (c.y - r..=c.y + r + 1).all(|y| {
                seen.mark_run(y, c.x - r, c.x + r + 1, |x| {
                    if let Some(k) = convex_corner(map, x, y) {
                        corners.push((y, x, k));
                    }
                    corners.len() <= room
                })
            })
        });
        if !within {
            break;
        }
    }
    seen.clear();
    if !within {
        return None;
    }
    corners.sort_unstable();
    Some(search_nodes(route, &corners, margin))
}

/// The search's nodes of a piece: its two ends first, then its interior vertices, then the
/// `corners` (`(y, x, which cell is blocked)`, in the order given), each moved `margin` into the
/// free cell diagonally opposite its blocked one.
fn search_nodes(route: &[Vec2], corners: &[(i32, i32, usize)], margin: f64) -> Vec<Node> {
    let free = |at| Node { at, tangent: 0.0 };
    let mut pts = Vec::with_capacity(route.len() + corners.len());
    pts.push(free(route[0]));
    pts.push(free(route[route.len() - 1]));
    pts.extend(route[1..route.len() - 1].iter().map(|&p| free(p)));
    // Away from the one blocked cell (up-left, up-right, down-left, down-right of the grid
    // point), into the diagonally opposite free one.
    let away = [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];
    for &(y, x, k) in corners {
        let (ox, oy) = away[k];
        let tangent = if k == 0 || k == 3 { 1.0 } else { -1.0 };
        pts.push(Node { at: Vec2::new(x as f64 + ox * margin, y as f64 + oy * margin), tangent });
    }
    pts
}

/// Which of the four cells around grid point `(x, y)` (up-left, up-right, down-left,
/// down-right) is blocked, when exactly one is: the point is then a convex corner of the blocked
/// region.
fn convex_corner(map: &CostMap, x: i32, y: i32) -> Option<usize> {
    let around = [(x - 1, y - 1), (x, y - 1), (x - 1, y), (x, y)];
    let blocked = around.map(|(ax, ay)| map.is_blocked(Cell::new(ax, ay)));
    if blocked.iter().filter(|&&v| v).count() != 1 {
        return None;
    }
    blocked.iter().position(|&v| v)
}

/// A* node on the open list: smaller `f` first.
struct Open {
    f: f64,
    node: usize,
}

impl PartialEq for Open {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other.f.total_cmp(&self.f).then_with(|| other.node.cmp(&self.node))
    }
}

/// Shortest path from `nodes[0]` to `nodes[1]` over the reduced visibility graph of `nodes`, or
/// `None` when none is shorter than `bound`. Edges are checked lazily, only when they would
/// improve a node, could still beat `bound` and are tangent at both ends.
fn visibility_search(map: &CostMap, nodes: &[Node], bound: f64, cfg: &PruneConfig) -> Option<Vec<Vec2>> {
    let n = nodes.len();
    let goal = nodes[1].at;
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let mut open = BinaryHeap::new();
    // Every node's straight-line distance to the goal, once (the scan below needs it for every
    // pair it looks at).
    let to_goal: Vec<f64> = nodes.iter().map(|v| (goal - v.at).length()).collect();
    // The nodes other than the start and the goal that are not closed yet, in no set order:
    // each scan looks at these alone (a closed node is never improved).
    let mut others: Vec<usize> = (2..n).collect();
    // Where each of them sits in `others`.
    let mut slot: Vec<usize> = (0..n).map(|v| v.saturating_sub(2)).collect();
    g[0] = 0.0;
    open.push(Open { f: (goal - nodes[0].at).length(), node: 0 });
    let usable = |a: Vec2, b: Vec2| {
        segment_clear(map, a, b)
            && (cfg.min_clearance_cells <= 0.0 || clearance::segment_keeps(map, a, b, cfg.min_clearance_cells))
    };
    while let Some(Open { node: u, .. }) = open.pop() {
        if closed[u] {
            continue;
        }
        if u == 1 {
            let mut path = vec![goal];
            let mut at = 1;
            while at != 0 {
                at = parent[at];
                path.push(nodes[at].at);
            }
            path.reverse();
            return Some(path);
        }
        closed[u] = true;
        if u >= 2 {
            let at = slot[u];
            others.swap_remove(at);
            if let Some(&moved) = others.get(at) {
                slot[moved] = at;
            }
        }
        let here = nodes[u];
        // The goal first, then the other nodes not closed yet. Only a better path to the goal
        // (through the ceiling) changes what another node's test decides, so looking at them in
        // any order after it decides the same (the open list pops by (f, node) whatever the
        // order of the pushes).
        for v in std::iter::once(1).filter(|&v| !closed[v]).chain(others.iter().copied()) {
            let there = nodes[v];
            let d = there.at - here.at;
            // The tangent tests are the cheapest and refuse about half the pairs.
            if !(here.tangent_along(d) && there.tangent_along(d)) {
                continue;
            }
            let through = g[u] + d.length();
            // Nothing through `v` can help once it cannot beat the input or the goal's best so far.
            let ceiling = bound.min(g[1]);
            if through < g[v] - 1e-12 && through + to_goal[v] < ceiling - 1e-9 && usable(here.at, there.at) {
                g[v] = through;
                parent[v] = u;
                open.push(Open { f: through + to_goal[v], node: v });
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{CornerRule, OccupancyGrid};

    fn map(picture: &str) -> CostMap {
        CostMap::uniform(&OccupancyGrid::from_picture(picture).unwrap())
    }

    #[test]
    fn touched_cells_include_corners_and_edges() {
        let mut cells = Vec::new();
        touched_cells(Vec2::new(0.5, 0.5), Vec2::new(1.5, 1.5), |c| {
            cells.push((c.x, c.y));
            true
        });
        cells.sort_unstable();
        // Through the shared corner (1, 1): all four cells around it are touched.
        assert_eq!(cells, [(0, 0), (0, 1), (1, 0), (1, 1)]);
    }

    #[test]
    fn pulls_a_centre_path_onto_the_corner() {
        let m = map("
            .......
            ...#...
            ...#...
            .......
        ");
        let cells = [Cell::new(0, 0), Cell::new(3, 0), Cell::new(6, 1)];
        assert!(los::line_of_sight(&m, cells[0], cells[1], CornerRule::NoCutting));
        assert!(los::line_of_sight(&m, cells[1], cells[2], CornerRule::NoCutting));
        let cfg = PruneConfig::default();
        let p = pull(&m, &cells, &cfg);
        assert_eq!((p[0], p[p.len() - 1]), (cell_point(cells[0]), cell_point(cells[2])));
        for w in p.windows(2) {
            assert!(segment_clear(&m, w[0], w[1]));
        }
        // Over the top of the block, bending once, at its top right corner (4, 1), a margin off.
        let expect =
            Vec2::new(0.5, 0.5).distance(Vec2::new(4.0, 1.0)) + Vec2::new(4.0, 1.0).distance(Vec2::new(6.5, 1.5));
        let len = polyline_length(&p);
        assert!(len < los::cell_path_length(&cells));
        assert!(len >= expect && len < expect + 0.05, "{len} vs {expect}");
    }

    /// The corridor's corners as they were first collected: runs of grid points per row,
    /// sorted and merged, every point of them tested (the reference for the bit set).
    fn candidates_by_runs(map: &CostMap, route: &[Vec2], r: i32, margin: f64) -> Vec<Node> {
        let free = |at| Node { at, tangent: 0.0 };
        let mut pts = vec![free(route[0]), free(route[route.len() - 1])];
        pts.extend(route[1..route.len() - 1].iter().map(|&p| free(p)));
        let mut runs: Vec<(i32, i32, i32)> = Vec::new();
        for w in route.windows(2) {
            touched_cells(w[0], w[1], |c| {
                for y in c.y - r..=c.y + r + 1 {
                    runs.push((y, c.x - r, c.x + r + 1));
                }
                true
            });
        }
        runs.sort_unstable();
        let mut merged: Vec<(i32, i32, i32)> = Vec::new();
        for (y, a, b) in runs {
            match merged.last_mut() {
                Some((my, _, mb)) if *my == y && a <= *mb + 1 => *mb = (*mb).max(b),
                _ => merged.push((y, a, b)),
            }
        }
        let away = [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];
        for (y, a, b) in merged {
            for x in a..=b {
                let around = [(x - 1, y - 1), (x, y - 1), (x - 1, y), (x, y)];
                let blocked = around.map(|(ax, ay)| map.is_blocked(Cell::new(ax, ay)));
                if blocked.iter().filter(|&&v| v).count() != 1 {
                    continue;
                }
                let k = blocked.iter().position(|&v| v).unwrap();
                let (ox, oy) = away[k];
                let tangent = if k == 0 || k == 3 { 1.0 } else { -1.0 };
                pts.push(Node { at: Vec2::new(x as f64 + ox * margin, y as f64 + oy * margin), tangent });
            }
        }
        pts
    }

    #[test]
    fn corridor_candidates_equal_the_sorted_runs_on_random_maps() {
        use crate::prune::test_maps::{Rng, blob_map, random_path};
        let mut rng = Rng(0x5eed_1234_abcd);
        let mut capped = 0;
        for round in 0..120 {
            // Every fourth map is big and cluttered, so that wide corridors pass the cap.
            let big = round % 4 == 1;
            let (w, h) = if big { (100, 100) } else { (8 + rng.below(50) as u32, 8 + rng.below(50) as u32) };
            let percent = 5 + rng.below(25);
            let map = blob_map(&mut rng, w, h, percent, 1.0, 2.0);
            let mut seen = SeenPoints::new(&map);
            let Some(path) = random_path(&mut rng, &map) else { continue };
            // Routes of every length, including polylines through arbitrary points on and off
            // the map's edge.
            let mut route: Vec<Vec2> = path.iter().step_by(1 + rng.below(6) as usize).map(|&c| cell_point(c)).collect();
            if round % 3 == 0 {
                route.push(Vec2::new(rng.below(w as u64 + 2) as f64 - 1.0, rng.below(h as u64 + 2) as f64 - 0.5));
            }
            if route.len() < 2 {
                continue;
            }
            let r = if big { MAX_CORRIDOR_CELLS as i32 } else { rng.below(MAX_CORRIDOR_CELLS as u64 + 1) as i32 };
            let margin = [CORNER_MARGIN_CELLS, 0.5, 1.0][rng.below(3) as usize];
            let want = candidates_by_runs(&map, &route, r, margin);
            match corridor_candidates(&map, &route, r, margin, &mut seen) {
                Some(got) => {
                    assert!(want.len() <= MAX_CANDIDATES, "round {round}");
                    assert_eq!(got.len(), want.len(), "round {round}");
                    for (g, e) in got.iter().zip(&want) {
                        assert_eq!((g.at, g.tangent), (e.at, e.tangent), "round {round}");
                    }
                }
                None => {
                    assert!(want.len() > MAX_CANDIDATES, "round {round}: {} candidates", want.len());
                    capped += 1;
                }
            }
            // The bit set is left clean for the next piece.
            assert!(seen.bits.iter().all(|&b| b == 0) && seen.dirty.is_empty());
        }
        assert!(capped > 0, "no route hit the cap: the test lost half its cases");
    }

    #[test]
    fn segment_clear_equals_the_walk_on_random_maps() {
        use crate::prune::test_maps::{Rng, blob_map};
        let mut rng = Rng(0xc1ea_5e67);
        let (mut clear, mut blocked) = (0, 0);
        for _ in 0..60 {
            let (w, h) = (4 + rng.below(40) as u32, 4 + rng.below(40) as u32);
            let (percent, inner) = (5 + rng.below(30), rng.below(2) as f64);
            let map = blob_map(&mut rng, w, h, percent, inner, 1.0);
            // Ends anywhere on and around the map, on grid lines and corners too (the probes'
            // hardest cases), at quarter-cell and hundredth-cell positions.
            let coord = |rng: &mut Rng, n: u32| {
                let q = [4.0, 100.0][rng.below(2) as usize];
                (rng.below(((n + 2) as f64 * q) as u64) as f64) / q - 1.0
            };
            for _ in 0..300 {
                let a = Vec2::new(coord(&mut rng, w), coord(&mut rng, h));
                let b = if rng.below(4) == 0 { a } else { Vec2::new(coord(&mut rng, w), coord(&mut rng, h)) };
                let want = segment_clear_walk(&map, a, b);
                assert_eq!(segment_clear(&map, a, b), want, "{a} → {b}");
                if want { clear += 1 } else { blocked += 1 }
            }
        }
        assert!(clear > 500 && blocked > 500, "{clear} clear, {blocked} blocked");
    }

    /// [`polyline_risk_cost`] without the one-cell shortcut: every segment walked.
    fn polyline_risk_cost_walked(map: &CostMap, points: &[Vec2]) -> f64 {
        let mut sum = 0.0;
        for w in points.windows(2) {
            let (x0, y0) = (floor(w[0].x), floor(w[0].y));
            touched_cells(w[0], w[1], |c| {
                if (c.x as i64, c.y as i64) != (x0, y0) && enters(w[0], w[1], c) {
                    sum += map.k(c);
                }
                true
            });
        }
        sum
    }

    #[test]
    fn risk_cost_equals_the_walk_on_random_polylines() {
        use crate::prune::test_maps::{Rng, blob_map};
        let mut rng = Rng(0x7157_c057);
        let (mut shortcut, mut moves) = (0, 0);
        for _ in 0..60 {
            let (w, h) = (6 + rng.below(30) as u32, 6 + rng.below(30) as u32);
            let (percent, outer) = (5 + rng.below(20), 1.0 + rng.below(3) as f64);
            let map = blob_map(&mut rng, w, h, percent, 0.0, outer);
            // Fine steps (most inside one cell), on grid lines and a hair off them too.
            let mut p = Vec2::new(rng.below(w as u64) as f64 + 0.5, rng.below(h as u64) as f64 + 0.5);
            let mut pts = vec![p];
            for _ in 0..200 {
                let q = [1e3, 1e7, 4.0][rng.below(3) as usize];
                let step = |rng: &mut Rng| (rng.below(601) as f64 - 300.0) / 1000.0;
                p += Vec2::new(step(&mut rng), step(&mut rng));
                p = Vec2::new((p.x * q).round() / q, (p.y * q).round() / q);
                shortcut += usize::from(within_one_cell(pts[pts.len() - 1], p));
                pts.push(p);
            }
            assert_eq!(polyline_risk_cost(&map, &pts), polyline_risk_cost_walked(&map, &pts));
            // Grid paths between cell centres, with a longer jump now and then, on and off the map.
            let mut c = Cell::new(rng.below(w as u64) as i32, rng.below(h as u64) as i32);
            let mut centres = vec![cell_point(c)];
            for _ in 0..200 {
                let reach = if rng.below(10) == 0 { 4 } else { 1 };
                let step = |rng: &mut Rng| rng.below(2 * reach + 1) as i32 - reach as i32;
                c = c.offset(step(&mut rng), step(&mut rng));
                moves += usize::from(grid_move_target(centres[centres.len() - 1], cell_point(c)).is_some());
                centres.push(cell_point(c));
            }
            assert_eq!(polyline_risk_cost(&map, &centres), polyline_risk_cost_walked(&map, &centres));
        }
        assert!(shortcut > 1000 && moves > 5000, "{shortcut} {moves}");
    }

    /// The visibility search as first written: every node looked at from every closed one, in
    /// index order (the reference for the scan over the nodes not closed yet).
    fn visibility_search_reference(map: &CostMap, nodes: &[Node], bound: f64, cfg: &PruneConfig) -> Option<Vec<Vec2>> {
        let n = nodes.len();
        let goal = nodes[1].at;
        let mut g = vec![f64::INFINITY; n];
        let mut parent = vec![usize::MAX; n];
        let mut closed = vec![false; n];
        let mut open = BinaryHeap::new();
        g[0] = 0.0;
        open.push(Open { f: (goal - nodes[0].at).length(), node: 0 });
        let usable = |a: Vec2, b: Vec2| {
            segment_clear_walk(map, a, b)
                && (cfg.min_clearance_cells <= 0.0 || clearance::segment_keeps(map, a, b, cfg.min_clearance_cells))
        };
        while let Some(Open { node: u, .. }) = open.pop() {
            if closed[u] {
                continue;
            }
            if u == 1 {
                let mut path = vec![goal];
                let mut at = 1;
                while at != 0 {
                    at = parent[at];
                    path.push(nodes[at].at);
                }
                path.reverse();
                return Some(path);
            }
            closed[u] = true;
            let here = nodes[u];
            for v in 0..n {
                if closed[v] {
                    continue;
                }
                let there = nodes[v];
                let d = there.at - here.at;
                let through = g[u] + d.length();
                let ceiling = bound.min(g[1]);
                if through < g[v] - 1e-12
                    && through + (goal - there.at).length() < ceiling - 1e-9
                    && here.tangent_along(d)
                    && there.tangent_along(d)
                    && usable(here.at, there.at)
                {
                    g[v] = through;
                    parent[v] = u;
                    open.push(Open { f: through + (goal - there.at).length(), node: v });
                }
            }
        }
        None
    }

    #[test]
    fn visibility_search_equals_the_reference_on_random_maps() {
        use crate::prune::test_maps::{Rng, blob_map, random_path};
        let mut rng = Rng(0x7a07_5ea2);
        let mut shorter = 0;
        for round in 0..150 {
            let (w, h) = (8 + rng.below(50) as u32, 8 + rng.below(50) as u32);
            let (percent, inner) = (5 + rng.below(25), rng.below(2) as f64);
            let map = blob_map(&mut rng, w, h, percent, inner, 2.0);
            let mut seen = SeenPoints::new(&map);
            let Some(path) = random_path(&mut rng, &map) else { continue };
            let route: Vec<Vec2> = path.iter().step_by(1 + rng.below(4) as usize).map(|&c| cell_point(c)).collect();
            if route.len() < 3 {
                continue;
            }
            let r = rng.below(MAX_CORRIDOR_CELLS as u64 + 1) as i32;
            let Some(nodes) = corridor_candidates(&map, &route, r, CORNER_MARGIN_CELLS, &mut seen) else { continue };
            let cfg =
                PruneConfig { min_clearance_cells: [0.0, 0.0, 1.2][rng.below(3) as usize], ..PruneConfig::default() };
            let bound = [polyline_length(&route), f64::INFINITY][rng.below(2) as usize];
            let want = visibility_search_reference(&map, &nodes, bound, &cfg);
            assert_eq!(visibility_search(&map, &nodes, bound, &cfg), want, "round {round}");
            shorter += usize::from(want.is_some_and(|p| polyline_length(&p) < polyline_length(&route) - 1e-9));
        }
        assert!(shorter > 20, "only {shorter} searches found a shorter path");
    }

    /// What [`pull`] promises of `got`, pulled from `route`: the same ends, every segment clear
    /// (or kept from the input), never longer, and with keep_outer_cost never dearer.
    fn assert_pulled_keeps_the_guarantees(
        map: &CostMap,
        route: &[Vec2],
        got: &[Vec2],
        cfg: &PruneConfig,
        round: usize,
    ) {
        assert_eq!((got[0], got[got.len() - 1]), (route[0], route[route.len() - 1]), "round {round}");
        for w in got.windows(2) {
            // A segment of the input kept as it was is in line of sight between cell centres,
            // which may pass a corner the stricter segment_clear refuses.
            let kept = route.windows(2).any(|v| v == w);
            assert!(kept || segment_clear(map, w[0], w[1]), "round {round}: {} → {}", w[0], w[1]);
        }
        let (len, old_len) = (polyline_length(got), polyline_length(route));
        assert!(len <= old_len + 1e-9, "round {round}: {len} > {old_len}");
        if cfg.keep_outer_cost {
            assert!(path_risk_cost(map, got) <= path_risk_cost(map, route) + 1e-6, "round {round}");
        }
    }

    /// Routes long enough for the first pass to sweep them in two halves (serpentines, every
    /// grid-path cell a vertex): the guarantees hold and the result stays near the whole-corridor
    /// reference.
    #[test]
    fn routes_swept_in_two_halves_keep_the_guarantees() {
        use crate::prune::test_maps::{Rng, serpentine_route};
        let mut rng = Rng(0x5e7e_4a11);
        let (mut long, mut worst) = (0, 1.0f64);
        for round in 0..8 {
            let Some((map, cells)) = serpentine_route(&mut rng) else { continue };
            if cells.len() < SPLIT_SWEEP_VERTICES {
                continue;
            }
            long += 1;
            let cfg = PruneConfig { keep_outer_cost: round % 2 == 0, ..PruneConfig::default() };
            let route: Vec<Vec2> = cells.iter().map(|&c| cell_point(c)).collect();
            let got = pull(&map, &cells, &cfg);
            assert_pulled_keeps_the_guarantees(&map, &route, &got, &cfg, round);
            let (len, old_len) = (polyline_length(&got), polyline_length(&route));
            assert!(len < old_len - 1.0, "round {round}: {len} vs {old_len}: nothing pulled");
            worst = worst.max(len / polyline_length(&pull_reference(&map, &cells, &cfg)));
        }
        eprintln!("{long} routes swept in halves, worst {worst:.5} × the reference");
        assert!(long >= 4 && worst <= 1.02, "{long} routes, worst {worst}");
    }

    /// Long routes (corridors of more than [`MAX_CANDIDATES`] nodes) go through the pieces:
    /// the result keeps the ends, touches no blocked cell, is never longer than the input nor,
    /// with keep_outer_cost, dearer, and stays within a small ratio of the whole-route reference.
    #[test]
    fn pieces_keep_the_guarantees_and_stay_near_the_reference_on_big_maps() {
        use crate::prune::test_maps::{Rng, blob_map};
        use crate::search::{SearchConfig, find_path};
        let mut rng = Rng(0x9ece_5a11);
        let (mut pieced, mut shorter, mut worst) = (0, 0, 1.0f64);
        let mut worst_refined = 1.0f64;
        for round in 0..40 {
            let side = 150 + rng.below(150) as i32;
            let (percent, inner, outer) = (8 + rng.below(25), rng.below(2) as f64, rng.below(3) as f64);
            let map = blob_map(&mut rng, side as u32, side as u32, percent, inner, outer);
            // Corner to corner, for long routes.
            let (Some(a), Some(b)) =
                (map.nearest_free(Cell::new(0, 0)), map.nearest_free(Cell::new(side - 1, side - 1)))
            else {
                continue;
            };
            let Ok(found) = find_path(&map, a, b, &SearchConfig::default()) else { continue };
            let path = found.path.cells;
            let cfg = PruneConfig {
                keep_outer_cost: rng.below(2) == 0,
                corridor_cells: 3 + rng.below(6) as u32,
                ..PruneConfig::default()
            };
            // What the pipeline pulls (the refined kept cells), or every grid-path cell a vertex
            // (the most vertices per piece, so the narrowest second-pass windows).
            let corner = CornerRule::NoCutting;
            let cells: Vec<Cell> = if round % 2 == 0 {
                let kept: Vec<Cell> = los::prune(&map, &path, corner, &cfg).into_iter().map(|i| path[i]).collect();
                crate::prune::refine(&map, &kept, corner, &cfg)
            } else {
                path.clone()
            };
            let route: Vec<Vec2> = cells.iter().map(|&c| cell_point(c)).collect();
            let mut seen = SeenPoints::new(&map);
            let r = cfg.corridor_cells as i32;
            if corridor_candidates(&map, &route, r, cfg.corner_margin_cells, &mut seen).is_some() {
                continue;
            }
            pieced += 1;
            let got = pull(&map, &cells, &cfg);
            assert_pulled_keeps_the_guarantees(&map, &route, &got, &cfg, round);
            let (len, old_len) = (polyline_length(&got), polyline_length(&route));
            let reference = polyline_length(&pull_reference(&map, &cells, &cfg));
            worst = worst.max(len / reference);
            if round % 2 == 0 {
                worst_refined = worst_refined.max(len / reference);
            }
            shorter += usize::from(len < old_len - 1e-9);
        }
        assert!(pieced >= 15 && shorter >= 10, "{pieced} routes in pieces, {shorter} pulled shorter");
        // Pieces cannot move a bend that a first-pass boundary and its window both miss, nor
        // accept a piece that costs more where the whole route would have paid for it elsewhere.
        assert!(worst <= 1.02, "pieces {worst:.4} × the whole-route reference, {worst_refined:.4} on refined routes");
        eprintln!(
            "{pieced} routes in pieces, {shorter} pulled shorter, worst {worst:.5} × the reference, {worst_refined:.5} on refined routes"
        );
    }

    #[test]
    fn corridor_zero_keeps_the_centres() {
        let m = map("...\n...");
        let cells = [Cell::new(0, 0), Cell::new(2, 1)];
        let cfg = PruneConfig { corridor_cells: 0, ..PruneConfig::default() };
        assert_eq!(pull(&m, &cells, &cfg), vec![cell_point(cells[0]), cell_point(cells[1])]);
    }
}
