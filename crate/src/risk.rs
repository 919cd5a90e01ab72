//! The risk map of the paper (section 2.2, Eq. 4, Fig. 3): around every obstacle an inner risk zone
//! that no planner enters, and an outer risk zone entered at an extra cost k(m).
//!
//! # Zones
//! Let `d(m)` be the Euclidean distance, in cells, from the centre of cell `m` to the centre of the
//! nearest obstacle cell (the exact distance transform of [`crate::distance::DistanceField`]; a cell
//! edge-adjacent to an obstacle has `d = 1`, a diagonal neighbour `d = √2`). With the widths of
//! [`RiskConfig`] converted to cells, `inner` and `outer`:
//!
//! | zone | condition | k(m) |
//! |---|---|---|
//! | [`Zone::Obstacle`] | `d = 0` | — (never entered) |
//! | [`Zone::Inner`] | `0 < d ≤ inner` | — (never entered) |
//! | [`Zone::Outer`] | `inner < d ≤ inner + outer` | `weight · exp(−decay · (d − inner))` (default: weight 2, decay 0.5 per cell) or `weight` (constant) |
//! | [`Zone::Free`] | `d > inner + outer` | 0 |
//!
//! The exponential profile is the one of nav2's inflation layer (cost falling as
//! `exp(−cost_scaling_factor · (distance − inscribed_radius))`), with the inner zone playing the part
//! of the inscribed radius: k is largest just outside the inner zone and falls with distance from it.
//!
//! # How k enters f = g + h + k (Eq. 4)
//! A move from cell `n` into a neighbouring cell `m` costs its length (1 straight, √2 diagonal) plus
//! `k(m)`, so `g(m) = g(n) + |n m| + k(m)` and the A* priority is `f(m) = g(m) + h(m)`: the k of
//! every cell entered on the way so far is inside `g`. Because every `k ≥ 0`, each move costs at
//! least its length, so a heuristic that is admissible for path length (octile, Euclidean, …) stays
//! admissible for this cost, edge costs stay positive, and the optimum is an ordinary shortest path
//! in a graph with non-negative weights: well defined, and found exactly by Dijkstra and A*. The
//! start cell's own k is not paid (the robot is already there); the goal's is.

use crate::distance::DistanceField;
use crate::geom::Cell;
use crate::grid::{GridFrame, OccupancyGrid};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The largest zone width accepted, in cells; wider zones would swallow any real map.
pub const MAX_WIDTH_CELLS: f64 = 10_000.0;

/// The largest accepted `weight`: costs beyond it only lose floating-point precision.
pub const MAX_WEIGHT: f64 = 1.0e6;

/// The largest accepted exponential `decay`, per cell.
pub const MAX_DECAY: f64 = 1.0e3;

/// Why a risk configuration or cost map was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RiskError {
    /// A zone width that is negative, not a number, or absurdly large.
    #[error("{which} width {} {unit} is not usable: {reason}", crate::geom::ShownNumber(*.value))]
    Width {
        /// "inner" or "outer".
        which: &'static str,
        /// The value given.
        value: f64,
        /// Its unit as written ("cells" or "m").
        unit: &'static str,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A weight that is negative, not a number, or absurdly large.
    #[error(
        "risk weight {0} is not usable: give a finite number between 0 and {MAX_WEIGHT} (0 turns the outer-zone cost off)"
    )]
    Weight(f64),
    /// An exponential decay that is negative, not a number, or absurdly large.
    #[error(
        "exponential decay {0} per cell is not usable: give a finite number between 0 and {MAX_DECAY} (0 = constant cost)"
    )]
    Decay(f64),
    /// Widths in metres on a field whose resolution cannot convert them.
    #[error(
        "a width in metres needs a positive map resolution, but the map's is {0} m per cell; set the resolution or give widths in cells"
    )]
    Resolution(f64),
    /// The grid and the distance field describe different maps.
    #[error(
        "the distance field is {field_w}×{field_h} but the map is {grid_w}×{grid_h}; recompute the field for this map"
    )]
    SizeMismatch {
        /// Field width in cells.
        field_w: u32,
        /// Field height in cells.
        field_h: u32,
        /// Grid width in cells.
        grid_w: u32,
        /// Grid height in cells.
        grid_h: u32,
    },
}

