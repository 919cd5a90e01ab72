//! Redundant-point removal and what refines it: the pruning stage between the grid search and
//! the spline.
//!
//! The paper (section 2.3, Fig. 4) removes redundant points from a grid path: for three
//! consecutive points P1, P2, P3, if the straight segment P1→P3 is collision free, P2 is dropped;
//! this is repeated until nothing more drops. The stage runs in three steps, each in its own
//! module:
//! 1. [`los`]: line of sight between cell centres under the corner rule, and the paper's removal
//!    ([`los::prune`], [`PruneMethod::Fixpoint`], or a greedy variant);
//! 2. [`mod@refine`]: the kept vertices slide to nearby cell centres when that shortens the path;
//! 3. [`taut`]: the path is pulled taut around the corners of the blocked cells.
//!
//! [`prune_path`] runs all three and returns a [`PrunedPath`].

pub mod los;
pub mod refine;
mod speculate;
pub mod taut;

pub use los::{
    cell_path_length, cells_risk_cost, line_of_sight, prune, segment_cells, segment_cost, segment_risk_cost, traverse,
};
pub use refine::refine;
pub use taut::{path_risk_cost, polyline_risk_cost};

use crate::clearance::cell_point;
use crate::geom::{Cell, ShownNumber, Vec2};
use crate::grid::CornerRule;
use crate::risk::CostMap;
use serde::{Deserialize, Serialize};

/// Why a pruning configuration cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PruneError {
    /// The refinement radius is too large.
    #[error("prune.refine_radius_cells is {0}; use 0 (off) to {MAX_REFINE_RADIUS_CELLS}")]
    BadRefineRadius(u32),
    /// The corner-pulling corridor is too wide.
    #[error("prune.corridor_cells is {0}; use 0 (off) to {MAX_CORRIDOR_CELLS}")]
    BadCorridor(u32),
    /// The corner margin is not a small positive number of cells.
    #[error(
        "prune.corner_margin_cells is {0}; use a number above 0 and at most {MAX_CORNER_MARGIN_CELLS} (a cell is 1)"
    )]
    BadCornerMargin(ShownNumber),
    /// The minimum clearance is negative or not a number.
    #[error("prune.min_clearance_cells is {0}; use 0 (no extra requirement) or a positive number of cells")]
    BadClearance(f64),
}

/// The largest accepted [`PruneConfig::refine_radius_cells`] (each vertex tries (2r + 1)² cells).
pub const MAX_REFINE_RADIUS_CELLS: u32 = 16;

/// The largest accepted [`PruneConfig::corner_margin_cells`]: beyond a cell the bend would leave
/// the free cell beside the corner it goes around.
pub const MAX_CORNER_MARGIN_CELLS: f64 = 1.0;

/// The largest accepted [`PruneConfig::corridor_cells`] (the corner search grows with its square).
pub const MAX_CORRIDOR_CELLS: u32 = 16;

/// Which redundant-point removal to run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PruneMethod {
    /// The paper's Fig. 4 rule: drop P2 of P1, P2, P3 when P1 sees P3; repeat until nothing drops.
    #[default]
    Fixpoint,
    /// From every kept point jump to the furthest later point in line of sight.
    Greedy,
    /// Keep every point (for comparisons).
    None,
}

/// Settings of redundant-point removal.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PruneConfig {
    /// The removal rule. Default: [`PruneMethod::Fixpoint`], the paper's.
    pub method: PruneMethod,
    /// Keep what the outer-zone cost k bought: a shortcut, a slid vertex ([`refine::refine`]) or
    /// a pulled corner ([`taut::pull`]) is taken only when the path's risk cost (its length plus
    /// Σ k over the cells it enters, the measure the search minimises, Eq. 4; see
    /// [`path_risk_cost`]) does not rise. So the pruned path never costs more than the grid path
    /// it came from. Default: true. False gives the paper's bare rule (a shortcut only has to be
    /// collision free), which lets the path cut back into the outer zone the search avoided.
    pub keep_outer_cost: bool,
    /// Extra requirement: every point of a shortcut keeps at least this distance from every
    /// obstacle-cell centre. 0 (default) turns it off; the inner zone is avoided in any case.
    ///
    /// # Units
    /// Cells.
    pub min_clearance_cells: f64,
    /// After removal, let every interior vertex slide to a free cell centre within this many cells
    /// when that shortens the path (see [`refine::refine`]); 0 keeps the paper's rule alone. Default 4:
    /// the paper's rule can only keep cells of the grid path, which often run a few cells away
    /// from the obstacle corner the shortest path bends around.
    ///
    /// # Units
    /// Cells.
    pub refine_radius_cells: u32,
    /// After refinement, pull the path taut around the corners of the blocked cells within this
    /// many cells of it (see [`taut`]); 0 keeps every vertex at a cell centre. Default 4.
    ///
    /// # Units
    /// Cells.
    pub corridor_cells: u32,
    /// How far a pulled vertex stays from the blocked corner it bends around, in x and in y,
    /// inside the free cell diagonally opposite the blocked one. Default
    /// [`taut::CORNER_MARGIN_CELLS`] (0.01: the shortest path that never touches a blocked
    /// cell); 0.5 puts bends where the cell-centre path had them, for controllers that cut corners.
    ///
    /// # Units
    /// Cells; more than 0 and at most [`MAX_CORNER_MARGIN_CELLS`].
    pub corner_margin_cells: f64,
}

