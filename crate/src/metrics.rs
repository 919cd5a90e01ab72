//! The path measures of the paper's Table 1 (section 3) and a few more, for any polyline or sampled
//! curve: number of nodes, length beside its straight-line lower bound, average and maximum turning
//! angle, minimum clearance and maximum curvature; search effort and stage time are attached by the
//! caller.
//!
//! Everything is computed in continuous grid coordinates (cell `(x, y)` covers
//! `[x, x+1) × [y, y+1)`, see [`GridFrame::world_to_grid`](crate::grid::GridFrame::world_to_grid)),
//! so lengths come out in cells; [`PathMetrics::report`] adds metres and turns radians into
//! degrees, the only place degrees appear.
//!
//! Definitions (the paper names its Table 1 measures but does not define them; these are ours,
//! used by `amrplan plan`, `amrplan table1` and the page alike):
//! - *nodes*: the points of the polyline, start and goal included.
//! - *turning angle* at an interior vertex: the absolute change of heading between the segment
//!   arriving and the one leaving, in `[0, π]`. Zero-length segments are skipped, so a repeated
//!   point does not create a turn. A *turning vertex* is one whose turning angle is above
//!   [`TURN_EPS_RAD`].
//! - *average turning angle* ([`PathMetrics::avg_turn_turning_rad`], the Table 1 column): the sum
//!   of the turning angles over the number of turning vertices, so a grid path's collinear cells
//!   do not dilute it; 0 for a path without a turn.
//! - *mean turning angle over all interior vertices* ([`PathMetrics::avg_turn_rad`]): the same sum
//!   over `nodes − 2`, straight-through vertices counting as zero turns.
//! - *total turning*: the sum of the turning angles.
//! - *minimum clearance*: the smallest distance from any point of the polyline (not only its
//!   vertices) to an obstacle-cell centre, computed exactly ([`crate::clearance::polyline_clearance_cells`]).
//! - *risk cost*: length + Σ k(m) over the cells the polyline enters, the measure the risk-aware
//!   search minimises (Eq. 4; [`crate::prune::path_risk_cost`]); on a grid path it is the search's
//!   own path cost.

use crate::clearance::{cell_point, polyline_clearance_cells};
use crate::geom::{Cell, Vec2};
use crate::prune::polyline_risk_cost;
use crate::risk::CostMap;
use crate::spline::Sample;
use serde::{Deserialize, Serialize};

/// Measures of one path.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathMetrics {
    /// Points of the path, start and goal included.
    pub nodes: usize,
    /// Length.
    ///
    /// # Units
    /// Cells.
    pub length_cells: f64,
    /// Distance from start to goal: the lower bound of any path's length.
    ///
    /// # Units
    /// Cells.
    pub straight_line_cells: f64,
    /// Mean absolute heading change over all interior vertices (0 with fewer than three nodes).
    ///
    /// # Units
    /// Radians.
    pub avg_turn_rad: f64,
    /// Mean absolute heading change over the turning vertices only (0 without a turn): the
    /// average turning angle of Table 1.
    ///
    /// # Units
    /// Radians.
    pub avg_turn_turning_rad: f64,
    /// Interior vertices whose heading changes by more than [`TURN_EPS_RAD`].
    pub turning_vertices: usize,
    /// Length + Σ k over the cells entered (see the module docs).
    ///
    /// # Units
    /// Cells of path length.
    pub risk_cost_cells: f64,
    /// Largest absolute heading change at one vertex.
    ///
    /// # Units
    /// Radians.
    pub max_turn_rad: f64,
    /// Sum of the absolute heading changes.
    ///
    /// # Units
    /// Radians.
    pub total_turn_rad: f64,
    /// Smallest distance from the path to an obstacle-cell centre (infinite without obstacles).
    ///
    /// # Units
    /// Cells.
    pub min_clearance_cells: f64,
    /// Largest absolute curvature, for sampled curves (`None` for polylines).
    ///
    /// # Units
    /// 1/cell.
    pub max_curvature_per_cell: Option<f64>,
}