/// The unit a zone width is given in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum WidthUnit {
    /// Grid cells (written `"cells"`).
    #[default]
    #[serde(rename = "cells")]
    Cells,
    /// Metres, converted with the map's resolution (written `"m"`).
    #[serde(rename = "m")]
    Metres,
}

impl WidthUnit {
    fn label(self) -> &'static str {
        match self {
            WidthUnit::Cells => "cells",
            WidthUnit::Metres => "m",
        }
    }
}

/// The width of a risk zone, in cells or metres.
///
/// In JSON either `{"value": 0.15, "unit": "m"}` or a bare number, which means cells (`2` =
/// `{"value": 2, "unit": "cells"}`).
///
/// # Units
/// `value` is in `unit`; [`Width::to_cells`] converts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(from = "WidthRepr")]
pub struct Width {
    /// How wide, in `unit`; 0 means no zone.
    pub value: f64,
    /// Cells or metres.
    pub unit: WidthUnit,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum WidthRepr {
    Cells(f64),
    Full {
        value: f64,
        #[serde(default)]
        unit: WidthUnit,
    },
}

impl From<WidthRepr> for Width {
    fn from(r: WidthRepr) -> Self {
        match r {
            WidthRepr::Cells(value) => Width::cells(value),
            WidthRepr::Full { value, unit } => Width { value, unit },
        }
    }
}

impl Width {
    /// A width of `value` cells.
    pub const fn cells(value: f64) -> Self {
        Self { value, unit: WidthUnit::Cells }
    }

    /// A width of `value` metres.
    pub const fn metres(value: f64) -> Self {
        Self { value, unit: WidthUnit::Metres }
    }

    /// The width in cells on a map of `resolution_m` metres per cell.
    ///
    /// # Units
    /// `resolution_m` in metres per cell; result in cells.
    pub fn to_cells(self, resolution_m: f64) -> f64 {
        match self.unit {
            WidthUnit::Cells => self.value,
            WidthUnit::Metres => self.value / resolution_m,
        }
    }

    fn check(self, which: &'static str) -> Result<(), RiskError> {
        let fail = |reason: &str| RiskError::Width {
            which,
            value: self.value,
            unit: self.unit.label(),
            reason: reason.into(),
        };
        if !self.value.is_finite() {
            return Err(fail("give a finite number (0 means no zone)"));
        }
        if self.value < 0.0 {
            return Err(fail("a width cannot be negative; use 0 for no zone"));
        }
        if self.unit == WidthUnit::Cells && self.value > MAX_WIDTH_CELLS {
            return Err(fail(&format!("more than {MAX_WIDTH_CELLS} cells would cover any map; give a smaller width")));
        }
        Ok(())
    }

