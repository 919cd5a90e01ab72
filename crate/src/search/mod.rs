//! Grid search on a [`CostMap`]: Dijkstra, A* with f = g + h + k (the paper's Eq. 1–4, section
//! 2.3) and Jump Point Search, with optional recorded traces and reusable scratch.
//!
//! # Cost model
//! A move from cell n to a neighbour m costs its length — 1 for a straight move, √2 for a diagonal
//! one — plus k(m), the outer-zone cost of the cell *entered* ([`CostMap::k`], ≥ 0). The path cost
//! is the sum over its moves, so the start's own k never counts and the goal's does. Obstacles,
//! the inner risk zone and everything off the map are never entered. Because every move costs at
//! least its length, every heuristic admissible on the empty uniform grid stays admissible here
//! and Dijkstra and A* return the same, optimal cost (see [`heuristic`] for which pairs are).
//!
//! # Algorithms
//! - [`Algorithm::Dijkstra`]: the A* engine with h = 0 (the configured heuristic is ignored).
//! - [`Algorithm::AStar`]: best-first on f = g + h, ties towards the deeper node.
//! - [`Algorithm::Jps`]: risk-aware Jump Point Search, A*'s optimal cost on the risk map: jumps
//!   run through regions of equal k and stop where a change of k makes a turn worth having (see
//!   [`jps`] for the rule and its checks). On a [`SearchMap`] it reads precomputed jumps that
//!   also skip cells whose extra successors lead nowhere (`jump_table`), the same cost with far
//!   fewer jump points. With 4-connectivity JPS does not apply and it runs A* on the risk map.
//! - [`Algorithm::JpsUniform`]: Jump Point Search on the *uniform view* (k ignored, obstacles and
//!   inner zone blocked). It is optimal on that view only; on a map with outer-zone costs it
//!   returns a shortest collision-free path, not the cheapest one. With 4-connectivity it runs A*
//!   on the same uniform view.
//! - [`Algorithm::Bfs`]: breadth-first, the fewest moves; costs ignored ([`bfs`]).
//! - [`Algorithm::Greedy`]: greedy best-first on h alone; a path, no bound on its cost.
//! - [`Algorithm::WeightedAStar`]: f = g + w·h ([`SearchConfig::weight`]); cost ≤ w × optimal.
//! - [`Algorithm::BidirectionalAStar`]: A* from both ends; optimal ([`bidir`]).
//! - [`Algorithm::ThetaStar`]: any-angle paths that bend only at corners ([`theta`] says what
//!   its cost counts); its [`GridPath::cells`] walk the segments, its waypoints are the vertices.
//!
//! All of them share [`SearchCtx`]: per-cell cost words and parents (12 bytes per cell, reset
//! through the list of cells the last query reached, 4 bytes each) and a radix-heap open list
//! (16 bytes per entry, about one per reached cell), reused across queries with no clearing,
//! plus the prepared view of the map (2.5 bytes per cell: a zone copy to detect changes, one
//! byte of free neighbours, four bit layouts). A 1024×1024 map stays under 40 bytes
//! per cell (tested); bidirectional A* adds a second set of costs and parents and a second open
//! list (under 60 bytes per cell in all, tested). [`SearchMap`] + [`find_path_in`] skip the per-call change check.
//!
//! ```
//! use amrplan::{geom::Cell, grid::OccupancyGrid, risk::CostMap, search::{find_path, SearchConfig}};
//! let grid = OccupancyGrid::from_picture("
//!     ....
//!     .##.
//!     ....
//! ").unwrap();
//! let found = find_path(&CostMap::uniform(&grid), Cell::new(0, 1), Cell::new(3, 1), &SearchConfig::default()).unwrap();
//! // No corner cutting: the path goes round the wall, never diagonally past its ends.
//! assert!((found.path.cost - 5.0).abs() < 1e-9);
//! assert_eq!(found.path.cells.first(), Some(&Cell::new(0, 1)));
//! ```

mod astar;
pub mod best_first;
pub mod bfs;
pub mod bidir;
mod boundary;
mod forced;
pub mod heuristic;
pub mod jps;
mod jump_table;
mod lines;
mod moves;
mod neighbours;
mod risk_jps;
mod state;
mod stats;
pub mod theta;
pub mod trace;
mod view;

pub use heuristic::{Heuristic, octile};
pub use state::SearchCtx;
pub use stats::SearchStats;
pub use trace::{Trace, TraceEvent, TraceKind};
pub use view::SearchMap;

