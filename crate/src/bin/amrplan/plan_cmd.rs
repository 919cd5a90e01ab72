//! `amrplan plan`: run the whole pipeline (risk map → search → pruning → B-spline) on a map file
//! and print every stage's path and metrics, as text or as one JSON object.

use crate::args::{Args, parse_cell, parse_choice, parse_real};
use crate::limits_opt;
use crate::out::outln;
use amrplan::geom::Cell;
use amrplan::grid::{Connectivity, GridFrame, OccupancyGrid};
use amrplan::limits::{CountRange, RESOLUTION_M, RealRange, SAMPLE_SPACING_M};
use amrplan::metrics::Report;
use amrplan::plan::{self, Leg, PlanOptions, Planner, PlannerConfig, StageKind, TebOutcome};
use amrplan::prune::{MAX_CORRIDOR_CELLS, MAX_REFINE_RADIUS_CELLS};
use amrplan::risk::{CostProfile, MAX_DECAY, MAX_WEIGHT, MAX_WIDTH_CELLS, RiskConfig, Width};
use amrplan::search::Algorithm;
use serde_json::{Value, json};
use std::time::Instant;

/// Options that take a value.
const WITH_VALUE: &[&str] = &[
    "map",
    "start",
    "inner",
    "outer",
    "weight",
    "profile",
    "algo",
    "heuristic",
    "rule",
    "corner",
    "prune",
    "refine",
    "corridor",
    "resolution",
    "spacing",
    "settings",
];

/// Default cell size when the map file does not say (MovingAI maps do not): 5 cm, a common
/// ROS map_server resolution.
pub const DEFAULT_RESOLUTION_M: f64 = 0.05;

/// Takes every `--goal X,Y` (or `--goal=X,Y`) out of `argv`, in order.
fn take_goals(argv: &[String]) -> Result<(Vec<Cell>, Vec<String>), String> {
    let mut goals = Vec::new();
    let mut rest = Vec::new();
    let mut it = argv.iter();
    while let Some(a) = it.next() {
        if a == "--goal" {
            let v = it.next().ok_or("--goal needs a value X,Y")?;
            goals.push(parse_cell(v).map_err(|e| format!("--goal: {e}"))?);
        } else if let Some(v) = a.strip_prefix("--goal=") {
            goals.push(parse_cell(v).map_err(|e| format!("--goal: {e}"))?);
        } else {
            rest.push(a.clone());
        }
    }
    Ok((goals, rest))
}

/// The risk-zone options, shared by every subcommand that builds a risk map (`plan`, `table1`,
/// `bench search`) so that they parse alike: `--inner CELLS`, `--outer CELLS`, `--weight K`,
/// `--profile constant|exponential:DECAY`.
pub const RISK_OPTIONS: &[&str] = &["inner", "outer", "weight", "profile"];

/// `--inner`/`--outer`: what the risk module accepts as a width in cells.
const ZONE_WIDTH_CELLS: RealRange = RealRange { min: 0.0, max: MAX_WIDTH_CELLS, unit: "cells" };

/// `--weight`: what the risk module accepts as k.
const RISK_WEIGHT: RealRange = RealRange { min: 0.0, max: MAX_WEIGHT, unit: "(cost added per outer-zone cell)" };

/// `--profile exponential:DECAY`: what the risk module accepts as the decay.
const PROFILE_DECAY: RealRange = RealRange { min: 0.0, max: MAX_DECAY, unit: "per cell" };

/// `--refine`: what the pruning stage accepts.
const REFINE_CELLS: CountRange = CountRange { min: 0, max: MAX_REFINE_RADIUS_CELLS as u64, unit: "cells (0 = off)" };

/// `--corridor`: what the pruning stage accepts.
const CORRIDOR_CELLS: CountRange = CountRange { min: 0, max: MAX_CORRIDOR_CELLS as u64, unit: "cells (0 = off)" };