    fn check_cells(self, which: &'static str, resolution_m: f64) -> Result<f64, RiskError> {
        if self.unit == WidthUnit::Metres && !(resolution_m.is_finite() && resolution_m > 0.0) {
            return Err(RiskError::Resolution(resolution_m));
        }
        let cells = self.to_cells(resolution_m);
        if cells.is_nan() || cells > MAX_WIDTH_CELLS {
            return Err(RiskError::Width {
                which,
                value: self.value,
                unit: self.unit.label(),
                reason: format!(
                    "at {resolution_m} m per cell that is {cells} cells, more than {MAX_WIDTH_CELLS}; give a smaller width"
                ),
            });
        }
        Ok(cells)
    }
}

/// The default [`CostProfile::Exponential`] decay: k halves about every 1.4 cells away from the
/// inner zone, so across the default 2-cell outer zone it falls from 2 · e^(−0.5·0.41) ≈ 1.63 (at
/// d = √2, the first ring outside a 1-cell inner zone) to 2 · e^(−1) ≈ 0.74 (at its outer edge,
/// d = 3) with the default weight 2.
///
/// # Units
/// Per cell.
pub const DEFAULT_DECAY_PER_CELL: f64 = 0.5;

/// How k(m) varies across the outer zone, as a function of `d`, the distance in cells from the
/// cell's centre to the nearest obstacle-cell centre, and `inner`, the inner-zone width in cells.
///
/// The default is distance dependent, as the paper says k is ("the risk cost function depending
/// on the added distance to the obstacle", section 2.2): [`CostProfile::Exponential`] with
/// [`DEFAULT_DECAY_PER_CELL`], largest just outside the inner zone and falling with the distance
/// from it. [`CostProfile::Constant`] stays available for the paper's single level of risk.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum CostProfile {
    /// `k = weight` everywhere in the outer zone (one level of risk).
    Constant,
    /// `k = weight · exp(−decay · (d − inner))` (cells of path length, `d` and `inner` in cells),
    /// as nav2's inflation layer: the default, with `decay` = [`DEFAULT_DECAY_PER_CELL`].
    Exponential {
        /// How fast the cost falls with distance from the inner zone.
        ///
        /// # Units
        /// Per cell.
        decay: f64,
    },
}

impl Default for CostProfile {
    fn default() -> Self {
        CostProfile::Exponential { decay: DEFAULT_DECAY_PER_CELL }
    }
}

/// The risk zones: how wide the inner and outer zones are and what entering the outer zone costs.
///
/// `Default` is one level of risk zone around every obstacle, as in the paper's Fig. 3: an inner
/// zone 1 cell wide (the cells edge-adjacent to an obstacle; diagonal neighbours at √2 fall in the
/// outer zone), an outer zone 2 cells wide beyond it, and an extra cost that falls with the
/// distance from the inner zone: `k = 2 · exp(−0.5 · (d − 1))` cells of path length per outer
/// cell entered (≈ 1.63 at d = √2 down to ≈ 0.74 at d = 3). The paper gives no numbers for these;
/// they are our choice.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RiskConfig {
    /// Width of the inner zone, measured from obstacle-cell centres; 0 = no inner zone.
    ///
    /// # Units
    /// Cells or metres, see [`Width`]. Default 1 cell.
    pub inner_width: Width,
    /// Width of the outer zone beyond the inner one; 0 = no outer zone.
    ///
    /// # Units
    /// Cells or metres, see [`Width`]. Default 2 cells.
    pub outer_width: Width,
    /// How k falls across the outer zone. Default exponential with decay
    /// [`DEFAULT_DECAY_PER_CELL`].
    pub profile: CostProfile,
    /// Extra cost of entering an outer-zone cell (for the exponential profile its value at the
    /// inner edge, `d = inner`); 0 makes the outer zone free.
    ///
    /// # Units
    /// Cells of path length (1 = one straight move). Default 2.
    pub weight: f64,
}

impl Default for RiskConfig {
    fn default() -> Self {
        Self {
            inner_width: Width::cells(1.0),
            outer_width: Width::cells(2.0),
            profile: CostProfile::Exponential { decay: DEFAULT_DECAY_PER_CELL },
            weight: 2.0,
        }
    }
}

impl RiskConfig {
    /// No risk zones at all: the cost map is the plain obstacle map.
    pub const NONE: RiskConfig = RiskConfig {
        inner_width: Width::cells(0.0),
        outer_width: Width::cells(0.0),
        profile: CostProfile::Constant,
        weight: 0.0,
    };

    /// Checks every field; the message says which one is wrong and how to fix it. Widths in metres
    /// are checked again against the map resolution by [`CostMap::build`].
    pub fn validate(&self) -> Result<(), RiskError> {
        self.inner_width.check("inner")?;
        self.outer_width.check("outer")?;
        if !(self.weight.is_finite() && (0.0..=MAX_WEIGHT).contains(&self.weight)) {
            return Err(RiskError::Weight(self.weight));
        }
        if let CostProfile::Exponential { decay } = self.profile {
            if !(decay.is_finite() && (0.0..=MAX_DECAY).contains(&decay)) {
                return Err(RiskError::Decay(decay));
            }
        }
        Ok(())
    }

