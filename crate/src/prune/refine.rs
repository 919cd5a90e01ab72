//! Refinement of the kept points: string pulling on the lattice of cell centres.
//!
//! The paper's rule ([`super::los::prune`]) can only keep cells of the grid path, and a grid path
//! often passes a few cells away from the corner the shortest path bends around; here every
//! interior vertex may slide to a nearby free cell centre when that shortens the path.

use super::los::{COST_TOL, line_of_sight, segment_cost};
use super::speculate;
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
    refine_split(map, points, corner, cfg, PARALLEL_MIN_VERTICES)
}

/// [`refine`], whose first pass splits paths from `parallel_min` interior vertices.
fn refine_split(
    map: &CostMap,
    points: &[Cell],
    corner: CornerRule,
    cfg: &PruneConfig,
    parallel_min: usize,
) -> Vec<Cell> {
    let r = cfg.refine_radius_cells.min(MAX_REFINE_RADIUS_CELLS) as i32;
    let mut pts = points.to_vec();
    if r == 0 || pts.len() < 3 {
        return pts;
    }
    let mover = Mover { map, corner, cfg, r };
    // The outcome at a vertex depends only on it and its two neighbours, so a vertex whose
    // three cells are those it last stayed put with stays put again without a look: later
    // passes only look where something moved (the same passes, in the same order, as looking
    // everywhere, at the cost of the moves alone).
    let mut settled: Vec<Option<[Cell; 3]>> = vec![None; pts.len()];
    // Bounded: every accepted move shortens the path by a positive amount on a finite lattice.
    for round in 0..10_000 {
        let (mut out, mut out_settled, changed) =
            if round == 0 { mover.first_pass(&pts, parallel_min) } else { mover.pass(&pts, &settled) };
        out.insert(0, pts[0]);
        out_settled.insert(0, None);
        out.push(pts[pts.len() - 1]);
        out_settled.push(None);
        pts = out;
        settled = out_settled;
        if !changed || pts.len() < 3 {
            break;
        }
    }
    pts
}

/// Interior vertices from which [`Mover::first_pass`] walks its second half on another thread
/// (about 3 µs a vertex on a maze: a few milliseconds).
const PARALLEL_MIN_VERTICES: usize = 2048;

/// The local move of [`refine`] at one vertex, and passes of it over the path.
struct Mover<'a> {
    map: &'a CostMap,
    corner: CornerRule,
    cfg: &'a PruneConfig,
    r: i32,
}

