//! Refinement of the kept points: string pulling on the lattice of cell centres.
//!
//! The paper's rule ([`super::los::prune`]) can only keep cells of the grid path, and a grid path
//! often passes a few cells away from the corner the shortest path bends around; here every
//! interior vertex may slide to a nearby free cell centre when that shortens the path.

use super::los::{COST_TOL, line_of_sight, segment_cost};
use super::{MAX_REFINE_RADIUS_CELLS, PruneConfig};
use crate::clearance::segment_keeps_clearance;
use crate::geom::Cell;
use crate::grid::CornerRule;
use crate::risk::CostMap;

/// Shortens a pruned path by local moves of its interior vertices: each vertex may move to any
/// free cell within `cfg.refine_radius_cells` (Chebyshev) whose centre sees both neighbours (same
/// rules as [`super::los::prune`]; with `keep_outer_cost` the two new segments may not have a
/// higher risk cost, length + Σ k, than the two old ones) when that makes the path shorter; vertices whose neighbours see each
/// other are dropped. Repeated until nothing changes. Start and goal never move; the result is
/// never longer than the input and keeps line of sight between consecutive points that had it.
///
/// This is string pulling on the lattice of cell centres: the paper's rule can only keep cells of
/// the grid path, and a grid path often passes a few cells away from the corner the shortest path
/// bends around.
pub fn refine(map: &CostMap, points: &[Cell], corner: CornerRule, cfg: &PruneConfig) -> Vec<Cell> {
    let r = cfg.refine_radius_cells.min(MAX_REFINE_RADIUS_CELLS) as i32;
    let mut pts = points.to_vec();
    if r == 0 || pts.len() < 3 {
        return pts;
    }
    let ok = |a: Cell, b: Cell| {
        line_of_sight(map, a, b, corner)
            && (cfg.min_clearance_cells <= 0.0 || segment_keeps_clearance(map, a, b, cfg.min_clearance_cells))
    };
    let dist = |a: Cell, b: Cell| ((a.x - b.x) as f64).hypot((a.y - b.y) as f64);
    // The outcome at a vertex depends only on it and its two neighbours, so a vertex whose
    // three cells are those it last stayed put with stays put again without a look: later
    // passes only look where something moved (the same passes, in the same order, as looking
    // everywhere, at the cost of the moves alone).
    let mut settled: Vec<Option<[Cell; 3]>> = vec![None; pts.len()];
    // Each pass rewrites the path front to back into `out` (so a removal costs nothing): the
    // vertex at `j` sees its predecessor as already moved in this pass, its successor as not
    // yet, as when moving the vertices in place.
    let (mut out, mut out_settled) = (Vec::with_capacity(pts.len()), Vec::with_capacity(pts.len()));
    // Bounded: every accepted move shortens the path by a positive amount on a finite lattice.
    for _ in 0..10_000 {
        let mut changed = false;
        out.clear();
        out_settled.clear();
        out.push(pts[0]);
        out_settled.push(None);
        for j in 1..pts.len() - 1 {
            let (prev, here, next) = (out[out.len() - 1], pts[j], pts[j + 1]);
            if settled[j] == Some([prev, here, next]) {
                out.push(here);
                out_settled.push(settled[j]);
                continue;
            }
            // With keep_outer_cost no move may raise the risk cost (length + Σ k) of the path.
            let old_cost =
                if cfg.keep_outer_cost { segment_cost(map, prev, here) + segment_cost(map, here, next) } else { 0.0 };
            let affordable = |a: Cell, b: Cell, c: Option<Cell>| {
                !cfg.keep_outer_cost
                    || match c {
                        None => segment_cost(map, a, b),
                        Some(c) => segment_cost(map, a, c) + segment_cost(map, c, b),
                    } <= old_cost + COST_TOL
            };
            if ok(prev, next) && affordable(prev, next, None) {
                changed = true;
                continue;
            }
            let mut best = (dist(prev, here) + dist(here, next), here);
            for dy in -r..=r {
                for dx in -r..=r {
                    let c = here.offset(dx, dy);
                    // Most candidates are no shorter: the square roots tell without the two
                    // (costlier) hypot calls whose sum decides (see `surely_no_shorter`).
                    if surely_no_shorter(prev, c, next, best.0 - 1e-9) {
                        continue;
                    }
                    let len = dist(prev, c) + dist(c, next);
                    if len >= best.0 - 1e-9 || map.is_blocked(c) || !ok(prev, c) || !ok(c, next) {
                        continue;
                    }
                    if !affordable(prev, next, Some(c)) {
                        continue;
                    }
                    best = (len, c);
                }
            }
            if best.1 != here {
                changed = true;
                out.push(best.1);
                out_settled.push(None);
            } else {
                out.push(here);
                out_settled.push(Some([prev, here, next]));
            }
        }
        out.push(pts[pts.len() - 1]);
        out_settled.push(None);
        std::mem::swap(&mut pts, &mut out);
        std::mem::swap(&mut settled, &mut out_settled);
        if !changed || pts.len() < 3 {
            break;
        }
    }
    pts
}