    /// The inner and outer widths in cells on a map of `resolution_m` metres per cell, validated.
    ///
    /// # Units
    /// `resolution_m` in metres per cell; result in cells.
    pub fn widths_cells(&self, resolution_m: f64) -> Result<(f64, f64), RiskError> {
        self.validate()?;
        Ok((self.inner_width.check_cells("inner", resolution_m)?, self.outer_width.check_cells("outer", resolution_m)?))
    }

    /// The zone and extra cost k of a cell at centre distance `d` cells from the nearest obstacle,
    /// given the widths in cells (k is 0 outside the outer zone).
    ///
    /// # Units
    /// `d`, `inner`, `outer` in cells; result in cells of path length.
    pub fn classify(&self, d: f64, inner: f64, outer: f64) -> (Zone, f32) {
        if d <= 0.0 {
            (Zone::Obstacle, 0.0)
        } else if d <= inner + CLASSIFY_EPS {
            (Zone::Inner, 0.0)
        } else if d <= inner + outer + CLASSIFY_EPS {
            let k = match self.profile {
                CostProfile::Constant => self.weight,
                CostProfile::Exponential { decay } => self.weight * (-decay * (d - inner)).exp(),
            };
            (Zone::Outer, k as f32)
        } else {
            (Zone::Free, 0.0)
        }
    }
}

/// Zones are looked up per squared distance when the outer edge is at most this far (squared
/// cells: 256 cells of inner plus outer width; the table then has at most 65 537 entries).
const LOOKUP_MAX_SQ: u32 = 1 << 16;

/// A hair of tolerance on the zone edges, so that widths converted from metres
/// (0.1 / 0.05 = 2.0000000000000004) or typed as 1.4142 still put the expected ring of cells inside.
const CLASSIFY_EPS: f64 = 1e-9;

/// The largest integer `s` with `√s ≤ limit` (0 when `limit < 1`), capped below
/// [`crate::distance::NO_OBSTACLE`].
fn last_sq_within(limit: f64) -> u32 {
    if limit.is_nan() || limit < 1.0 {
        return 0;
    }
    let cap = (crate::distance::NO_OBSTACLE - 1) as f64;
    let mut s = (limit * limit).floor().min(cap) as u32;
    // The square may round either way; settle on the exact boundary with the same sqrt test.
    while s < crate::distance::NO_OBSTACLE - 1 && ((s + 1) as f64).sqrt() <= limit {
        s += 1;
    }
    while s > 0 && (s as f64).sqrt() > limit {
        s -= 1;
    }
    s
}

/// What a cell of the risk map is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[repr(u8)]
pub enum Zone {
    /// Free space, no extra cost.
    Free = 0,
    /// Outer risk zone: may be entered at cost k(m).
    Outer = 1,
    /// Inner risk zone: never entered by any planner.
    Inner = 2,
    /// An obstacle cell of the map.
    Obstacle = 3,
}

impl Zone {
    /// True for the zones no planner may enter (obstacle and inner zone).
    pub fn is_blocked(self) -> bool {
        matches!(self, Zone::Inner | Zone::Obstacle)
    }
}