use crate::geom::Cell;
use crate::grid::{Connectivity, Neighbourhood};
use crate::risk::{CostMap, Zone};
use boundary::Boundary;
use serde::{Deserialize, Serialize};
#[cfg(not(feature = "mono-search"))]
use trace::MaybeTrace;
#[cfg(feature = "mono-search")]
use trace::NoTrace;
use trace::Recorder;
use view::GridView;

/// Which search runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Uniform-cost search (h = 0): the baseline of the paper's comparison.
    Dijkstra,
    /// A* with f = g + h + k.
    #[default]
    #[serde(rename = "astar", alias = "a-star")]
    AStar,
    /// Jump Point Search exact on the risk map (jumps stop where k changes): A*'s cost, faster.
    Jps,
    /// Jump Point Search on the uniform view (ignores k): a shortest path avoiding the inner zone.
    JpsUniform,
    /// Breadth-first search: the fewest moves, costs ignored.
    Bfs,
    /// Greedy best-first search on h alone: quick, any path, no cost bound.
    #[serde(rename = "greedy", alias = "greedy-best-first")]
    Greedy,
    /// Weighted A*, f = g + w·h: cost at most w times the optimum.
    #[serde(rename = "weighted-astar", alias = "weighted-a-star")]
    WeightedAStar,
    /// Bidirectional A*: searches from both ends, optimal.
    #[serde(rename = "bidirectional-astar", alias = "bidirectional-a-star")]
    BidirectionalAStar,
    /// Theta*: any-angle segments between corners, as a baseline for pruning.
    ThetaStar,
}

impl Algorithm {
    /// Every algorithm, in the order a menu lists them.
    pub const ALL: [Algorithm; 9] = [
        Algorithm::Dijkstra,
        Algorithm::AStar,
        Algorithm::Jps,
        Algorithm::JpsUniform,
        Algorithm::Bfs,
        Algorithm::Greedy,
        Algorithm::WeightedAStar,
        Algorithm::BidirectionalAStar,
        Algorithm::ThetaStar,
    ];

    /// The serde name (the same in JSON, on the command line and on the page).
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Dijkstra => "dijkstra",
            Algorithm::AStar => "astar",
            Algorithm::Jps => "jps",
            Algorithm::JpsUniform => "jps-uniform",
            Algorithm::Bfs => "bfs",
            Algorithm::Greedy => "greedy",
            Algorithm::WeightedAStar => "weighted-astar",
            Algorithm::BidirectionalAStar => "bidirectional-astar",
            Algorithm::ThetaStar => "theta-star",
        }
    }

    /// A label for people.
    pub fn label(self) -> &'static str {
        match self {
            Algorithm::Dijkstra => "Dijkstra",
            Algorithm::AStar => "A*",
            Algorithm::Jps => "JPS (risk-aware)",
            Algorithm::JpsUniform => "JPS (uniform costs)",
            Algorithm::Bfs => "Breadth-first (fewest moves)",
            Algorithm::Greedy => "Greedy best-first",
            Algorithm::WeightedAStar => "Weighted A*",
            Algorithm::BidirectionalAStar => "Bidirectional A*",
            Algorithm::ThetaStar => "Theta* (any-angle)",
        }
    }

    /// True when the result is always the optimal cost on the risk map.
    pub fn is_optimal(self) -> bool {
        matches!(self, Algorithm::Dijkstra | Algorithm::AStar | Algorithm::Jps | Algorithm::BidirectionalAStar)
    }
}

impl std::str::FromStr for Algorithm {
    type Err = String;

    /// Parses a serde name (`"a-star"` too); the error lists the accepted names.
    fn from_str(s: &str) -> Result<Self, String> {
        if s == "a-star" {
            return Ok(Algorithm::AStar);
        }
        Algorithm::ALL.into_iter().find(|a| a.name() == s).ok_or_else(|| {
            let names: Vec<&str> = Algorithm::ALL.iter().map(|a| a.name()).collect();
            format!("unknown algorithm '{s}'; use one of {}", names.join(", "))
        })
    }
}

