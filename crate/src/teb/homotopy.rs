//! Homotopy-class planning: several bands in distinct topologies, the cheapest followed.
//!
//! The paper's §2.5 splits the global path into local paths, optimises them with TEB and
//! "selects the optimal local path based on the TEB cost". As in Rösmann et al. (2017,
//! "Integrated online trajectory planning and optimization in distinctive topologies") and
//! teb_local_planner's `HomotopyClassPlanner`, the candidates of one control cycle are:
//! 1. the bands kept from the last cycle (each warm-started in its own class);
//! 2. a band along the global path (the "initial plan");
//! 3. bands along the start-to-goal routes of a keypoint graph: two keypoints beside every
//!    obstacle ahead (left and right of it, across the start→goal direction), edges between
//!    keypoints that point forward and keep the robot clear of the obstacles, every simple route
//!    found by depth-first search (teb_local_planner's left/right keypoint graph, its
//!    `simple_exploration`; its default samples random roadmap points instead, which needs a random
//!    source this crate's core does not use).
//!
//! Two routes with the same ends are in the same class when they wind around every obstacle by
//! the same angle. The winding angle of a route about an obstacle's anchor point (the sum of the
//! angle increments of the vector from the anchor to the route) differs between two routes by
//! 2π times the number of times the loop they form encircles the anchor, so comparing the angles
//! per obstacle (equal within π) is the exact homotopy test for point obstacles; it plays the
//! role of the H-signature (Bhattacharya et al. 2012), which sums these per-obstacle terms with
//! complex weights and can, rarely, make two classes collide.
//!
//! Each class's band is optimised by [`super::optimize`] with its own route as the path term's
//! guide, so it stays in its class. The selection cost is the band's objective with the obstacle
//! terms multiplied by `selection_obst_cost_scale` and the via-points by
//! `selection_viapoint_cost_scale`; the followed class's cost is multiplied by
//! `selection_cost_hysteresis` and the global path's class by `selection_prefer_initial_plan`
//! before the cheapest is taken (teb_local_planner's `selectBestTeb`). Bands that take more than
//! `max_ratio_detours_duration_best_duration` times the fastest one are dropped as detours.

use super::band::Band;
use super::config::{TebConfig, TebError};
use super::obstacles::MovingDisc;
use super::optimizer::{
    OuterProgress, Record, TebInput, TebResult, TebWorkspace, band_costs, finish, initial_band, optimize,
    run_outer_iterations,
};
use super::problem::TermCosts;
use super::terms::wrap;
use crate::distance::ClearanceField;
use crate::geom::{Cell, Point, Pose, Vec2};
use crate::grid::{GridFrame, OccupancyGrid};
use serde::{Deserialize, Serialize};

/// One obstacle as the class test and the keypoint graph see it.
///
/// # Units
/// Metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Blob {
    /// A point inside the obstacle: routes are told apart by how they wind around it.
    pub anchor: Point,
    /// Points of the obstacle (cell centres, or a disc's centre), m.
    pub points: Vec<Point>,
    /// Radius around each point that the obstacle covers (half a cell's diagonal, or a disc's
    /// radius), m.
    pub pad_m: f64,
}

impl Blob {
    /// A disc obstacle.
    pub fn disc(center: Point, radius_m: f64) -> Self {
        Blob { anchor: center, points: vec![center], pad_m: radius_m.max(0.0) }
    }

    /// How far the obstacle reaches from its anchor along the unit vector `n`, m.
    fn reach(&self, n: Vec2) -> f64 {
        self.points.iter().map(|&p| (p - self.anchor).dot(n)).fold(0.0, f64::max) + self.pad_m
    }
}