/// The planning view of a map: every cell's zone and the extra cost of entering it.
///
/// A move into cell `m` costs its length (1 or √2 cells) plus `k(m)`; `k` is 0 outside the outer
/// zone, so with no risk zones the optimum is the ordinary shortest path (see the module docs for
/// how k enters f = g + h + k).
///
/// ```
/// use amrplan::{distance::DistanceField, geom::Cell, grid::{GridFrame, OccupancyGrid}};
/// use amrplan::risk::{CostMap, RiskConfig, Zone};
/// let grid = OccupancyGrid::from_picture("
///     #.....
///     ......
/// ").unwrap();
/// let field = DistanceField::compute(&grid, GridFrame::new(0.05, grid.height()));
/// let map = CostMap::build(&grid, &field, &RiskConfig::default()).unwrap();
/// assert_eq!(map.zone(Cell::new(1, 0)), Zone::Inner); // d = 1
/// assert_eq!(map.zone(Cell::new(1, 1)), Zone::Outer); // d = √2
/// assert_eq!(map.zone(Cell::new(3, 0)), Zone::Outer); // d = 3 = inner + outer
/// assert_eq!(map.zone(Cell::new(4, 0)), Zone::Free);
/// // k = 2 exp(−0.5 (d − 1)) falls with the distance: 2/e at the outer edge.
/// assert!((map.k(Cell::new(3, 0)) - 2.0 * (-1.0f64).exp()).abs() < 1e-6);
/// assert!(map.k(Cell::new(1, 1)) > map.k(Cell::new(3, 0)));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct CostMap {
    width: u32,
    height: u32,
    zone: Vec<Zone>,
    k: Vec<f32>,
    /// Row-major squared centre distances to the nearest obstacle cell (the distance field it
    /// was built from, [`crate::distance::NO_OBSTACLE`] everywhere on a map without obstacles):
    /// the far field of the exact clearance queries of [`crate::clearance`].
    sq: Arc<Vec<u32>>,
    /// No cell is blocked and none costs extra (a map without obstacles and zones): every
    /// segment between cells on it is in sight and enters no cost, so the pruning's and the
    /// metrics' cell walks need not run.
    open: bool,
}

impl CostMap {
    /// The uniform view of a grid: obstacles blocked, everything else free at no extra cost.
    pub fn uniform(grid: &OccupancyGrid) -> Self {
        let zone = grid.blocked().iter().map(|&b| if b { Zone::Obstacle } else { Zone::Free }).collect();
        let sq = DistanceField::compute(grid, GridFrame::new(1.0, grid.height())).squared_shared();
        let open = !grid.blocked().iter().any(|&b| b);
        Self { width: grid.width(), height: grid.height(), zone, k: vec![0.0; grid.len()], sq, open }
    }

    /// The risk map of `grid` under `config`, with distances from `field` (computed for this grid).
    pub fn build(grid: &OccupancyGrid, field: &DistanceField, config: &RiskConfig) -> Result<Self, RiskError> {
        let mut map = Self { width: 0, height: 0, zone: Vec::new(), k: Vec::new(), sq: Arc::default(), open: false };
        map.rebuild(grid, field, config)?;
        Ok(map)
    }

    /// Rebuilds this cost map in place for `grid` (reusing its buffers); on error the map is left
    /// unchanged.
    pub fn rebuild(
        &mut self,
        grid: &OccupancyGrid,
        field: &DistanceField,
        config: &RiskConfig,
    ) -> Result<(), RiskError> {
        if (field.width(), field.height()) != (grid.width(), grid.height()) || field.squared().len() != grid.len() {
            return Err(RiskError::SizeMismatch {
                field_w: field.width(),
                field_h: field.height(),
                grid_w: grid.width(),
                grid_h: grid.height(),
            });
        }
        let (inner, outer) = config.widths_cells(field.frame().resolution_m)?;
        self.width = grid.width();
        self.height = grid.height();
        // Zones depend on the integer squared distance only: find the largest squared distance of
        // each zone once (exactly as `classify` decides), so the per-cell work is two compares.
        let inner_sq = last_sq_within(inner + CLASSIFY_EPS);
        let outer_sq = last_sq_within(inner + outer + CLASSIFY_EPS).max(inner_sq);
        // Exponential k per squared distance, tabulated when the outer zone is not huge.
        let table: Vec<f32> = match config.profile {
            CostProfile::Exponential { .. } if outer_sq - inner_sq <= 1 << 16 => {
                (inner_sq + 1..=outer_sq).map(|sq| config.classify((sq as f64).sqrt(), inner, outer).1).collect()
            }
            _ => Vec::new(),
        };
        let k_outer = |sq: u32| -> f32 {
            match config.profile {
                CostProfile::Constant => config.weight as f32,
                CostProfile::Exponential { .. } if !table.is_empty() => table[(sq - inner_sq - 1) as usize],
                CostProfile::Exponential { .. } => config.classify((sq as f64).sqrt(), inner, outer).1,
            }
        };
        self.width = grid.width();
        self.height = grid.height();
        self.zone.resize(grid.len(), Zone::Free);
        self.k.resize(grid.len(), 0.0);
        // The distances are the field's own (shared, not copied).
        self.sq = field.squared_shared();
        // Zones and costs surround obstacles: without one every cell is free at no cost.
        self.open = !field.has_obstacles();
        let classify = |sq: u32| -> (Zone, f32) {
            if sq == 0 {
                (Zone::Obstacle, 0.0)
            } else if sq <= inner_sq {
                (Zone::Inner, 0.0)
            } else if sq <= outer_sq {
                (Zone::Outer, k_outer(sq))
            } else {
                (Zone::Free, 0.0)
            }
        };
        let cells = field.squared().iter().zip(grid.blocked()).zip(self.zone.iter_mut().zip(self.k.iter_mut()));
        if outer_sq <= LOOKUP_MAX_SQ {
            // Every squared distance up to the outer edge looked up, everything beyond it free.
            let lookup: Vec<(Zone, f32)> = (0..=outer_sq).map(classify).collect();
            for ((&sq, &blocked), (zone, k)) in cells {
                let (z, c) = if sq > outer_sq { (Zone::Free, 0.0) } else { lookup[sq as usize] };
                (*zone, *k) = if blocked { (Zone::Obstacle, 0.0) } else { (z, c) };
            }
        } else {
            for ((&sq, &blocked), (zone, k)) in cells {
                (*zone, *k) = if blocked { (Zone::Obstacle, 0.0) } else { classify(sq) };
            }
        }
        Ok(())
    }

