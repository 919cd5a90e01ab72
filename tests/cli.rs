//! The `amrplan` command line, run as a process: `bench search` on a small map and scenario
//! written here, its costs against a plain Dijkstra written here (its own move rule, no shared
//! code with the engines) over the same cost map, with and without the risk options of `plan`;
//! the JSON-line format; a closed stdout pipe ends the command cleanly.
// Native-only: these tests start processes.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use amrplan::distance::DistanceField;
use amrplan::geom::Cell;
use amrplan::grid::{GridFrame, OccupancyGrid};
use amrplan::io::movingai::write_map;
use amrplan::risk::{CostMap, CostProfile, RiskConfig, Width};
use std::path::PathBuf;
use std::process::{Command, Stdio};

const MAP: &str = "
    ..............................
    ..####..........#.............
    ..#.............#.............
    ..#......###....#......#......
    .........#.#...........#......
    ............#..........#......
    ####.......#......######......
    ...........#..................
    ..##.......#......##..........
    ..##..............##.....#....
    .........................#....
    .......######............#....
    ..............................
    ....#.............#####.......
    ....#.........................
    ..............................
";

fn amrplan() -> Command {
    Command::new(env!("CARGO_BIN_EXE_amrplan"))
}

/// A fresh directory for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("amrplan-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// A scratch directory holding `m.map` with `text`; returns the directory and the map's path.
fn map_file(name: &str, text: &str) -> (PathBuf, String) {
    let dir = scratch(name);
    let map = dir.join("m.map");
    std::fs::write(&map, text).expect("write map");
    let path = map.to_str().expect("utf-8 path").to_string();
    (dir, path)
}

fn lcg(s: &mut u64) -> u64 {
    *s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    *s >> 33
}

/// Writes the map and `n` seeded queries between free cells of the grid (column 9 = 0: the tests
/// compare with the oracle, not with the file); returns the paths and the queries.
fn write_files(dir: &std::path::Path, grid: &OccupancyGrid, n: usize) -> (String, String, Vec<(Cell, Cell)>) {
    let free: Vec<Cell> = (0..grid.len()).map(|i| grid.cell_at(i)).filter(|&c| !grid.is_blocked(c)).collect();
    let mut seed = 7;
    let queries: Vec<(Cell, Cell)> = (0..n)
        .map(|_| (free[lcg(&mut seed) as usize % free.len()], free[lcg(&mut seed) as usize % free.len()]))
        .collect();
    let mut scen = String::from("version 1\n");
    for (s, g) in &queries {
        scen += &format!("0\tm.map\t{}\t{}\t{}\t{}\t{}\t{}\t0\n", grid.width(), grid.height(), s.x, s.y, g.x, g.y);
    }
    let (map_path, scen_path) = (dir.join("m.map"), dir.join("m.scen"));
    std::fs::write(&map_path, write_map(grid)).expect("write map");
    std::fs::write(&scen_path, scen).expect("write scen");
    (map_path.display().to_string(), scen_path.display().to_string(), queries)
}

/// The oracle: the shared textbook Dijkstra (`tests/common`) with the MovingAI rule (8-connected,
/// no corner cutting), over the cost map's zones and k.
fn oracle(map: &CostMap, start: Cell, goal: Cell) -> Option<f64> {
    common::dijkstra(map, start, goal, amrplan::grid::Neighbourhood::MOVINGAI)
}

