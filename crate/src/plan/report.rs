//! The measures of every stage of a plan over the whole route, with the definitions of
//! [`crate::metrics`]: the CLI prints them, the page's metrics table shows them, the tests check
//! them, all from this one function.

use super::{Leg, Plan, TebOutcome};
use crate::geom::Vec2;
use crate::grid::GridFrame;
use crate::metrics::{self, Report};
use crate::risk::CostMap;
use crate::threads;
use serde::{Deserialize, Serialize};

/// The stages a plan reports, in pipeline order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StageKind {
    /// The grid search's path of cells.
    Search,
    /// The pruned path (redundant points removed, refined, pulled taut).
    Pruned,
    /// The B-spline curve.
    Spline,
    /// The TEB trajectory.
    Teb,
}

/// How a stage came out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StageStatus {
    /// A result within every limit.
    Ok,
    /// A result that breaks a limit: shown, but never as if it were good.
    Infeasible,
    /// No result: see the problems.
    Failed,
    /// Switched off.
    Off,
}

/// One stage's row: measures over the whole route S → G1 → …
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StageReport {
    /// Which stage.
    pub stage: StageKind,
    /// How it came out.
    pub status: StageStatus,
    /// Path measures (absent when the stage gave no path). Nodes of the spline are its control
    /// points; of the TEB, its poses.
    pub metrics: Option<Report>,
    /// Search cost: length plus the k of every cell entered (search stage only).
    ///
    /// # Units
    /// Cells.
    pub cost: Option<f64>,
    /// Cells expanded (JPS: jump points) over all legs (search stage only).
    pub expanded: Option<usize>,
    /// JPS jump scans over all legs (search stage only).
    pub jump_scans: Option<usize>,
    /// Travel time of the trajectory (TEB only).
    ///
    /// # Units
    /// Seconds.
    pub time_s: Option<f64>,
    /// Largest wheel speed |V_L|, |V_R| on the trajectory (TEB only; Eq. 6).
    ///
    /// # Units
    /// Metres per second.
    pub max_wheel_speed_mps: Option<f64>,
    /// This stage's own time over all legs, by the caller's clock.
    ///
    /// # Units
    /// Microseconds.
    pub micros: f64,
    /// What broke or failed, in words (empty when `status` is ok).
    pub problems: Vec<String>,
    /// How much of the route the result covers (TEB only: it looks a horizon ahead per leg).
    pub coverage: Option<Coverage>,
}

/// How much of the route a stage's result covers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Coverage {
    /// Length of the route the result covers, summed over legs.
    ///
    /// # Units
    /// Metres.
    pub covered_m: f64,
    /// Length of the whole route the stage was given.
    ///
    /// # Units
    /// Metres.
    pub route_m: f64,
    /// Legs covered only up to the horizon.
    pub partial_legs: usize,
}

impl Coverage {
    /// Whether every leg is covered whole.
    pub fn is_whole(&self) -> bool {
        self.partial_legs == 0
    }

    /// In words, for a note beside the stage's figures (`None` when whole).
    pub fn describe(&self) -> Option<String> {
        (!self.is_whole()).then(|| {
            format!(
                "covers {:.1} m of the route's {:.1} m: {} leg{} longer than the horizon \
                 (stages.teb_horizon_m) {} followed that far only, as a local planner looks ahead; \
                 length and travel time are of the covered part (a horizon of 0 covers every leg whole)",
                self.covered_m,
                self.route_m,
                self.partial_legs,
                if self.partial_legs == 1 { "" } else { "s" },
                if self.partial_legs == 1 { "is" } else { "are" },
            )
        })
    }
}

/// Every stage's row, in pipeline order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanReport {
    /// Search, pruned, spline, TEB.
    pub stages: Vec<StageReport>,
}

impl PlanReport {
    /// The row of one stage.
    pub fn stage(&self, kind: StageKind) -> Option<&StageReport> {
        self.stages.iter().find(|s| s.stage == kind)
    }
}

fn row(stage: StageKind) -> StageReport {
    StageReport {
        stage,
        status: StageStatus::Ok,
        metrics: None,
        cost: None,
        expanded: None,
        jump_scans: None,
        time_s: None,
        max_wheel_speed_mps: None,
        micros: 0.0,
        problems: Vec::new(),
        coverage: None,
    }
}

/// Appends `pts` to `out`, leaving out the first point when it repeats the last one (where one
/// leg ends and the next begins).
fn chain(out: &mut Vec<Vec2>, pts: impl IntoIterator<Item = Vec2>) {
    let mut it = pts.into_iter().peekable();
    if let (Some(last), Some(first)) = (out.last(), it.peek())
        && (*last - *first).length() < 1e-12
    {
        it.next();
    }
    out.extend(it);
}

