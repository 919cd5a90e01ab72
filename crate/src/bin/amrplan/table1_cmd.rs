//! `amrplan table1`: the paper's Table 1 on the project's own Fig. 10 maps, beside the paper's
//! figures.
//!
//! Rows (the `method` names), per map:
//! - `traditional-astar`: the paper's traditional A* (section 2.1): Euclidean heuristic (Eq. 3),
//!   8 neighbours, no risk zones;
//! - `dijkstra-risk`: Dijkstra on the risk map, a stand-in for the cited improved Dijkstra
//!   [Shaher 2022], whose own method is not described in the paper;
//! - `astar-risk`: A* with f = g + h + k (Eq. 4);
//! - `jps-risk`: Jump Point Search on the risk map ([`Algorithm::Jps`]);
//! - `pruned`: the proposed method: JPS on the risk map, redundant-point removal (Fig. 4), its
//!   refinement and corner pulling, measured at its vertices;
//! - `bspline`: the cubic B-spline over the pruned path (Fig. 5 corner transitions by default),
//!   measured along its samples; nodes = control points.
//!
//! Beside each row that has a counterpart in the paper (traditional A*, improved Dijkstra,
//! proposed method) are the paper's nodes, average turning angle and length, and the ratios
//! `method ÷ traditional A*` of ours and of the paper's. Definitions of the measures:
//! [`amrplan::metrics`]. Times are the stages that produce the row's path (µs, median of
//! several runs, risk map excluded).

use crate::args::Args;
use crate::out::outln;
use crate::plan_cmd::{DEFAULT_RESOLUTION_M, apply_options};
use amrplan::geom::Cell;
use amrplan::grid::GridFrame;
use amrplan::io::movingai;
use amrplan::metrics::Report;
use amrplan::plan::{PlanOptions, Planner, PlannerConfig, RiskStage, StageKind, Stages};
use amrplan::risk::RiskConfig;
use amrplan::search::{Algorithm, Heuristic, SearchConfig};
use serde::Serialize;
use std::time::Instant;

/// The maps of the table: the project's drawings of the paper's Fig. 10, as (name, text). Built
/// into the binary, so `amrplan table1` gives the same table from any directory (it read them
/// relative to the working directory, and failed outside the repository).
const MAPS: [(&str, &str); 2] = [
    ("fig10a-three-obstacles", include_str!("../../../../maps/fig10a-three-obstacles.map")),
    ("fig10b-two-obstacles", include_str!("../../../../maps/fig10b-two-obstacles.map")),
];

/// Runs per row; the median time is reported.
const RUNS: usize = 5;

/// One row of the paper's Table 1 (one table for both scenarios of Fig. 10).
#[derive(Clone, Copy, Serialize)]
struct PaperRow {
    /// The paper's method name.
    method: &'static str,
    nodes: f64,
    avg_turn_deg: f64,
    length: f64,
}

/// The paper's Table 1: the two baselines are cited from [Shaher 2022].
const PAPER: [PaperRow; 3] = [
    PaperRow { method: "Traditional A* [Shaher 2022]", nodes: 70.0, avg_turn_deg: 42.56, length: 72.5 },
    PaperRow { method: "Improved Dijkstra [Shaher 2022]", nodes: 36.0, avg_turn_deg: 32.78, length: 63.6 },
    PaperRow { method: "Proposed method", nodes: 6.0, avg_turn_deg: 13.68, length: 56.2 },
];

/// The paper's row a method of ours stands beside, if any.
fn paper_row(method: &str) -> Option<PaperRow> {
    match method {
        "traditional-astar" => Some(PAPER[0]),
        "dijkstra-risk" => Some(PAPER[1]),
        "pruned" | "bspline" => Some(PAPER[2]),
        _ => None,
    }
}

/// Ratios `method ÷ traditional A*` of nodes, average turning angle (turning vertices) and length.
#[derive(Clone, Copy, Serialize)]
struct Ratios {
    nodes: f64,
    avg_turn: f64,
    length: f64,
}