pub use crate::geom::polyline_length;

/// Absolute heading change at every interior vertex, skipping zero-length segments (a vertex
/// that only repeats its predecessor turns by 0).
///
/// # Units
/// Radians, each in `[0, π]`.
pub fn turning_angles(points: &[Vec2]) -> Vec<f64> {
    let mut out = Vec::with_capacity(points.len().saturating_sub(2));
    let mut prev: Option<Vec2> = None;
    for (i, w) in points.windows(2).enumerate() {
        let d = w[1] - w[0];
        if d.length_squared() == 0.0 {
            if i > 0 {
                out.push(0.0);
            }
            continue;
        }
        if i > 0 {
            out.push(prev.map_or(0.0, |p| unsigned_angle(p, d)));
        }
        prev = Some(d);
    }
    out
}

/// The unsigned angle between two non-zero vectors, in `[0, π]`: `acos` of their normalised dot
/// product `x`, as glam's `angle_to` computes it. Near 1 (turns below about 2.5°, almost every
/// vertex of a finely sampled curve) the series `acos(1 − y) = √(2y) (1 + y/12 + 3y²/160 +
/// 5y³/896 + 35y⁴/18432)` (next term below 1e-18 of it for `y ≤ 2⁻¹⁰`) replaces the library
/// call: the same value to an ulp or two, from the same rounded `x`, so a rounding-noise turn
/// still measures about what it did (0 where `x` rounds to 1, 2⁻²⁶ an ulp below, both far
/// below [`TURN_EPS_RAD`]).
///
/// # Units
/// Radians.
fn unsigned_angle(a: Vec2, b: Vec2) -> f64 {
    let x = (a.dot(b) / (a.length_squared() * b.length_squared()).sqrt()).clamp(-1.0, 1.0);
    if x >= 1.0 - 1.0 / 1024.0 {
        // Exact: x lies within a factor of 2 of 1.
        let y = 1.0 - x;
        let series = 1.0 + y * (1.0 / 12.0 + y * (3.0 / 160.0 + y * (5.0 / 896.0 + y * (35.0 / 18432.0))));
        (2.0 * y).sqrt() * series
    } else {
        x.acos()
    }
}

/// Measures a polyline given in continuous grid coordinates on a cost map (whose obstacle cells
/// define the clearance).
///
/// ```
/// use amrplan::{geom::Vec2, grid::OccupancyGrid, metrics::polyline, risk::CostMap};
/// let map = CostMap::uniform(&OccupancyGrid::new(10, 10).unwrap());
/// let m = polyline(&[Vec2::new(0.5, 0.5), Vec2::new(3.5, 0.5), Vec2::new(3.5, 4.5)], &map);
/// assert_eq!(m.nodes, 3);
/// assert!((m.length_cells - 7.0).abs() < 1e-12 && (m.straight_line_cells - 5.0).abs() < 1e-12);
/// assert!((m.avg_turn_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// ```
pub fn polyline(points: &[Vec2], map: &CostMap) -> PathMetrics {
    shape(points, map, polyline_clearance_cells(map, points))
}

/// Heading changes at or below this count as going straight: the rounding of collinear points
/// (`acos` of a dot product one unit in the last place below 1 is 1.5e-8 rad) stays far below it,
/// and any turn a path really makes far above it.
///
/// # Units
/// Radians.
pub const TURN_EPS_RAD: f64 = 1e-6;

/// [`polyline`] with the minimum clearance given by the caller (for callers that measure it
/// another way).
///
/// # Units
/// `min_clearance_cells` in cells.
pub fn shape(points: &[Vec2], map: &CostMap, min_clearance_cells: f64) -> PathMetrics {
    let t = turns(points);
    let length_cells = polyline_length(points);
    PathMetrics {
        nodes: points.len(),
        length_cells,
        straight_line_cells: match (points.first(), points.last()) {
            (Some(a), Some(b)) => (*b - *a).length(),
            _ => 0.0,
        },
        avg_turn_rad: t.avg_turn_rad,
        avg_turn_turning_rad: t.avg_turn_turning_rad,
        turning_vertices: t.turning_vertices,
        // `path_risk_cost`, its length term measured once.
        risk_cost_cells: length_cells + polyline_risk_cost(map, points),
        max_turn_rad: t.max_turn_rad,
        total_turn_rad: t.total_turn_rad,
        min_clearance_cells,
        max_curvature_per_cell: None,
    }
}