/// The obstacles of a grid in the box `[lo, hi]` as blobs: each 8-connected component of blocked
/// cells (clipped to the box) is one blob, anchored at its cell nearest its centroid. At most
/// `max_blobs` are returned, those nearest to `near` first.
pub fn blobs_from_grid(
    grid: &OccupancyGrid,
    frame: &GridFrame,
    lo: Point,
    hi: Point,
    near: Point,
    max_blobs: usize,
) -> Vec<Blob> {
    let (a, b) = (frame.cell_of(Point::new(lo.x, hi.y)), frame.cell_of(Point::new(hi.x, lo.y)));
    let x0 = a.x.min(b.x).max(0);
    let y0 = a.y.min(b.y).max(0);
    let x1 = a.x.max(b.x).min(grid.width() as i32 - 1);
    let y1 = a.y.max(b.y).min(grid.height() as i32 - 1);
    if x1 < x0 || y1 < y0 {
        return Vec::new();
    }
    let (w, h) = ((x1 - x0 + 1) as usize, (y1 - y0 + 1) as usize);
    let mut seen = vec![false; w * h];
    let local = |c: Cell| (c.y - y0) as usize * w + (c.x - x0) as usize;
    let mut blobs: Vec<(f64, Blob)> = Vec::new();
    let mut stack = Vec::new();
    for y in y0..=y1 {
        for x in x0..=x1 {
            let c = Cell::new(x, y);
            if seen[local(c)] || !grid.is_blocked(c) {
                continue;
            }
            seen[local(c)] = true;
            stack.push(c);
            let mut cells = Vec::new();
            while let Some(c) = stack.pop() {
                cells.push(c);
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let q = Cell::new(c.x + dx, c.y + dy);
                        if q.x < x0 || q.x > x1 || q.y < y0 || q.y > y1 {
                            continue;
                        }
                        if !seen[local(q)] && grid.is_blocked(q) {
                            seen[local(q)] = true;
                            stack.push(q);
                        }
                    }
                }
            }
            let points: Vec<Point> = cells.iter().map(|&c| frame.cell_center(c)).collect();
            let inv = 1.0 / points.len() as f64;
            let centroid = Point::new(
                points.iter().map(|p| p.x).sum::<f64>() * inv,
                points.iter().map(|p| p.y).sum::<f64>() * inv,
            );
            let anchor = points
                .iter()
                .copied()
                .min_by(|p, q| p.distance(centroid).total_cmp(&q.distance(centroid)))
                .unwrap_or(centroid);
            let dist = points.iter().map(|p| p.distance(near)).fold(f64::INFINITY, f64::min);
            blobs.push((dist, Blob { anchor, points, pad_m: std::f64::consts::FRAC_1_SQRT_2 * frame.resolution_m }));
        }
    }
    blobs.sort_by(|a, b| a.0.total_cmp(&b.0));
    blobs.truncate(max_blobs);
    blobs.into_iter().map(|(_, b)| b).collect()
}

/// Winding angle of the polyline `route` about `anchor`: the sum of the signed angle increments
/// of the vector from the anchor to the route, rad.
pub fn winding_angle(route: &[Point], anchor: Point) -> f64 {
    let mut total = 0.0;
    for w in route.windows(2) {
        let (a, b) = (w[0] - anchor, w[1] - anchor);
        if a.length_squared() == 0.0 || b.length_squared() == 0.0 {
            continue;
        }
        total += wrap(b.y.atan2(b.x) - a.y.atan2(a.x));
    }
    total
}

/// The class signature of `route`: its winding angle about every blob's anchor.
pub fn signature(route: &[Point], blobs: &[Blob]) -> Vec<f64> {
    blobs.iter().map(|b| winding_angle(route, b.anchor)).collect()
}

/// True when two signatures (of routes with the same ends, over the same blobs) are one class:
/// every winding angle agrees within π (different classes differ by multiples of 2π).
pub fn same_class(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < std::f64::consts::PI)
}

/// Most depth-first expansions of the keypoint graph per cycle (the number of routes grows
/// exponentially with the obstacles; the classes wanted are found long before).
pub const MAX_GRAPH_EXPANSIONS: usize = 4096;