/// One row of the table.
#[derive(Serialize)]
struct Row {
    map: String,
    method: &'static str,
    /// What the row is, in words.
    label: &'static str,
    #[serde(flatten)]
    metrics: Report,
    #[serde(skip_serializing_if = "Option::is_none")]
    max_curvature_per_cell: Option<f64>,
    /// Ours ÷ our traditional A*.
    ratio: Ratios,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper: Option<PaperRow>,
    /// The paper's ÷ the paper's traditional A*.
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_ratio: Option<Ratios>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn label(method: &str) -> &'static str {
    match method {
        "traditional-astar" => "traditional A* (Euclidean h, 8 neighbours, no zones)",
        "dijkstra-risk" => "risk-aware Dijkstra (stand-in for the cited improved Dijkstra)",
        "astar-risk" => "risk-aware A* (f = g + h + k)",
        "jps-risk" => "risk-aware JPS",
        "pruned" => "proposed: JPS + redundant-point removal",
        _ => "proposed + cubic B-spline",
    }
}

fn ratio(a: &Report, base: &Report) -> Ratios {
    Ratios {
        nodes: a.nodes as f64 / base.nodes as f64,
        avg_turn: a.avg_turn_turning_deg / base.avg_turn_turning_deg,
        length: a.length_cells / base.length_cells,
    }
}

