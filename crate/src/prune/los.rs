//! Line of sight between cell centres under the corner rule, and the paper's redundant-point
//! removal (section 2.3, Fig. 4).
//!
//! For three consecutive points P1, P2, P3, if the straight segment P1→P3 is collision free, P2 is
//! dropped; this is repeated until nothing more drops ([`PruneMethod::Fixpoint`]). A stronger
//! greedy variant jumps from every kept point to the furthest later point it can see
//! ([`PruneMethod::Greedy`]). Both return the indices of the kept points, in the style of
//! georust/geo's `simplify_idx`.
//!
//! # Line of sight
//! A segment between two cell centres is traversed exactly: every cell whose interior the segment
//! crosses is visited (a *supercover* traversal, not Bresenham, which skips cells the segment clips).
//! The traversal uses integer arithmetic only: the segment from centre `a` to centre `b` crosses
//! its `i`-th vertical cell boundary at parameter `(2i + 1) / (2|dx|)` and its `j`-th horizontal one
//! at `(2j + 1) / (2|dy|)`, so comparing `(2i + 1)|dy|` with `(2j + 1)|dx|` orders the crossings, and
//! equality means the segment passes exactly through a cell corner. At such a corner the two cells
//! beside it are only touched at a point: when both are blocked the segment is blocked (it would
//! squeeze through a zero-width gap), when one is blocked the corner rule of the
//! [`Neighbourhood`] decides, exactly as it does for a diagonal grid move.
//!
//! # Risk awareness
//! Line of sight uses [`CostMap::is_blocked`], so a shortcut never enters an obstacle or the inner
//! risk zone. When [`PruneConfig::keep_outer_cost`] is set, a shortcut is also refused when the sum
//! of k(m) over the cells it enters is larger than over the cells of the path part it replaces (the
//! same per-cell measure the search minimises, Eq. 4). [`PruneConfig::min_clearance_cells`] can
//! further require a minimum exact distance from every obstacle-cell centre
//! ([`crate::clearance`]).

use super::speculate;
use super::{PruneConfig, PruneMethod};
use crate::clearance::segment_keeps_clearance;
use crate::geom::Cell;
use crate::grid::{Connectivity, CornerRule, Neighbourhood};
use crate::risk::CostMap;

/// Walks the segment between the centres of `a` and `b`: `enter` is called for every cell whose
/// interior the segment crosses, in order from `a` to `b` (both included), and `corner` with the
/// two side cells whenever the segment passes exactly through a cell corner. Stops and returns
/// false as soon as a callback returns false.
pub fn traverse(
    a: Cell,
    b: Cell,
    mut enter: impl FnMut(Cell) -> bool,
    mut corner: impl FnMut(Cell, Cell) -> bool,
) -> bool {
    let (dx, dy) = (b.x as i64 - a.x as i64, b.y as i64 - a.y as i64);
    let (sx, sy) = (dx.signum() as i32, dy.signum() as i32);
    let (nx, ny) = (dx.abs(), dy.abs());
    let (mut ix, mut iy) = (0i64, 0i64);
    let mut c = a;
    if !enter(c) {
        return false;
    }
    while ix < nx || iy < ny {
        // Crossing parameters of the next vertical and horizontal boundary, scaled by 2·nx·ny.
        let tx = (2 * ix + 1) * ny;
        let ty = (2 * iy + 1) * nx;
        if tx == ty {
            if !corner(c.offset(sx, 0), c.offset(0, sy)) {
                return false;
            }
            c = c.offset(sx, sy);
            ix += 1;
            iy += 1;
        } else if tx < ty {
            c = c.offset(sx, 0);
            ix += 1;
        } else {
            c = c.offset(0, sy);
            iy += 1;
        }
        if !enter(c) {
            return false;
        }
    }
    true
}

/// Every cell the segment between the centres of `a` and `b` enters, from `a` to `b`.
///
/// ```
/// use amrplan::{geom::Cell, prune::los::segment_cells};
/// // A shallow segment clips cells Bresenham would skip.
/// let cells = segment_cells(Cell::new(0, 0), Cell::new(3, 1));
/// assert_eq!(cells, [(0, 0), (1, 0), (2, 1), (3, 1)].map(|(x, y)| Cell::new(x, y)));
/// ```
pub fn segment_cells(a: Cell, b: Cell) -> Vec<Cell> {
    let mut out = Vec::new();
    traverse(
        a,
        b,
        |c| {
            out.push(c);
            true
        },
        |_, _| true,
    );
    out
}