/// Reads the risk-zone options ([`RISK_OPTIONS`]) into `risk`; returns whether any was given.
pub fn apply_risk_options(risk: &mut RiskConfig, args: &Args) -> Result<bool, String> {
    let mut given = false;
    if args.get("inner").is_some() {
        risk.inner_width = Width::cells(args.real("inner", 0.0, ZONE_WIDTH_CELLS)?);
        given = true;
    }
    if args.get("outer").is_some() {
        risk.outer_width = Width::cells(args.real("outer", 0.0, ZONE_WIDTH_CELLS)?);
        given = true;
    }
    if args.get("weight").is_some() {
        risk.weight = args.real("weight", risk.weight, RISK_WEIGHT)?;
        given = true;
    }
    if let Some(p) = args.get("profile") {
        risk.profile = parse_profile(p)?;
        given = true;
    }
    Ok(given)
}

/// Parses `--profile constant` or `--profile exponential:DECAY` (DECAY per cell), the `kind`
/// names of the JSON settings.
fn parse_profile(text: &str) -> Result<CostProfile, String> {
    let bad =
        || format!("--profile '{text}': use constant or exponential:DECAY (DECAY per cell, e.g. exponential:0.5)");
    match text.split_once(':') {
        None if text == "constant" => Ok(CostProfile::Constant),
        Some(("exponential", d)) => Ok(CostProfile::Exponential { decay: parse_real("profile", d, PROFILE_DECAY)? }),
        _ => Err(bad()),
    }
}

/// Parses `--rule`: the JSON names `eight` and `four`, or the digits for short.
pub fn parse_rule(text: &str) -> Result<Connectivity, String> {
    let name = match text {
        "8" => "eight",
        "4" => "four",
        other => other,
    };
    parse_choice("rule", name).map_err(|e| format!("{e} (or 8, 4)"))
}

/// Reads the stage options shared by `plan` and `table1` into a configuration.
pub fn apply_options(cfg: &mut PlannerConfig, args: &Args) -> Result<(), String> {
    apply_risk_options(&mut cfg.risk, args)?;
    if let Some(h) = args.choice("heuristic")? {
        cfg.search.heuristic = h;
    }
    if let Some(a) = args.choice("algo")? {
        cfg.search.algorithm = a;
    }
    if let Some(r) = args.get("rule") {
        cfg.search.neighbourhood.connectivity = parse_rule(r)?;
    }
    if let Some(c) = args.choice("corner")? {
        cfg.search.neighbourhood.corner = c;
    }
    if let Some(p) = args.choice("prune")? {
        cfg.prune.method = p;
    }
    cfg.prune.refine_radius_cells = args.count("refine", cfg.prune.refine_radius_cells as u64, REFINE_CELLS)? as u32;
    cfg.prune.corridor_cells = args.count("corridor", cfg.prune.corridor_cells as u64, CORRIDOR_CELLS)? as u32;
    if args.has("keep-outer-cost") {
        cfg.prune.keep_outer_cost = true;
    }
    cfg.spline.sample_spacing_m = args.real("spacing", cfg.spline.sample_spacing_m, SAMPLE_SPACING_M)?;
    Ok(())
}

/// The algorithm's name as used in the JSON stage key.
pub fn algo_name(a: Algorithm) -> &'static str {
    a.name()
}

fn cells_json(cells: &[Cell]) -> Value {
    json!(cells.iter().map(|c| [c.x, c.y]).collect::<Vec<_>>())
}