/// Settings of the search stage.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SearchConfig {
    /// Which search runs. Default: A*.
    pub algorithm: Algorithm,
    /// The estimate A* and JPS order by; ignored by Dijkstra. Default: octile.
    pub heuristic: Heuristic,
    /// The move rule. Default: 8-connected, no corner cutting (the MovingAI rule).
    pub neighbourhood: Neighbourhood,
    /// Record a [`Trace`] of the search for replay. Default: off.
    pub record_trace: bool,
    /// Weighted A*'s inflation w of the heuristic (f = g + w·h), 1 ≤ w ≤ 100; its path costs at
    /// most w times the optimum. Ignored by the other algorithms. Default: 2.
    pub weight: f64,
}

impl Default for SearchConfig {
    fn default() -> Self {
        Self {
            algorithm: Algorithm::AStar,
            heuristic: Heuristic::Octile,
            neighbourhood: Neighbourhood::MOVINGAI,
            record_trace: false,
            weight: 2.0,
        }
    }
}

/// The largest weight weighted A* accepts.
pub const MAX_WEIGHT: f64 = 100.0;

impl SearchConfig {
    /// The default settings with another algorithm.
    pub fn with_algorithm(algorithm: Algorithm) -> Self {
        Self { algorithm, ..Self::default() }
    }

    /// Checks the settings: the heuristic must be admissible for the neighbourhood (only
    /// Manhattan with 8 neighbours is not, and is rejected) so that the result stays optimal (or
    /// within its bound), and the weight must lie in 1..=[`MAX_WEIGHT`].
    pub fn validate(&self) -> Result<(), SearchError> {
        let uses_h = !matches!(self.algorithm, Algorithm::Dijkstra | Algorithm::Bfs);
        if uses_h && !self.heuristic.is_admissible(self.neighbourhood.connectivity) {
            return Err(SearchError::InadmissibleHeuristic { heuristic: self.heuristic });
        }
        if !(self.weight.is_finite() && (1.0..=MAX_WEIGHT).contains(&self.weight)) {
            return Err(SearchError::Weight { weight: self.weight });
        }
        Ok(())
    }
}

/// Why a search could not return a path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SearchError {
    /// An endpoint is off the map.
    #[error("{what} {cell} is outside the {width}×{height} map; pick a cell with 0 ≤ x < {width} and 0 ≤ y < {height}")]
    OutOfBounds {
        /// "start" or "goal".
        what: &'static str,
        /// The offending cell.
        cell: Cell,
        /// Map width in cells.
        width: u32,
        /// Map height in cells.
        height: u32,
    },
    /// An endpoint is an obstacle cell.
    #[error("{what} {cell} is inside an obstacle; move it to a free cell{}", suggest(*nearest))]
    Blocked {
        /// "start" or "goal".
        what: &'static str,
        /// The offending cell.
        cell: Cell,
        /// The nearest cell a planner may enter, if any.
        nearest: Option<Cell>,
    },
    /// An endpoint is in the inner risk zone, which no planner enters.
    #[error("{what} {cell} is in the inner risk zone, which no planner enters; move it{} or shrink the inner zone", suggest(*nearest))]
    InInnerZone {
        /// "start" or "goal".
        what: &'static str,
        /// The offending cell.
        cell: Cell,
        /// The nearest cell a planner may enter, if any.
        nearest: Option<Cell>,
    },
    /// The search exhausted the region reachable from the start without meeting the goal.
    #[error(
        "the goal {goal} cannot be reached from {start}: {explored} {} explored and none leads to it; check for walls or a too wide inner zone between them",
        if *explored == 1 { "cell was" } else { "cells were" }
    )]
    Unreachable {
        /// Start cell.
        start: Cell,
        /// Goal cell.
        goal: Cell,
        /// Cells (JPS: jump points) expanded before giving up.
        explored: usize,
    },
    /// The weighted-A* weight is not a number in 1..=[`MAX_WEIGHT`].
    #[error("the weighted A* weight {weight} is not allowed; give a number from 1 (plain A*) to 100")]
    Weight {
        /// The rejected weight.
        weight: f64,
    },
    /// The heuristic could overestimate under this neighbourhood, which would break optimality.
    #[error(
        "the {heuristic:?} heuristic overestimates diagonal moves on an 8-connected grid; use octile (or 4-connectivity)"
    )]
    InadmissibleHeuristic {
        /// The rejected heuristic.
        heuristic: Heuristic,
    },
}

fn suggest(nearest: Option<Cell>) -> String {
    nearest.map(|c| format!(" (the nearest free cell is {c})")).unwrap_or_default()
}