/// True when the segment between the centres of `a` and `b` enters no blocked cell (obstacle,
/// inner zone, off the map) and passes no cell corner the corner rule forbids (a corner between
/// two blocked cells is always forbidden).
///
/// ```
/// use amrplan::{geom::Cell, grid::{CornerRule, OccupancyGrid}, prune::los::line_of_sight, risk::CostMap};
/// let map = CostMap::uniform(&OccupancyGrid::from_picture("
///     ...
///     .#.
///     ...
/// ").unwrap());
/// assert!(!line_of_sight(&map, Cell::new(0, 1), Cell::new(2, 1), CornerRule::NoCutting));
/// // Through the corner of the obstacle: refused without corner cutting, allowed with it.
/// assert!(!line_of_sight(&map, Cell::new(0, 0), Cell::new(2, 2), CornerRule::NoCutting));
/// assert!(!line_of_sight(&map, Cell::new(0, 2), Cell::new(1, 0), CornerRule::NoCutting));
/// assert!(line_of_sight(&map, Cell::new(0, 0), Cell::new(2, 0), CornerRule::NoCutting));
/// ```
pub fn line_of_sight(map: &CostMap, a: Cell, b: Cell, corner: CornerRule) -> bool {
    // Every cell the walk looks at lies within the box of the two cells: on an open map there is
    // nothing to find (pruning's first pass on a straight run looks at ever longer segments).
    if map.is_open() && map.in_bounds(a) && map.in_bounds(b) {
        return true;
    }
    // The segment's midpoint, doubled: (a + b + 1) in each axis, in units of half cells. Unless
    // it is a cell corner, the cell (⌊x/2⌋, ⌊y/2⌋) is one the walk enters: its centre, or a point
    // of an edge the segment crosses (not along, since centres sit mid-cell). Most refused
    // segments (refinement tries dozens per vertex) are refused by this one look.
    let (x2, y2) = (a.x as i64 + b.x as i64 + 1, a.y as i64 + b.y as i64 + 1);
    if (x2 % 2 != 0 || y2 % 2 != 0) && map.is_blocked(Cell::new(x2.div_euclid(2) as i32, y2.div_euclid(2) as i32)) {
        return false;
    }
    line_of_sight_walk(map, a, b, corner)
}

/// [`line_of_sight`] by the walk over every cell alone.
fn line_of_sight_walk(map: &CostMap, a: Cell, b: Cell, corner: CornerRule) -> bool {
    let rule = Neighbourhood { connectivity: Connectivity::Eight, corner };
    traverse(
        a,
        b,
        |c| !map.is_blocked(c),
        |p, q| {
            let (bp, bq) = (map.is_blocked(p), map.is_blocked(q));
            !(bp && bq) && rule.diagonal_allowed(bp, bq)
        },
    )
}

/// Σ k(m) over the cells the segment `a → b` enters, `a` excluded (the cost the search would
/// charge for entering them, Eq. 4).
///
/// # Units
/// Cells of path length.
pub fn segment_risk_cost(map: &CostMap, a: Cell, b: Cell) -> f64 {
    if map.is_open() {
        return 0.0;
    }
    let mut sum = 0.0;
    let mut first = true;
    traverse(
        a,
        b,
        |c| {
            if !first {
                sum += map.k(c);
            }
            first = false;
            true
        },
        |_, _| true,
    );
    sum
}

/// Euclidean length of the polyline through the centres of `cells`.
///
/// # Units
/// Cells.
pub fn cell_path_length(cells: &[Cell]) -> f64 {
    crate::geom::sum(cells.windows(2).map(|w| ((w[1].x - w[0].x) as f64).hypot((w[1].y - w[0].y) as f64)))
}

/// Whether P2 = `path[m]` drops between P1 = `path[a]` and P3 = `path[b]` (`[a, m, b]`): P1 sees
/// P3 and, with keep_outer_cost, the shortcut is not dearer than P1 → P2 → P3 as the path is now
/// (so no step raises its cost). Not inlined: both the first pass and the later ones call it.
#[inline(never)]
fn drops_between(map: &CostMap, path: &[Cell], corner: CornerRule, cfg: &PruneConfig, [a, m, b]: [usize; 3]) -> bool {
    let (pa, pb) = (path[a], path[b]);
    let visible = line_of_sight(map, pa, pb, corner)
        && (cfg.min_clearance_cells <= 0.0 || segment_keeps_clearance(map, pa, pb, cfg.min_clearance_cells));
    if !visible {
        return false;
    }
    !cfg.keep_outer_cost
        || segment_cost(map, pa, pb) <= segment_cost(map, pa, path[m]) + segment_cost(map, path[m], pb) + COST_TOL
}

