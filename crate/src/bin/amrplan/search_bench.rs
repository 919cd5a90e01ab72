//! `amrplan bench search`: runs every query of a MovingAI scenario file through one search and
//! prints one JSON line per query, then a summary line. The format is fixed so that the same
//! queries can be run through other libraries and compared line by line:
//!
//! `{"algo":"astar","map":"brc202d.map","query":0,"cost":123.4,"expanded":456,"micros":78.9,"valid":true}`
//! `{"summary":true,"queries":200,"total_micros":12345.6,"median_micros":61.2,"prepare_micros":0.3}`
//!
//! With `--algo A,B,…` every query runs through each algorithm in turn (the order rotating from
//! query to query), the per-query lines of all of them are printed, one summary per algorithm, and
//! one comparison line per algorithm against the first (the baseline):
//!
//! `{"compare":true,"baseline":"astar","algo":"jps","queries":200,"speedup_median":6.1,"speedup_total":5.8,"expanded_mean":123.4,"baseline_expanded_mean":4567.8,"equal_cost":200,"both_found":200}`
//!
//! `micros` times the search call only (map loading, risk map and checking excluded); `valid`
//! says the returned path re-walks under the rule from start to goal, never entering an obstacle
//! or the inner zone, at the reported cost. With the risk options of `amrplan plan` the queries
//! run on that risk map (see [`HELP`] for what `cost` then means).

use crate::args::{Args, read_file};
use crate::out;
use crate::plan_cmd::{DEFAULT_RESOLUTION_M, RISK_OPTIONS, apply_risk_options};
use amrplan::distance::DistanceField;
use amrplan::grid::{GridFrame, Neighbourhood};
use amrplan::io::movingai;
use amrplan::risk::{CostMap, RiskConfig};
use amrplan::search::{Algorithm, SearchConfig, SearchCtx, SearchMap, find_path_in, path_cost};
use std::time::Instant;

/// `amrplan bench search --help`.
pub const HELP: &str = "\
amrplan bench search --algo NAME[,NAME...] --map FILE.map --scen FILE.scen
                     [--rule 8|4] [--corner no-cutting|one-free|always] [--trace] [--reps R]
                     [--inner CELLS] [--outer CELLS] [--weight K] [--profile constant|exponential:DECAY]

NAME: dijkstra, astar, jps (risk-aware JPS, exact on the risk map) or jps-uniform (JPS on the
uniform view, ignoring k).

