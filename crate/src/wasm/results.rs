//! The answers the page gets, converted from the core's: [`PlanResult`] is the core's
//! [`crate::plan::PlanReport`] row for row in the page's camelCase, and [`PlanView`] the plan's
//! paths as flat arrays in fractional cells (cell centres at +0.5, rows from the top: the canvas
//! frame). No measure is computed here.

use crate::geom::Point;
use crate::grid::GridFrame;
use crate::io::movingai::Query;
use crate::plan::{Plan, PlanError, PlanReport, StageKind, StageStatus, TebOutcome};
use crate::search::Algorithm;
use serde::Serialize;

/// One stage's row of the metrics table: the core's [`crate::plan::StageReport`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct StageMetrics {
    /// Stage name: `search`, `pruned`, `spline`, `teb`.
    pub stage: String,
    /// `ok`, `infeasible`, `failed` or `off`.
    pub status: String,
    /// Number of path nodes (Table 1 "nodes"; control points of the spline, poses of the TEB).
    pub nodes: usize,
    /// Path length, cells.
    pub length_cells: f64,
    /// Path length, metres.
    pub length_m: f64,
    /// Start-to-goal distance (the lower bound of any length), cells.
    pub straight_line_cells: f64,
    /// Mean heading change over all interior vertices, degrees ([`crate::metrics`]).
    pub avg_turn_deg: f64,
    /// Average turning angle over the vertices that turn (the Table 1 column), degrees.
    pub avg_turn_turning_deg: f64,
    /// Vertices where the heading changes.
    pub turning_vertices: usize,
    /// Risk cost: length plus the k of every cell the path enters (the search's measure), cells.
    pub risk_cost_cells: f64,
    /// Total turning, degrees.
    pub total_turn_deg: f64,
    /// Largest turn at one vertex, degrees.
    pub max_turn_deg: f64,
    /// Search cost g of the whole route (length plus risk cost), cells; search stage only.
    pub cost: f64,
    /// Cells expanded by the search; search stage only.
    pub expanded: usize,
    /// Smallest distance from the path to an obstacle-cell centre, cells; `None` without
    /// obstacles.
    pub min_clearance_cells: Option<f64>,
    /// Largest curvature, 1/m (sampled curves).
    pub max_curvature_per_m: Option<f64>,
    /// Travel time of the trajectory, s; TEB only.
    pub time_s: Option<f64>,
    /// Largest wheel speed, m/s; TEB only.
    pub max_wheel_speed_mps: Option<f64>,
    /// Whether the stage's result keeps every limit (TEB) or exists (spline).
    pub feasible: Option<bool>,
    /// This stage's time, ms.
    pub compute_ms: f64,
    /// What broke or failed.
    pub problems: Vec<String>,
    /// Length of the route the result covers, m (TEB only: it looks a horizon ahead per leg).
    pub covered_m: Option<f64>,
    /// Length of the whole route the stage was given, m (TEB only).
    pub route_m: Option<f64>,
    /// When the result covers the route only in part: what, in words (TEB beyond its horizon).
    pub partial: Option<String>,
}

/// The answer of [`super::Session::plan`]: the metrics of every stage, or why there is no path.
#[derive(Clone, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PlanResult {
    /// True when every leg start → G1 → G2 … was found.
    pub ok: bool,
    /// The core's message when planning failed (the page shows it and keeps the previous result).
    pub error: Option<String>,
    /// True when the failure is a goal walled off (not bad input).
    pub unreachable: bool,
    /// Which algorithm ran.
    pub algorithm: Option<Algorithm>,
    /// Search cost of each leg, cells.
    pub leg_costs: Vec<f64>,
    /// Total search cost over all legs, cells.
    pub cost: f64,
    /// Cells (JPS: jump points) expanded over all legs.
    pub expanded: usize,
    /// JPS jump scans over all legs (0 for the others).
    pub jump_scans: usize,
    /// Whether the search was recorded for the timeline.
    pub traced: bool,
    /// One row per stage, in pipeline order.
    pub stages: Vec<StageMetrics>,
    /// Why smoothing gave no curve (the pruned path is still shown), if it did not.
    pub spline_error: Option<String>,
    /// Why the TEB gave no trajectory, or what it broke, if anything.
    pub teb_error: Option<String>,
    /// Band snapshots recorded for the timeline.
    pub teb_snapshots: usize,
    /// Every stage's time together, ms.
    pub total_ms: f64,
}