impl Plan {
    /// Measures every stage over the whole route on `map` (whose obstacle cells define the
    /// clearance) in `frame`.
    pub fn report(&self, map: &CostMap, frame: GridFrame) -> PlanReport {
        report_legs(&self.legs, map, frame)
    }
}

/// [`Plan::report`] over any run of consecutive legs (one leg alone, for a per-leg table).
///
/// On a long route (a maze's 1 km path has ~10⁵ spline samples) the spline's row is measured on
/// a second thread beside the other three (native builds; the numbers are the same either way).
pub fn report_legs(legs: &[Leg], map: &CostMap, frame: GridFrame) -> PlanReport {
    report_legs_from(legs, map, frame, PARALLEL_MIN_SAMPLES)
}

/// [`report_legs`], measuring the spline on a thread of its own from `parallel_min` samples.
fn report_legs_from(legs: &[Leg], map: &CostMap, frame: GridFrame, parallel_min: usize) -> PlanReport {
    let this = LegsView { legs };
    let samples: usize = legs.iter().map(|l| l.smooth.as_ref().map_or(0, |s| s.samples.len())).sum();
    let others = || [search_row(&this, map, frame), pruned_row(&this, map, frame), teb_row(&this, map, frame)];
    let spline = || spline_row(&this, map, frame);
    let ([search, pruned, teb], spline) =
        if samples >= parallel_min { threads::join(others, spline) } else { (others(), spline()) };
    PlanReport { stages: vec![search, pruned, spline, teb] }
}

/// Spline samples from which [`report_legs`] measures the spline on a thread of its own: about
/// a millisecond of work, far above the cost of starting a thread.
const PARALLEL_MIN_SAMPLES: usize = 20_000;

/// The search stage's row: the grid path's measures, cost and expansions.
fn search_row(this: &LegsView, map: &CostMap, frame: GridFrame) -> StageReport {
    let res = frame.resolution_m;
    let mut search = row(StageKind::Search);
    let cells = this.search_cells();
    let mut m = metrics::cells(&cells, map).report(res);
    m.expanded = Some(this.legs.iter().map(|l| l.search.stats.expanded).sum());
    search.metrics = Some(m);
    search.cost = Some(this.cost());
    search.expanded = m.expanded;
    search.jump_scans = Some(this.legs.iter().map(|l| l.search.stats.jump_scans).sum());
    search.micros = this.legs.iter().map(|l| l.micros.search).sum();
    search
}

/// The pruning stage's row: the pulled path's measures.
fn pruned_row(this: &LegsView, map: &CostMap, frame: GridFrame) -> StageReport {
    let res = frame.resolution_m;
    let mut pruned = row(StageKind::Pruned);
    let mut pts = Vec::new();
    for l in this.legs {
        chain(&mut pts, l.pruned.points.iter().copied());
    }
    pruned.metrics = Some(metrics::polyline(&pts, map).report(res));
    pruned.micros = this.legs.iter().map(|l| l.micros.prune).sum();
    pruned
}

/// The spline stage's row: the curve's length, clearance, risk cost and curvature, and the
/// turning of its control polygon.
fn spline_row(this: &LegsView, map: &CostMap, frame: GridFrame) -> StageReport {
    let res = frame.resolution_m;
    let to_grid = |p: crate::geom::Point| frame.world_to_grid(p);
    let mut spline = row(StageKind::Spline);
    spline.micros = this.legs.iter().map(|l| l.micros.spline).sum();
    let mut samples = Vec::new();
    let mut control_points = Vec::new();
    let mut control = 0;
    let mut curvature: Option<f64> = None;
    for l in this.legs {
        match &l.smooth {
            Ok(s) => {
                chain(&mut samples, s.samples.iter().map(|x| to_grid(x.pos)));
                chain(&mut control_points, s.spline.control_points().into_iter().map(to_grid));
                control += s.control_source.len();
                if let Some(k) = metrics::max_abs_curvature(&s.samples) {
                    curvature = Some(curvature.map_or(k, |c: f64| c.max(k)));
                }
            }
            Err(e) => {
                spline.status = StageStatus::Failed;
                spline.problems.push(e.to_string());
            }
        }
    }
    if spline.status == StageStatus::Ok {
        // Length, clearance, risk cost and curvature of the curve itself; nodes and turning
        // angles at its control polygon (the paper's Table 1 counts a spline by its points).
        let mut m = metrics::polyline(&samples, map).report(res);
        // Only the turning of the control polygon is reported: no clearance or risk cost
        // is measured for it.
        let poly = metrics::turns(&control_points);
        m.nodes = control;
        m.avg_turn_deg = poly.avg_turn_rad.to_degrees();
        m.avg_turn_turning_deg = poly.avg_turn_turning_rad.to_degrees();
        m.turning_vertices = poly.turning_vertices;
        m.max_turn_deg = poly.max_turn_rad.to_degrees();
        m.max_curvature_per_m = curvature;
        spline.metrics = Some(m);
    }
    spline
}

