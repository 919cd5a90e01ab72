//! The one pipeline: risk map → grid search → redundant-point removal (with refinement and
//! corner pulling where enabled) → cubic B-spline → Timed Elastic Band (the paper's sections
//! 2.2–2.5). The page, the CLI, `amrplan table1`, the simulation's global planner and the tests
//! all call it, so what a student sees is what the tests check.
//!
//! - [`PlannerConfig`] is the only settings schema ([`config`]).
//! - [`Planner`] holds a map, its distance field and risk map, and the reusable scratch of the
//!   search and the TEB: edits and settings changes rebuild only what they touch, and
//!   [`Planner::plan`] runs S → G1 → G2 → … ([`Leg`] per goal).
//! - [`plan`] is the one-call form for a map you have in hand.
//! - [`Plan::report`] measures every stage with the same definitions ([`report`]).
//!
//! The core reads no clock: [`Planner::plan`] leaves stage times at 0, and
//! [`Planner::plan_timed`] takes the caller's clock (µs) — `Instant` in the CLI,
//! `performance.now` on the page, a counter in tests.
//!
//! Later stages never hide a failure: a leg whose spline or TEB failed keeps its error
//! ([`Leg::smooth`] is a `Result`, [`TebOutcome::Failed`]), and [`Plan::first_problem`] gives it
//! to callers that want all or nothing.

pub mod config;
mod leg;
mod planner;
pub mod report;
mod teb_stage;

pub use config::{PlannerConfig, SettingsError, Stages};
pub use leg::{LegRecording, run_leg};
pub use planner::{PlanContext, PlanOptions, Planner, Recording};
pub use report::{Coverage, PlanReport, StageKind, StageReport, StageStatus, report_legs};
pub use teb_stage::{TebLeg, TebOutcome};

pub use crate::risk::RiskConfig;
pub use crate::search::{Algorithm, SearchConfig};

use crate::distance::DistanceField;
use crate::geom::Cell;
use crate::grid::{GridFrame, OccupancyGrid};
use crate::limits::LimitError;
use crate::prune::PruneError;
use crate::prune::PrunedPath;
use crate::risk::{CostMap, RiskError};
use crate::search::{SearchError, SearchOutcome};
use crate::spline::{SmoothPath, SplineError};
use crate::teb::TebError;

/// Why a plan could not be made; each stage's own error is kept, so callers can match it
/// (e.g. [`SearchError::Unreachable`] through [`PlanError::is_unreachable`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A route was asked for without any goal.
    #[error("a route needs at least one goal; place G1 (CLI: add --goal X,Y)")]
    NoGoals,
    /// The map frame has an unusable cell size.
    #[error(
        "the map resolution is {} m per cell; give a positive number of metres per cell (at most 1000)",
        crate::geom::ShownNumber(*.0)
    )]
    BadResolution(f64),
    /// The settings could not be read.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// More goals than the limits allow.
    #[error(transparent)]
    Limit(#[from] LimitError),
    /// The risk settings are out of range, or the risk map could not be built.
    #[error(transparent)]
    Risk(#[from] RiskError),
    /// The search settings are unusable (an inadmissible heuristic).
    #[error("search settings: {0}")]
    SearchSettings(SearchError),
    /// The B-spline settings are out of range.
    #[error("B-spline settings: {0}")]
    SplineSettings(SplineError),
    /// The TEB settings are out of range.
    #[error(transparent)]
    TebSettings(TebError),
    /// A leg's search failed (no path, an endpoint blocked or off the map).
    #[error("{}{source}", leg_prefix(*leg, *legs))]
    Search {
        /// 0-based leg (the leg to goal `leg + 1`).
        leg: usize,
        /// Number of legs in the route.
        legs: usize,
        /// The search's error.
        source: SearchError,
    },
    /// Redundant-point removal refused its settings.
    #[error(transparent)]
    Prune(#[from] PruneError),
    /// A leg's B-spline could not be made.
    #[error("{}B-spline: {source}", leg_prefix(*leg, *legs))]
    Spline {
        /// 0-based leg.
        leg: usize,
        /// Number of legs in the route.
        legs: usize,
        /// The spline's error.
        source: SplineError,
    },
    /// A leg's TEB could not run (invalid input or a robot that cannot fit).
    #[error("{}TEB: {source}", leg_prefix(*leg, *legs))]
    Teb {
        /// 0-based leg.
        leg: usize,
        /// Number of legs in the route.
        legs: usize,
        /// What went wrong.
        source: TebStageError,
    },
}

/// Why the TEB stage of a leg did not produce a trajectory.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TebStageError {
    /// The optimiser refused its configuration or input.
    #[error(transparent)]
    Optimizer(#[from] TebError),
    /// The robot is wider than the room the path leaves it: said before optimising.
    #[error(
        "the robot does not fit: it needs {needed_m:.2} m from its centre to an obstacle (half its width), but the smoothed path passes {clearance_m:.2} m from one near ({x_m:.2} m, {y_m:.2} m); widen the gap, make the cells smaller or the robot narrower"
    )]
    DoesNotFit {
        /// Half the robot's width (footprint radius or half the track width, whichever is more).
        ///
        /// # Units
        /// Metres.
        needed_m: f64,
        /// The path's smallest clearance.
        ///
        /// # Units
        /// Metres.
        clearance_m: f64,
        /// Where, world x.
        ///
        /// # Units
        /// Metres.
        x_m: f64,
        /// Where, world y.
        ///
        /// # Units
        /// Metres.
        y_m: f64,
    },
}