/// A path of consecutive cells from start to goal, and its cost.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridPath {
    /// Every cell from start to goal inclusive; consecutive cells are neighbours under the rule.
    pub cells: Vec<Cell>,
    /// Σ (move length + k of the cell entered) over the path, on the cost map searched (for
    /// uniform JPS too, which minimises only the length).
    ///
    /// # Units
    /// Cells.
    pub cost: f64,
}

/// A found path with the statistics of the search that found it.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchOutcome {
    /// The path.
    pub path: GridPath,
    /// JPS: the jump points from start to goal. Dijkstra and A*: the cells where the path turns,
    /// with start and goal.
    pub waypoints: Vec<Cell>,
    /// What the search did.
    pub stats: SearchStats,
    /// The recorded search, when [`SearchConfig::record_trace`] is on.
    pub trace: Option<Trace>,
}

/// The nearest cell a planner may enter (ring by ring, by Chebyshev radius then distance).
fn nearest_free(width: u32, height: u32, zone: &impl Fn(Cell) -> Zone, from: Cell) -> Option<Cell> {
    let on_map = |c: Cell| c.x >= 0 && c.y >= 0 && (c.x as u32) < width && (c.y as u32) < height;
    let max_r = width.max(height) as i32;
    for r in 1..=max_r {
        let mut best: Option<(i64, Cell)> = None;
        for dy in -r..=r {
            // Only the ring itself, in the order of a row-by-row sweep (ties go to the first):
            // the whole row at its top and bottom, the two ends in between. Sweeping the full
            // square every ring made a far answer cost O(r³), tens of ms on a 500-cell map.
            let step = if dy.abs() == r { 1 } else { 2 * r as usize };
            for dx in (-r..=r).step_by(step) {
                let c = from.offset(dx, dy);
                let d2 = (dx as i64).pow(2) + (dy as i64).pow(2);
                if on_map(c) && !zone(c).is_blocked() && best.is_none_or(|(b, _)| d2 < b) {
                    best = Some((d2, c));
                }
            }
        }
        if let Some((_, c)) = best {
            return Some(c);
        }
    }
    None
}

/// Checks that an endpoint is on the map and enterable; `zone` is only called on-map.
fn check_endpoint(
    width: u32,
    height: u32,
    zone: impl Fn(Cell) -> Zone,
    what: &'static str,
    cell: Cell,
) -> Result<(), SearchError> {
    if cell.x < 0 || cell.y < 0 || cell.x as u32 >= width || cell.y as u32 >= height {
        return Err(SearchError::OutOfBounds { what, cell, width, height });
    }
    match zone(cell) {
        Zone::Obstacle => Err(SearchError::Blocked { what, cell, nearest: nearest_free(width, height, &zone, cell) }),
        Zone::Inner => Err(SearchError::InInnerZone { what, cell, nearest: nearest_free(width, height, &zone, cell) }),
        Zone::Free | Zone::Outer => Ok(()),
    }
}

/// Finds the optimal path from `start` to `goal` (see the module docs for the cost model and what
/// JPS optimises). Allocates fresh scratch; use [`find_path_with`] or [`find_path_in`] for many
/// queries.
pub fn find_path(map: &CostMap, start: Cell, goal: Cell, cfg: &SearchConfig) -> Result<SearchOutcome, SearchError> {
    find_path_with(&mut SearchCtx::new(), map, start, goal, cfg)
}

/// [`find_path`] reusing the scratch in `ctx`: no allocation once it has grown to the map. The
/// context keeps the prepared view of the last map and checks on every call, with one pass over
/// the map's zones, that the map is still the same (rebuilding the view if not). For many queries
/// on one map, [`SearchMap`] + [`find_path_in`] skips even that check.
pub fn find_path_with(
    ctx: &mut SearchCtx,
    map: &CostMap,
    start: Cell,
    goal: Cell,
    cfg: &SearchConfig,
) -> Result<SearchOutcome, SearchError> {
    cfg.validate()?;
    let (w, h) = (map.width(), map.height());
    check_endpoint(w, h, |c| map.zone(c), "start", start)?;
    check_endpoint(w, h, |c| map.zone(c), "goal", goal)?;
    let mut view = ctx.view.take().unwrap_or_default();
    view.sync(map);
    if matches!(cfg.algorithm, Algorithm::Jps | Algorithm::JpsUniform | Algorithm::ThetaStar) {
        view.ensure_lines();
    }
    if cfg.algorithm == Algorithm::Jps && cfg.neighbourhood.connectivity == Connectivity::Eight {
        view.ensure_boundary(map.costs(), cfg.neighbourhood.corner);
    }
    // k is read every step (the map may have changed since the view was built).
    let result = search_view(ctx, &view, view.boundary.as_ref(), map.costs(), true, start, goal, cfg);
    ctx.view = Some(view);
    result
}