fn name(kind: StageKind) -> &'static str {
    match kind {
        StageKind::Search => "search",
        StageKind::Pruned => "pruned",
        StageKind::Spline => "spline",
        StageKind::Teb => "teb",
    }
}

fn status(s: StageStatus) -> &'static str {
    match s {
        StageStatus::Ok => "ok",
        StageStatus::Infeasible => "infeasible",
        StageStatus::Failed => "failed",
        StageStatus::Off => "off",
    }
}

impl PlanResult {
    /// The page's answer for a failed plan.
    pub fn failed(e: &PlanError, algorithm: Algorithm) -> Self {
        PlanResult {
            error: Some(e.to_string()),
            unreachable: e.is_unreachable(),
            algorithm: Some(algorithm),
            ..PlanResult::default()
        }
    }

    /// The page's answer for `plan`, whose stages were measured as `report`.
    pub fn of(plan: &Plan, report: &PlanReport, algorithm: Algorithm, traced: bool) -> Self {
        let stages: Vec<StageMetrics> = report
            .stages
            .iter()
            .filter(|s| s.status != StageStatus::Off)
            .map(|s| {
                let m = s.metrics.unwrap_or_else(empty_report);
                StageMetrics {
                    stage: name(s.stage).into(),
                    status: status(s.status).into(),
                    nodes: m.nodes,
                    length_cells: m.length_cells,
                    length_m: m.length_m,
                    straight_line_cells: m.straight_line_cells,
                    avg_turn_deg: m.avg_turn_deg,
                    avg_turn_turning_deg: m.avg_turn_turning_deg,
                    turning_vertices: m.turning_vertices,
                    risk_cost_cells: m.risk_cost_cells,
                    total_turn_deg: m.total_turn_deg,
                    max_turn_deg: m.max_turn_deg,
                    cost: s.cost.unwrap_or(0.0),
                    expanded: s.expanded.unwrap_or(0),
                    min_clearance_cells: m.min_clearance_cells.is_finite().then_some(m.min_clearance_cells),
                    max_curvature_per_m: m.max_curvature_per_m,
                    time_s: s.time_s,
                    max_wheel_speed_mps: s.max_wheel_speed_mps,
                    feasible: matches!(s.stage, StageKind::Teb | StageKind::Spline)
                        .then_some(s.status == StageStatus::Ok),
                    compute_ms: s.micros / 1e3,
                    problems: s.problems.clone(),
                    covered_m: s.coverage.map(|c| c.covered_m),
                    route_m: s.coverage.map(|c| c.route_m),
                    partial: s.coverage.and_then(|c| c.describe()),
                }
            })
            .collect();
        let stage_problem =
            |k: StageKind| report.stage(k).filter(|s| !s.problems.is_empty()).map(|s| s.problems.join("; "));
        PlanResult {
            ok: true,
            error: None,
            unreachable: false,
            algorithm: Some(algorithm),
            leg_costs: plan.legs.iter().map(|l| l.search.path.cost).collect(),
            cost: plan.cost(),
            expanded: plan.legs.iter().map(|l| l.search.stats.expanded).sum(),
            jump_scans: plan.legs.iter().map(|l| l.search.stats.jump_scans).sum(),
            traced,
            total_ms: stages.iter().map(|s| s.compute_ms).sum(),
            stages,
            spline_error: stage_problem(StageKind::Spline),
            teb_error: stage_problem(StageKind::Teb),
            teb_snapshots: plan
                .legs
                .first()
                .map_or(0, |l| if let TebOutcome::Ran(t) = &l.teb { t.history.len() } else { 0 }),
        }
    }
}

/// The measures of a stage row without a path: zero, and no clearance.
fn empty_report() -> crate::metrics::Report {
    crate::metrics::Report {
        nodes: 0,
        length_cells: 0.0,
        length_m: 0.0,
        straight_line_cells: 0.0,
        straight_line_m: 0.0,
        avg_turn_deg: 0.0,
        avg_turn_turning_deg: 0.0,
        turning_vertices: 0,
        risk_cost_cells: 0.0,
        max_turn_deg: 0.0,
        total_turn_deg: 0.0,
        min_clearance_cells: f64::INFINITY,
        min_clearance_m: f64::INFINITY,
        max_curvature_per_m: None,
        expanded: None,
        micros: None,
    }
}