    /// The nearest cell (by Euclidean distance between centres) that a planner may enter, for
    /// suggestions such as "the start is in the inner zone: try (x, y)". `cell` itself when it is
    /// enterable; `None` when no cell of the map is. Ties go to the smaller row, then column.
    ///
    /// `cell` may lie off the map. Cost: rings of growing radius around `cell`, stopping as soon as
    /// no farther ring can hold a nearer cell.
    pub fn nearest_free(&self, cell: Cell) -> Option<Cell> {
        let (w, h) = (self.width as i64, self.height as i64);
        let (cx, cy) = (cell.x as i64, cell.y as i64);
        // Chebyshev distance from `cell` to the map rectangle, and to its farthest corner.
        let gap = |c: i64, n: i64| {
            if c < 0 {
                -c
            } else if c >= n {
                c - n + 1
            } else {
                0
            }
        };
        let r_min = gap(cx, w).max(gap(cy, h));
        let r_max = (cx.abs_diff(0).max(cx.abs_diff(w - 1))).max(cy.abs_diff(0).max(cy.abs_diff(h - 1))) as i64;
        let mut best: Option<(i64, i64, i64)> = None; // (d², y, x)
        let consider = |x: i64, y: i64, best: &mut Option<(i64, i64, i64)>| {
            if x < 0 || y < 0 || x >= w || y >= h {
                return;
            }
            if self.zone[(y * w + x) as usize].is_blocked() {
                return;
            }
            let cand = ((x - cx).pow(2) + (y - cy).pow(2), y, x);
            if best.is_none_or(|b| cand < b) {
                *best = Some(cand);
            }
        };
        for r in r_min..=r_max {
            if let Some((d2, _, _)) = best {
                if r * r > d2 {
                    break;
                }
            }
            if r == 0 {
                consider(cx, cy, &mut best);
                continue;
            }
            let (x_lo, x_hi) = ((cx - r).max(0), (cx + r).min(w - 1));
            for y in [cy - r, cy + r] {
                if (0..h).contains(&y) {
                    for x in x_lo..=x_hi {
                        consider(x, y, &mut best);
                    }
                }
            }
            let (y_lo, y_hi) = ((cy - r + 1).max(0), (cy + r - 1).min(h - 1));
            for x in [cx - r, cx + r] {
                if (0..w).contains(&x) {
                    for y in y_lo..=y_hi {
                        consider(x, y, &mut best);
                    }
                }
            }
        }
        best.map(|(_, y, x)| Cell::new(x as i32, y as i32))
    }