/// [`find_path_with`] on a map prepared once as a [`SearchMap`] (the fastest form for many
/// queries on one map).
pub fn find_path_in(
    ctx: &mut SearchCtx,
    map: &SearchMap,
    start: Cell,
    goal: Cell,
    cfg: &SearchConfig,
) -> Result<SearchOutcome, SearchError> {
    cfg.validate()?;
    let (w, h) = (map.width(), map.height());
    let zone = |c: Cell| map.zone_at(c.y as usize * w as usize + c.x as usize);
    check_endpoint(w, h, zone, "start", start)?;
    check_endpoint(w, h, zone, "goal", goal)?;
    let jps8 = cfg.algorithm == Algorithm::Jps && cfg.neighbourhood.connectivity == Connectivity::Eight;
    let boundary = (jps8 && map.has_k).then(|| map.boundary(cfg.neighbourhood.corner));
    search_view(ctx, &map.view, boundary, &map.k, map.has_k, start, goal, cfg)
}

#[allow(clippy::too_many_arguments)]
fn search_view(
    ctx: &mut SearchCtx,
    view: &GridView,
    boundary: Option<&Boundary>,
    costs: &[f32],
    has_k: bool,
    start: Cell,
    goal: Cell,
    cfg: &SearchConfig,
) -> Result<SearchOutcome, SearchError> {
    let w = view.w as usize;
    let (s, t) = (start.y as usize * w + start.x as usize, goal.y as usize * w + goal.x as usize);
    let mut stats = SearchStats::default();
    #[cfg(feature = "mono-search")]
    let (found, trace) = if cfg.record_trace {
        let mut trace = Trace::new(w as u32);
        let found = dispatch(ctx, view, boundary, costs, has_k, s, t, cfg, &mut trace, &mut stats);
        (found, Some(trace))
    } else {
        (dispatch(ctx, view, boundary, costs, has_k, s, t, cfg, &mut NoTrace, &mut stats), None)
    };
    // One loop for both: the recorder keeps events only when it holds a trace.
    #[cfg(not(feature = "mono-search"))]
    let (found, trace) = {
        let mut trace = cfg.record_trace.then(|| Trace::new(w as u32));
        let found = dispatch(ctx, view, boundary, costs, has_k, s, t, cfg, &mut MaybeTrace(trace.as_mut()), &mut stats);
        (found, trace)
    };
    if found.is_none() {
        return Err(SearchError::Unreachable { start, goal, explored: stats.expanded });
    }
    // Parents lead from the goal back to the start (JPS: through jump points only).
    let mut nodes = vec![t];
    let mut at = t;
    while at != s {
        at = ctx.parent(at);
        nodes.push(at);
    }
    nodes.reverse();
    let nodes: Vec<Cell> = nodes.into_iter().map(|i| Cell::new((i % w) as i32, (i / w) as i32)).collect();
    let k_of = |c: Cell| costs[c.y as usize * w + c.x as usize] as f64;
    if cfg.algorithm == Algorithm::ThetaStar {
        // Vertices joined by clear segments; the cells walk them, the cost is Theta*'s own.
        let mut cells = vec![nodes[0]];
        let mut cost = 0.0;
        for pair in nodes.windows(2) {
            cells.extend(theta::segment_walk(view, cfg.neighbourhood, pair[0], pair[1]).into_iter().skip(1));
            cost += theta::segment_cost(view, costs, cfg.neighbourhood, pair[0], pair[1]).unwrap_or(f64::INFINITY);
        }
        return Ok(SearchOutcome { path: GridPath { cells, cost }, waypoints: nodes, stats, trace });
    }
    let (cells, waypoints) = if uses_jps(cfg) {
        (fill_segments(&nodes), nodes)
    } else {
        let turns = corners(&nodes);
        (nodes, turns)
    };
    let cost = cells_cost(&cells, k_of);
    Ok(SearchOutcome { path: GridPath { cells, cost }, waypoints, stats, trace })
}