/// Path points from which the first pass of [`prune`] walks its two halves side by side (a few
/// microseconds a point with the outer-zone cost compared: a few milliseconds).
const PARALLEL_MIN_POINTS: usize = 4096;

/// Redundant-point removal on a path of cells: the indices of the points kept, in increasing
/// order, always including the first and the last. Consecutive kept points see each other
/// (under [`line_of_sight`] and the [`PruneConfig`] options) unless they were consecutive in the
/// input already; the result is never longer than the input (triangle inequality).
///
/// Empty input gives no indices; one or two points are all kept.
///
/// ```
/// use amrplan::{geom::Cell, grid::{CornerRule, OccupancyGrid}, prune::{prune, PruneConfig}, risk::CostMap};
/// let map = CostMap::uniform(&OccupancyGrid::new(5, 5).unwrap());
/// let path: Vec<Cell> = (0..5).map(|i| Cell::new(i, i)).collect();
/// assert_eq!(prune(&map, &path, CornerRule::NoCutting, &PruneConfig::default()), vec![0, 4]);
/// ```
pub fn prune(map: &CostMap, path: &[Cell], corner: CornerRule, cfg: &PruneConfig) -> Vec<usize> {
    prune_split(map, path, corner, cfg, PARALLEL_MIN_POINTS)
}

/// [`prune`], whose first fixpoint pass walks paths of `parallel_min` points or more in halves.
fn prune_split(map: &CostMap, path: &[Cell], corner: CornerRule, cfg: &PruneConfig, parallel_min: usize) -> Vec<usize> {
    let n = path.len();
    if n <= 2 || cfg.method == PruneMethod::None {
        return (0..n).collect();
    }
    let visible = |i: usize, j: usize| {
        let (a, b) = (path[i], path[j]);
        line_of_sight(map, a, b, corner)
            && (cfg.min_clearance_cells <= 0.0 || segment_keeps_clearance(map, a, b, cfg.min_clearance_cells))
    };
    // A shortcut i → j replacing a part of risk cost `replaced` (length + Σ k, the search's own
    // measure): taken when in sight and, with keep_outer_cost, not dearer.
    let cheap_enough = |i: usize, j: usize, replaced: f64| {
        !cfg.keep_outer_cost || segment_cost(map, path[i], path[j]) <= replaced + COST_TOL
    };
    match cfg.method {
        PruneMethod::Fixpoint => {
            // One pass walks the kept points once: P2 (`m`) is dropped when its predecessor on
            // the new path (`a`) sees its successor (`b`), so dropping continues from `a`, as
            // repeated P1 P2 P3 tests do; passes repeat until nothing drops. Linear per pass (no
            // removal from the middle of a vector).
            //
            // Whether P2 drops depends only on P1 P2 P3, so a point kept last pass between the
            // same two neighbours is kept again without a look (passes after the first only look
            // where something dropped). The first pass looks at every point; on a long path it
            // walks its two halves side by side ([`speculate::walk`]; the state is the last kept
            // point, guessed for the second half as the point before it).
            let drops = |a: usize, m: usize, b: usize| drops_between(map, path, corner, cfg, [a, m, b]);
            let walked = speculate::walk(
                n - 2,
                0usize,
                parallel_min,
                |mid| mid,
                |a, t| {
                    let m = t + 1;
                    if drops(a, m, m + 1) { (None, a) } else { (Some((m, Some((a, m + 1)))), m) }
                },
            );
            if walked.len() == n - 2 {
                return (0..n).collect();
            }
            let mut kept: Vec<usize> = Vec::with_capacity(walked.len() + 2);
            let mut settled: Vec<Option<(usize, usize)>> = Vec::with_capacity(walked.len() + 2);
            kept.push(0);
            settled.push(None);
            for (m, s) in walked {
                kept.push(m);
                settled.push(s);
            }
            kept.push(n - 1);
            settled.push(None);
            let mut out = Vec::with_capacity(n);
            let mut out_settled = Vec::with_capacity(n);
            loop {
                out.clear();
                out_settled.clear();
                out.push(kept[0]);
                out_settled.push(None);
                let mut changed = false;
                for j in 1..kept.len() {
                    let m = kept[j];
                    if let (Some(&a), Some(&b)) = (out.last(), kept.get(j + 1)) {
                        if settled[j] == Some((a, b)) {
                            out.push(m);
                            out_settled.push(settled[j]);
                            continue;
                        }
                        if drops(a, m, b) {
                            changed = true;
                            continue;
                        }
                        out.push(m);
                        out_settled.push(Some((a, b)));
                        continue;
                    }
                    out.push(m);
                    out_settled.push(None);
                }
                std::mem::swap(&mut kept, &mut out);
                std::mem::swap(&mut settled, &mut out_settled);
                if !changed {
                    return kept;
                }
            }
        }
        PruneMethod::Greedy => {
            // Risk cost of the original path up to each point: the part a shortcut replaces.
            let mut acc = 0.0;
            let prefix: Vec<f64> = std::iter::once(0.0)
                .chain(path.windows(2).map(|w| {
                    acc += segment_cost(map, w[0], w[1]);
                    acc
                }))
                .collect();
            let mut kept = vec![0];
            let mut i = 0;
            while i + 1 < n {
                let mut j = n - 1;
                while j > i + 1 && !(visible(i, j) && cheap_enough(i, j, prefix[j] - prefix[i])) {
                    j -= 1;
                }
                kept.push(j);
                i = j;
            }
            kept
        }
        PruneMethod::None => (0..n).collect(),
    }
}