/// True when the path `a → c → b` through cell centres is certainly at least `limit` long by
/// `f64::hypot`'s measure: its length by plain square roots (of exact integers, so correctly
/// rounded) clears `limit` by far more than the two hypot results can differ from them (an ulp
/// or two each).
fn surely_no_shorter(a: Cell, c: Cell, b: Cell, limit: f64) -> bool {
    let sq = |p: Cell, q: Cell| {
        let (dx, dy) = ((p.x - q.x) as f64, (p.y - q.y) as f64);
        (dx * dx + dy * dy).sqrt()
    };
    let approx = sq(a, c) + sq(c, b);
    approx - 1e-12 * approx.max(1.0) >= limit
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prune::los;
    use crate::prune::test_maps::{Rng, random_case};

    /// The refinement as first written: every vertex looked at in every pass, moved in place
    /// (the reference for the pass that skips settled vertices).
    fn refine_reference(map: &CostMap, points: &[Cell], corner: CornerRule, cfg: &PruneConfig) -> Vec<Cell> {
        let r = cfg.refine_radius_cells.min(MAX_REFINE_RADIUS_CELLS) as i32;
        let mut pts = points.to_vec();
        if r == 0 || pts.len() < 3 {
            return pts;
        }
        let ok = |a: Cell, b: Cell| {
            line_of_sight(map, a, b, corner)
                && (cfg.min_clearance_cells <= 0.0 || segment_keeps_clearance(map, a, b, cfg.min_clearance_cells))
        };
        let dist = |a: Cell, b: Cell| ((a.x - b.x) as f64).hypot((a.y - b.y) as f64);
        for _ in 0..10_000 {
            let mut changed = false;
            let mut i = 1;
            while i + 1 < pts.len() {
                let (prev, here, next) = (pts[i - 1], pts[i], pts[i + 1]);
                let old_cost = if cfg.keep_outer_cost {
                    segment_cost(map, prev, here) + segment_cost(map, here, next)
                } else {
                    0.0
                };
                let affordable = |a: Cell, b: Cell, c: Option<Cell>| {
                    !cfg.keep_outer_cost
                        || match c {
                            None => segment_cost(map, a, b),
                            Some(c) => segment_cost(map, a, c) + segment_cost(map, c, b),
                        } <= old_cost + COST_TOL
                };
                if ok(prev, next) && affordable(prev, next, None) {
                    pts.remove(i);
                    changed = true;
                    continue;
                }
                let mut best = (dist(prev, here) + dist(here, next), here);
                for dy in -r..=r {
                    for dx in -r..=r {
                        let c = here.offset(dx, dy);
                        let len = dist(prev, c) + dist(c, next);
                        if len >= best.0 - 1e-9 || map.is_blocked(c) || !ok(prev, c) || !ok(c, next) {
                            continue;
                        }
                        if !affordable(prev, next, Some(c)) {
                            continue;
                        }
                        best = (len, c);
                    }
                }
                if best.1 != here {
                    pts[i] = best.1;
                    changed = true;
                }
                i += 1;
            }
            if !changed {
                break;
            }
        }
        pts
    }

    #[test]
    fn surely_no_shorter_never_contradicts_hypot() {
        let mut rng = Rng(0x5a5a_1234);
        let mut decided = 0;
        for _ in 0..200_000 {
            let cell = |rng: &mut Rng| Cell::new(rng.below(3000) as i32 - 1500, rng.below(3000) as i32 - 1500);
            let (a, c, b) = (cell(&mut rng), cell(&mut rng), cell(&mut rng));
            let h = |p: Cell, q: Cell| ((p.x - q.x) as f64).hypot((p.y - q.y) as f64);
            let len = h(a, c) + h(c, b);
            // Limits right at the length (the hard case) and around it.
            let limit = len * (1.0 + [0.0, 1e-15, -1e-15, 1e-9, -1e-9][rng.below(5) as usize]);
            if surely_no_shorter(a, c, b, limit) {
                assert!(len >= limit, "{a:?} {c:?} {b:?}: {len} < {limit}");
                decided += 1;
            }
        }
        assert!(decided > 10_000);
    }

    #[test]
    fn refine_equals_the_reference_on_random_maps() {
        let mut rng = Rng(0xface_b00c);
        let mut moved = 0;
        for round in 0..150 {
            let Some((map, path, corner, cfg)) = random_case(&mut rng, 6, 45) else { continue };
            let cfg = PruneConfig { refine_radius_cells: rng.below(7) as u32, ..cfg };
            // From the paper's kept points, and from the whole grid path (every vertex movable).
            let kept: Vec<Cell> = los::prune(&map, &path, corner, &cfg).into_iter().map(|i| path[i]).collect();
            for input in [kept, path.clone()] {
                let want = refine_reference(&map, &input, corner, &cfg);
                assert_eq!(refine(&map, &input, corner, &cfg), want, "round {round}");
                moved += usize::from(want.len() > 2 && want != input);
            }
        }
        assert!(moved > 20, "only {moved} inputs changed: the comparison tested little");
    }
}
