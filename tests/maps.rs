//! Every file in `maps/` speaks the one settings schema: the presets of `maps/index.json` and
//! the scenarios' `settings` read strictly as `PlannerConfig` (a misspelled key fails here, not
//! silently on the page), and every preset plans through every stage with its own settings, as
//! the page opens it.

use amrplan::io::{movingai, scenario};
use amrplan::plan::{PlanOptions, Planner, PlannerConfig, StageKind, StageStatus};
use amrplan::{Cell, GridFrame};
use std::path::Path;

fn maps_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/maps"))
}

#[test]
fn every_preset_reads_strictly_and_plans_every_stage() {
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(maps_dir().join("index.json")).unwrap()).unwrap();
    let presets = index["maps"].as_array().unwrap();
    assert!(presets.len() >= 5, "maps/index.json lists {} presets", presets.len());
    for p in presets {
        let file = p["file"].as_str().unwrap();
        let cfg = PlannerConfig::from_value(&p["settings"]).unwrap_or_else(|e| panic!("{file}: {e}"));
        cfg.validate().unwrap_or_else(|e| panic!("{file}: {e}"));
        let res = p["resolution_m"].as_f64().unwrap_or_else(|| panic!("{file}: no resolution_m"));
        let grid = movingai::parse_map(&std::fs::read_to_string(maps_dir().join(file)).unwrap()).unwrap();
        let cell = |v: &serde_json::Value| Cell::new(v[0].as_i64().unwrap() as i32, v[1].as_i64().unwrap() as i32);
        let start = cell(&p["start"]);
        let goals: Vec<Cell> = p["goals"].as_array().unwrap().iter().map(cell).collect();
        let frame = GridFrame::new(res, grid.height());
        let mut planner = Planner::new(grid, frame, cfg).unwrap();
        let plan = planner.plan(start, &goals, &PlanOptions::default()).unwrap_or_else(|e| panic!("{file}: {e}"));
        let report = plan.report(planner.cost_map(), frame);
        for kind in [StageKind::Search, StageKind::Pruned, StageKind::Spline, StageKind::Teb] {
            let row = report.stage(kind).unwrap();
            assert!(row.metrics.is_some(), "{file}: no {kind:?} path ({:?})", row.problems);
            println!("{file}: {kind:?} {:?} {}", row.status, row.problems.join("; "));
        }
        // The presets are the paper's figures and lessons: their TEB covers every leg whole at the
        // default horizon, so its length and travel time are the route's (Table 1's meaning).
        let coverage = report.stage(StageKind::Teb).unwrap().coverage.unwrap();
        println!("{file}: TEB covers {:.1} of {:.1} m", coverage.covered_m, coverage.route_m);
        assert!(coverage.is_whole(), "{file}: {:?}", coverage.describe());
        // The stages that have no limits to break are never reported broken.
        for kind in [StageKind::Search, StageKind::Pruned, StageKind::Spline] {
            assert_eq!(report.stage(kind).unwrap().status, StageStatus::Ok, "{file}: {kind:?}");
        }
    }
}

#[test]
fn every_scenario_reads_strictly() {
    let mut n = 0;
    for entry in std::fs::read_dir(maps_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") || path.file_name().is_some_and(|f| f == "index.json") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let sc = scenario::parse_scenario(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        PlannerConfig::from_value(&sc.settings).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        n += 1;
    }
    assert!(n >= 4, "only {n} scenarios in maps/");
}