/// The TEB stage's row: the trajectory's measures, travel time, wheel speeds and coverage.
fn teb_row(this: &LegsView, map: &CostMap, frame: GridFrame) -> StageReport {
    let res = frame.resolution_m;
    let to_grid = |p: crate::geom::Point| frame.world_to_grid(p);
    let mut teb = row(StageKind::Teb);
    teb.micros = this.legs.iter().map(|l| l.micros.teb).sum();
    let mut poses = Vec::new();
    let (mut time_s, mut wheel, mut ran, mut off) = (0.0, 0.0f64, false, true);
    let mut coverage = Coverage { covered_m: 0.0, route_m: 0.0, partial_legs: 0 };
    for l in this.legs {
        match &l.teb {
            TebOutcome::Off => {}
            TebOutcome::Skipped => off = false,
            TebOutcome::Ran(t) => {
                off = false;
                ran = true;
                chain(&mut poses, t.trajectory.points.iter().map(|p| to_grid(p.pose.pos)));
                time_s += t.trajectory.duration_s();
                coverage.covered_m += t.covered_m;
                coverage.route_m += t.path_m;
                coverage.partial_legs += usize::from(!t.is_whole());
                for p in &t.trajectory.points {
                    wheel = wheel.max(p.wheels.left_mps.abs()).max(p.wheels.right_mps.abs());
                }
                if !t.problems.is_empty() {
                    teb.status = StageStatus::Infeasible;
                    teb.problems.extend(t.problems.iter().cloned());
                }
            }
            TebOutcome::Failed(e) => {
                off = false;
                teb.status = StageStatus::Failed;
                teb.problems.push(e.to_string());
            }
        }
    }
    if off {
        teb.status = StageStatus::Off;
    } else if ran && teb.status != StageStatus::Failed {
        let mut m = metrics::polyline(&poses, map).report(res);
        m.micros = None;
        teb.metrics = Some(m);
        teb.time_s = Some(time_s);
        teb.max_wheel_speed_mps = Some(wheel);
        teb.coverage = Some(coverage);
    }
    teb
}

/// The legs being measured, with the route-wide helpers [`Plan`] has.
struct LegsView<'a> {
    legs: &'a [Leg],
}

impl LegsView<'_> {
    fn search_cells(&self) -> Vec<crate::geom::Cell> {
        let mut out = Vec::new();
        for l in self.legs {
            let skip = usize::from(!out.is_empty());
            out.extend(l.search.path.cells.iter().skip(skip));
        }
        out
    }

    fn cost(&self) -> f64 {
        crate::geom::sum(self.legs.iter().map(|l| l.search.path.cost))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Cell;
    use crate::grid::OccupancyGrid;
    use crate::plan::{PlannerConfig, plan};

    #[test]
    fn the_spline_row_measured_on_its_own_thread_is_the_same_and_in_its_place() {
        let mut grid = OccupancyGrid::new(40, 30).unwrap();
        for y in 10..18 {
            for x in 15..22 {
                grid.set_blocked(Cell::new(x, y), true);
            }
        }
        let frame = GridFrame::new(0.05, grid.height());
        let goals = [Cell::new(37, 27), Cell::new(3, 26)];
        let p = plan(&grid, frame, Cell::new(2, 2), &goals, &PlannerConfig::default()).unwrap();
        let map = CostMap::uniform(&grid);
        let together = report_legs_from(&p.legs, &map, frame, 0);
        let in_turn = report_legs_from(&p.legs, &map, frame, usize::MAX);
        assert_eq!(together, in_turn);
        let kinds: Vec<StageKind> = together.stages.iter().map(|s| s.stage).collect();
        assert_eq!(kinds, [StageKind::Search, StageKind::Pruned, StageKind::Spline, StageKind::Teb]);
        assert!(together.stages.iter().all(|s| s.metrics.is_some()), "{together:?}");
    }
}