impl Default for PruneConfig {
    fn default() -> Self {
        Self {
            method: PruneMethod::Fixpoint,
            keep_outer_cost: true,
            min_clearance_cells: 0.0,
            refine_radius_cells: 4,
            corridor_cells: 4,
            corner_margin_cells: taut::CORNER_MARGIN_CELLS,
        }
    }
}

impl PruneConfig {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), PruneError> {
        if !(self.min_clearance_cells.is_finite() && self.min_clearance_cells >= 0.0) {
            return Err(PruneError::BadClearance(self.min_clearance_cells));
        }
        if self.refine_radius_cells > MAX_REFINE_RADIUS_CELLS {
            return Err(PruneError::BadRefineRadius(self.refine_radius_cells));
        }
        if self.corridor_cells > MAX_CORRIDOR_CELLS {
            return Err(PruneError::BadCorridor(self.corridor_cells));
        }
        let m = self.corner_margin_cells;
        if !(m.is_finite() && m > 0.0 && m <= MAX_CORNER_MARGIN_CELLS) {
            return Err(PruneError::BadCornerMargin(ShownNumber(m)));
        }
        Ok(())
    }
}

/// The output of the pruning stage: which grid-path cells the paper's rule kept, the cell-centre
/// path after refinement, and the final vertices after corner pulling.
#[derive(Clone, Debug, PartialEq)]
pub struct PrunedPath {
    /// Indices into the grid path of the points kept by redundant-point removal.
    pub indices: Vec<usize>,
    /// The kept cells after [`refine::refine`]: every vertex at a cell centre (the paper's nodes).
    pub cells: Vec<Cell>,
    /// The final vertices in continuous grid coordinates (columns, rows from the top; cell
    /// `(x, y)` covers `[x, x+1) × [y, y+1)`): `cells` pulled taut by [`taut::pull`], or their centres
    /// when pulling is off or found nothing shorter.
    pub points: Vec<Vec2>,
}

impl PrunedPath {
    /// The path the smoothing stage starts from, in continuous grid coordinates: the pulled
    /// `points` when `pulled`, else the centres of `cells` (see
    /// [`crate::spline::SplineConfig::over_pulled_path`]).
    pub fn smoothing_input(&self, pulled: bool) -> Vec<Vec2> {
        if pulled { self.points.clone() } else { self.cells.iter().map(|&c| cell_point(c)).collect() }
    }
}

/// The whole pruning stage on a grid path: [`los::prune`], [`refine::refine`], then [`taut::pull`].
///
/// With [`PruneMethod::None`] every cell is kept and nothing moves (for comparisons).
pub fn prune_path(map: &CostMap, path: &[Cell], corner: CornerRule, cfg: &PruneConfig) -> PrunedPath {
    let indices = los::prune(map, path, corner, cfg);
    let kept: Vec<Cell> = indices.iter().map(|&i| path[i]).collect();
    if cfg.method == PruneMethod::None {
        let points = kept.iter().map(|&c| cell_point(c)).collect();
        return PrunedPath { indices, cells: kept, points };
    }
    let cells = refine::refine(map, &kept, corner, cfg);
    let points = taut::pull(map, &cells, cfg);
    PrunedPath { indices, cells, points }
}

/// Random maps and grid paths for the tests that compare a stage with its reference version.
#[cfg(test)]
pub(crate) mod test_maps {
    use super::PruneConfig;
    use crate::distance::DistanceField;
    use crate::geom::Cell;
    use crate::grid::{CornerRule, GridFrame, OccupancyGrid};
    use crate::risk::{CostMap, RiskConfig, Width};
    use crate::search::{SearchConfig, find_path};

    /// A deterministic xorshift generator.
    pub struct Rng(pub u64);