fn uses_jps(cfg: &SearchConfig) -> bool {
    matches!(cfg.algorithm, Algorithm::Jps | Algorithm::JpsUniform)
        && cfg.neighbourhood.connectivity == Connectivity::Eight
}

#[allow(clippy::too_many_arguments)]
fn dispatch<R: Recorder>(
    ctx: &mut SearchCtx,
    view: &GridView,
    boundary: Option<&Boundary>,
    costs: &[f32],
    has_k: bool,
    s: usize,
    t: usize,
    cfg: &SearchConfig,
    rec: &mut R,
    stats: &mut SearchStats,
) -> Option<f64> {
    let rule = cfg.neighbourhood;
    // On a map without outer-zone costs (known for a SearchMap) the loop skips reading k: adding
    // 0 changes nothing, and one memory stream fewer per neighbour is measurably faster.
    match cfg.algorithm {
        Algorithm::Dijkstra if has_k => {
            astar::run::<heuristic::Zero, R, true>(ctx, view, costs, s, t, rule, rec, stats)
        }
        Algorithm::Dijkstra => astar::run::<heuristic::Zero, R, false>(ctx, view, costs, s, t, rule, rec, stats),
        Algorithm::AStar if has_k => {
            with_heuristic!(cfg.heuristic, H => astar::run::<H, R, true>(ctx, view, costs, s, t, rule, rec, stats))
        }
        Algorithm::AStar => {
            with_heuristic!(cfg.heuristic, H => astar::run::<H, R, false>(ctx, view, costs, s, t, rule, rec, stats))
        }
        Algorithm::Jps if rule.connectivity == Connectivity::Four && has_k => {
            with_heuristic!(cfg.heuristic, H => astar::run::<H, R, true>(ctx, view, costs, s, t, rule, rec, stats))
        }
        Algorithm::Jps | Algorithm::JpsUniform if rule.connectivity == Connectivity::Four => {
            with_heuristic!(cfg.heuristic, H => astar::run::<H, R, false>(ctx, view, costs, s, t, rule, rec, stats))
        }
        Algorithm::Jps if has_k && boundary.is_some_and(|b| b.jumps.is_some()) => {
            let boundary = boundary.unwrap_or(&NO_BOUNDARY);
            let jumps = boundary.jumps.as_ref()?;
            with_heuristic!(cfg.heuristic, H => risk_jps::run::<H, R>(ctx, view, boundary, jumps, costs, s, t, rule.corner, rec, stats))
        }
        Algorithm::Jps if has_k && boundary.is_some_and(|b| !b.uniform) => {
            let boundary = boundary.unwrap_or(&NO_BOUNDARY);
            with_heuristic!(cfg.heuristic, H => jps::run::<H, R, true>(ctx, view, boundary, costs, s, t, rule.corner, rec, stats))
        }
        Algorithm::Jps | Algorithm::JpsUniform => {
            with_heuristic!(cfg.heuristic, H => jps::run::<H, R, false>(ctx, view, &NO_BOUNDARY, costs, s, t, rule.corner, rec, stats))
        }
        Algorithm::Bfs => bfs::run(ctx, view, costs, s, t, rule, rec, stats),
        Algorithm::Greedy => {
            with_heuristic!(cfg.heuristic, H => best_first::run::<H, R, true>(ctx, view, costs, s, t, rule, 1.0, rec, stats))
        }
        Algorithm::WeightedAStar => {
            with_heuristic!(cfg.heuristic, H => best_first::run::<H, R, false>(ctx, view, costs, s, t, rule, cfg.weight, rec, stats))
        }
        Algorithm::BidirectionalAStar => {
            with_heuristic!(cfg.heuristic, H => bidir::run::<H, R>(ctx, view, costs, s, t, rule, rec, stats))
        }
        Algorithm::ThetaStar => {
            with_heuristic!(cfg.heuristic, H => theta::run::<H, R>(ctx, view, costs, s, t, rule, rec, stats))
        }
    }
}

impl SearchMap {
    /// Builds now what searches under `cfg` would otherwise build on first use (the boundary
    /// layer and jump table of risk-aware JPS for its corner rule), so that no timed query pays
    /// for it.
    pub fn prepare(&self, cfg: &SearchConfig) {
        if cfg.algorithm == Algorithm::Jps && self.has_k {
            self.boundary(cfg.neighbourhood.corner);
        }
    }
}

/// The boundary layer of a map where k never changes (what uniform JPS reads: nothing).
static NO_BOUNDARY: Boundary = Boundary::EMPTY;