fn leg_json(leg: &Leg, report: &plan::PlanReport, algo: &str, frame: GridFrame) -> Value {
    let metrics = |k: StageKind| report.stage(k).map(|r| json!(r));
    let mut stages = serde_json::Map::new();
    stages.insert(
        algo.to_string(),
        json!({"units": "cells", "path": cells_json(&leg.search.path.cells), "cost_cells": leg.search.path.cost, "metrics": metrics(StageKind::Search)}),
    );
    stages.insert(
        "pruned".into(),
        json!({"units": "m", "path": pruned_metres(leg, frame), "cells": cells_json(&leg.pruned.cells), "indices": leg.pruned.indices, "metrics": metrics(StageKind::Pruned)}),
    );
    let spline = match &leg.smooth {
        Ok(sm) => {
            let samples: Vec<[f64; 2]> = sm.samples.iter().map(|s| [s.pos.x, s.pos.y]).collect();
            let ctrl: Vec<[f64; 2]> = sm.spline.control_points().iter().map(|p| [p.x, p.y]).collect();
            json!({"units": "m", "path": samples, "control_points": ctrl, "required_clearance_m": sm.required_clearance_m, "metrics": metrics(StageKind::Spline)})
        }
        Err(e) => json!({"error": e.to_string(), "metrics": metrics(StageKind::Spline)}),
    };
    stages.insert("spline".into(), spline);
    let teb = match &leg.teb {
        TebOutcome::Ran(t) => {
            let poses: Vec<[f64; 4]> =
                t.trajectory.points.iter().map(|p| [p.pose.pos.x, p.pose.pos.y, p.pose.theta_rad, p.time_s]).collect();
            json!({"units": "m, rad, s", "poses": poses, "windows": t.windows, "covered_m": t.covered_m, "path_m": t.path_m, "whole": t.is_whole(), "feasibility": t.feasibility, "problems": t.problems, "metrics": metrics(StageKind::Teb)})
        }
        TebOutcome::Failed(e) => json!({"error": e.to_string(), "metrics": metrics(StageKind::Teb)}),
        TebOutcome::Off => json!({"off": true}),
        TebOutcome::Skipped => json!({"skipped": "the leg starts at its goal"}),
    };
    stages.insert("teb".into(), teb);
    json!({"start": [leg.start.x, leg.start.y], "goal": [leg.goal.x, leg.goal.y], "stages": stages})
}

/// One line of metrics for the text output.
pub fn metrics_line(r: &Report) -> String {
    let mut s = format!(
        "nodes {}, length {:.2} cells ({:.3} m; straight line {:.2} cells), avg turn {:.2}°, max turn {:.2}°, total turn {:.1}°, min clearance {:.3} cells",
        r.nodes,
        r.length_cells,
        r.length_m,
        r.straight_line_cells,
        r.avg_turn_deg,
        r.max_turn_deg,
        r.total_turn_deg,
        r.min_clearance_cells
    );
    if let Some(k) = r.max_curvature_per_m {
        s += &format!(", max curvature {k:.3} 1/m");
    }
    if let Some(e) = r.expanded {
        s += &format!(", {e} expanded");
    }
    if let Some(t) = r.micros {
        s += &format!(", {t:.0} µs");
    }
    s
}

/// The pruned path's final vertices (after corner pulling) in world metres.
fn pruned_metres(leg: &Leg, frame: GridFrame) -> Vec<[f64; 2]> {
    leg.pruned.points.iter().map(|g| frame.grid_to_world(g.x, g.y)).map(|p| [p.x, p.y]).collect()
}

fn cells_text(cells: &[Cell]) -> String {
    cells.iter().map(|c| format!("({},{})", c.x, c.y)).collect::<Vec<_>>().join(" ")
}

/// What `amrplan plan` plans once its options are checked and its map is read.
pub struct PlanJob {
    /// The map file as given.
    pub path: String,
    /// The map.
    pub grid: OccupancyGrid,
    /// Where it sits in the world (the resolution from `--resolution`, a ROS map or the default).
    pub frame: GridFrame,
    /// Start cell.
    pub start: Cell,
    /// Goal cells in order.
    pub goals: Vec<Cell>,
    /// The validated configuration.
    pub cfg: PlannerConfig,
    /// `--json` was given.
    pub json: bool,
}