/// Start-to-goal routes through the left/right keypoint graph of `blobs` (see the module doc),
/// one per homotopy class not among `known` (signatures over `blobs`): keypoints `margin_m`
/// beyond each blob ahead of `start` on either side, level with its anchor and with its far end
/// along start→goal; an edge joins two nodes when it points
/// forward (cosine with start→goal above `heading_threshold`) and every point on it keeps
/// `fit_m` from the obstacles of `field`. Routes come in depth-first order with their
/// signatures, at most `max_routes`.
#[allow(clippy::too_many_arguments)]
pub fn keypoint_routes(
    start: Point,
    goal: Point,
    blobs: &[Blob],
    field: &dyn ClearanceField,
    margin_m: f64,
    fit_m: f64,
    heading_threshold: f64,
    known: &[Vec<f64>],
    max_routes: usize,
) -> Vec<(Vec<Point>, Vec<f64>)> {
    let diff = goal - start;
    let len = diff.length();
    if len < 1e-6 || max_routes == 0 {
        return Vec::new();
    }
    let dir = diff / len;
    let normal = Vec2::new(-dir.y, dir.x);
    let mut nodes = vec![start];
    for b in blobs {
        let to = b.anchor - start;
        if to.length() < 1e-9 || to.dot(dir) / to.length() < 0.1 {
            continue; // behind the start
        }
        // beside the obstacle on either side, level with its anchor and with its far end (so a
        // route can leave a long obstacle towards a goal close behind it)
        let far = b.reach(dir);
        for n in [normal, -normal] {
            let side = b.anchor + n * (b.reach(n) + margin_m);
            for k in [side, side + dir * far] {
                if field.clearance_m(k) >= fit_m {
                    nodes.push(k);
                }
            }
        }
    }
    nodes.push(goal);
    let m = nodes.len();
    let clear = |a: Point, b: Point| {
        let steps = (a.distance(b) / 0.05).ceil().max(1.0) as usize;
        (0..=steps).all(|s| field.clearance_m(a.lerp(b, s as f64 / steps as f64)) >= fit_m)
    };
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); m];
    for i in 0..m - 1 {
        for j in 1..m {
            if i == j {
                continue;
            }
            let d = nodes[j] - nodes[i];
            let l = d.length();
            if l < 1e-9 || d.dot(dir) / l <= heading_threshold {
                continue;
            }
            if clear(nodes[i], nodes[j]) {
                adj[i].push(j);
            }
        }
    }
    // goal edges first, so the direct route comes before the detours
    for a in &mut adj {
        a.sort_by_key(|&j| if j == m - 1 { 0 } else { 1 });
    }
    let mut routes: Vec<(Vec<Point>, Vec<f64>)> = Vec::new();
    let mut visited = vec![0usize];
    let mut on = vec![false; m];
    on[0] = true;
    let mut budget = MAX_GRAPH_EXPANSIONS;
    dfs(&adj, &mut visited, &mut on, m - 1, &mut budget, &mut |route: &[usize]| {
        let r: Vec<Point> = route.iter().map(|&k| nodes[k]).collect();
        let sig = signature(&r, blobs);
        let new = !known.iter().chain(routes.iter().map(|(_, s)| s)).any(|s| same_class(s, &sig));
        if new {
            routes.push((r, sig));
        }
        routes.len() < max_routes
    });
    routes
}

/// Depth-first enumeration of simple paths to `goal`; `found` returns false to stop.
fn dfs(
    adj: &[Vec<usize>],
    visited: &mut Vec<usize>,
    on: &mut [bool],
    goal: usize,
    budget: &mut usize,
    found: &mut dyn FnMut(&[usize]) -> bool,
) -> bool {
    let Some(&back) = visited.last() else { return true };
    for &j in &adj[back] {
        if *budget == 0 {
            return false;
        }
        *budget -= 1;
        if on[j] {
            continue;
        }
        visited.push(j);
        let go_on = if j == goal {
            found(visited)
        } else {
            on[j] = true;
            let r = dfs(adj, visited, on, goal, budget, found);
            on[j] = false;
            r
        };
        visited.pop();
        if !go_on {
            return false;
        }
    }
    true
}

/// One candidate of a cycle, for the recording and the page.
///
/// # Units
/// Poses in metres/radians.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// Identifier of the class, stable over the cycles it survives.
    pub class_id: u64,
    /// The optimised band's poses.
    pub poses: Vec<Pose>,
    /// Selection cost (see the module doc) before the hysteresis and initial-plan factors.
    pub cost: f64,
    /// True for the class that is followed.
    pub chosen: bool,
    /// True for the class of the global path.
    pub initial_plan: bool,
}