fn leg_prefix(leg: usize, legs: usize) -> String {
    if legs > 1 { format!("leg to G{}: ", leg + 1) } else { String::new() }
}

impl PlanError {
    /// True when a leg has no path at all (the goal is walled off), as opposed to bad input.
    pub fn is_unreachable(&self) -> bool {
        matches!(self, PlanError::Search { source: SearchError::Unreachable { .. }, .. })
    }
}

/// The distance field and the risk map of one map.
#[derive(Clone, Debug)]
pub struct RiskStage {
    /// Exact Euclidean distance transform of the obstacle cells.
    pub distance: DistanceField,
    /// The inner-zone width, the clearance every planned path keeps.
    ///
    /// # Units
    /// Cells.
    pub inner_width_cells: f64,
    /// Zones and k(m) of every cell.
    pub cost_map: CostMap,
}

impl RiskStage {
    /// Builds the distance field and the risk map of `grid` in `frame` with `cfg.risk`.
    pub fn build(grid: &OccupancyGrid, frame: GridFrame, cfg: &PlannerConfig) -> Result<Self, PlanError> {
        check_resolution(frame.resolution_m)?;
        let (inner_width_cells, _) = cfg.risk.widths_cells(frame.resolution_m)?;
        let distance = DistanceField::compute(grid, frame);
        let cost_map = CostMap::build(grid, &distance, &cfg.risk)?;
        Ok(RiskStage { distance, inner_width_cells, cost_map })
    }
}

fn check_resolution(r: f64) -> Result<(), PlanError> {
    if r.is_finite() && r > 0.0 && r <= 1e3 { Ok(()) } else { Err(PlanError::BadResolution(r)) }
}

/// Stage times of one leg, by the caller's clock (0 from [`Planner::plan`]).
///
/// # Units
/// Microseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegMicros {
    /// Grid search.
    pub search: f64,
    /// Redundant-point removal, refinement, corner pulling.
    pub prune: f64,
    /// B-spline.
    pub spline: f64,
    /// Timed Elastic Band.
    pub teb: f64,
}

/// One start → goal leg: every stage's output.
#[derive(Clone, Debug)]
pub struct Leg {
    /// Start cell.
    pub start: Cell,
    /// Goal cell.
    pub goal: Cell,
    /// The grid search's result (path of cells, cost, statistics, trace).
    pub search: SearchOutcome,
    /// The pruned path: kept indices, refined cells and the taut points.
    pub pruned: PrunedPath,
    /// The smoothed curve, or why there is none (the pruned path still stands).
    pub smooth: Result<SmoothPath, SplineError>,
    /// The TEB trajectory of this leg, or why there is none.
    pub teb: TebOutcome,
    /// Stage times.
    pub micros: LegMicros,
}

/// The result of a plan: one leg per goal.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The legs S → G1, G1 → G2, …
    pub legs: Vec<Leg>,
    /// Time to build the distance field and risk map when this plan had to, µs (0 otherwise).
    pub risk_micros: f64,
}

impl Plan {
    /// The first stage failure of any leg (a spline that could not be made, a TEB that could not
    /// run), for callers that want every stage or nothing. A TEB that ran but broke a limit is
    /// not a failure here: it is reported by [`Plan::report`] as infeasible.
    pub fn first_problem(&self) -> Option<PlanError> {
        let legs = self.legs.len();
        self.legs.iter().enumerate().find_map(|(leg, l)| {
            if let Err(e) = &l.smooth {
                return Some(PlanError::Spline { leg, legs, source: e.clone() });
            }
            match &l.teb {
                TebOutcome::Failed(e) => Some(PlanError::Teb { leg, legs, source: e.clone() }),
                _ => None,
            }
        })
    }

    /// The search path over all legs (each leg's start cell after the first left out).
    pub fn search_cells(&self) -> Vec<Cell> {
        let mut out = Vec::new();
        for l in &self.legs {
            let skip = usize::from(!out.is_empty());
            out.extend(l.search.path.cells.iter().skip(skip));
        }
        out
    }

    /// Total search cost over all legs (length plus risk cost).
    ///
    /// # Units
    /// Cells.
    pub fn cost(&self) -> f64 {
        crate::geom::sum(self.legs.iter().map(|l| l.search.path.cost))
    }
}