/// The turning measures of a polyline alone (the [`PathMetrics`] fields of the same names), for
/// callers that need no length, clearance or risk cost (a spline's control polygon).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turns {
    /// See [`PathMetrics::avg_turn_rad`].
    ///
    /// # Units
    /// Radians.
    pub avg_turn_rad: f64,
    /// See [`PathMetrics::avg_turn_turning_rad`].
    ///
    /// # Units
    /// Radians.
    pub avg_turn_turning_rad: f64,
    /// See [`PathMetrics::turning_vertices`].
    pub turning_vertices: usize,
    /// See [`PathMetrics::max_turn_rad`].
    ///
    /// # Units
    /// Radians.
    pub max_turn_rad: f64,
    /// See [`PathMetrics::total_turn_rad`].
    ///
    /// # Units
    /// Radians.
    pub total_turn_rad: f64,
}

/// The turning measures of a polyline (see the module docs for the definitions).
pub fn turns(points: &[Vec2]) -> Turns {
    let angles = turning_angles(points);
    let interior = points.len().saturating_sub(2);
    let total = crate::geom::sum(angles.iter().copied());
    let (mut turning_sum, mut turning) = (0.0, 0usize);
    for &t in angles.iter().filter(|&&t| t > TURN_EPS_RAD) {
        turning_sum += t;
        turning += 1;
    }
    let max = angles.iter().copied().fold(0.0, f64::max);
    Turns {
        avg_turn_rad: if interior > 0 { total / interior as f64 } else { 0.0 },
        avg_turn_turning_rad: if turning == 0 { 0.0 } else { turning_sum / turning as f64 },
        turning_vertices: turning,
        max_turn_rad: max,
        total_turn_rad: total,
    }
}

/// Measures a path of cells as the polyline through their centres.
pub fn cells(path: &[Cell], map: &CostMap) -> PathMetrics {
    let pts: Vec<Vec2> = path.iter().map(|&c| cell_point(c)).collect();
    polyline(&pts, map)
}

/// Largest absolute curvature over curve samples, where defined.
///
/// # Units
/// 1/metre.
pub fn max_abs_curvature(samples: &[Sample]) -> Option<f64> {
    samples.iter().filter_map(|s| s.curvature_per_m).map(f64::abs).reduce(f64::max)
}

/// Metrics as printed and sent as JSON: the names used by `amrplan plan --json` and
/// `amrplan table1 --json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// Points of the path, start and goal included (control points for a spline).
    pub nodes: usize,
    /// Length in cells.
    pub length_cells: f64,
    /// Length in metres.
    pub length_m: f64,
    /// Start-to-goal distance in cells (lower bound).
    pub straight_line_cells: f64,
    /// Start-to-goal distance in metres.
    pub straight_line_m: f64,
    /// Mean turning angle over all interior vertices, in degrees.
    pub avg_turn_deg: f64,
    /// Average turning angle over the turning vertices (Table 1's), in degrees.
    pub avg_turn_turning_deg: f64,
    /// Interior vertices that turn.
    pub turning_vertices: usize,
    /// Length + Σ k over the cells entered, in cells of path length.
    pub risk_cost_cells: f64,
    /// Maximum turning angle in degrees.
    pub max_turn_deg: f64,
    /// Total turning in degrees.
    pub total_turn_deg: f64,
    /// Minimum clearance in cells (`null` in JSON when there is no obstacle).
    pub min_clearance_cells: f64,
    /// Minimum clearance in metres.
    pub min_clearance_m: f64,
    /// Maximum absolute curvature in 1/m (sampled curves only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_curvature_per_m: Option<f64>,
    /// Cells expanded by the search that produced the path (searches only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expanded: Option<usize>,
    /// Time of the stage(s) that produced the path, measured by the caller's clock, in µs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub micros: Option<f64>,
}