/// Expands to `$body` with the type `$h` bound to the heuristic's zero-sized type (with the
/// `mono-search` feature: one loop per heuristic).
#[cfg(feature = "mono-search")]
macro_rules! with_heuristic {
    ($value:expr, $h:ident => $body:expr) => {
        match $value {
            Heuristic::Manhattan => {
                type $h = heuristic::Manhattan;
                $body
            }
            Heuristic::Euclidean => {
                type $h = heuristic::Euclidean;
                $body
            }
            Heuristic::Octile => {
                type $h = heuristic::Octile;
                $body
            }
            Heuristic::Chebyshev => {
                type $h = heuristic::Chebyshev;
                $body
            }
            Heuristic::Zero => {
                type $h = heuristic::Zero;
                $body
            }
        }
    };
}
/// Without `mono-search` (the page's first-load wasm module): octile, the default, gets its
/// own loop; the others share one that picks the estimate at run time (`heuristic::Chosen`).
#[cfg(not(feature = "mono-search"))]
macro_rules! with_heuristic {
    ($value:expr, $h:ident => $body:expr) => {
        match $value {
            Heuristic::Octile => {
                type $h = heuristic::Octile;
                $body
            }
            other => {
                heuristic::Chosen::set(other);
                type $h = heuristic::Chosen;
                $body
            }
        }
    };
}
use with_heuristic;

/// Cells along straight or diagonal segments between consecutive jump points.
fn fill_segments(nodes: &[Cell]) -> Vec<Cell> {
    let mut out = vec![nodes[0]];
    for w in nodes.windows(2) {
        let (mut c, b) = (w[0], w[1]);
        let (dx, dy) = ((b.x - c.x).signum(), (b.y - c.y).signum());
        while c != b {
            c = c.offset(dx, dy);
            out.push(c);
        }
    }
    out
}

/// Start, every cell where the direction changes, and goal.
fn corners(cells: &[Cell]) -> Vec<Cell> {
    let mut out = Vec::new();
    for (i, &c) in cells.iter().enumerate() {
        let turn = i == 0 || i + 1 == cells.len() || {
            let (a, b) = (cells[i - 1], cells[i + 1]);
            (c.x - a.x, c.y - a.y) != (b.x - c.x, b.y - c.y)
        };
        if turn {
            out.push(c);
        }
    }
    out
}

/// Σ (move length + k of the cell entered) along a path of neighbouring cells.
///
/// # Units
/// Cells.
pub fn path_cost(map: &CostMap, cells: &[Cell]) -> f64 {
    cells_cost(cells, |c| map.k(c))
}

fn cells_cost(cells: &[Cell], k: impl Fn(Cell) -> f64) -> f64 {
    crate::geom::sum(cells.windows(2).map(|w| {
        let diagonal = w[0].x != w[1].x && w[0].y != w[1].y;
        (if diagonal { std::f64::consts::SQRT_2 } else { 1.0 }) + k(w[1])
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::OccupancyGrid;

    #[test]
    fn corners_and_segments_invert_each_other() {
        let c = Cell::new;
        let cells = vec![c(0, 0), c(1, 0), c(2, 0), c(3, 1), c(4, 2), c(4, 3)];
        let turns = corners(&cells);
        assert_eq!(turns, vec![c(0, 0), c(2, 0), c(4, 2), c(4, 3)]);
        assert_eq!(fill_segments(&turns), cells);
        assert_eq!(corners(&[c(5, 5)]), vec![c(5, 5)]);
    }

    #[test]
    fn endpoint_messages_say_what_to_do() {
        let err = SearchError::OutOfBounds { what: "goal", cell: Cell::new(9, 0), width: 4, height: 3 };
        assert!(err.to_string().contains("0 ≤ x < 4"), "{err}");
        let err = SearchError::Unreachable { start: Cell::new(0, 0), goal: Cell::new(1, 1), explored: 12 };
        assert!(err.to_string().contains("12 cells were explored"), "{err}");
        let walled = OccupancyGrid::from_picture(
            "
            .#.
            ##.
            ...
        ",
        )
        .unwrap();
        let err = find_path(&CostMap::uniform(&walled), Cell::new(0, 0), Cell::new(2, 2), &SearchConfig::default())
            .expect_err("the start is walled in");
        assert!(err.to_string().contains(": 1 cell was explored and"), "{err}");
    }
}