/// Plans `start → goals[0] → goals[1] → …` on `grid` with `cfg`: every stage, no timing.
///
/// ```
/// use amrplan::{geom::Cell, grid::{GridFrame, OccupancyGrid}, plan::{plan, PlannerConfig}};
/// let grid = OccupancyGrid::from_picture("
///     ..........
///     ..........
///     ....##....
///     ....##....
///     ..........
///     ..........
/// ").unwrap();
/// let p = plan(&grid, GridFrame::new(0.1, 6), Cell::new(0, 3), &[Cell::new(9, 2)], &PlannerConfig::default()).unwrap();
/// let leg = &p.legs[0];
/// assert_eq!(leg.pruned.cells.first(), Some(&Cell::new(0, 3)));
/// assert_eq!(leg.pruned.cells.last(), Some(&Cell::new(9, 2)));
/// assert!(leg.pruned.points.len() <= leg.search.path.cells.len());
/// assert!(leg.smooth.is_ok());
/// ```
pub fn plan(
    grid: &OccupancyGrid,
    frame: GridFrame,
    start: Cell,
    goals: &[Cell],
    cfg: &PlannerConfig,
) -> Result<Plan, PlanError> {
    let mut planner = Planner::new(grid.clone(), frame, cfg.clone())?;
    planner.plan(start, goals, &PlanOptions::default())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;

    fn counter() -> impl FnMut() -> f64 {
        let mut t = 0.0;
        move || {
            t += 10.0;
            t
        }
    }

    #[test]
    fn stages_are_timed_with_the_callers_clock() {
        let grid = OccupancyGrid::new(8, 8).unwrap();
        let mut planner = Planner::new(grid, GridFrame::new(0.1, 8), PlannerConfig::default()).unwrap();
        let mut clock = counter();
        let p = planner.plan_timed(Cell::new(0, 0), &[Cell::new(7, 7)], &PlanOptions::default(), &mut clock).unwrap();
        let m = p.legs[0].micros;
        assert_eq!((m.search, m.prune, m.spline, m.teb), (10.0, 10.0, 10.0, 10.0));
        assert_eq!(p.legs[0].pruned.cells, vec![Cell::new(0, 0), Cell::new(7, 7)]);
        assert_eq!(p.legs[0].pruned.points, vec![Vec2::new(0.5, 0.5), Vec2::new(7.5, 7.5)]);
        let untimed = planner.plan(Cell::new(0, 0), &[Cell::new(7, 7)], &PlanOptions::default()).unwrap();
        assert_eq!(untimed.legs[0].micros, LegMicros::default());
    }

    #[test]
    fn degenerate_plans() {
        let grid = OccupancyGrid::from_picture("...\n.#.\n...").unwrap();
        let frame = GridFrame::new(1.0, 3);
        let cfg = PlannerConfig { risk: RiskConfig::NONE, ..PlannerConfig::default() };
        let same = plan(&grid, frame, Cell::new(0, 0), &[Cell::new(0, 0)], &cfg).unwrap();
        assert_eq!(same.legs[0].pruned.cells, vec![Cell::new(0, 0)]);
        assert_eq!(same.legs[0].smooth.as_ref().map(|s| s.samples.len()).ok(), Some(1));
        assert!(matches!(same.legs[0].teb, TebOutcome::Skipped), "{:?}", same.legs[0].teb);
        assert!(matches!(
            plan(&grid, frame, Cell::new(1, 1), &[Cell::new(0, 0)], &cfg),
            Err(PlanError::Search { leg: 0, .. })
        ));
        assert!(matches!(plan(&grid, frame, Cell::new(0, 0), &[], &cfg), Err(PlanError::NoGoals)));
        let wall = OccupancyGrid::from_picture(".#.\n.#.\n.#.").unwrap();
        let none = plan(&wall, frame, Cell::new(0, 0), &[Cell::new(2, 2)], &cfg).unwrap_err();
        assert!(none.is_unreachable(), "{none:?}");
        let tiny = OccupancyGrid::new(1, 1).unwrap();
        assert!(plan(&tiny, GridFrame::new(1.0, 1), Cell::new(0, 0), &[Cell::new(0, 0)], &cfg).is_ok());
        let bad = plan(&grid, GridFrame::new(0.0, 3), Cell::new(0, 0), &[Cell::new(2, 2)], &cfg);
        assert!(matches!(bad, Err(PlanError::BadResolution(_))));
        let route = plan(&grid, frame, Cell::new(0, 0), &[Cell::new(2, 2), Cell::new(0, 2)], &cfg).unwrap();
        assert_eq!(route.legs.len(), 2);
        assert_eq!(route.legs[1].start, Cell::new(2, 2));
        let two = plan(&wall, frame, Cell::new(0, 0), &[Cell::new(0, 2), Cell::new(2, 2)], &cfg).unwrap_err();
        assert!(two.to_string().starts_with("leg to G2: "), "{two}");
    }
}