/// What one cycle of [`HomotopyPlanner::plan`] produced.
#[derive(Clone, Debug, PartialEq)]
pub struct HomotopyOutcome {
    /// The chosen class's full result.
    pub best: TebResult,
    /// Every candidate, the chosen one included.
    pub candidates: Vec<Candidate>,
}

#[derive(Clone, Debug)]
struct Class {
    id: u64,
    band: Option<Band>,
    guide: Vec<Point>,
    initial_plan: bool,
}

/// Keeps the bands of every class between control cycles; one per robot.
#[derive(Clone, Debug)]
pub struct HomotopyPlanner {
    classes: Vec<Class>,
    best: Option<u64>,
    next_id: u64,
    ws: TebWorkspace,
    refine_cost_ratio: f64,
    refine_after_outer: usize,
}

impl Default for HomotopyPlanner {
    fn default() -> Self {
        HomotopyPlanner {
            classes: Vec::new(),
            best: None,
            next_id: 0,
            ws: TebWorkspace::default(),
            refine_cost_ratio: REFINE_COST_RATIO,
            refine_after_outer: REFINE_AFTER_OUTER,
        }
    }
}

/// After every class's first [`REFINE_AFTER_OUTER`] outer iterations, only the classes whose
/// selection cost is within this factor of the cheapest one's (and the class followed so far,
/// and those whose loop already stopped) run the remaining outer iterations; teb_local_planner
/// optimises every class fully. The others keep the band they have, costed with the obstacle
/// weight of the last outer iteration, as their candidate and warm start. Measured on the
/// bench's `four_classes` scene and `maps/box-on-path.json`: see the README.
pub const REFINE_COST_RATIO: f64 = 1.5;

/// Outer iterations every class runs before [`REFINE_COST_RATIO`] is applied.
pub const REFINE_AFTER_OUTER: usize = 3;

/// The selection cost of a result: the objective with the obstacle terms scaled by
/// `selection_obst_cost_scale` and via-points by `selection_viapoint_cost_scale`.
pub fn selection_cost(cfg: &TebConfig, r: &TebResult) -> f64 {
    selection_cost_of(cfg, &r.costs)
}

/// [`selection_cost`] from a band's weighted costs.
fn selection_cost_of(cfg: &TebConfig, c: &TermCosts) -> f64 {
    let obst = c.obstacle + c.inflation + c.dynamic_obstacle + c.dynamic_obstacle_inflation;
    c.total + (cfg.selection_obst_cost_scale - 1.0) * obst + (cfg.selection_viapoint_cost_scale - 1.0) * c.via_point
}

fn route_of(start: Point, path: &[Point], goal: Point) -> Vec<Point> {
    std::iter::once(start).chain(path.iter().copied()).chain([goal]).collect()
}

impl HomotopyPlanner {
    /// Forgets every class (after a new global path or goal).
    pub fn reset(&mut self) {
        self.classes.clear();
        self.best = None;
    }

    /// Runs every class's optimisation with `variant` (the bench's baseline only).
    #[doc(hidden)]
    pub fn set_loop_variant(&mut self, variant: super::optimizer::LoopVariant) {
        self.ws.variant = variant;
    }

    /// Sets [`REFINE_COST_RATIO`] and [`REFINE_AFTER_OUTER`] for this planner (a ratio of ∞
    /// refines every class, as teb_local_planner: the bench's baseline).
    #[doc(hidden)]
    pub fn set_refinement(&mut self, ratio: f64, after_outer: usize) {
        self.refine_cost_ratio = ratio;
        self.refine_after_outer = after_outer;
    }

    /// Number of classes kept.
    pub fn class_count(&self) -> usize {
        self.classes.len()
    }