/// Runs `amrplan bench search` and returns its stdout lines, checking it succeeded.
fn bench(args: &[&str]) -> Vec<String> {
    let out = amrplan().args(["bench", "search"]).args(args).output().expect("run amrplan");
    assert!(out.status.success(), "amrplan {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).expect("utf-8").lines().map(str::to_string).collect()
}

/// Checks the documented JSON-line format (keys in order) and returns (cost, valid) per query.
fn parse_lines(lines: &[String], algo: &str, queries: usize) -> Vec<(Option<f64>, bool)> {
    assert_eq!(lines.len(), queries + 1, "one line per query and a summary");
    let keys = ["\"algo\":", "\"map\":", "\"query\":", "\"cost\":", "\"expanded\":", "\"micros\":", "\"valid\":"];
    let mut out = Vec::new();
    for (i, line) in lines[..queries].iter().enumerate() {
        let pos: Vec<usize> =
            keys.iter().map(|k| line.find(k).unwrap_or_else(|| panic!("{k} missing: {line}"))).collect();
        assert!(pos.windows(2).all(|p| p[0] < p[1]), "keys out of order: {line}");
        let v: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
        assert_eq!(v.as_object().map(|o| o.len()), Some(keys.len()), "{line}");
        assert_eq!(v["algo"], algo);
        assert_eq!(v["map"], "m.map");
        assert_eq!(v["query"], i);
        assert!(v["expanded"].is_u64() && v["micros"].as_f64().is_some_and(|t| t >= 0.0), "{line}");
        out.push((v["cost"].as_f64(), v["valid"].as_bool().expect("valid is a bool")));
    }
    let summary = &lines[queries];
    assert!(summary.starts_with(r#"{"summary":true,"queries":"#), "{summary}");
    let v: serde_json::Value = serde_json::from_str(summary).expect("a JSON summary");
    assert_eq!(v["queries"], queries);
    assert!(v["total_micros"].as_f64().is_some() && v["median_micros"].as_f64().is_some(), "{summary}");
    out
}

fn risk_map(grid: &OccupancyGrid, risk: &RiskConfig) -> CostMap {
    let field = DistanceField::compute(grid, GridFrame::new(0.05, grid.height()));
    CostMap::build(grid, &field, risk).expect("risk map")
}

/// Runs every algorithm on `map` with `extra` options and checks each query against the oracle:
/// Dijkstra and A* at the optimal cost, JPS at a cost no lower; null exactly when the oracle
/// finds no path; every returned path valid.
fn check_against_oracle(name: &str, grid: &OccupancyGrid, map: &CostMap, extra: &[&str]) {
    let dir = scratch(name);
    let (map_path, scen_path, queries) = write_files(&dir, grid, 40);
    let truth: Vec<Option<f64>> = queries.iter().map(|&(s, g)| oracle(map, s, g)).collect();
    assert!(truth.iter().filter(|t| t.is_some()).count() >= 20, "{name}: too few reachable queries to test");
    for algo in ["dijkstra", "astar", "jps"] {
        let mut args = vec!["--algo", algo, "--map", &map_path, "--scen", &scen_path];
        args.extend_from_slice(extra);
        let got = parse_lines(&bench(&args), algo, queries.len());
        for (i, ((cost, valid), want)) in got.iter().zip(&truth).enumerate() {
            let (s, g) = queries[i];
            match (cost, want) {
                (None, None) => assert!(!valid, "{name} {algo} query {i}: no path cannot be valid"),
                (Some(c), Some(w)) => {
                    assert!(valid, "{name} {algo} query {i} {s} → {g}: path not valid");
                    if algo == "jps" {
                        assert!(*c >= w - 1e-9, "{name} jps query {i} {s} → {g}: {c} below the optimum {w}");
                    } else {
                        assert!((c - w).abs() < 1e-9, "{name} {algo} query {i} {s} → {g}: cost {c}, oracle {w}");
                    }
                }
                _ => panic!("{name} {algo} query {i} {s} → {g}: cost {cost:?}, oracle {want:?}"),
            }
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bench_search_without_risk_options_searches_the_plain_map() {
    let grid = OccupancyGrid::from_picture(MAP).expect("map");
    check_against_oracle("plain", &grid, &CostMap::uniform(&grid), &[]);
}

#[test]
fn bench_search_with_risk_options_searches_plans_risk_map() {
    let grid = OccupancyGrid::from_picture(MAP).expect("map");
    // Constant profile: inner and outer widths and the weight as given.
    let risk =
        RiskConfig { inner_width: Width::cells(1.0), outer_width: Width::cells(2.0), weight: 1.5, ..RiskConfig::NONE };
    let map = risk_map(&grid, &risk);
    assert!(map.zone_counts()[1] > 0 && map.zone_counts()[2] > 0, "the map has outer and inner cells");
    // (The default profile falls with the distance, so the constant one is asked for by name.)
    check_against_oracle(
        "constant",
        &grid,
        &map,
        &["--inner", "1", "--outer", "2", "--weight", "1.5", "--profile", "constant"],
    );
    // Exponential profile; unset options take plan's defaults (inner 1).
    let risk = RiskConfig {
        outer_width: Width::cells(3.0),
        weight: 4.0,
        profile: CostProfile::Exponential { decay: 0.7 },
        ..RiskConfig::default()
    };
    let map = risk_map(&grid, &risk);
    check_against_oracle(
        "exponential",
        &grid,
        &map,
        &["--outer", "3", "--weight", "4", "--profile", "exponential:0.7"],
    );
}

#[test]
fn bench_search_rejects_a_bad_profile_with_a_hint() {
    let out = amrplan()
        .args(["bench", "search", "--algo", "astar", "--map", "x.map", "--scen", "x.scen", "--profile", "steep"])
        .output()
        .expect("run amrplan");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("exponential:DECAY"), "{err}");
}

/// Runs amrplan with `args`, closes its stdout at once, and checks it still ends successfully
/// without a panic (a reader such as `head` going away is not an error).
fn assert_closed_pipe_is_a_clean_stop(args: &[&str]) {
    let mut child = amrplan().args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("start amrplan");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait for amrplan");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?}: exit {:?}, stderr: {err}", out.status);
    assert!(!err.contains("panicked"), "{args:?}: {err}");
}

#[test]
fn a_closed_stdout_pipe_ends_bench_search_cleanly() {
    let grid = OccupancyGrid::from_picture(MAP).expect("map");
    let dir = scratch("pipe");
    // About 110 bytes a line: 1000 lines overflow the 64 KiB pipe buffer, so a write must fail
    // after the reader is gone, however the processes are scheduled.
    let (map_path, scen_path, _) = write_files(&dir, &grid, 1000);
    assert_closed_pipe_is_a_clean_stop(&[
        "bench", "search", "--algo", "astar", "--map", &map_path, "--scen", &scen_path,
    ]);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn every_command_answers_help_with_the_usage() {
    for args in [
        &["plan", "--help"][..],
        &["table1", "-h"],
        &["sim", "x.json", "--help"],
        &["bench", "teb", "--help"],
        &["help"],
    ] {
        let out = amrplan().args(args).output().expect("run amrplan");
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{args:?}: exit {:?}", out.status);
        assert!(text.contains("USAGE:") && text.contains("amrplan plan --map"), "{args:?}: {text}");
    }
}

#[test]
fn a_closed_stdout_pipe_ends_plan_cleanly() {
    let map = format!("{}/maps/fig10a-three-obstacles.map", env!("CARGO_MANIFEST_DIR"));
    // The reader is gone before the plan (milliseconds of work) prints its first line.
    assert_closed_pipe_is_a_clean_stop(&["plan", "--map", &map, "--start", "0,0", "--goal", "49,49", "--goal", "0,49"]);
}

// ---- output that cannot crash ------------------------------------------------------------------

/// A small valid map, given to the CLI on its stdin (`--map /dev/stdin`), so a test can decide
/// when the process gets to write: only after its input is complete.
const STDIN_MAP: &str = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n";

/// Runs `plan --map /dev/stdin` with `map` on stdin, after closing the pipes `close_out` and
/// `close_err` (their readers gone before the process writes anything); returns the exit code
/// and what stderr said (empty when closed).
fn plan_from_stdin(map: &str, close_out: bool, close_err: bool) -> (Option<i32>, String) {
    use std::io::Write;
    let mut child = amrplan()
        .args(["plan", "--map", "/dev/stdin", "--start", "0,0", "--goal", "3,2", "--inner", "0"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start amrplan");
    if close_out {
        drop(child.stdout.take());
    }
    if close_err {
        drop(child.stderr.take());
    }
    let mut stdin = child.stdin.take().expect("stdin piped");
    stdin.write_all(map.as_bytes()).expect("write the map");
    drop(stdin);
    let out = child.wait_with_output().expect("wait for amrplan");
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Runs `args` with stdout and stderr sent to `/dev/full` as chosen; returns the exit code and
/// stderr (when not full).
fn with_full_device(args: &[&str], full_out: bool, full_err: bool) -> (Option<i32>, String) {
    let full = || Stdio::from(std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full exists"));
    let mut cmd = amrplan();
    cmd.args(args).stdout(if full_out { full() } else { Stdio::null() });
    cmd.stderr(if full_err { full() } else { Stdio::piped() });
    let out = cmd.output().expect("run amrplan");
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_closed_stderr_pipe_keeps_the_error_status() {
    let (code, _) = plan_from_stdin("type hexagonal\n", false, true);
    assert_eq!(code, Some(2), "an error with stderr closed must still exit 2, never 101");
    // The same input with stderr open says what is wrong.
    let (code, err) = plan_from_stdin("type hexagonal\n", false, false);
    assert_eq!(code, Some(2));
    assert!(err.contains("hexagonal"), "{err}");
}

#[test]
fn a_closed_stdout_pipe_is_success_and_a_closed_stderr_changes_nothing() {
    let (code, err) = plan_from_stdin(STDIN_MAP, true, false);
    assert_eq!(code, Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let (code, _) = plan_from_stdin(STDIN_MAP, true, true);
    assert_eq!(code, Some(0));
}

#[test]
fn a_full_stderr_keeps_the_error_status() {
    for args in [&["plan", "--map", "/nonexistent.map", "--start", "0,0", "--goal", "1,1"][..], &[], &["nonsense"]] {
        let (code, _) = with_full_device(args, false, true);
        assert_eq!(code, Some(2), "{args:?}: an error with stderr on /dev/full must exit 2, never 101");
    }
}

#[test]
fn a_full_stdout_is_reported_with_status_1() {
    let map = format!("{}/maps/fig10a-three-obstacles.map", env!("CARGO_MANIFEST_DIR"));
    let plan = ["plan", "--map", &map, "--start", "0,0", "--goal", "49,49"];
    for args in [&plan[..], &["help"]] {
        let (code, err) = with_full_device(args, true, false);
        assert_eq!(code, Some(1), "{args:?}: {err}");
        assert!(err.contains("cannot write the output") && !err.contains("panicked"), "{args:?}: {err}");
        // Both streams full: nothing can be said, the status still tells.
        assert_eq!(with_full_device(args, true, true).0, Some(1), "{args:?}");
    }
}

// ---- reading within the limits -----------------------------------------------------------------

/// The default input limit, 64 MiB, as the messages write it.
const LIMIT: &str = "more than 67108864 bytes";

fn run_err(args: &[&str]) -> String {
    let out = amrplan().args(args).output().expect("run amrplan");
    assert_eq!(out.status.code(), Some(2), "{args:?} should fail with status 2");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn a_device_that_never_ends_is_read_to_the_limit_and_refused() {
    let point = ["--start", "0,0", "--goal", "1,1"];
    for args in [
        &["plan", "--map", "/dev/zero"][..],
        &["sim", "/dev/zero"],
        &["bench", "distance", "--map", "/dev/zero"],
        &["bench", "prune", "--map", "/dev/zero", "--scen", "/dev/zero"],
        &["bench", "search", "--algo", "astar", "--map", "/dev/zero", "--scen", "/dev/zero"],
    ] {
        let args: Vec<&str> =
            if args[0] == "plan" { args.iter().chain(&point).copied().collect() } else { args.to_vec() };
        let err = run_err(&args);
        assert!(err.contains("/dev/zero") && err.contains(LIMIT), "{args:?}: {err}");
    }
}

/// Writes zeros to `w` until the reader goes away.
fn endless(mut w: impl std::io::Write) {
    let block = vec![b'.'; 1 << 16];
    while w.write_all(&block).is_ok() {}
}

#[test]
fn a_pipe_that_never_ends_is_read_to_the_limit_and_refused() {
    let mut child = amrplan()
        .args(["plan", "--map", "/dev/stdin", "--start", "0,0", "--goal", "1,1"])
        .stdin(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start amrplan");
    let stdin = child.stdin.take().expect("stdin piped");
    let writer = std::thread::spawn(move || endless(stdin));
    let out = child.wait_with_output().expect("wait for amrplan");
    writer.join().expect("the writer stops when the reader is gone");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(LIMIT), "{err}");
}

#[test]
fn a_fifo_that_never_ends_is_read_to_the_limit_and_refused() {
    let dir = scratch("fifo");
    let fifo = dir.join("map.fifo");
    let _ = std::fs::remove_file(&fifo);
    match Command::new("mkfifo").arg(&fifo).status() {
        Ok(s) if s.success() => {}
        _ => {
            println!("skipping: mkfifo is not available here");
            return;
        }
    }
    let path = fifo.clone();
    let writer = std::thread::spawn(move || {
        // Opening blocks until the CLI opens the other end.
        if let Ok(f) = std::fs::OpenOptions::new().write(true).open(path) {
            endless(f);
        }
    });
    let err = run_err(&["plan", "--map", &fifo.display().to_string(), "--start", "0,0", "--goal", "1,1"]);
    writer.join().expect("the writer stops when the reader is gone");
    assert!(err.contains(LIMIT), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_regular_file_past_the_limit_is_refused_before_it_is_read() {
    let dir = scratch("big");
    let path = dir.join("big.map");
    // Sparse: 65 MiB long without taking the disk space.
    std::fs::File::create(&path).and_then(|f| f.set_len(65 << 20)).expect("make a sparse file");
    let p = path.display().to_string();
    for args in [
        &["plan", "--map", &p, "--start", "0,0", "--goal", "1,1"][..],
        &["bench", "search", "--algo", "jps", "--map", &p, "--scen", &p],
        &["sim", &p],
    ] {
        let err = run_err(args);
        assert!(err.contains("68157440 bytes, more than the limit of 67108864 bytes"), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn plan_reads_a_ros_map_with_its_resolution() {
    let yaml = format!("{}/tests/fixtures/room.yaml", env!("CARGO_MANIFEST_DIR"));
    let out = amrplan()
        .args(["plan", "--map", &yaml, "--start", "1,1", "--goal", "3,3", "--inner", "0", "--json"])
        .output()
        .expect("run amrplan");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let meta = amrplan::io::pgm::parse_map_yaml(&std::fs::read_to_string(&yaml).unwrap()).unwrap();
    assert_eq!(v["resolution_m"], meta.resolution_m);
}

// ---- every number is checked -------------------------------------------------------------------

/// One test per numeric option: the value is refused with status 2, and the message names the
/// option, the value and the accepted range.
macro_rules! refused {
    ($name:ident, [$($arg:expr),*], $option:expr, $range:expr) => {
        #[test]
        fn $name() {
            let scenario = format!("{}/maps/fig11-indoor.json", env!("CARGO_MANIFEST_DIR"));
            let map = format!("{}/maps/fig10a-three-obstacles.map", env!("CARGO_MANIFEST_DIR"));
            let args: Vec<String> = [$($arg),*]
                .iter()
                .map(|a: &&str| a.replace("SCENARIO", &scenario).replace("MAP", &map))
                .collect();
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let err = run_err(&args);
            assert!(err.contains($option), "{args:?}: the message should name {}: {err}", $option);
            assert!(err.contains($range), "{args:?}: the message should give the range {}: {err}", $range);
        }
    };
}

const PLAN: [&str; 7] = ["plan", "--map", "MAP", "--start", "0,0", "--goal", "49,49"];

refused!(
    sim_bench_steps_1e12,
    ["sim", "SCENARIO", "--bench", "--steps", "1e12"],
    "--steps 1e12 is out of range",
    "from 1 to 100000"
);
refused!(
    sim_max_time_negative,
    ["sim", "SCENARIO", "--max-time", "-1"],
    "--max-time -1 is out of range",
    "from 0.001 to 1000000 seconds"
);
refused!(
    sim_dt_nan,
    ["sim", "SCENARIO", "--dt", "NaN"],
    "--dt NaN is not a finite number",
    "from 0.0001 to 10 seconds"
);
refused!(sim_seed_fraction, ["sim", "SCENARIO", "--seed", "1.5"], "--seed 1.5 is not a whole number", "from 0 to");
refused!(teb_runs_1e12, ["bench", "teb", "--runs", "1e12"], "--runs 1e12 is out of range", "from 1 to 1000");
refused!(
    distance_samples_1e12,
    ["bench", "distance", "--samples", "1e12"],
    "--samples 1e12 is out of range",
    "from 1 to 100000"
);
refused!(
    distance_density_nan,
    ["bench", "distance", "--density", "NaN"],
    "--density NaN is not a finite number",
    "from 0 to 1"
);
refused!(
    distance_size_huge,
    ["bench", "distance", "--size", "100000"],
    "--size 100000 is out of range",
    "from 1 to 4096"
);
refused!(distance_reps_zero, ["bench", "distance", "--reps", "0"], "--reps 0 is out of range", "from 1 to 1000");
refused!(
    prune_reps_huge,
    ["bench", "prune", "--map", "MAP", "--scen", "x.scen", "--reps", "1e9"],
    "--reps 1e9 is out of range",
    "from 1 to 1000"
);
refused!(
    prune_corridor_zero,
    ["bench", "prune", "--map", "MAP", "--scen", "x.scen", "--corridor", "0"],
    "--corridor 0 is out of range",
    "from 1 to 16"
);
refused!(
    plan_resolution_1e300,
    [PLAN[0], PLAN[1], PLAN[2], PLAN[3], PLAN[4], PLAN[5], PLAN[6], "--resolution", "1e300"],
    "--resolution 1e300 is out of range",
    "from 0.0001 to 100 metres per cell"
);
refused!(
    table1_resolution_zero,
    ["table1", "--resolution", "0"],
    "--resolution 0 is out of range",
    "from 0.0001 to 100"
);
refused!(
    plan_spacing_inf,
    [PLAN[0], PLAN[1], PLAN[2], PLAN[3], PLAN[4], PLAN[5], PLAN[6], "--spacing", "inf"],
    "--spacing inf is not a finite number",
    "from 0.0001 to 100 metres"
);
refused!(
    plan_inner_nan,
    [PLAN[0], PLAN[1], PLAN[2], PLAN[3], PLAN[4], PLAN[5], PLAN[6], "--inner", "NaN"],
    "--inner NaN is not a finite number",
    "from 0 to 10000 cells"
);
refused!(
    plan_outer_negative,
    [PLAN[0], PLAN[1], PLAN[2], PLAN[3], PLAN[4], PLAN[5], PLAN[6], "--outer", "-2"],
    "--outer -2 is out of range",
    "from 0 to 10000 cells"
);
refused!(
    plan_weight_huge,
    [PLAN[0], PLAN[1], PLAN[2], PLAN[3], PLAN[4], PLAN[5], PLAN[6], "--weight", "1e99"],
    "--weight 1e99 is out of range",
    "from 0 to 1000000"
);
refused!(
    plan_profile_decay_nan,
    [PLAN[0], PLAN[1], PLAN[2], PLAN[3], PLAN[4], PLAN[5], PLAN[6], "--profile", "exponential:NaN"],
    "--profile NaN is not a finite number",
    "from 0 to 1000 per cell"
);
refused!(
    plan_refine_huge,
    [PLAN[0], PLAN[1], PLAN[2], PLAN[3], PLAN[4], PLAN[5], PLAN[6], "--refine", "1e6"],
    "--refine 1e6 is out of range",
    "from 0 to 16"
);
refused!(
    plan_corridor_fraction,
    [PLAN[0], PLAN[1], PLAN[2], PLAN[3], PLAN[4], PLAN[5], PLAN[6], "--corridor", "2.5"],
    "--corridor 2.5 is not a whole number",
    "from 0 to 16"
);
refused!(
    plan_max_cells_zero,
    [PLAN[0], PLAN[1], PLAN[2], PLAN[3], PLAN[4], PLAN[5], PLAN[6], "--max-cells", "0"],
    "--max-cells 0 is out of range",
    "from 1 to 67108864"
);
refused!(
    plan_max_goals_1e12,
    [PLAN[0], PLAN[1], PLAN[2], PLAN[3], PLAN[4], PLAN[5], PLAN[6], "--max-goals", "1e12"],
    "--max-goals 1e12 is out of range",
    "from 1 to 1000000"
);
refused!(
    search_inner_inf,
    ["bench", "search", "--algo", "astar", "--map", "MAP", "--scen", "x.scen", "--inner", "inf"],
    "--inner inf is not a finite number",
    "from 0 to 10000 cells"
);

// ---- one vocabulary ----------------------------------------------------------------------------

#[test]
fn named_values_are_the_json_names_and_errors_list_them() {
    let map = format!("{}/maps/fig10a-three-obstacles.map", env!("CARGO_MANIFEST_DIR"));
    let plan = |extra: &[&str]| {
        let mut args = vec!["plan", "--map", &map, "--start", "0,0", "--goal", "49,49", "--json"];
        args.extend_from_slice(extra);
        amrplan().args(&args).output().expect("run amrplan")
    };
    // Each value the CLI takes is written the same way in the configuration it prints.
    for (option, value, key) in [
        ("--algo", "dijkstra", "algorithm"),
        ("--heuristic", "euclidean", "heuristic"),
        ("--prune", "greedy", "method"),
        ("--corner", "cut-if-one-free", "corner"),
    ] {
        let out = plan(&[option, value]);
        assert!(out.status.success(), "{option} {value}: {}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains(&format!("\"{key}\":\"{value}\"")), "{option} {value}: config lacks {key}: {text}");
    }
    for (option, listed) in [
        ("--algo", "use dijkstra, astar, jps"),
        ("--heuristic", "use manhattan, euclidean, octile, chebyshev, zero"),
        ("--corner", "use no-cutting, cut-if-one-free, always"),
        ("--prune", "use fixpoint, greedy, none"),
        ("--rule", "use four, eight"),
    ] {
        let out = plan(&[option, "bogus"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{option}");
        assert!(err.contains(&format!("{option} 'bogus': {listed}")), "{option}: {err}");
    }
    let out = amrplan().arg("help").output().expect("run amrplan");
    let usage = String::from_utf8_lossy(&out.stdout);
    assert!(
        usage.contains("--algo dijkstra|astar|jps") && usage.contains("--corner no-cutting|cut-if-one-free|always"),
        "{usage}"
    );
}

/// A leg longer than the TEB's horizon: the text and the JSON say how much the TEB covers, and a
/// horizon of 0 covers the leg whole.
#[test]
fn plan_says_when_the_teb_covers_a_leg_only_to_its_horizon() {
    let map = format!("{}/maps/demo-small.map", env!("CARGO_MANIFEST_DIR"));
    let run = |horizon: &str, json: bool| {
        let settings = format!(r#"{{"stages":{{"teb_horizon_m":{horizon}}}}}"#);
        let mut args = vec!["plan", "--map", &map, "--start", "2,2", "--goal", "29,21", "--resolution", "0.5"];
        args.extend(["--settings", &settings]);
        if json {
            args.push("--json");
        }
        let out = amrplan().args(&args).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let text = run("5", false);
    assert!(text.contains("over the first 5.0 m of"), "{text}");
    let json: serde_json::Value = serde_json::from_str(&run("5", true)).unwrap();
    let teb = &json["stages"]["teb"];
    assert_eq!(teb["whole"], false, "{teb}");
    assert!((teb["covered_m"].as_f64().unwrap() - 5.0).abs() < 1e-9, "{teb}");
    assert!(teb["path_m"].as_f64().unwrap() > 5.0, "{teb}");
    let whole = run("0", false);
    assert!(!whole.contains("over the first"), "{whole}");
}

#[test]
fn bench_plan_runs_the_chosen_search_and_refuses_an_unknown_one() {
    // The same small maze planned with A* and with risk-aware JPS: both rows come out, with the
    // same path length in cells (both searches are optimal on the risk map).
    let rows: Vec<String> = ["astar", "jps"]
        .iter()
        .map(|algo| {
            let out = amrplan()
                .args(["bench", "plan", "--sizes", "64", "--kinds", "maze", "--reps", "1", "--algo", algo])
                .output()
                .expect("run amrplan");
            assert!(out.status.success(), "{algo}: {}", String::from_utf8_lossy(&out.stderr));
            let text = String::from_utf8_lossy(&out.stdout).into_owned();
            text.lines().find(|l| l.starts_with("| maze 64²")).unwrap_or_else(|| panic!("{algo}: {text}")).to_string()
        })
        .collect();
    let path_cells = |row: &str| row.split('|').nth(3).map(|c| c.trim().to_string());
    assert_eq!(path_cells(&rows[0]), path_cells(&rows[1]), "{rows:?}");
    let err = run_err(&["bench", "plan", "--sizes", "64", "--algo", "dijkstar"]);
    assert!(err.contains("--algo") && err.contains("dijkstra") && err.contains("jps"), "{err}");
}

#[test]
fn a_route_that_starts_at_its_goal_reports_zeros_not_negative_zeros() {
    // The standard library's float sum starts from −0, so an empty sum (the length of a
    // one-point path, its turns, its cost) printed as "-0.00" and went into the JSON as -0.0.
    let (_, map) = map_file("zero-route", "type octile\nheight 1\nwidth 1\nmap\n.\n");
    let map = map.as_str();
    for json in [false, true] {
        let mut cmd = amrplan();
        cmd.args(["plan", "--map", map, "--start", "0,0", "--goal", "0,0"]);
        if json {
            cmd.arg("--json");
        }
        let out = cmd.output().expect("run amrplan");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8(out.stdout).expect("utf-8 output");
        assert!(text.contains("leg") || text.contains("\"stages\""), "{text}");
        for bad in ["-0.0", "-0."] {
            assert!(!text.contains(bad), "'{bad}' in the output of a zero-length route:\n{text}");
        }
    }
}

#[test]
fn sim_names_the_map_file_it_means() {
    let dir = scratch("sim-map-file");
    std::fs::write(dir.join("room.map"), "type octile\nheight 3\nwidth 6\nmap\n......\n......\n......\n").expect("map");
    std::fs::write(dir.join("broken.map"), "......\n..x...\n").expect("map");
    let run = |scenario: &str| {
        let path = dir.join("s.json");
        std::fs::write(&path, scenario).expect("scenario");
        let out = amrplan().args(["sim", path.to_str().expect("utf-8 path")]).output().expect("run amrplan");
        (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    // A file name where the map text goes: said as such, with the form that refers to a file.
    let (code, err) = run(r#"{"map": "room.map", "start": [0, 1], "goals": [[5, 1]]}"#);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("'room.map'") && err.contains(r#""map": {"file": "room.map"}"#), "{err}");
    // The same file referred to properly runs.
    let (code, err) = run(r#"{"map": {"file": "room.map"}, "resolution_m": 0.5, "start": [0, 1], "goals": [[5, 1]]}"#);
    assert_eq!(code, Some(0), "{err}");
    // A map file that does not read is named by its own path (its line numbers are its own).
    let (code, err) = run(r#"{"map": {"file": "broken.map"}, "start": [0, 0], "goals": [[5, 0]]}"#);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("broken.map: line 2") && err.contains("'x'"), "{err}");
}

#[test]
fn table1_runs_from_any_directory() {
    // Its two Fig. 10 maps are built into the binary; they were read relative to the working
    // directory, so the command failed anywhere but the repository's root.
    let dir = scratch("table1-elsewhere");
    let out = amrplan().args(["table1", "--json"]).current_dir(&dir).output().expect("run amrplan");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).expect("utf-8 output");
    for map in ["fig10a-three-obstacles", "fig10b-two-obstacles"] {
        let rows = text.lines().filter(|l| l.contains(&format!("\"map\":\"{map}\""))).count();
        assert!(rows >= 6, "{rows} rows for {map}:\n{text}");
    }
}

#[test]
fn settings_that_are_json_but_not_an_object_are_named_as_such() {
    // It was taken for a file name: "cannot read '[1,2]'".
    let (dir, map) = map_file("settings-kind", "type octile\nheight 2\nwidth 4\nmap\n....\n....\n");
    let map = map.as_str();
    for v in ["[1, 2]", "42", "\"risk\"", "null"] {
        let out = amrplan()
            .args(["plan", "--map", map, "--start", "0,0", "--goal", "3,1", "--settings", v])
            .output()
            .expect("run amrplan");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{v}: {err}");
        assert!(err.contains("settings are a JSON object like"), "{v}: {err}");
    }
    // A file of that name is still read as the file it is.
    std::fs::write(dir.join("42"), r#"{"risk": {"inner_width": 0, "outer_width": 0}}"#).expect("settings");
    let out = amrplan()
        .current_dir(&dir)
        .args(["plan", "--map", "m.map", "--start", "0,0", "--goal", "3,1", "--settings", "42"])
        .output()
        .expect("run amrplan");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn sim_keeps_its_outcome_when_the_recording_cannot_be_written() {
    // The recording's file is opened before the run (a bad path fails at once) and written after
    // the outcome is printed (a full disk loses the recording, not the result).
    let scenario = format!("{}/maps/head-on.json", env!("CARGO_MANIFEST_DIR"));
    let dir = scratch("sim-record");
    let bad = dir.join("no-such-dir").join("rec.json");
    let out = amrplan()
        .args(["sim", &scenario, "--record", bad.to_str().expect("utf-8 path")])
        .output()
        .expect("run amrplan");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot write") && err.contains("rec.json"), "{err}");
    if std::path::Path::new("/dev/full").exists() {
        let out = amrplan().args(["sim", &scenario, "--record", "/dev/full"]).output().expect("run amrplan");
        let (text, err) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(text.contains("status: completed") && err.contains("cannot write /dev/full"), "{text}\n{err}");
    } else {
        eprintln!("skipped the full-device case: this system has no /dev/full");
    }
    // A seed out of range says what is accepted, in words.
    let out = amrplan().args(["sim", &scenario, "--seed", "-1"]).output().expect("run amrplan");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("use a whole number from 0 to 18446744073709551615"), "{err}");
}

#[test]
fn bench_search_says_when_the_scen_names_another_map_and_reports_no_speedup_without_queries() {
    let dir = scratch("scen-other-map");
    let grid = OccupancyGrid::from_picture(MAP).expect("map");
    let (map, _, _) = write_files(&dir, &grid, 0);
    let (w, h) = (grid.width(), grid.height());
    let scen = dir.join("other.scen");
    std::fs::write(&scen, format!("version 1\n0\tsomewhere-else.map\t{w}\t{h}\t0\t0\t5\t0\t5\n")).expect("scen");
    let out = amrplan()
        .args(["bench", "search", "--algo", "astar", "--map", &map, "--scen", scen.to_str().expect("utf-8")])
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("names the map 'somewhere-else.map'"), "{err}");
    // No queries: totals are 0 (not -0) and the speed-ups are null (not 0).
    std::fs::write(&scen, "version 1\n").expect("scen");
    let out = amrplan()
        .args(["bench", "search", "--algo", "astar,jps", "--map", &map, "--scen", scen.to_str().expect("utf-8")])
        .output()
        .expect("run");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(!text.contains("-0") && text.contains("\"speedup_median\":null"), "{text}");
}

#[test]
fn bench_prune_without_queries_prints_json_with_nulls() {
    // It printed "time_ratio":NaN, which is no JSON.
    let dir = scratch("prune-empty");
    let grid = OccupancyGrid::from_picture(MAP).expect("map");
    let (map, scen, _) = write_files(&dir, &grid, 0);
    let out = amrplan().args(["bench", "prune", "--map", &map, "--scen", &scen]).output().expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).expect("utf-8");
    let summary: serde_json::Value = serde_json::from_str(text.trim()).expect("the summary is JSON");
    assert_eq!(summary["queries"], 0);
    assert!(summary["time_ratio"].is_null() && summary["worst_length_ratio"].is_null(), "{summary}");
}