    /// Number of cells in each zone: `[free, outer, inner, obstacle]`.
    pub fn zone_counts(&self) -> [usize; 4] {
        let mut n = [0usize; 4];
        for &z in &self.zone {
            n[z as usize] += 1;
        }
        n
    }

    /// Assembles a cost map from per-cell zones and extra costs (row-major, same length).
    ///
    /// # Panics
    /// When either vector's length is not `width × height` (a programming error; nothing from the
    /// page reaches this).
    /// The distances of the clearance queries are computed from the [`Zone::Obstacle`] cells.
    pub fn from_parts(width: u32, height: u32, zone: Vec<Zone>, k: Vec<f32>) -> Self {
        assert_eq!(zone.len(), width as usize * height as usize);
        assert_eq!(k.len(), zone.len());
        let blocked: Vec<bool> = zone.iter().map(|&z| z == Zone::Obstacle).collect();
        let sq =
            DistanceField::compute_from_blocked(width, height, &blocked, GridFrame::new(1.0, height)).squared_shared();
        let open = zone.iter().all(|&z| z == Zone::Free) && k.iter().all(|&c| c == 0.0);
        Self { width, height, zone, k, sq, open }
    }

    /// Squared distance from the centre of an on-map cell to the centre of the nearest obstacle
    /// cell ([`crate::distance::NO_OBSTACLE`] on a map without obstacles); `None` off the map.
    ///
    /// # Units
    /// Cells squared.
    pub fn obstacle_distance_sq(&self, c: Cell) -> Option<u32> {
        if self.in_bounds(c) { Some(self.sq[self.index(c)]) } else { None }
    }

    /// True when the map has at least one obstacle cell.
    pub fn has_obstacles(&self) -> bool {
        self.sq.first().is_some_and(|&s| s != crate::distance::NO_OBSTACLE)
    }

    /// Width in cells.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in cells.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// True when the cell lies on the map.
    pub fn in_bounds(&self, c: Cell) -> bool {
        c.x >= 0 && c.y >= 0 && (c.x as u32) < self.width && (c.y as u32) < self.height
    }

    /// Row-major index of an in-bounds cell.
    pub fn index(&self, c: Cell) -> usize {
        c.y as usize * self.width as usize + c.x as usize
    }

    /// The cell at a row-major index.
    pub fn cell_at(&self, index: usize) -> Cell {
        Cell::new((index % self.width as usize) as i32, (index / self.width as usize) as i32)
    }

    /// The zone of a cell; cells off the map are obstacles.
    pub fn zone(&self, c: Cell) -> Zone {
        if self.in_bounds(c) { self.zone[self.index(c)] } else { Zone::Obstacle }
    }

    /// True when no planner may enter the cell (obstacle, inner zone, or off the map).
    pub fn is_blocked(&self, c: Cell) -> bool {
        self.zone(c).is_blocked()
    }

    /// The extra cost k(m) of entering a cell.
    ///
    /// # Units
    /// Cells of path length (the same unit as a straight move).
    pub fn k(&self, c: Cell) -> f64 {
        if self.in_bounds(c) { self.k[self.index(c)] as f64 } else { 0.0 }
    }

    /// Row-major zones.
    pub fn zones(&self) -> &[Zone] {
        &self.zone
    }

    /// Row-major extra costs.
    pub fn costs(&self) -> &[f32] {
        &self.k
    }

    /// True when no cell is blocked and none carries an extra cost (no obstacle, no zone): every
    /// segment between two cells of the map is then in sight and enters no cost.
    pub fn is_open(&self) -> bool {
        self.open
    }

