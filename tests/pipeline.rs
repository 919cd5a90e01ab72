//! The whole pipeline on every map in `maps/`, and the paper's Table 1 claims on the Fig. 10 maps.
// Native-only: these tests use proptest and the file system; the browser runs tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use amrplan::clearance::{cell_point, polyline_clearance_cells};
use amrplan::geom::{Cell, Vec2};
use amrplan::grid::{GridFrame, Neighbourhood, OccupancyGrid};
use amrplan::io::movingai;
use amrplan::metrics::{self, polyline_length};
use amrplan::plan::{self, Plan, PlannerConfig, StageKind};
use amrplan::prune::taut::segment_clear;
use amrplan::prune::{cell_path_length, line_of_sight, path_risk_cost};
use amrplan::risk::CostMap;
use amrplan::risk::RiskConfig;
use amrplan::search::{Algorithm, SearchConfig};

fn maps() -> Vec<(String, OccupancyGrid)> {
    let dir = format!("{}/maps", env!("CARGO_MANIFEST_DIR"));
    let mut out: Vec<(String, OccupancyGrid)> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let path = e.ok()?.path();
            (path.extension()? == "map").then(|| {
                let text = std::fs::read_to_string(&path).unwrap();
                let grid = movingai::parse_map(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                (path.file_name().unwrap().to_string_lossy().into_owned(), grid)
            })
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(!out.is_empty(), "no .map files in {dir}");
    out
}

/// The plan and the risk map it was made on.
fn run(grid: &OccupancyGrid, frame: GridFrame, start: Cell, goal: Cell, cfg: &PlannerConfig) -> (Plan, CostMap) {
    let mut planner = plan::Planner::new(grid.clone(), frame, cfg.clone()).unwrap();
    let p = planner.plan(start, &[goal], &plan::PlanOptions::default()).unwrap();
    (p, planner.cost_map().clone())
}

#[test]
fn every_map_plans_a_valid_clear_path() {
    for (name, grid) in maps() {
        let cfg = PlannerConfig::default();
        let frame = GridFrame::new(0.05, grid.height());
        let risk = plan::RiskStage::build(&grid, frame, &cfg).unwrap();
        let map = &risk.cost_map;
        let free: Vec<Cell> = (0..grid.len()).map(|i| grid.cell_at(i)).filter(|c| !map.is_blocked(*c)).collect();
        let (start, goal) = (free[0], free[free.len() - 1]);
        let (p, _) = run(&grid, frame, start, goal, &cfg);
        let leg = &p.legs[0];
        let cells = &leg.search.path.cells;
        common::assert_walk(map, cells, Neighbourhood::MOVINGAI, &name);
        assert_eq!((leg.pruned.cells[0], *leg.pruned.cells.last().unwrap()), (start, goal), "{name}");
        for w in leg.pruned.cells.windows(2) {
            assert!(line_of_sight(map, w[0], w[1], cfg.search.neighbourhood.corner), "{name}: {} ↛ {}", w[0], w[1]);
        }
        assert_eq!(
            (leg.pruned.points[0], *leg.pruned.points.last().unwrap()),
            (cell_point(start), cell_point(goal)),
            "{name}"
        );
        for w in leg.pruned.points.windows(2) {
            assert!(segment_clear(map, w[0], w[1]), "{name}: {} → {} touches a blocked cell", w[0], w[1]);
        }
        let pulled = polyline_length(&leg.pruned.points);
        assert!(pulled <= cell_path_length(&leg.pruned.cells) + 1e-9, "{name}: pulling lengthened the path");
        assert!(cell_path_length(&leg.pruned.cells) <= cell_path_length(cells) + 1e-9, "{name}");
        let inner = cfg.risk.inner_width.value;
        assert!(polyline_clearance_cells(map, &leg.pruned.points) >= inner - 1e-9, "{name}: pruned path too close");
        let spline_pts: Vec<Vec2> =
            leg.smooth.as_ref().unwrap().samples.iter().map(|s| frame.world_to_grid(s.pos)).collect();
        assert!(polyline_clearance_cells(map, &spline_pts) >= inner - 1e-6, "{name}: spline too close");
        assert!(spline_pts[0].distance(cell_point(start)) < 1e-9);
        assert!(spline_pts.last().unwrap().distance(cell_point(goal)) < 1e-9);
    }
}

#[test]
fn the_papers_claims_hold_on_the_fig10_maps() {
    for name in ["fig10a-three-obstacles.map", "fig10b-two-obstacles.map"] {
        let grid = maps().into_iter().find(|(n, _)| n == name).map(|(_, g)| g).unwrap();
        let frame = GridFrame::new(0.05, grid.height());
        let (start, goal) = (Cell::new(0, 0), Cell::new(49, 49));
        let traditional_cfg = PlannerConfig {
            risk: RiskConfig::NONE,
            search: SearchConfig::with_algorithm(Algorithm::AStar),
            ..PlannerConfig::default()
        };
        let (traditional, traditional_map) = run(&grid, frame, start, goal, &traditional_cfg);
        let t = metrics::cells(&traditional.legs[0].search.path.cells, &traditional_map);
        let cfg = PlannerConfig { search: SearchConfig::with_algorithm(Algorithm::Jps), ..PlannerConfig::default() };
        let (ours, ours_map) = run(&grid, frame, start, goal, &cfg);
        let map = &ours_map;
        let pruned = metrics::polyline(&ours.legs[0].pruned.points, map);
        println!(
            "{name}: traditional {} nodes, {:.2} cells, avg turn {:.2}°, total {:.1}°; pruned {} nodes, {:.2} cells, avg turn {:.2}°, total {:.1}°",
            t.nodes,
            t.length_cells,
            t.avg_turn_rad.to_degrees(),
            t.total_turn_rad.to_degrees(),
            pruned.nodes,
            pruned.length_cells,
            pruned.avg_turn_rad.to_degrees(),
            pruned.total_turn_rad.to_degrees()
        );
        assert!(pruned.nodes * 10 <= t.nodes, "{name}: {} nodes vs {}", pruned.nodes, t.nodes);
        assert!(pruned.length_cells <= t.length_cells + 1e-9, "{name}");
        // Total turning falls; the *average* over vertices cannot fall with it, since the pruned
        // path keeps only its few real corners (see the report).
        assert!(pruned.total_turn_rad < t.total_turn_rad, "{name}");
        let inner = cfg.risk.inner_width.value;
        assert!(pruned.min_clearance_cells >= inner - 1e-9, "{name}: {}", pruned.min_clearance_cells);
        let r = ours.report(map, frame).stage(StageKind::Spline).and_then(|s| s.metrics).unwrap();
        assert!(r.min_clearance_cells >= inner - 1e-6, "{name}: spline clearance {}", r.min_clearance_cells);
        // The curve smooths the cell-centre path (SplineConfig::over_pulled_path is off) and cuts
        // its corners, so it is shorter than that polygon.
        let polygon = metrics::cells(&ours.legs[0].pruned.cells, map);
        assert!(r.length_cells <= polygon.length_cells + 1e-9, "{name}: the spline cuts corners, so it is shorter");
    }
}

#[test]
fn routes_chain_their_legs() {
    // The paper's 50×50 map: its three corners are free, so the route S → G1 → G2 → G3 exists.
    let (_, grid) = maps().into_iter().find(|(name, _)| name.starts_with("fig10a")).expect("maps/fig10a-*.map");
    let frame = GridFrame::new(0.05, grid.height());
    let goals = [Cell::new(49, 0), Cell::new(49, 49), Cell::new(0, 49)];
    let route = plan::plan(&grid, frame, Cell::new(0, 0), &goals, &PlannerConfig::default()).unwrap();
    assert_eq!(route.legs.len(), 3);
    for (i, leg) in route.legs.iter().enumerate() {
        assert_eq!(leg.goal, goals[i]);
        assert_eq!(leg.start, if i == 0 { Cell::new(0, 0) } else { goals[i - 1] });
        assert_eq!(leg.pruned.cells.last(), Some(&goals[i]));
        assert_eq!(leg.pruned.points.last(), Some(&cell_point(goals[i])));
    }
}

/// The risk cost (length + Σ k over the cells entered, the search's own measure) of the pruned
/// path, and the risk-aware A* path's cost, for a plan with the default settings.
fn costs(p: &Plan, map: &CostMap) -> (f64, f64) {
    (path_risk_cost(map, &p.legs[0].pruned.points), p.legs[0].search.path.cost)
}

#[test]
fn the_proposed_path_never_costs_more_than_risk_aware_astar() {
    let cfg = PlannerConfig::default();
    assert_eq!(cfg.search.algorithm, Algorithm::AStar);
    let mut checked = 0;
    let mut check = |name: &str, grid: &OccupancyGrid, start: Cell, goal: Cell| {
        let frame = GridFrame::new(0.05, grid.height());
        let cfg = PlannerConfig { stages: plan::Stages { teb: false, ..cfg.stages }, ..cfg.clone() };
        let Ok(mut planner) = plan::Planner::new(grid.clone(), frame, cfg) else { return };
        let Ok(p) = planner.plan(start, &[goal], &plan::PlanOptions::default()) else { return };
        let map = planner.cost_map();
        // The grid path's risk cost, measured segment by segment, is the search's cost.
        let cells: Vec<Vec2> = p.legs[0].search.path.cells.iter().map(|&c| cell_point(c)).collect();
        let (pruned, astar) = costs(&p, map);
        assert!((path_risk_cost(map, &cells) - astar).abs() < 1e-6 * (1.0 + astar), "{name}");
        assert!(pruned <= astar + 1e-6, "{name}: pruned path costs {pruned} > A* {astar}");
        checked += 1;
    };
    for (name, grid) in maps() {
        let map = plan::RiskStage::build(&grid, GridFrame::new(0.05, grid.height()), &cfg).unwrap().cost_map;
        let free: Vec<Cell> = (0..grid.len()).map(|i| grid.cell_at(i)).filter(|c| !map.is_blocked(*c)).collect();
        check(&name, &grid, free[0], free[free.len() - 1]);
        check(&name, &grid, free[free.len() / 3], free[2 * free.len() / 3]);
    }
    // Random maps: scattered blocks at three densities, 40 queries.
    let mut rng = common::Rng::new(0x2545_f491_4f6c_dd1d);
    let mut next = move || rng.next_u64();
    for i in 0..40 {
        let (w, h) = (20 + (next() % 40) as u32, 20 + (next() % 40) as u32);
        let density = [3, 8, 15][i % 3];
        let blocked: Vec<bool> = (0..w * h).map(|_| next() % 100 < density).collect();
        let grid = OccupancyGrid::from_blocked(w, h, blocked).unwrap();
        let pick = |r: u64| Cell::new((r % w as u64) as i32, ((r >> 20) % h as u64) as i32);
        check(&format!("random {i}"), &grid, pick(next()), pick(next()));
    }
    assert!(checked >= 30, "only {checked} plans found a path");
}

#[test]
fn the_outer_zone_reaches_the_proposed_path() {
    // With k in force the pruned path differs from the one planned without an outer zone, and it
    // keeps the risk cost the search bought (measured on the default risk map).
    for name in ["fig10a-three-obstacles.map", "fig10b-two-obstacles.map"] {
        let grid = maps().into_iter().find(|(n, _)| n == name).map(|(_, g)| g).unwrap();
        let frame = GridFrame::new(0.05, grid.height());
        let (start, goal) = (Cell::new(0, 0), Cell::new(49, 49));
        let (with, map) = run(&grid, frame, start, goal, &PlannerConfig::default());
        let no_outer = PlannerConfig {
            risk: RiskConfig { outer_width: amrplan::risk::Width::cells(0.0), ..RiskConfig::default() },
            ..PlannerConfig::default()
        };
        let (without, _) = run(&grid, frame, start, goal, &no_outer);
        let (wp, wo) = (&with.legs[0].pruned.points, &without.legs[0].pruned.points);
        assert_ne!(wp, wo, "{name}: the outer zone changed nothing");
        let map = &map;
        let (a, b) = (path_risk_cost(map, wp), path_risk_cost(map, wo));
        assert!(a <= b + 1e-6, "{name}: {a} vs {b}");
        let (ca, cb) = (polyline_clearance_cells(map, wp), polyline_clearance_cells(map, wo));
        println!("{name}: risk cost {a:.2} vs {b:.2} without the outer zone; clearance {ca:.2} vs {cb:.2}");
    }
}

/// The plan's TEB is a receding horizon: a leg longer than `stages.teb_horizon_m` is followed
/// from its start to the horizon (and driven through it, not stopped at it), the report says how
/// much is covered, and a horizon of 0 covers the leg whole, ending at rest at the goal.
#[test]
fn the_teb_covers_a_long_leg_to_its_horizon_and_says_so() {
    let grid = OccupancyGrid::new(200, 9).unwrap();
    let frame = GridFrame::new(0.1, grid.height());
    let (start, goal) = (Cell::new(2, 4), Cell::new(197, 4));
    let leg_m = (goal.x - start.x) as f64 * frame.resolution_m;
    let teb_of = |horizon_m: f64| {
        let mut cfg = PlannerConfig::default();
        cfg.stages.teb_horizon_m = horizon_m;
        let (p, map) = run(&grid, frame, start, goal, &cfg);
        let report = p.report(&map, frame);
        let row = report.stage(StageKind::Teb).unwrap().clone();
        let plan::TebOutcome::Ran(t) = &p.legs[0].teb else { panic!("no TEB: {:?}", row.problems) };
        (t.clone(), row)
    };
    let (part, row) = teb_of(8.0);
    assert!((part.path_m - leg_m).abs() < 1e-6, "{} vs {leg_m}", part.path_m);
    assert!((part.covered_m - 8.0).abs() < 1e-6, "{}", part.covered_m);
    assert!(!part.is_whole());
    let coverage = row.coverage.unwrap();
    assert_eq!(coverage.partial_legs, 1);
    assert!(coverage.describe().unwrap().contains("8.0 m of the route's 19.5 m"), "{:?}", coverage.describe());
    let first = part.trajectory.points.first().unwrap().pose.pos;
    let last = part.trajectory.points.last().unwrap();
    assert!((first - frame.cell_center(start)).length() < 1e-6);
    // Ends 8 m along the corridor, still moving.
    assert!((last.pose.pos.x - first.x - 8.0).abs() < 0.05, "{:?}", last.pose.pos);
    // The last segment's twist (the last pose carries the goal's, which a horizon leaves free).
    let last_segment = part.trajectory.points[part.trajectory.points.len() - 2].twist;
    assert!(last_segment.v_mps > 0.1, "slowed to a stop at the horizon: {last_segment:?}");
    // Every limit holds in the covered part.
    assert_eq!(row.status, plan::StageStatus::Ok, "{:?}", row.problems);

    let (whole, row) = teb_of(0.0);
    assert!(whole.is_whole() && row.coverage.unwrap().is_whole());
    assert!(row.coverage.unwrap().describe().is_none());
    let end = whole.trajectory.points.last().unwrap();
    assert!((end.pose.pos - frame.cell_center(goal)).length() < 1e-6, "{:?}", end.pose.pos);
    assert!(end.twist.v_mps.abs() < 1e-6, "{:?}", end.twist);
    assert!(whole.trajectory.duration_s() > part.trajectory.duration_s() * 2.0);
}