fn rows_for((name, text): (&str, &str), base: &PlannerConfig, resolution: f64) -> Result<Vec<Row>, String> {
    let grid = movingai::parse_map(text).map_err(|e| format!("maps/{name}.map: {e}"))?;
    let frame = GridFrame::new(resolution, grid.height());
    let (start, goal) = (Cell::new(0, 0), Cell::new(grid.width() as i32 - 1, grid.height() as i32 - 1));
    let t0 = Instant::now();
    let mut clock = move || t0.elapsed().as_secs_f64() * 1e6;
    let traditional = PlannerConfig {
        risk: RiskConfig::NONE,
        search: SearchConfig {
            algorithm: Algorithm::AStar,
            heuristic: Heuristic::Euclidean,
            neighbourhood: base.search.neighbourhood,
            ..base.search
        },
        ..base.clone()
    };
    let with = |algorithm| PlannerConfig { search: SearchConfig { algorithm, ..base.search }, ..base.clone() };
    let mut found: Vec<(&'static str, Report, Option<f64>)> = Vec::new();
    for (method, cfg) in [
        ("traditional-astar", traditional),
        ("dijkstra-risk", with(Algorithm::Dijkstra)),
        ("astar-risk", with(Algorithm::AStar)),
        ("jps-risk", with(Algorithm::Jps)),
    ] {
        let cfg = PlannerConfig { stages: Stages { teb: false, ..cfg.stages }, ..cfg };
        let mut planner = Planner::new(grid.clone(), frame, cfg).map_err(|e| e.to_string())?;
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..RUNS {
            let p = planner
                .plan_timed(start, &[goal], &PlanOptions::default(), &mut clock)
                .map_err(|e| format!("{name} {method}: {e}"))?;
            times.push(p.legs[0].micros.search);
            last = Some(p);
        }
        let p = last.ok_or("no run")?;
        // Measured on the risk map of the proposed method, so every row's risk cost counts the
        // same k (the traditional A* plans without zones but drives through them).
        let measure = RiskStage::build(&grid, frame, base).map_err(|e| e.to_string())?;
        let report = p.report(&measure.cost_map, frame);
        let mut r = report.stage(StageKind::Search).and_then(|s| s.metrics).ok_or("no search row")?;
        r.micros = Some(median(times));
        found.push((method, r, None));
    }
    let cfg = with(Algorithm::Jps);
    let cfg = PlannerConfig { stages: Stages { teb: false, ..cfg.stages }, ..cfg };
    let mut planner = Planner::new(grid.clone(), frame, cfg).map_err(|e| e.to_string())?;
    let (mut t_pruned, mut t_spline) = (Vec::new(), Vec::new());
    let mut last = None;
    for _ in 0..RUNS {
        let p = planner
            .plan_timed(start, &[goal], &PlanOptions::default(), &mut clock)
            .map_err(|e| format!("{name} pruned: {e}"))?;
        let m = p.legs[0].micros;
        t_pruned.push(m.search + m.prune);
        t_spline.push(m.search + m.prune + m.spline);
        last = Some(p);
    }
    let p = last.ok_or("no run")?;
    if let Some(e) = p.first_problem() {
        return Err(format!("{name}: {e}"));
    }
    let report = p.report(planner.cost_map(), frame);
    let metrics = |k: StageKind| report.stage(k).and_then(|s| s.metrics).ok_or(format!("{name}: no {k:?} row"));
    let mut pruned = metrics(StageKind::Pruned)?;
    pruned.micros = Some(median(t_pruned));
    found.push(("pruned", pruned, None));
    let mut spline = metrics(StageKind::Spline)?;
    spline.micros = Some(median(t_spline));
    let k_cell = spline.max_curvature_per_m.map(|k| k * resolution);
    found.push(("bspline", spline, k_cell));
    let base_report = found[0].1;
    Ok(found
        .into_iter()
        .map(|(method, metrics, max_k)| {
            let paper = paper_row(method);
            Row {
                map: name.to_string(),
                method,
                label: label(method),
                ratio: ratio(&metrics, &base_report),
                metrics,
                max_curvature_per_cell: max_k,
                paper,
                paper_ratio: paper.map(|p| Ratios {
                    nodes: p.nodes / PAPER[0].nodes,
                    avg_turn: p.avg_turn_deg / PAPER[0].avg_turn_deg,
                    length: p.length / PAPER[0].length,
                }),
            }
        })
        .collect())
}

/// Runs `amrplan table1`.
pub fn run(argv: &[String]) -> Result<(), String> {
    let args = Args::parse(
        argv,
        &[
            "inner",
            "outer",
            "weight",
            "profile",
            "heuristic",
            "corner",
            "prune",
            "refine",
            "corridor",
            "resolution",
            "spacing",
        ],
        &["json", "keep-outer-cost", "bare-prune", "global-spline"],
    )?;
    let mut base = PlannerConfig::default();
    apply_options(&mut base, &args)?;
    if args.has("bare-prune") {
        base.prune.keep_outer_cost = false;
    }
    if args.has("global-spline") {
        base.spline.mode = amrplan::spline::SplineMode::Global;
    }
    let resolution = args.real("resolution", DEFAULT_RESOLUTION_M, amrplan::limits::RESOLUTION_M)?;
    let mut rows = Vec::new();
    for m in MAPS {
        rows.extend(rows_for(m, &base, resolution)?);
    }
    if args.has("json") {
        for r in &rows {
            outln!("{}", serde_json::to_string(r).map_err(|e| e.to_string())?);
        }
        return Ok(());
    }
    outln!(
        "Table 1 on the project's Fig. 10 maps: start (0, 0), goal (49, 49); risk zones inner {} / outer {} cells, k: {:?} with weight {}; pruning {}; spline {:?}. Times in µs, median of {RUNS} runs, risk map excluded. Risk cost and clearance measured on the risk map of the proposed method for every row.",
        base.risk.inner_width.to_cells(resolution),
        base.risk.outer_width.to_cells(resolution),
        base.risk.profile,
        base.risk.weight,
        if base.prune.keep_outer_cost { "never raising the risk cost" } else { "bare (collision free only)" },
        base.spline.mode,
    );
    outln!();
    outln!(
        "| map | method | nodes | avg turn, turning vertices (°) | turning vertices | mean turn, all interior (°) | total turn (°) | length (cells) | min clearance (cells) | risk cost (cells) | max curvature (1/cell) | time (µs) | ratio ours: nodes / turn / length | paper: nodes / turn (°) / length | ratio paper: nodes / turn / length |"
    );
    outln!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|");
    for r in &rows {
        let m = &r.metrics;
        outln!(
            "| {} | {} | {} | {:.2} | {} | {:.2} | {:.1} | {:.2} | {:.3} | {:.2} | {} | {:.0} | {:.3} / {:.3} / {:.3} | {} | {} |",
            r.map,
            r.method,
            m.nodes,
            m.avg_turn_turning_deg,
            m.turning_vertices,
            m.avg_turn_deg,
            m.total_turn_deg,
            m.length_cells,
            m.min_clearance_cells,
            m.risk_cost_cells,
            r.max_curvature_per_cell.map_or("—".to_string(), |k| format!("{k:.3}")),
            m.micros.unwrap_or(f64::NAN),
            r.ratio.nodes,
            r.ratio.avg_turn,
            r.ratio.length,
            r.paper.map_or("—".to_string(), |p| format!(
                "{} / {:.2} / {:.1} ({})",
                p.nodes, p.avg_turn_deg, p.length, p.method
            )),
            r.paper_ratio
                .map_or("—".to_string(), |p| format!("{:.3} / {:.3} / {:.3}", p.nodes, p.avg_turn, p.length)),
        );
    }
    outln!();
    for line in FOOTER {
        outln!("{line}");
    }
    Ok(())
}

/// The definitions and the straight-line bound, printed under the table.
const FOOTER: [&str; 9] = [
    "Rows: traditional-astar = the paper's traditional A* (Euclidean heuristic, Eq. 3; 8 neighbours; no zones); dijkstra-risk = Dijkstra on the risk map, a stand-in for the cited improved Dijkstra [Shaher 2022], which the paper does not describe; astar-risk = A* with f = g + h + k (Eq. 4); jps-risk = JPS on the risk map; pruned = the proposed method (JPS + redundant-point removal of Fig. 4, refinement, corner pulling); bspline = its cubic B-spline (nodes = control points, measured along the samples).",
    "nodes: points of the path, start and goal included. Turning angle at an interior vertex: |change of heading| in [0°, 180°]. avg turn, turning vertices: their sum over the vertices that turn (Table 1's 'average turning angle', which the paper does not define); mean turn, all interior: the same sum over all nodes − 2; total turn: the sum.",
    "length: Euclidean, in cells. min clearance: exact distance from any point of the path to the nearest obstacle-cell centre. risk cost: length + Σ k(m) over the cells the path enters (the risk-aware search's own measure, Eq. 4).",
    "Ratios are method ÷ traditional A* (ours from our rows, the paper's from its Table 1, one table for both Fig. 10 scenarios).",
    "Straight-line bound: no path is shorter than the straight line from start to goal. The paper's test runs from S (0, 0) to G (50, 50) on a 50 × 50 grid: √(50² + 50²) = 50√2 = 70.71 cells (our maps: (0, 0) to (49, 49), 49√2 = 69.30 cells).",
    "The paper's 72.5 (traditional A*) is 1.025 × 70.71, possible; its 63.6 (improved Dijkstra) = 0.899 × 70.71 and 56.2 (proposed) = 0.795 × 70.71 are shorter than the straight line, so they cannot be path lengths in cells between those points: they must use another unit or another start and goal, which the paper does not say.",
    "So the paper's length ratios (0.877, 0.775) cannot be reproduced by any path with the same ends; ours are bounded below by 69.30 / (our traditional A* length).",
    "What a reader can compare: the node ratio (pruning leaves a handful of vertices of a grid path of about 50-70 cells) and the turning-angle ratio (fewer, smaller turns), not absolute figures.",
    "Options: --outer 0 (no outer zone, k never counts), --bare-prune (the paper's bare shortcut rule), --global-spline (one curve through all pruned vertices), --inner/--weight/--profile as for `plan`.",
];