    impl Rng {
        pub fn below(&mut self, n: u64) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0 % n.max(1)
        }
    }

    /// A stream of numbers in [0, 1) from the same xorshift generator seeded with `seed`, for the
    /// tests that draw real-valued cases.
    pub fn unit_stream(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// A `w × h` map of square blobs over about `percent` % of it, with the risk zones of
    /// `inner`/`outer` cells (the outer zone costing the default k).
    pub fn blob_map(rng: &mut Rng, w: u32, h: u32, percent: u64, inner: f64, outer: f64) -> CostMap {
        let (wu, hu) = (w as usize, h as usize);
        let mut blocked = vec![false; wu * hu];
        let mut covered = 0;
        while covered * 100 < wu * hu * percent as usize {
            let s = 1 + rng.below(4) as usize;
            let (x0, y0) = (rng.below(w as u64) as usize, rng.below(h as u64) as usize);
            for y in y0..(y0 + s).min(hu) {
                for x in x0..(x0 + s).min(wu) {
                    covered += usize::from(!blocked[y * wu + x]);
                    blocked[y * wu + x] = true;
                }
            }
        }
        let grid = OccupancyGrid::from_blocked(w, h, blocked).unwrap();
        let field = DistanceField::compute(&grid, GridFrame::new(1.0, h));
        let cfg =
            RiskConfig { inner_width: Width::cells(inner), outer_width: Width::cells(outer), ..RiskConfig::default() };
        CostMap::build(&grid, &field, &cfg).unwrap()
    }

    /// A `w × h` serpentine: walls every 7 rows, open at alternate ends, with 150 scattered
    /// posts, and random zones (inner 0–1, outer 1–2 cells), so that a path from the top-left to
    /// the bottom-left corner is long and bends.
    pub fn serpentine_map(rng: &mut Rng, w: u32, h: u32) -> CostMap {
        let (wu, hu) = (w as usize, h as usize);
        let mut blocked = vec![false; wu * hu];
        for y in (7..hu - 1).step_by(7) {
            let gap_left = (y / 7) % 2 == 0;
            for x in 0..wu {
                if (gap_left && x > 8) || (!gap_left && x + 9 < wu) {
                    blocked[y * wu + x] = true;
                }
            }
        }
        for _ in 0..150 {
            let (x, y) = (rng.below(w as u64) as usize, rng.below(h as u64) as usize);
            blocked[y * wu + x] = true;
        }
        let grid = OccupancyGrid::from_blocked(w, h, blocked).unwrap();
        let field = DistanceField::compute(&grid, GridFrame::new(1.0, h));
        let (inner, outer) = (rng.below(2) as f64, 1.0 + rng.below(2) as f64);
        let cfg =
            RiskConfig { inner_width: Width::cells(inner), outer_width: Width::cells(outer), ..RiskConfig::default() };
        CostMap::build(&grid, &field, &cfg).unwrap()
    }

    /// A 160² [`serpentine_map`] and the risk-aware A* path from its top-left to its bottom-left
    /// corner (a long, bending route), when the posts leave one.
    pub fn serpentine_route(rng: &mut Rng) -> Option<(CostMap, Vec<Cell>)> {
        let map = serpentine_map(rng, 160, 160);
        let (a, b) = (map.nearest_free(Cell::new(0, 0))?, map.nearest_free(Cell::new(0, 159))?);
        let cells = find_path(&map, a, b, &SearchConfig::default()).ok()?.path.cells;
        Some((map, cells))
    }

    /// The risk-aware A* path between two random free cells, when there is one.
    pub fn random_path(rng: &mut Rng, map: &CostMap) -> Option<Vec<Cell>> {
        let mut pick = || {
            let c = Cell::new(rng.below(map.width() as u64) as i32, rng.below(map.height() as u64) as i32);
            map.nearest_free(c)
        };
        let (a, b) = (pick()?, pick()?);
        find_path(map, a, b, &SearchConfig::default()).ok().map(|f| f.path.cells)
    }

    /// A random pruning case: a blob map of `min_side` to `min_side + span − 1` cells a side with
    /// random zones, a path on it, a corner rule and settings (clearance floor, outer-cost rule);
    /// `None` when the two picked cells are not connected.
    pub fn random_case(
        rng: &mut Rng,
        min_side: u32,
        span: u64,
    ) -> Option<(CostMap, Vec<Cell>, CornerRule, PruneConfig)> {
        let (w, h) = (min_side + rng.below(span) as u32, min_side + rng.below(span) as u32);
        let (percent, inner, outer) = (3 + rng.below(30), rng.below(2) as f64, rng.below(3) as f64);
        let map = blob_map(rng, w, h, percent, inner, outer);
        let path = random_path(rng, &map)?;
        let corner = [CornerRule::NoCutting, CornerRule::CutIfOneFree, CornerRule::Always][rng.below(3) as usize];
        let cfg = PruneConfig {
            keep_outer_cost: rng.below(2) == 0,
            min_clearance_cells: [0.0, 0.0, 1.5, 2.2][rng.below(4) as usize],
            ..PruneConfig::default()
        };
        Some((map, path, corner, cfg))
    }
}