/// Checks the options of `amrplan plan` and reads its map: everything before the planning.
pub fn prepare(argv: &[String]) -> Result<PlanJob, String> {
    let (goals, rest) = take_goals(argv)?;
    let with_value: Vec<&str> = WITH_VALUE.iter().chain(&limits_opt::OPTIONS).copied().collect();
    let args = Args::parse(&rest, &with_value, &["json", "keep-outer-cost"])?;
    if goals.is_empty() {
        return Err("--goal X,Y is required (repeat it for a route through several goals)".into());
    }
    let limits = limits_opt::from_args(&args)?;
    limits.check_goals(goals.len()).map_err(|e| format!("{e} (or raise --max-goals)"))?;
    let path = args.require("map")?;
    let start = args.cell("start")?;
    let mut cfg = match args.get("settings") {
        None => PlannerConfig::default(),
        Some(v) => read_settings(v, &limits)?,
    };
    apply_options(&mut cfg, &args)?;
    let given_resolution = args.get("resolution").map(|v| parse_real("resolution", v, RESOLUTION_M)).transpose()?;
    let (grid, map_frame) = limits_opt::read_map(path, &limits)?;
    // --resolution wins over a ROS map's own; a .map file has none, so the default applies.
    let frame = match (given_resolution, map_frame) {
        (Some(r), Some(f)) => GridFrame { resolution_m: r, ..f },
        (Some(r), None) => GridFrame::new(r, grid.height()),
        (None, Some(f)) => f,
        (None, None) => GridFrame::new(DEFAULT_RESOLUTION_M, grid.height()),
    };
    cfg.validate().map_err(|e| e.to_string())?;
    Ok(PlanJob { path: path.to_string(), grid, frame, start, goals, cfg, json: args.has("json") })
}

/// Runs `amrplan plan`.
pub fn run(argv: &[String]) -> Result<(), String> {
    let PlanJob { path, grid, frame, start, goals, cfg, json } = prepare(argv)?;
    let resolution = frame.resolution_m;
    let t0 = Instant::now();
    let mut clock = move || t0.elapsed().as_secs_f64() * 1e6;
    let t_risk = clock();
    let mut planner = Planner::new(grid.clone(), frame, cfg.clone()).map_err(|e| e.to_string())?;
    let risk_micros = clock() - t_risk;
    let route = planner.plan_timed(start, &goals, &PlanOptions::default(), &mut clock).map_err(|e| e.to_string())?;
    let algo = algo_name(cfg.search.algorithm);
    let map = planner.cost_map();
    let route_report = route.report(map, frame);
    if json {
        let legs: Vec<Value> = route
            .legs
            .iter()
            .map(|l| leg_json(l, &plan::report_legs(std::slice::from_ref(l), map, frame), algo, frame))
            .collect();
        let mut out = json!({
            "map": path,
            "width": grid.width(),
            "height": grid.height(),
            "resolution_m": resolution,
            "risk_micros": risk_micros,
            "config": cfg,
            "report": route_report,
        });
        if legs.len() == 1 {
            out["stages"] = legs[0]["stages"].clone();
            out["start"] = legs[0]["start"].clone();
            out["goal"] = legs[0]["goal"].clone();
        } else {
            out["legs"] = json!(legs);
        }
        outln!("{out}");
        return Ok(());
    }
    outln!(
        "map {path} ({}×{}), {resolution} m per cell; risk zones: inner {} cells, outer {} cells (k = {}); risk map {:.0} µs",
        grid.width(),
        grid.height(),
        planner.risk().inner_width_cells,
        cfg.risk.outer_width.to_cells(resolution),
        cfg.risk.weight,
        risk_micros
    );
    outln!("cells are (x = column, y = row from the top); metres are world coordinates (y up)");
    for (i, leg) in route.legs.iter().enumerate() {
        let r = plan::report_legs(std::slice::from_ref(leg), map, frame);
        let line = |k: StageKind| match r.stage(k) {
            Some(s) => stage_line(s),
            None => String::new(),
        };
        outln!("leg {}: {} → {}", i + 1, leg.start, leg.goal);
        outln!("  {algo} path (cells): {}", cells_text(&leg.search.path.cells));
        outln!("    {}", line(StageKind::Search));
        outln!("  pruned cells (the kept cell centres): {}", cells_text(&leg.pruned.cells));
        let pulled: Vec<String> =
            pruned_metres(leg, frame).iter().map(|p| format!("({:.3},{:.3})", p[0], p[1])).collect();
        outln!("  pruned path (m, pulled taut around the corners): {}", pulled.join(" "));
        outln!("    {}", line(StageKind::Pruned));
        match &leg.smooth {
            Ok(sm) => {
                let ctrl: Vec<String> =
                    sm.spline.control_points().iter().map(|p| format!("({:.3},{:.3})", p.x, p.y)).collect();
                outln!(
                    "  spline control points (m): {}; {} samples every ≤ {} m",
                    ctrl.join(" "),
                    sm.samples.len(),
                    cfg.spline.sample_spacing_m
                );
            }
            Err(e) => outln!("  spline: none ({e})"),
        }
        outln!("    {}", line(StageKind::Spline));
        match &leg.teb {
            TebOutcome::Ran(t) => outln!(
                "  TEB trajectory: {} poses in {} band(s), {:.2} s",
                t.trajectory.points.len(),
                t.windows,
                t.trajectory.duration_s()
            ),
            TebOutcome::Failed(e) => outln!("  TEB: none ({e})"),
            TebOutcome::Off => outln!("  TEB: off"),
            TebOutcome::Skipped => outln!("  TEB: nothing to drive"),
        }
        outln!("    {}", line(StageKind::Teb));
    }
    Ok(())
}