Runs query i = the i-th line after 'version 1' of FILE.scen (from 0) on FILE.map and prints one
JSON line per query, then a summary:
  {\"algo\":...,\"map\":...,\"query\":i,\"cost\":c or null,\"expanded\":n,\"micros\":t,\"valid\":true|false}
  {\"summary\":true,\"queries\":N,\"total_micros\":T,\"median_micros\":M,\"prepare_micros\":P}
micros: the search call only (loading, risk map and checks excluded), the fastest of R runs of
the query (--reps, default 1; on a loaded machine the minimum is the least disturbed).
prepare_micros: what the algorithm builds once per map before the first query, timed apart and
never inside micros (risk-aware JPS with risk options: its boundary layer and jump table; about
0 for the others). expanded: cells (JPS: jump
points) taken off the open list. valid: the path re-walks under the rule from start to goal,
never entering an obstacle or the inner zone, at the reported cost. cost null: no path (or an
endpoint blocked, e.g. in the inner zone).

With several names (--algo astar,jps) each query runs through every algorithm in turn, the order
rotating from query to query; the lines of all of them are printed, then one summary per
algorithm (with its \"algo\") and one comparison per algorithm against the first:
  {\"compare\":true,\"baseline\":B,\"algo\":A,\"queries\":N,\"speedup_median\":x,\"speedup_total\":y,
   \"expanded_mean\":e,\"baseline_expanded_mean\":eb,\"equal_cost\":n,\"both_found\":m}
speedup_median: median of B's µs / median of A's µs; speedup_total: total over total (both null without queries); equal_cost:
queries where both found a path at costs within 1e-6 (relative), out of both_found.

Without risk options the map is searched as it is (obstacles only) and cost is the path length,
which for rule 8 with no corner cutting is the optimal length in column 9 of the .scen file.
With any of --inner/--outer/--weight/--profile the queries run on the risk map that
'amrplan plan' builds with the same options (unset ones take plan's defaults: inner 1, outer 2,
weight 1, constant profile): cost is then the path's risk cost, the sum over its moves of the
move length (1 or 1.414...) plus k of the cell entered, which dijkstra, astar and jps minimise;
jps-uniform ignores k (it finds a shortest path that avoids the inner zone) and reports the risk
cost of that path. Column 9 no longer applies.";

/// Parses `--algo`: one serde name or several separated by commas.
fn algorithms(names: &str) -> Result<Vec<Algorithm>, String> {
    names.split(',').map(|n| crate::args::parse_choice("algo", n.trim())).collect()
}

/// Parses `--rule` and `--corner` into a neighbourhood.
fn neighbourhood(rule: &str, corner: &str) -> Result<Neighbourhood, String> {
    let connectivity = crate::plan_cmd::parse_rule(rule)?;
    let corner = crate::args::parse_choice("corner", corner)?;
    Ok(Neighbourhood { connectivity, corner })
}

/// Runs `amrplan bench search`.
pub fn run(argv: &[String]) -> Result<(), String> {
    let with_value: Vec<&str> =
        ["algo", "map", "scen", "rule", "corner", "reps"].into_iter().chain(RISK_OPTIONS.iter().copied()).collect();
    let args = Args::parse(argv, &with_value, &["trace", "help"])?;
    let stdout = std::io::stdout();
    let mut stdout = stdout.lock();
    if args.has("help") {
        out::line(&mut stdout, HELP)?;
        return Ok(());
    }
    let algos = algorithms(args.require("algo")?)?;
    let map_path = args.require("map")?;
    let scen_path = args.require("scen")?;
    let reps: usize = match args.get("reps") {
        None => 1,
        Some(v) => v
            .parse()
            .ok()
            .filter(|&r| (1..=1000).contains(&r))
            .ok_or_else(|| format!("--reps {v} is not a whole number from 1 to 1000"))?,
    };
    let rule = neighbourhood(args.get("rule").unwrap_or("8"), args.get("corner").unwrap_or("no-cutting"))?;
    let mut risk = RiskConfig::default();
    let with_risk = apply_risk_options(&mut risk, &args)?;
    let grid = movingai::parse_map(&read_file(map_path)?).map_err(|e| format!("{map_path}: {e}"))?;
    let queries = movingai::parse_scen_for(&read_file(scen_path)?, &grid, &amrplan::limits::Limits::default())
        .map_err(|e| format!("{scen_path}: {e}"))?;
    let map = if with_risk {
        // Widths are in cells, so the resolution only sets the distance field's frame.
        let field = DistanceField::compute(&grid, GridFrame::new(DEFAULT_RESOLUTION_M, grid.height()));
        CostMap::build(&grid, &field, &risk).map_err(|e| e.to_string())?
    } else {
        CostMap::uniform(&grid)
    };
    let map_name = std::path::Path::new(map_path).file_name().map_or(map_path.into(), |n| n.to_string_lossy());
    // A query written for a map of another name (but the same size) may be for another map: said
    // once on stderr, and run, since a copy or a renamed file is the usual reason.
    if let Some(q) = queries
        .iter()
        .find(|q| std::path::Path::new(&q.map).file_name().is_some_and(|n| n.to_string_lossy() != map_name))
    {
        crate::out::errln!(
            "warning: {scen_path} names the map '{}', not '{map_name}'; its queries run on {map_path} (same size)",
            q.map
        );
    }
    let cfgs: Vec<SearchConfig> = algos
        .iter()
        .map(|&algorithm| SearchConfig {
            algorithm,
            neighbourhood: rule,
            record_trace: args.has("trace"),
            ..SearchConfig::default()
        })
        .collect();
    for cfg in &cfgs {
        cfg.validate().map_err(|e| e.to_string())?;
    }
    // Preparing the map for search is part of loading it, so it is outside the timed calls. What
    // an algorithm builds once per map on top (risk-aware JPS: its boundary layer and jump table)
    // is timed on its own and printed in that algorithm's summary as `prepare_micros`.
    let prepared = SearchMap::new(&map);
    let prepare_micros: Vec<f64> = cfgs
        .iter()
        .map(|cfg| {
            let t0 = Instant::now();
            prepared.prepare(cfg);
            round2(t0.elapsed().as_secs_f64() * 1e6)
        })
        .collect();
    let mut ctx = SearchCtx::new();
    let n_algos = algos.len();
    // Per algorithm and query: (micros, cost if found, expanded).
    let mut results: Vec<Vec<(f64, Option<f64>, usize)>> = vec![Vec::with_capacity(queries.len()); n_algos];
    let map_json = serde_json::Value::from(map_name.as_ref());
    for (i, q) in queries.iter().enumerate() {
        for turn in 0..n_algos {
            // Rotate who goes first, so no algorithm always meets a cold cache.
            let a = (i + turn) % n_algos;
            let cfg = &cfgs[a];
            // The fastest of `reps` runs: on a loaded machine the minimum is the least disturbed.
            let t0 = Instant::now();
            let result = find_path_in(&mut ctx, &prepared, q.start, q.goal, cfg);
            let mut micros = t0.elapsed().as_secs_f64() * 1e6;
            for _ in 1..reps {
                let t0 = Instant::now();
                let again = find_path_in(&mut ctx, &prepared, q.start, q.goal, cfg);
                micros = micros.min(t0.elapsed().as_secs_f64() * 1e6);
                std::hint::black_box(again.is_ok());
            }
            let algo_json = serde_json::Value::from(algos[a].name());
            let shown = round2(micros);
            // Written by hand so the keys keep the documented order.
            let line = match &result {
                Ok(found) => {
                    let cells = &found.path.cells;
                    let cost = found.path.cost;
                    // The walk checks every move against the rule and the blocked cells (obstacles,
                    // inner zone, off the map); the cost is summed again independently of the search.
                    let valid = cells.first() == Some(&q.start)
                        && cells.last() == Some(&q.goal)
                        && rule.walk(cells, |c| map.is_blocked(c)).is_some()
                        && (path_cost(&map, cells) - cost).abs() <= 1e-6 * cost.max(1.0);
                    results[a].push((micros, Some(cost), found.stats.expanded));
                    let cost = serde_json::Value::from(cost);
                    let expanded = found.stats.expanded;
                    format!(
                        r#"{{"algo":{algo_json},"map":{map_json},"query":{i},"cost":{cost},"expanded":{expanded},"micros":{shown},"valid":{valid}}}"#
                    )
                }
                Err(_) => {
                    results[a].push((micros, None, 0));
                    format!(
                        r#"{{"algo":{algo_json},"map":{map_json},"query":{i},"cost":null,"expanded":0,"micros":{shown},"valid":false}}"#
                    )
                }
            };
            if !out::line(&mut stdout, &line)? {
                return Ok(());
            }
        }
    }
    let n = queries.len();
    let mut medians = Vec::with_capacity(n_algos);
    for (a, res) in results.iter().enumerate() {
        let mut times: Vec<f64> = res.iter().map(|r| r.0).collect();
        let total = round2(amrplan::geom::sum(times.iter().copied()));
        let med = median(&mut times);
        medians.push(med);
        let med = round2(med);
        let prep = prepare_micros[a];
        let summary = if n_algos == 1 {
            format!(
                r#"{{"summary":true,"queries":{n},"total_micros":{total},"median_micros":{med},"prepare_micros":{prep}}}"#
            )
        } else {
            let algo_json = serde_json::Value::from(algos[a].name());
            format!(
                r#"{{"summary":true,"algo":{algo_json},"queries":{n},"total_micros":{total},"median_micros":{med},"prepare_micros":{prep}}}"#
            )
        };
        if !out::line(&mut stdout, &summary)? {
            return Ok(());
        }
    }
    for a in 1..n_algos {
        let line = compare_line(algos[0], algos[a], &results[0], &results[a], medians[0], medians[a]);
        if !out::line(&mut stdout, &line)? {
            return Ok(());
        }
    }
    out::flush(&mut stdout)?;
    Ok(())
}

/// The comparison of `algo` against `baseline` over the same queries (see [`HELP`]).
fn compare_line(
    baseline: Algorithm,
    algo: Algorithm,
    base: &[(f64, Option<f64>, usize)],
    other: &[(f64, Option<f64>, usize)],
    base_median: f64,
    other_median: f64,
) -> String {
    let n = base.len();
    let total = |r: &[(f64, Option<f64>, usize)]| amrplan::geom::sum(r.iter().map(|x| x.0));
    let mean_expanded =
        |r: &[(f64, Option<f64>, usize)]| amrplan::geom::sum(r.iter().map(|x| x.2 as f64)) / n.max(1) as f64;
    // No time to divide by (no queries): no speed-up to report, rather than a speed-up of 0.
    let ratio = |a: f64, b: f64| if b > 0.0 { round2(a / b).to_string() } else { "null".to_string() };
    let (mut both, mut equal) = (0, 0);
    for (b, o) in base.iter().zip(other) {
        if let (Some(cb), Some(co)) = (b.1, o.1) {
            both += 1;
            if (cb - co).abs() <= 1e-6 * cb.max(1.0) {
                equal += 1;
            }
        }
    }
    format!(
        r#"{{"compare":true,"baseline":"{}","algo":"{}","queries":{n},"speedup_median":{},"speedup_total":{},"expanded_mean":{},"baseline_expanded_mean":{},"equal_cost":{equal},"both_found":{both}}}"#,
        baseline.name(),
        algo.name(),
        ratio(base_median, other_median),
        ratio(total(base), total(other)),
        round2(mean_expanded(other)),
        round2(mean_expanded(base)),
    )
}

fn round2(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// The median of a list of timings (0 when empty).
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { (v[n / 2 - 1] + v[n / 2]) / 2.0 }
}
