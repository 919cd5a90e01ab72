//! `amrplan bench prune`: what corner pulling costs and gains. Every query of a MovingAI scenario
//! is searched once with JPS; its grid path then goes through the pruning stage twice in the same
//! process, with corner pulling off (`--corridor 0`, the paper's rule and refinement alone) and on,
//! and the two are compared: time, length and nodes, per query and as medians.

use crate::args::Args;
use crate::limits_opt::{read_map, read_text};
use crate::out;
use crate::search_bench::median;
use amrplan::grid::CornerRule;
use amrplan::grid::OccupancyGrid;
use amrplan::io::movingai::{self, Query};
use amrplan::limits::{BENCH_RUNS, CountRange, Limits};
use amrplan::metrics::polyline_length;
use amrplan::prune::{self, MAX_CORRIDOR_CELLS, PruneConfig};
use amrplan::risk::CostMap;
use amrplan::search::{Algorithm, SearchConfig, SearchCtx, SearchMap, find_path_in};

use std::time::Instant;

/// `amrplan bench prune --help`.
pub const HELP: &str = "\
amrplan bench prune --map FILE.map --scen FILE.scen [--corridor CELLS] [--reps R]

Searches every query of FILE.scen on FILE.map (8 neighbours, no corner cutting, obstacles only)
with JPS, then times the pruning stage on its path twice in the same process: corner pulling off
(redundant-point removal + refinement, cell-centre vertices) and on (corridor CELLS, default 4).
Prints one JSON line per query and a summary:
  {\"query\":i,\"off_micros\":t0,\"on_micros\":t1,\"off_length\":l0,\"on_length\":l1,\"off_nodes\":n0,\"on_nodes\":n1}
  {\"summary\":true,\"queries\":N,\"median_off_micros\":..,\"median_on_micros\":..,\"time_ratio\":..,
   \"median_length_ratio\":..,\"worst_length_ratio\":..}
Times are the median of R runs (default 3) of the pruning call alone; lengths in cells.";

/// Median time of `reps` runs of `f`, µs, and its last result.
fn timed<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(reps);
    let mut last = None;
    for _ in 0..reps.max(1) {
        let t0 = Instant::now();
        last = Some(f());
        times.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    (median(&mut times), last.unwrap_or_else(f))
}

/// Checks the options and reads the map and the queries (checked against the map): everything
/// before the timing. Returns the map, the queries, the corridor and the repetitions.
pub fn prepare(args: &Args) -> Result<(OccupancyGrid, Vec<Query>, u32, usize), String> {
    let map_path = args.require("map")?;
    let scen_path = args.require("scen")?;
    // 0 would compare off with off.
    const CORRIDOR: CountRange =
        CountRange { min: 1, max: MAX_CORRIDOR_CELLS as u64, unit: "cells (0 would compare off with off)" };
    let corridor = args.count("corridor", PruneConfig::default().corridor_cells as u64, CORRIDOR)? as u32;
    let reps = args.count("reps", 3, BENCH_RUNS)? as usize;
    let limits = Limits::default();
    let (grid, _) = read_map(map_path, &limits)?;
    let scen = read_text(scen_path, "scenario list", &limits)?;
    let queries = movingai::parse_scen_for(&scen, &grid, &limits).map_err(|e| format!("{scen_path}: {e}"))?;
    Ok((grid, queries, corridor, reps))
}

/// The option names that take a value, and the switches.
pub const OPTIONS: (&[&str], &[&str]) = (&["map", "scen", "corridor", "reps"], &["help"]);

/// Runs `amrplan bench prune`.
pub fn run(argv: &[String]) -> Result<(), String> {
    let args = Args::parse(argv, OPTIONS.0, OPTIONS.1)?;
    let stdout = std::io::stdout();
    let mut stdout = stdout.lock();
    if args.has("help") {
        out::line(&mut stdout, HELP)?;
        return Ok(());
    }
    let (grid, queries, corridor, reps) = prepare(&args)?;
    let map = CostMap::uniform(&grid);
    let prepared = SearchMap::new(&map);
    let mut ctx = SearchCtx::new();
    let search = SearchConfig::with_algorithm(Algorithm::Jps);
    let off = PruneConfig { corridor_cells: 0, ..PruneConfig::default() };
    let on = PruneConfig { corridor_cells: corridor, ..PruneConfig::default() };
    let corner = CornerRule::NoCutting;
    let (mut t_off, mut t_on, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for (i, q) in queries.iter().enumerate() {
        let Ok(found) = find_path_in(&mut ctx, &prepared, q.start, q.goal, &search) else { continue };
        let cells = &found.path.cells;
        let (a, without) = timed(reps, || prune::prune_path(&map, cells, corner, &off));
        let (b, with) = timed(reps, || prune::prune_path(&map, cells, corner, &on));
        let (l0, l1) = (polyline_length(&without.points), polyline_length(&with.points));
        t_off.push(a);
        t_on.push(b);
        if l0 > 0.0 {
            ratios.push(l1 / l0);
        }
        let line = format!(
            r#"{{"query":{i},"off_micros":{:.2},"on_micros":{:.2},"off_length":{l0:.4},"on_length":{l1:.4},"off_nodes":{},"on_nodes":{}}}"#,
            a,
            b,
            without.points.len(),
            with.points.len()
        );
        if !out::line(&mut stdout, &line)? {
            return Ok(());
        }
    }
    let (m_off, m_on) = (median(&mut t_off), median(&mut t_on));
    let worst = ratios.iter().copied().fold(0.0f64, f64::max);
    // Without a query (or a length to compare) there is no figure: null, never NaN, which is
    // no JSON at all.
    let shown = |v: f64, digits: usize, defined: bool| if defined { format!("{v:.digits$}") } else { "null".into() };
    let (timed_any, measured_any) = (!t_off.is_empty(), !ratios.is_empty());
    let summary = format!(
        r#"{{"summary":true,"queries":{},"median_off_micros":{},"median_on_micros":{},"time_ratio":{},"median_length_ratio":{},"worst_length_ratio":{}}}"#,
        t_off.len(),
        shown(m_off, 2, timed_any),
        shown(m_on, 2, timed_any),
        shown(if m_off > 0.0 { m_on / m_off } else { 0.0 }, 2, timed_any && m_off > 0.0),
        shown(median(&mut ratios), 4, measured_any),
        shown(worst, 4, measured_any),
    );
    if out::line(&mut stdout, &summary)? {
        out::flush(&mut stdout)?;
    }
    Ok(())
}