impl PathMetrics {
    /// The report of these metrics for a map with cells of `resolution_m` metres.
    pub fn report(&self, resolution_m: f64) -> Report {
        Report {
            nodes: self.nodes,
            length_cells: self.length_cells,
            length_m: self.length_cells * resolution_m,
            straight_line_cells: self.straight_line_cells,
            straight_line_m: self.straight_line_cells * resolution_m,
            avg_turn_deg: self.avg_turn_rad.to_degrees(),
            avg_turn_turning_deg: self.avg_turn_turning_rad.to_degrees(),
            turning_vertices: self.turning_vertices,
            risk_cost_cells: self.risk_cost_cells,
            max_turn_deg: self.max_turn_rad.to_degrees(),
            total_turn_deg: self.total_turn_rad.to_degrees(),
            min_clearance_cells: self.min_clearance_cells,
            min_clearance_m: self.min_clearance_cells * resolution_m,
            max_curvature_per_m: self.max_curvature_per_cell.map(|k| k / resolution_m),
            expanded: None,
            micros: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::OccupancyGrid;
    use std::f64::consts::{FRAC_PI_4, PI};

    #[test]
    fn collinear_points_do_not_turn_whatever_their_rounding() {
        // Points on lines of random slope, placed by floating-point arithmetic: their measured
        // heading changes are rounding noise (some above the 1e-9 rad once used as the threshold),
        // and none may count as a turning vertex; a real turn of 0.001° still does.
        let mut next = crate::prune::test_maps::unit_stream(0x2545_f491_4f6c_dd1du64);
        let (mut noisy, mut worst) = (0, 0.0f64);
        for _ in 0..2000 {
            let p = Vec2::new(100.0 * next(), 100.0 * next());
            let d = Vec2::new(next() - 0.5, next() - 0.5);
            let mut at = 0.0;
            let pts: Vec<Vec2> = (0..8)
                .map(|_| {
                    at += 0.3 + next();
                    p + d * at
                })
                .collect();
            let t = turns(&pts);
            assert_eq!(t.turning_vertices, 0, "{pts:?}: {:?}", turning_angles(&pts));
            let max = turning_angles(&pts).into_iter().fold(0.0, f64::max);
            noisy += usize::from(max > 1e-9);
            worst = worst.max(max);
        }
        assert!(noisy > 0 && worst < TURN_EPS_RAD / 10.0, "{noisy} noisy lines, worst {worst:e} rad");
        let bend = 0.001f64.to_radians();
        let pts = [Vec2::ZERO, Vec2::new(1.0, 0.0), Vec2::new(1.0 + bend.cos(), bend.sin())];
        assert_eq!(turns(&pts).turning_vertices, 1);
    }

    #[test]
    fn turning_angles_equal_glams_angle_to() {
        // The heading change as first measured (glam's `angle_to`, a library acos): within a
        // few ulps everywhere, the rounding-noise turns of collinear points included (so they
        // fall on the same side of TURN_EPS_RAD).
        let mut next = crate::prune::test_maps::unit_stream(0x5851_f42d_4c95_7f2du64);
        let mut worst_ulps = 0.0f64;
        for round in 0..20_000 {
            let scale = [1e-3, 1.0, 1e3][round % 3];
            let a = Vec2::new(next() - 0.5, next() - 0.5) * scale;
            let turn = match round % 4 {
                0 => (next() - 0.5) * 0.1,
                1 => (next() - 0.5) * 1e-6,
                2 => PI - next() * 1e-3,
                _ => (next() - 0.5) * std::f64::consts::TAU,
            };
            let b = Vec2::from_angle(turn).rotate(a) * (0.1 + next());
            let (got, old) = (unsigned_angle(a, b), a.angle_to(b).abs());
            let ulps = (got - old).abs() / (old.abs().max(f64::MIN_POSITIVE) * f64::EPSILON);
            worst_ulps = worst_ulps.max(ulps);
            assert!(ulps <= 4.0, "round {round}: {got} vs {old}");
        }
        // Collinear points far from the origin: noise turns measure what they did.
        let (o, d) = (Vec2::new(1234.5, 987.25), Vec2::from_angle(0.7));
        let mut at = 0.0;
        let pts: Vec<Vec2> = (0..2000)
            .map(|_| {
                at += 1e-3 + next() * next() * 2.0;
                o + d * at
            })
            .collect();
        let old: Vec<f64> = pts.windows(3).map(|w| (w[1] - w[0]).angle_to(w[2] - w[1]).abs()).collect();
        assert!(old.iter().any(|&t| t > 0.0), "the test needs noise turns");
        for (g, o) in turning_angles(&pts).iter().zip(&old) {
            assert!((g - o).abs() <= 4.0 * f64::EPSILON * o, "{g} vs {o}");
            assert_eq!(*g > TURN_EPS_RAD, *o > TURN_EPS_RAD);
        }
        assert!(worst_ulps <= 4.0);
    }

    #[test]
    fn degenerate_polylines() {
        let map = CostMap::uniform(&OccupancyGrid::new(3, 3).unwrap());
        let none = polyline(&[], &map);
        assert_eq!((none.nodes, none.length_cells, none.avg_turn_rad), (0, 0.0, 0.0));
        let one = polyline(&[Vec2::new(1.0, 1.0)], &map);
        assert_eq!((one.nodes, one.length_cells, one.straight_line_cells), (1, 0.0, 0.0));
        // A repeated point neither turns nor adds length.
        let rep = polyline(&[Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(2.0, 0.0)], &map);
        assert_eq!((rep.nodes, rep.total_turn_rad, rep.length_cells), (4, 0.0, 2.0));
        // Turning back is a turn of π.
        let back = turning_angles(&[Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)]);
        assert!((back[0] - PI).abs() < 1e-12);
    }

    #[test]
    fn average_over_turning_vertices_ignores_straight_ones() {
        let map = CostMap::uniform(&OccupancyGrid::new(10, 10).unwrap());
        // Two collinear interior vertices and one 90° turn.
        let pts =
            [Vec2::new(0.5, 0.5), Vec2::new(1.5, 0.5), Vec2::new(2.5, 0.5), Vec2::new(3.5, 0.5), Vec2::new(3.5, 3.5)];
        let m = polyline(&pts, &map);
        assert_eq!(m.turning_vertices, 1);
        assert!((m.avg_turn_turning_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((m.avg_turn_rad - std::f64::consts::FRAC_PI_2 / 3.0).abs() < 1e-12);
        // No zones: the risk cost is the length.
        assert!((m.risk_cost_cells - m.length_cells).abs() < 1e-12);
        let straight = polyline(&pts[..4], &map);
        assert_eq!((straight.turning_vertices, straight.avg_turn_turning_rad), (0, 0.0));
    }

    #[test]
    fn staircase_turns() {
        let map = CostMap::uniform(&OccupancyGrid::new(4, 4).unwrap());
        let path = [Cell::new(0, 0), Cell::new(1, 1), Cell::new(2, 1), Cell::new(3, 2)];
        let m = cells(&path, &map);
        assert!((m.avg_turn_rad - FRAC_PI_4).abs() < 1e-12);
        assert!((m.max_turn_rad - FRAC_PI_4).abs() < 1e-12);
        assert!((m.length_cells - (1.0 + 2.0 * 2f64.sqrt())).abs() < 1e-12);
        assert_eq!(m.min_clearance_cells, f64::INFINITY);
        let r = m.report(0.5);
        assert!((r.avg_turn_deg - 45.0).abs() < 1e-9 && (r.length_m - m.length_cells * 0.5).abs() < 1e-12);
    }
}