    /// One cycle: keep the last classes, add the global path's class and new keypoint routes up
    /// to `max_number_classes`, optimise every band, drop duplicates and detours, and choose.
    /// `blobs` are the obstacles of the local window ([`blobs_from_grid`], [`Blob::disc`]);
    /// `input.moving` obstacles are added as blobs at their current position.
    pub fn plan(&mut self, cfg: &TebConfig, input: &TebInput<'_>, blobs: &[Blob]) -> Result<HomotopyOutcome, TebError> {
        cfg.validate()?;
        let mut all: Vec<Blob> = blobs.to_vec();
        all.extend(input.moving.iter().map(|m: &MovingDisc| Blob::disc(m.center, m.radius_m)));
        let (start, goal) = (input.start, input.goal);
        let max = cfg.max_number_classes;

        // 1. last cycle's classes, followed one first, pruned to the new ends; duplicates dropped
        let mut old = std::mem::take(&mut self.classes);
        old.sort_by_key(|c| if Some(c.id) == self.best { 0 } else { 1 });
        let mut kept: Vec<(Class, Vec<f64>)> = Vec::new();
        for mut c in old {
            c.initial_plan = false;
            let Some(band) = c.band.as_mut() else { continue };
            band.update_and_prune(start, goal, cfg);
            let sig = signature(&band.poses.iter().map(|p| p.pos).collect::<Vec<_>>(), &all);
            if kept.iter().any(|(_, s)| same_class(s, &sig)) || kept.len() >= max {
                continue;
            }
            kept.push((c, sig));
        }
        // 2. the global path's class
        let plan_route = route_of(start.pos, input.path, goal.pos);
        let plan_sig = signature(&plan_route, &all);
        match kept.iter_mut().find(|(_, s)| same_class(s, &plan_sig)) {
            Some((c, _)) => {
                c.initial_plan = true;
                c.guide = input.path.to_vec();
            }
            None => {
                if kept.len() >= max {
                    kept.pop();
                }
                let id = self.fresh_id();
                kept.push((Class { id, band: None, guide: input.path.to_vec(), initial_plan: true }, plan_sig));
            }
        }
        // 3. new classes from the keypoint graph
        if kept.len() < max && max > 1 {
            let fit = cfg.footprint_model.bounding_radius_m() + 0.5 * cfg.min_obstacle_dist;
            let margin = cfg.footprint_model.bounding_radius_m() + cfg.min_obstacle_dist;
            let known: Vec<Vec<f64>> = kept.iter().map(|(_, s)| s.clone()).collect();
            let routes = keypoint_routes(
                start.pos,
                goal.pos,
                &all,
                input.field,
                margin,
                fit,
                cfg.obstacle_heading_threshold,
                &known,
                max - kept.len(),
            );
            for (r, sig) in routes {
                let id = self.fresh_id();
                let guide = r[1..r.len() - 1].to_vec();
                kept.push((Class { id, band: None, guide, initial_plan: false }, sig));
            }
        }
        // 4. optimise every class in its own topology: first every class's first
        //    `refine_after_outer` outer iterations, then the remaining ones for the classes that
        //    can still be chosen (see `REFINE_COST_RATIO`); drop those that collapsed into another
        let mut runs = Vec::with_capacity(kept.len());
        for (mut c, _) in kept {
            let guide_input = TebInput { path: &c.guide, ..*input };
            // a fresh band along the guide (start → guide → goal), or last cycle's pruned
            let mut band = initial_band(cfg, &guide_input, c.band.take());
            let mut progress = OuterProgress::new(cfg);
            let stage = self.refine_after_outer;
            run_outer_iterations(cfg, &guide_input, &mut band, None, &mut self.ws, &mut progress, stage)?;
            let w = progress.stats.final_weight_obstacle;
            let costs = band_costs(cfg, &guide_input, &band, w, &mut self.ws);
            runs.push((c, band, progress, selection_cost_of(cfg, &costs)));
        }
        let cheapest = runs.iter().map(|r| r.3).fold(f64::INFINITY, f64::min);
        let mut results: Vec<(Class, TebResult, Vec<f64>)> = Vec::new();
        for (mut c, mut band, mut progress, stage_cost) in runs {
            let guide_input = TebInput { path: &c.guide, ..*input };
            // a class whose loop already stopped is finished as it would be by a full run
            let refine = progress.done() || Some(c.id) == self.best || stage_cost <= self.refine_cost_ratio * cheapest;
            let cost_weight = if refine {
                let all_outer = cfg.no_outer_iterations;
                run_outer_iterations(cfg, &guide_input, &mut band, None, &mut self.ws, &mut progress, all_outer)?;
                progress.stats.final_weight_obstacle
            } else {
                // costed with the weight its last outer iteration would have had, so that its
                // lower weight does not make it look cheaper than the refined classes
                let left = cfg.no_outer_iterations.saturating_sub(1).min(i32::MAX as usize) as i32;
                cfg.weight_obstacle * cfg.weight_adapt_factor.powi(left)
            };
            let r = finish(cfg, &guide_input, band, progress.stats, Vec::new(), cost_weight, &mut self.ws);
            let sig = signature(&r.band.poses.iter().map(|p| p.pos).collect::<Vec<_>>(), &all);
            if results.iter().any(|(_, _, s)| same_class(s, &sig)) {
                continue;
            }
            c.band = Some(r.band.clone());
            results.push((c, r, sig));
        }
        // 5. detours
        let fastest = results.iter().map(|(_, r, _)| r.band.total_time_s()).fold(f64::INFINITY, f64::min);
        if results.len() > 1 {
            let limit = cfg.max_ratio_detours_duration_best_duration * fastest;
            results.retain(|(_, r, _)| r.band.total_time_s() <= limit);
        }
        // 6. choose
        let costs: Vec<f64> = results.iter().map(|(_, r, _)| selection_cost(cfg, r)).collect();
        let mut chosen = 0;
        let mut best_cost = f64::INFINITY;
        for (k, ((c, _, _), &cost)) in results.iter().zip(&costs).enumerate() {
            let mut v = cost;
            if Some(c.id) == self.best {
                v *= cfg.selection_cost_hysteresis;
            }
            if c.initial_plan {
                v *= cfg.selection_prefer_initial_plan;
            }
            if v < best_cost || k == 0 {
                best_cost = v;
                chosen = k;
            }
        }
        let candidates = results
            .iter()
            .zip(&costs)
            .enumerate()
            .map(|(k, ((c, r, _), &cost))| Candidate {
                class_id: c.id,
                poses: r.band.poses.clone(),
                cost,
                chosen: k == chosen,
                initial_plan: c.initial_plan,
            })
            .collect();
        let mut best = None;
        for (k, (c, r, _)) in results.into_iter().enumerate() {
            if k == chosen {
                self.best = Some(c.id);
                best = Some(r);
            }
            self.classes.push(c);
        }
        let best = match best {
            Some(b) => b,
            // unreachable in practice (the global path's class is always optimised), but never panic
            None => optimize(cfg, input, None, Record::None, &mut self.ws)?,
        };
        Ok(HomotopyOutcome { best, candidates })
    }