    /// True when no cell carries an extra cost (the map is uniform for the planners).
    pub fn is_uniform(&self) -> bool {
        self.k.iter().all(|&k| k == 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn build(pic: &str, config: &RiskConfig) -> CostMap {
        let grid = OccupancyGrid::from_picture(pic).unwrap();
        let field = DistanceField::compute(&grid, GridFrame::new(0.05, grid.height()));
        CostMap::build(&grid, &field, config).unwrap()
    }

    #[test]
    fn zones_equal_the_classification_of_every_cell() {
        // Scattered obstacles on a 90 × 70 map; widths that use the lookup table and ones past it.
        let (w, h) = (90u32, 70u32);
        let mut state = 0x9e37_79b9u64;
        let blocked: Vec<bool> = (0..w * h)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                state % 97 == 0
            })
            .collect();
        let grid = OccupancyGrid::from_blocked(w, h, blocked).unwrap();
        let field = DistanceField::compute(&grid, GridFrame::new(0.05, h));
        for (inner, outer) in [(1.0, 2.0), (0.0, 0.0), (0.0, 3.7), (2.5, 3.3), (40.0, 80.0), (300.0, 1.0)] {
            for profile in [CostProfile::Constant, CostProfile::Exponential { decay: 0.3 }] {
                let config = RiskConfig {
                    inner_width: Width::cells(inner),
                    outer_width: Width::cells(outer),
                    profile,
                    weight: 2.0,
                };
                let map = CostMap::build(&grid, &field, &config).unwrap();
                for y in 0..h as i32 {
                    for x in 0..w as i32 {
                        let c = Cell::new(x, y);
                        let (zone, k) = config.classify(field.cell_distance(c), inner, outer);
                        assert_eq!((map.zone(c), map.k(c)), (zone, k as f64), "{c} at {inner} + {outer}");
                    }
                }
                assert_eq!(map.obstacle_distance_sq(Cell::new(3, 4)), Some(field.squared_cells(Cell::new(3, 4))));
            }
        }
    }

    #[test]
    fn no_zones_is_the_uniform_view() {
        let pic = "#...\n..#.\n....";
        let grid = OccupancyGrid::from_picture(pic).unwrap();
        assert_eq!(build(pic, &RiskConfig::NONE), CostMap::uniform(&grid));
    }

    #[test]
    fn a_map_without_obstacles_is_all_free() {
        let map = build("...\n...", &RiskConfig::default());
        assert_eq!(map.zone_counts(), [6, 0, 0, 0]);
        assert!(map.is_uniform());
    }

    #[test]
    fn exponential_cost_falls_from_the_inner_edge() {
        let config =
            RiskConfig { profile: CostProfile::Exponential { decay: 0.5 }, weight: 4.0, ..RiskConfig::default() };
        let map = build("#....", &config);
        let k: Vec<f64> = (0..5).map(|x| map.k(Cell::new(x, 0))).collect();
        assert_eq!(map.zone(Cell::new(1, 0)), Zone::Inner);
        // d = 2 and 3: k = 4 exp(−0.5 (d − 1)).
        assert!((k[2] - 4.0 * (-0.5f64).exp()).abs() < 1e-6, "{k:?}");
        assert!((k[3] - 4.0 * (-1.0f64).exp()).abs() < 1e-6, "{k:?}");
        assert_eq!(k[4], 0.0);
    }

    #[test]
    fn squared_thresholds_agree_with_the_sqrt_test() {
        for limit in
            [0.0, 0.5, 1.0, 1.0 + 1e-9, std::f64::consts::SQRT_2, 2.0, 2.0000000000000004, 7.3, 99.999, 300.5, f64::NAN]
        {
            let brute = (0..200_000u32).take_while(|&s| (s as f64).sqrt() <= limit).last().unwrap_or(0);
            assert_eq!(last_sq_within(limit), brute, "limit {limit}");
        }
        assert_eq!(last_sq_within(f64::INFINITY), crate::distance::NO_OBSTACLE - 1);
    }

    #[test]
    fn nearest_free_on_a_fully_blocked_map_is_none() {
        let map = build("##\n##", &RiskConfig::default());
        assert_eq!(map.nearest_free(Cell::new(0, 0)), None);
        assert_eq!(map.nearest_free(Cell::new(-50, 7)), None);
    }
}