/// A plan's paths as the flat arrays the page draws, in fractional cells.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanView {
    /// Search path over all legs, `[x0, y0, x1, y1, ...]` cells.
    pub search: Vec<i32>,
    /// JPS jump points / A* turning cells over all legs, flat cells.
    pub waypoints: Vec<i32>,
    /// Pruned path over all legs, flat fractional cells.
    pub pruned: Vec<f64>,
    /// B-spline samples over all legs (empty when a leg has no curve), flat fractional cells.
    pub spline: Vec<f64>,
    /// TEB trajectory over all legs, `[x, y, theta_rad, t_s, ...]` with x, y in fractional
    /// cells, theta in the world frame, t from the start.
    pub teb: Vec<f64>,
    /// Whether the TEB trajectory breaks a limit (the page draws it dashed and grey).
    pub teb_infeasible: bool,
    /// The first band after every TEB iteration: `[n, x0, y0, ..., n, ...]` fractional cells.
    pub teb_history: Vec<f64>,
    /// The recorded searches: flat `[kind, from, to, ...]` triples (see the search trace).
    pub trace: Vec<u32>,
}

impl PlanView {
    /// The arrays of `plan` in `frame`.
    pub fn of(plan: &Plan, frame: GridFrame) -> Self {
        let to_grid = |p: Point| {
            let g = frame.world_to_grid(p);
            [g.x, g.y]
        };
        let mut v = PlanView::default();
        let mut t0 = 0.0;
        let spline_ok = plan.legs.iter().all(|l| l.smooth.is_ok());
        for (i, l) in plan.legs.iter().enumerate() {
            let skip = usize::from(i > 0);
            v.search.extend(l.search.path.cells.iter().skip(skip).flat_map(|c| [c.x, c.y]));
            v.waypoints.extend(l.search.waypoints.iter().skip(skip).flat_map(|c| [c.x, c.y]));
            v.pruned.extend(l.pruned.points.iter().skip(skip).flat_map(|p| [p.x, p.y]));
            if let (true, Ok(s)) = (spline_ok, &l.smooth) {
                v.spline.extend(s.samples.iter().flat_map(|x| to_grid(x.pos)));
            }
            if let TebOutcome::Ran(t) = &l.teb {
                let skip = usize::from(!v.teb.is_empty());
                for p in t.trajectory.points.iter().skip(skip) {
                    let [x, y] = to_grid(p.pose.pos);
                    v.teb.extend([x, y, p.pose.theta_rad, t0 + p.time_s]);
                }
                t0 += t.trajectory.duration_s();
                v.teb_infeasible |= !t.problems.is_empty();
                if i == 0 {
                    for snap in &t.history {
                        v.teb_history.push(snap.band.poses.len() as f64);
                        for p in &snap.band.poses {
                            v.teb_history.extend(to_grid(p.pos));
                        }
                    }
                }
            }
            if let Some(t) = &l.search.trace {
                v.trace.extend(t.to_flat());
            }
        }
        v
    }
}

/// One query of a MovingAI `.scen` file as the page's query picker shows it: the core's
/// [`Query`] in camelCase.
#[derive(Clone, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ScenQuery {
    /// The benchmark's bucket (length / 4, rounded down).
    pub bucket: u32,
    /// The map file the query is for, as written in the file.
    pub map: String,
    /// Map width as written in the file, cells.
    pub width: u32,
    /// Map height as written in the file, cells.
    pub height: u32,
    /// Start cell `[x, y]`.
    pub start: [i32; 2],
    /// Goal cell `[x, y]`.
    pub goal: [i32; 2],
    /// The benchmark's optimal length under the MovingAI rule (8 neighbours, no corner cutting).
    ///
    /// # Units
    /// Cells.
    pub optimal_length: f64,
    /// The 1-based line of the `.scen` file the query was read from.
    pub line: usize,
}

impl From<&Query> for ScenQuery {
    fn from(q: &Query) -> Self {
        ScenQuery {
            bucket: q.bucket,
            map: q.map.clone(),
            width: q.size.0,
            height: q.size.1,
            start: [q.start.x, q.start.y],
            goal: [q.goal.x, q.goal.y],
            optimal_length: q.optimal_length,
            line: q.line,
        }
    }
}