    fn fresh_id(&mut self) -> u64 {
        self.next_id += 1;
        self.next_id
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::teb::ObstacleSet;

    #[test]
    fn outer_iterations_in_stages_equal_one_run() {
        use crate::teb::bench;
        use crate::teb::optimizer::optimize_band;
        for s in [bench::scenarios().remove(3), bench::four_classes()] {
            let input = bench::input(&s);
            let fresh = Band::from_path(s.start, s.goal, &s.path, &s.config);
            let (mut whole, mut staged) = (fresh.clone(), fresh);
            let mut ws = TebWorkspace::default();
            let stats = optimize_band(&s.config, &input, &mut whole, None, &mut ws).unwrap();
            let mut progress = OuterProgress::new(&s.config);
            for until in [1, 1, 3, 4, 9] {
                run_outer_iterations(&s.config, &input, &mut staged, None, &mut ws, &mut progress, until).unwrap();
            }
            assert_eq!(staged, whole, "{}", s.name);
            assert_eq!(progress.stats, stats, "{}", s.name);
        }
    }

    #[test]
    fn refining_only_the_promising_classes_chooses_as_refining_all() {
        // the bench's four-class scene over cycles with the start moving along the chosen band:
        // the same class with the same cost in every cycle
        use crate::teb::bench;
        let s0 = bench::four_classes();
        let blobs: Vec<Blob> = s0.obstacles.discs.iter().map(|d| Blob::disc(d.center, d.radius_m)).collect();
        let run = |ratio: f64| {
            let mut s = s0.clone();
            let mut hp = HomotopyPlanner::default();
            hp.set_refinement(ratio, REFINE_AFTER_OUTER);
            let mut chosen = Vec::new();
            let mut others: Vec<f64> = Vec::new();
            for _ in 0..10 {
                let out = hp.plan(&s.config, &bench::input(&s), &blobs).unwrap();
                let c = out.candidates.iter().find(|c| c.chosen).unwrap();
                chosen.push((c.class_id, c.cost));
                others.extend(out.candidates.iter().filter(|o| !o.chosen).map(|o| o.cost / c.cost));
                s.start = out.best.band.poses[3];
            }
            (chosen, others)
        };
        let (all, all_others) = run(f64::INFINITY);
        let (some, _) = run(REFINE_COST_RATIO);
        assert_eq!(some, all);
        // not a trivial scene: the choice changes between classes, and some candidates are
        // dearer than the ratio (those a staged run leaves unrefined)
        assert!(all.iter().any(|c| c.0 != all[0].0), "{all:?}");
        assert!(all_others.iter().any(|r| *r > REFINE_COST_RATIO), "{all_others:?}");
    }

    #[test]
    fn winding_tells_sides_apart() {
        let o = Point::new(1.0, 0.0);
        let above = [Point::new(0.0, 0.0), Point::new(1.0, 1.0), Point::new(2.0, 0.0)];
        let below = [Point::new(0.0, 0.0), Point::new(1.0, -1.0), Point::new(2.0, 0.0)];
        let (a, b) = (winding_angle(&above, o), winding_angle(&below, o));
        assert!((a + std::f64::consts::PI).abs() < 1e-9, "{a}"); // clockwise past it
        assert!((b - std::f64::consts::PI).abs() < 1e-9, "{b}");
        assert!(!same_class(&[a], &[b]));
        let above2 = [Point::new(0.0, 0.0), Point::new(0.5, 2.0), Point::new(1.5, 0.5), Point::new(2.0, 0.0)];
        assert!(same_class(&[a], &[winding_angle(&above2, o)]));
    }

    #[test]
    fn one_disc_gives_two_routes_in_two_classes() {
        let field = ObstacleSet {
            discs: vec![crate::teb::Disc { center: Point::new(2.0, 0.0), radius_m: 0.3 }],
            rects: vec![],
        };
        let blobs = [Blob::disc(Point::new(2.0, 0.0), 0.3)];
        let routes =
            keypoint_routes(Point::new(0.0, 0.0), Point::new(4.0, 0.0), &blobs, &field, 0.3, 0.1, 0.45, &[], 10);
        // the direct edge crosses the disc; one route passes left, one right
        assert_eq!(routes.len(), 2, "{routes:?}");
        assert!(!same_class(&routes[0].1, &routes[1].1));
        assert_eq!(routes[0].1, signature(&routes[0].0, &blobs));
        // a class already known is not offered again
        let again = keypoint_routes(
            Point::new(0.0, 0.0),
            Point::new(4.0, 0.0),
            &blobs,
            &field,
            0.3,
            0.1,
            0.45,
            &[routes[0].1.clone()],
            10,
        );
        assert_eq!(again.len(), 1);
        assert!(same_class(&again[0].1, &routes[1].1));
        for (r, _) in &routes {
            for w in r.windows(2) {
                for k in 0..=20 {
                    assert!(field.clearance_m(w[0].lerp(w[1], k as f64 / 20.0)) >= 0.1 - 1e-9);
                }
            }
        }
    }

    #[test]
    fn grid_components_become_blobs() {
        let g = OccupancyGrid::from_picture(
            "
            ..........
            .##.......
            .##....#..
            .......#..
            ..........
        ",
        )
        .unwrap();
        let f = GridFrame::new(1.0, g.height());
        let blobs = blobs_from_grid(&g, &f, Point::new(0.0, 0.0), Point::new(10.0, 5.0), Point::new(0.0, 5.0), 8);
        assert_eq!(blobs.len(), 2);
        assert_eq!(blobs[0].points.len(), 4);
        assert_eq!(blobs[1].points.len(), 2);
        // every anchor is the centre of one of its own cells
        for b in &blobs {
            assert!(b.points.contains(&b.anchor));
        }
    }
}