impl Mover<'_> {
    fn ok(&self, a: Cell, b: Cell) -> bool {
        line_of_sight(self.map, a, b, self.corner)
            && (self.cfg.min_clearance_cells <= 0.0
                || segment_keeps_clearance(self.map, a, b, self.cfg.min_clearance_cells))
    }

    /// What becomes of `here` between `prev` (already decided in this pass) and `next` (not
    /// yet): `None` when it is dropped (its neighbours see each other), else where it goes
    /// (`here` itself when nothing shorter is allowed).
    // Not inlined: its two callers (the first pass and the later ones) share one copy, which
    // keeps the page's module small; a call per vertex costs nothing next to its body.
    #[inline(never)]
    fn decide(&self, prev: Cell, here: Cell, next: Cell) -> Option<Cell> {
        let (map, cfg) = (self.map, self.cfg);
        let dist = |a: Cell, b: Cell| ((a.x - b.x) as f64).hypot((a.y - b.y) as f64);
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
        if self.ok(prev, next) && affordable(prev, next, None) {
            return None;
        }
        let r = self.r;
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
                if len >= best.0 - 1e-9 || map.is_blocked(c) || !self.ok(prev, c) || !self.ok(c, next) {
                    continue;
                }
                if !affordable(prev, next, Some(c)) {
                    continue;
                }
                best = (len, c);
            }
        }
        Some(best.1)
    }

    /// One pass over the interior vertices, front to back: the kept vertices (ends left out),
    /// whether each stayed put with its three cells, and whether anything changed. Each vertex sees its predecessor as
    /// already moved in this pass and its successor as not yet, as when moving them in place;
    /// writing into a new list makes a removal cost nothing.
    #[allow(clippy::type_complexity)] // the pass's three outputs, named in the doc
    fn pass(&self, pts: &[Cell], settled: &[Option<[Cell; 3]>]) -> (Vec<Cell>, Vec<Option<[Cell; 3]>>, bool) {
        let n = pts.len();
        let mut out = Vec::with_capacity(n);
        let mut out_settled = Vec::with_capacity(n);
        let mut changed = false;
        let mut prev = pts[0];
        for j in 1..n - 1 {
            let (here, next) = (pts[j], pts[j + 1]);
            if settled[j] == Some([prev, here, next]) {
                out.push(here);
                out_settled.push(settled[j]);
                prev = here;
                continue;
            }
            match self.decide(prev, here, next) {
                None => changed = true,
                Some(to) if to != here => {
                    changed = true;
                    out.push(to);
                    out_settled.push(None);
                    prev = to;
                }
                Some(_) => {
                    out.push(here);
                    out_settled.push(Some([prev, here, next]));
                    prev = here;
                }
            }
        }
        (out, out_settled, changed)
    }

    /// The first pass, the same as [`Mover::pass`] with nothing settled; on a long path in two
    /// halves side by side ([`speculate::walk`]: the second half starts as if
    /// the vertex before it stayed put, which most do).
    #[allow(clippy::type_complexity)] // as `pass`
    fn first_pass(&self, pts: &[Cell], parallel_min: usize) -> (Vec<Cell>, Vec<Option<[Cell; 3]>>, bool) {
        let n = pts.len();
        // Item t is interior vertex t + 1; the state is the vertex kept last.
        let walked = speculate::walk(
            n - 2,
            pts[0],
            parallel_min,
            |mid| pts[mid],
            |prev, t| {
                let (here, next) = (pts[t + 1], pts[t + 2]);
                match self.decide(prev, here, next) {
                    None => (None, prev),
                    Some(to) if to != here => (Some((to, None)), to),
                    Some(_) => (Some((here, Some([prev, here, next]))), here),
                }
            },
        );
        let changed = walked.len() < n - 2 || walked.iter().any(|(_, s)| s.is_none());
        let (out, out_settled) = walked.into_iter().unzip();
        (out, out_settled, changed)
    }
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
    fn paths_refined_with_a_speculative_second_half_equal_the_reference() {
        // Long paths whose first pass looks at its second half on another thread, split at
        // different lengths: from the paper's kept points (most vertices stay put, so the guess
        // often holds) and from the whole grid path (they move, so it often does not).
        use crate::prune::test_maps::serpentine_map;
        use crate::search::{SearchConfig, find_path};
        let mut rng = Rng(0xbead_5eed);
        let mut long = 0;
        for round in 0..8 {
            let (w, h) = (160u32, 160u32);
            let map = serpentine_map(&mut rng, w, h);
            let (Some(a), Some(b)) = (map.nearest_free(Cell::new(0, 0)), map.nearest_free(Cell::new(0, h as i32 - 1)))
            else {
                continue;
            };
            let Ok(found) = find_path(&map, a, b, &SearchConfig::default()) else { continue };
            let path = found.path.cells;
            let cfg = PruneConfig { keep_outer_cost: round % 2 == 0, ..PruneConfig::default() };
            let corner = CornerRule::NoCutting;
            let kept: Vec<Cell> = los::prune(&map, &path, corner, &cfg).into_iter().map(|i| path[i]).collect();
            for input in [kept, path.clone()] {
                let want = refine_reference(&map, &input, corner, &cfg);
                for parallel_min in [2, 50, input.len() / 3] {
                    assert_eq!(refine_split(&map, &input, corner, &cfg, parallel_min), want, "round {round}");
                }
                long += 1;
            }
        }
        assert!(long >= 6, "only {long} inputs were refined");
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