/// Reads `--settings`: inline JSON (starting with `{`) or the path of a JSON file, in the one
/// settings schema (`PlannerConfig`) the page, scenario files and links use.
fn read_settings(v: &str, limits: &amrplan::limits::Limits) -> Result<PlannerConfig, String> {
    let inline = v.trim_start();
    let looks_like_json =
        inline.starts_with(['[', '"']) || inline.parse::<f64>().is_ok() || ["true", "false", "null"].contains(&inline);
    let text = if inline.starts_with('{') {
        v.to_string()
    } else if looks_like_json && !std::path::Path::new(v).is_file() {
        // Inline JSON that is not an object: not a file name either.
        return Err(format!(
            "--settings {v}: settings are a JSON object like '{{\"risk\": {{\"inner_width\": 1}}}}', or the name of a file holding one"
        ));
    } else {
        limits_opt::read_file_within(v, limits)
            .map_err(|e| format!("--settings: {e} (give a JSON object or a file holding one)"))?
    };
    PlannerConfig::from_json(&text).map_err(|e| format!("--settings: {e}"))
}

/// One stage's row for the text output: its metrics, then its status and problems.
fn stage_line(s: &plan::StageReport) -> String {
    let mut out = match &s.metrics {
        Some(m) => metrics_line(m),
        None => "no path".to_string(),
    };
    if let Some(t) = s.time_s {
        out += &format!(", travel time {t:.2} s");
    }
    if let Some(w) = s.max_wheel_speed_mps {
        out += &format!(", max wheel speed {w:.3} m/s");
    }
    if let Some(c) = s.coverage.filter(|c| !c.is_whole()) {
        out += &format!(
            ", over the first {:.1} m of {:.1} m (the TEB horizon, stages.teb_horizon_m; 0 covers the whole leg)",
            c.covered_m, c.route_m
        );
    }
    if s.micros > 0.0 {
        out += &format!(", stage {:.0} µs", s.micros);
    }
    match s.status {
        plan::StageStatus::Ok => {}
        plan::StageStatus::Off => out += " [off]",
        plan::StageStatus::Infeasible => out += &format!(" [INFEASIBLE: {}]", s.problems.join("; ")),
        plan::StageStatus::Failed => out += &format!(" [FAILED: {}]", s.problems.join("; ")),
    }
    out
}
