//! `cargo bench --bench astar_speed`: the pipeline's default search (risk-aware A*, octile, 8
//! neighbours, no corner cutting) on the page's "replan after a stroke" workload, natively.
//!
//! The workload is `strokeReplan` of `tests/e2e/speed.mjs`: an empty n×n map, S at (10 %, mid),
//! G at (90 %, mid), five vertical brush strokes (radius 1) painted one after the other across
//! the way, a plan after each. The search runs through `find_path_with` on the planner's risk map
//! with one context kept across the strokes, as the page's worker does, so each query also pays
//! for noticing the changed map.

use amrplan::geom::Cell;
use amrplan::grid::{DEFAULT_RESOLUTION_M, GridFrame, OccupancyGrid, paint};
use amrplan::plan::{Planner, PlannerConfig};
use amrplan::search::{SearchConfig, SearchCtx, find_path_with};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// An open n×n map planned corner to corner, as `amrplan bench plan` does: the first query on a
/// fresh context (which prepares the view and takes the context's memory) and a second one.
fn open_corner_to_corner(n: u32) {
    let grid = OccupancyGrid::new(n, n).unwrap_or_else(|e| panic!("{e}"));
    let planner = Planner::new(grid, GridFrame::new(DEFAULT_RESOLUTION_M, n), PlannerConfig::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let (s, g) = (Cell::new(0, 0), Cell::new(n as i32 - 1, n as i32 - 1));
    let mut ctx = SearchCtx::new();
    let mut ms = [0.0; 2];
    for m in &mut ms {
        let t0 = Instant::now();
        let found = find_path_with(&mut ctx, planner.cost_map(), s, g, &SearchConfig::default());
        *m = t0.elapsed().as_secs_f64() * 1e3;
        std::hint::black_box(found.ok());
    }
    println!("open {n}² corner to corner: {:.2} ms on a fresh context, {:.2} ms again", ms[0], ms[1]);
    let t0 = Instant::now();
    let prepared = amrplan::search::SearchMap::new(planner.cost_map());
    let t1 = Instant::now();
    let mut fresh = SearchCtx::new();
    let found = amrplan::search::find_path_in(&mut fresh, &prepared, s, g, &SearchConfig::default());
    let t2 = Instant::now();
    std::hint::black_box(found.ok());
    println!(
        "  SearchMap::new {:.2} ms, query on it with a fresh context {:.2} ms",
        (t1 - t0).as_secs_f64() * 1e3,
        (t2 - t1).as_secs_f64() * 1e3
    );
}

fn main() {
    open_corner_to_corner(1024);
    for n in [256u32, 1024] {
        let grid = OccupancyGrid::new(n, n).unwrap_or_else(|e| panic!("{e}"));
        let frame = GridFrame::new(DEFAULT_RESOLUTION_M, n);
        let mut planner = Planner::new(grid, frame, PlannerConfig::default()).unwrap_or_else(|e| panic!("{e}"));
        let cfg = SearchConfig::default();
        let (s, g) =
            (Cell::new((n / 10) as i32, (n / 2) as i32), Cell::new((n * 9).div_ceil(10) as i32 - 1, (n / 2) as i32));
        let mut ctx = SearchCtx::new();
        let mut times = Vec::new();
        for i in 0..5 {
            let x = (n as f64 * (0.3 + 0.1 * i as f64)) as i32;
            let pts = [Cell::new(x, (n / 10) as i32), Cell::new(x + 10, (n * 8 / 10) as i32)];
            planner.edit(|grid| paint::stroke(grid, &pts, 1, true)).unwrap_or_else(|e| panic!("{e}"));
            let map = planner.cost_map();
            let t0 = Instant::now();
            let found = find_path_with(&mut ctx, map, s, g, &cfg).unwrap_or_else(|e| panic!("{e}"));
            let t1 = t0.elapsed().as_secs_f64() * 1e3;
            let t2 = Instant::now();
            let again = find_path_with(&mut ctx, map, s, g, &cfg).unwrap_or_else(|e| panic!("{e}"));
            let t3 = t2.elapsed().as_secs_f64() * 1e3;
            assert_eq!(found.path, again.path);
            println!(
                "{n}² stroke {}: {:.2} ms after the change, {:.2} ms again; expanded {}, cost {:.3}",
                i + 1,
                t1,
                t3,
                found.stats.expanded,
                found.path.cost
            );
            times.push(t1);
        }
        println!("{n}² median {:.2} ms", median(times));
    }
}