/// Tolerance of the risk-cost comparisons (sums of square roots and `f32` costs).
pub const COST_TOL: f64 = 1e-9;

/// The risk cost of the straight segment between the centres of `a` and `b`: its length plus
/// Σ k(m) over the cells it enters ([`segment_risk_cost`]). For a single grid move it is exactly
/// the search's move cost (length 1 or √2 plus the k of the cell entered, Eq. 4).
///
/// # Units
/// Cells of path length.
pub fn segment_cost(map: &CostMap, a: Cell, b: Cell) -> f64 {
    ((b.x - a.x) as f64).hypot((b.y - a.y) as f64) + segment_risk_cost(map, a, b)
}

/// The risk cost of the polyline through the centres of `cells`: Σ [`segment_cost`], which on a
/// grid path equals the search's path cost.
///
/// # Units
/// Cells of path length.
pub fn cells_risk_cost(map: &CostMap, cells: &[Cell]) -> f64 {
    crate::geom::sum(cells.windows(2).map(|w| segment_cost(map, w[0], w[1])))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::OccupancyGrid;
    use crate::risk::Zone;

    fn map(picture: &str) -> CostMap {
        CostMap::uniform(&OccupancyGrid::from_picture(picture).unwrap())
    }

    #[test]
    fn open_maps_answer_without_walking_as_the_walk_does() {
        // Maps without obstacles (the risk map of such a grid has no zone either): every pair of
        // cells on it is in sight under every corner rule and enters no cost, as the walks say.
        let mut rng = crate::prune::test_maps::Rng(0x6a09_e667_f3bc_c909);
        for _ in 0..40 {
            let (w, h) = (1 + rng.below(40) as u32, 1 + rng.below(40) as u32);
            let grid = OccupancyGrid::new(w, h).unwrap();
            let field = crate::distance::DistanceField::compute(&grid, crate::grid::GridFrame::new(0.05, h));
            let risk = CostMap::build(&grid, &field, &crate::risk::RiskConfig::default()).unwrap();
            for m in [CostMap::uniform(&grid), risk] {
                assert!(m.is_open());
                for _ in 0..50 {
                    let mut cell = || Cell::new(rng.below(w as u64) as i32, rng.below(h as u64) as i32);
                    let (a, b) = (cell(), cell());
                    for rule in [CornerRule::NoCutting, CornerRule::CutIfOneFree, CornerRule::Always] {
                        assert!(line_of_sight(&m, a, b, rule) && line_of_sight_walk(&m, a, b, rule), "{a:?} {b:?}");
                    }
                    let mut walked = 0.0;
                    traverse(
                        a,
                        b,
                        |c| {
                            walked += m.k(c);
                            true
                        },
                        |_, _| true,
                    );
                    assert_eq!((segment_risk_cost(&m, a, b), walked), (0.0, 0.0));
                }
            }
        }
        // One obstacle anywhere and the walks run again.
        assert!(!map("...\n.#.\n...\n").is_open());
    }

    #[test]
    fn supercover_visits_every_clipped_cell() {
        let cells = segment_cells(Cell::new(0, 0), Cell::new(2, 1));
        // (0.5, 0.5) → (2.5, 1.5) crosses x = 1 at y = 0.75, y = 1 at x = 1.5, x = 2 at y = 1.25.
        assert_eq!(cells, vec![Cell::new(0, 0), Cell::new(1, 0), Cell::new(1, 1), Cell::new(2, 1)]);
        let diag = segment_cells(Cell::new(3, 3), Cell::new(0, 0));
        assert_eq!(diag, (0..4).rev().map(|i| Cell::new(i, i)).collect::<Vec<_>>());
        assert_eq!(segment_cells(Cell::new(2, 2), Cell::new(2, 2)), vec![Cell::new(2, 2)]);
    }

    #[test]
    fn corners_follow_the_rule() {
        let one = map("..\n#.\n");
        let (a, b) = (Cell::new(0, 0), Cell::new(1, 1));
        assert!(!line_of_sight(&one, a, b, CornerRule::NoCutting));
        assert!(line_of_sight(&one, a, b, CornerRule::CutIfOneFree));
        let two = map(".#\n#.\n");
        for rule in [CornerRule::NoCutting, CornerRule::CutIfOneFree, CornerRule::Always] {
            assert!(!line_of_sight(&two, a, b, rule), "{rule:?}");
        }
    }

    #[test]
    fn prune_ladder() {
        let m = map("...\n...\n");
        let cfg = PruneConfig::default();
        assert!(prune(&m, &[], CornerRule::NoCutting, &cfg).is_empty());
        assert_eq!(prune(&m, &[Cell::new(0, 0)], CornerRule::NoCutting, &cfg), vec![0]);
        let two = [Cell::new(0, 0), Cell::new(2, 1)];
        assert_eq!(prune(&m, &two, CornerRule::NoCutting, &cfg), vec![0, 1]);
        // Zero-length segments disappear.
        let dup = [Cell::new(0, 0), Cell::new(0, 0), Cell::new(1, 0), Cell::new(1, 0)];
        assert_eq!(prune(&m, &dup, CornerRule::NoCutting, &cfg), vec![0, 3]);
        let greedy = PruneConfig { method: PruneMethod::Greedy, ..cfg };
        assert_eq!(prune(&m, &dup, CornerRule::NoCutting, &greedy), vec![0, 3]);
    }

    #[test]
    fn prune_keeps_the_corner_of_an_l() {
        let m = map("
            ....
            ###.
            ....
        ");
        let path: Vec<Cell> = [(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2), (2, 2), (1, 2), (0, 2)]
            .iter()
            .map(|&(x, y)| Cell::new(x, y))
            .collect();
        for method in [PruneMethod::Fixpoint, PruneMethod::Greedy] {
            let cfg = PruneConfig { method, ..PruneConfig::default() };
            let kept = prune(&m, &path, CornerRule::NoCutting, &cfg);
            assert_eq!(kept, vec![0, 3, 5, 8], "{method:?}");
        }
    }

    /// The paper's removal as first written: every point looked at in every pass (the
    /// reference for the pass that skips points kept between the same neighbours).
    fn fixpoint_reference(map: &CostMap, path: &[Cell], corner: CornerRule, cfg: &PruneConfig) -> Vec<usize> {
        let n = path.len();
        if n <= 2 {
            return (0..n).collect();
        }
        let visible = |i: usize, j: usize| {
            let (a, b) = (path[i], path[j]);
            line_of_sight(map, a, b, corner)
                && (cfg.min_clearance_cells <= 0.0 || segment_keeps_clearance(map, a, b, cfg.min_clearance_cells))
        };
        let mut kept: Vec<usize> = (0..n).collect();
        loop {
            let mut out = vec![kept[0]];
            let mut changed = false;
            for j in 1..kept.len() {
                let m = kept[j];
                if let (Some(&a), Some(&b)) = (out.last(), kept.get(j + 1)) {
                    let replaced = if cfg.keep_outer_cost {
                        segment_cost(map, path[a], path[m]) + segment_cost(map, path[m], path[b])
                    } else {
                        0.0
                    };
                    let cheap = !cfg.keep_outer_cost || segment_cost(map, path[a], path[b]) <= replaced + COST_TOL;
                    if visible(a, b) && cheap {
                        changed = true;
                        continue;
                    }
                }
                out.push(m);
            }
            kept = out;
            if !changed {
                return kept;
            }
        }
    }

    #[test]
    fn long_paths_whose_first_pass_is_walked_in_halves_equal_the_reference() {
        use crate::prune::test_maps::{Rng, serpentine_route};
        let mut rng = Rng(0xf1e4_0002);
        let mut long = 0;
        for round in 0..16 {
            let Some((map, path)) = serpentine_route(&mut rng) else { continue };
            let cfg = PruneConfig { keep_outer_cost: round % 2 == 0, ..PruneConfig::default() };
            let corner = [CornerRule::NoCutting, CornerRule::CutIfOneFree, CornerRule::Always][round % 3];
            let want = fixpoint_reference(&map, &path, corner, &cfg);
            for parallel_min in [2, 50, path.len() / 3] {
                assert_eq!(prune_split(&map, &path, corner, &cfg, parallel_min), want, "round {round}");
            }
            long += 1;
        }
        assert!(long >= 4, "only {long} paths");
    }

    #[test]
    fn fixpoint_equals_the_reference_on_random_maps() {
        use crate::prune::test_maps::{Rng, random_case};
        let mut rng = Rng(0x0dd_ba11);
        let mut passes_mattered = 0;
        for round in 0..200 {
            let Some((map, path, corner, cfg)) = random_case(&mut rng, 4, 50) else { continue };
            let want = fixpoint_reference(&map, &path, corner, &cfg);
            assert_eq!(prune(&map, &path, corner, &cfg), want, "round {round}");
            passes_mattered += usize::from(want.len() > 2);
        }
        assert!(passes_mattered > 20);
    }

    #[test]
    fn line_of_sight_equals_the_walk_on_random_maps() {
        use crate::prune::test_maps::{Rng, blob_map};
        let mut rng = Rng(0x1a5e_5eed);
        let (mut seen, mut refused) = (0, 0);
        for _ in 0..60 {
            let (w, h) = (4 + rng.below(40) as u32, 4 + rng.below(40) as u32);
            let (percent, inner) = (5 + rng.below(30), rng.below(2) as f64);
            let map = blob_map(&mut rng, w, h, percent, inner, 1.0);
            for _ in 0..300 {
                // Ends on and just off the map; a == b sometimes.
                let cell =
                    |rng: &mut Rng| Cell::new(rng.below(w as u64 + 2) as i32 - 1, rng.below(h as u64 + 2) as i32 - 1);
                let a = cell(&mut rng);
                let b = if rng.below(5) == 0 { a } else { cell(&mut rng) };
                for rule in [CornerRule::NoCutting, CornerRule::CutIfOneFree, CornerRule::Always] {
                    let want = line_of_sight_walk(&map, a, b, rule);
                    assert_eq!(line_of_sight(&map, a, b, rule), want, "{a:?} → {b:?} {rule:?}");
                    if want { seen += 1 } else { refused += 1 }
                }
            }
        }
        assert!(seen > 1000 && refused > 1000, "{seen} seen, {refused} refused");
    }

    #[test]
    fn outer_cost_option_refuses_costlier_shortcuts() {
        let mut k = vec![0.0f32; 9];
        k[4] = 5.0; // the centre cell is expensive
        let m = CostMap::from_parts(3, 3, vec![Zone::Free; 9], k);
        let path = [Cell::new(0, 0), Cell::new(1, 0), Cell::new(2, 0), Cell::new(2, 1), Cell::new(2, 2)];
        let plain = PruneConfig { keep_outer_cost: false, ..PruneConfig::default() };
        assert_eq!(prune(&m, &path, CornerRule::NoCutting, &plain), vec![0, 4]);
        // The default keeps the risk cost: the diagonal through the dear centre (2√2 + 5) costs
        // more than the two legs it would replace (4).
        let careful = PruneConfig::default();
        assert_eq!(prune(&m, &path, CornerRule::NoCutting, &careful), vec![0, 2, 4]);
    }
}
