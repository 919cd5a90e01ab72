//! `amrplan bench plan`: the whole planning pipeline on big generated maps, open, random and
//! maze, at 256², 1024² and 4096² cells, stage by stage, with the process's peak memory.
//!
//! Every map is planned corner to corner with the default settings (risk-aware A*, pruning,
//! B-spline, TEB in windows) at 0.05 m per cell. Printed per map: the time of each stage (risk
//! map = distance transform + zones; search; pruning; spline; TEB; metrics of every stage, as
//! `plan` reports them),
//! the fastest of `--reps` runs; the peak resident memory while that map was planned (`VmHWM`,
//! reset before each map through `/proc/self/clear_refs` where Linux allows it) and that peak
//! per cell. The baseline beside the clearance work is the exact ring search the spline and the
//! metrics used before (it widens until it meets an obstacle, so it grows with the empty space
//! around the path): timed on a few of the same spline samples and scaled to all of them.

use crate::args::Args;
use crate::out::outln;
use amrplan::geom::{Cell, Vec2};
use amrplan::grid::{GridFrame, OccupancyGrid};
use amrplan::plan::{PlanOptions, Planner, PlannerConfig};
use amrplan::risk::{CostMap, Zone};
use std::time::Instant;

/// `amrplan bench plan --help`.
pub const HELP: &str = "\
amrplan bench plan [--sizes 256,1024,4096] [--kinds open,random,maze] [--reps R] [--seed S]
                   [--baseline-samples K] [--algo astar|jps|...]

Plans corner to corner on generated maps (open: no obstacle; random: square blobs over about
10 % of the map; maze: 6-cell corridors between 2-cell walls) with the default settings and
prints each stage's time in ms (fastest of R runs, default 3), the peak resident memory (VmHWM)
while the map was planned and that peak per cell, and the old ring-search clearance of the
spline samples, timed on K of them (default 20) and scaled to all. --algo picks the search
(default astar, the pipeline's; the names of `plan --algo`).";

/// Largest side accepted by `--sizes` (the library's map limit).
const MAX_SIDE: u32 = 8192;

/// Runs the subcommand.
pub fn run(argv: &[String]) -> Result<(), String> {
    if argv.iter().any(|a| a == "--help" || a == "-h") {
        outln!("{HELP}");
        return Ok(());
    }
    let args = Args::parse(argv, &["sizes", "kinds", "reps", "seed", "baseline-samples", "algo"], &[])?;
    let mut cfg = PlannerConfig::default();
    if let Some(a) = args.choice("algo")? {
        cfg.search.algorithm = a;
    }
    let reps: usize = args.number("reps", 3)?;
    if !(1..=100).contains(&reps) {
        return Err(format!("--reps {reps}: give 1 to 100 runs"));
    }
    let seed: u64 = args.number("seed", 1)?;
    let baseline_samples: usize = args.number("baseline-samples", 20)?;
    if baseline_samples > 10_000 {
        return Err(format!("--baseline-samples {baseline_samples}: give 0 to 10000"));
    }
    let sizes = args
        .get("sizes")
        .unwrap_or("256,1024,4096")
        .split(',')
        .map(|s| match s.trim().parse::<u32>() {
            Ok(n) if (8..=MAX_SIDE).contains(&n) => Ok(n),
            _ => Err(format!("--sizes: '{s}' is not a side from 8 to {MAX_SIDE} cells")),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let kinds: Vec<&str> = args.get("kinds").unwrap_or("open,random,maze").split(',').map(str::trim).collect();
    if let Some(bad) = kinds.iter().find(|k| !["open", "random", "maze"].contains(k)) {
        return Err(format!("--kinds: unknown map kind '{bad}'; use open, random, maze"));
    }
    outln!(
        "| map | cells | path cells | risk map (ms) | search (ms) | prune (ms) | spline (ms) | TEB (ms) | metrics (ms) | total (ms) | ring-search clearance of the samples, old (ms, est.) | peak memory (MiB) | peak per cell (B) |"
    );
    outln!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for &size in &sizes {
        for &kind in &kinds {
            let peak_reset = reset_peak();
            let grid = generate(kind, size, seed).map_err(|e| e.to_string())?;
            let row = bench_one(&grid, &cfg, reps, baseline_samples)?;
            let peak = peak_bytes();
            let cells = grid.len() as f64;
            outln!(
                "| {kind} {size}² | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {} | {} |",
                grid.len(),
                row.path_cells,
                row.ms[0],
                row.ms[1],
                row.ms[2],
                row.ms[3],
                row.ms[4],
                row.ms[5],
                row.ms.iter().sum::<f64>(),
                row.baseline_ms.map_or("—".into(), |b| format!("{b:.0}")),
                peak.map_or("n/a".into(), |p| format!("{:.1}", p as f64 / (1 << 20) as f64)),
                match (peak, peak_reset) {
                    (Some(p), true) => format!("{:.1}", p as f64 / cells),
                    (Some(p), false) => format!("{:.1} (peak of the whole run)", p as f64 / cells),
                    _ => "n/a".into(),
                },
            );
        }
    }
    Ok(())
}

/// One map's figures.
struct Row {
    path_cells: usize,
    /// Risk map, search, prune, spline, TEB, metrics, in ms (fastest of the runs).
    ms: [f64; 6],
    baseline_ms: Option<f64>,
}

fn bench_one(grid: &OccupancyGrid, cfg: &PlannerConfig, reps: usize, baseline_samples: usize) -> Result<Row, String> {
    let frame = GridFrame::new(0.05, grid.height());
    let t0 = Instant::now();
    let mut clock = move || t0.elapsed().as_secs_f64() * 1e6;
    let mut best = [f64::INFINITY; 6];
    let mut path_cells = 0;
    let mut baseline_ms = None;
    for rep in 0..reps {
        let r0 = clock();
        let mut planner = Planner::new(grid.clone(), frame, cfg.clone()).map_err(|e| e.to_string())?;
        let risk_us = clock() - r0;
        let map = planner.cost_map();
        let (w, h) = (grid.width() as i32, grid.height() as i32);
        let start = map.nearest_free(Cell::new(0, 0)).ok_or("the map has no free cell")?;
        let goal = map.nearest_free(Cell::new(w - 1, h - 1)).ok_or("the map has no free cell")?;
        let p = planner.plan_timed(start, &[goal], &PlanOptions::default(), &mut clock).map_err(|e| e.to_string())?;
        let map = planner.cost_map();
        let m0 = clock();
        let report = p.report(map, frame);
        let metrics_us = clock() - m0;
        std::hint::black_box(report);
        let leg = &p.legs[0];
        let m = leg.micros;
        let us = [risk_us, m.search, m.prune, m.spline, m.teb, metrics_us];
        for (b, t) in best.iter_mut().zip(us) {
            *b = b.min(t / 1e3);
        }
        path_cells = leg.search.path.cells.len();
        let smooth_samples = leg.smooth.as_ref().map(|s| s.samples.as_slice()).unwrap_or(&[]);
        if rep == 0 && baseline_samples > 0 && !smooth_samples.is_empty() {
            let samples: Vec<Vec2> = smooth_samples.iter().map(|s| frame.world_to_grid(s.pos)).collect();
            let step = (samples.len() / baseline_samples).max(1);
            let picked: Vec<Vec2> = samples.iter().step_by(step).take(baseline_samples).copied().collect();
            let b0 = Instant::now();
            for &p in &picked {
                std::hint::black_box(ring_search_clearance(map, p));
            }
            let per = b0.elapsed().as_secs_f64() * 1e3 / picked.len() as f64;
            baseline_ms = Some(per * samples.len() as f64);
        }
    }
    Ok(Row { path_cells, ms: best, baseline_ms })
}

/// The baseline: the exact clearance by Chebyshev rings of growing radius around `p` until no
/// farther ring can hold a nearer obstacle centre (the spline's and the metrics' query before
/// the distance-field far field), infinite without obstacles after scanning the whole map.
fn ring_search_clearance(map: &CostMap, p: Vec2) -> f64 {
    let (w, h) = (map.width() as i64, map.height() as i64);
    let cx = (p.x.floor() as i64).clamp(-1, w);
    let cy = (p.y.floor() as i64).clamp(-1, h);
    let offset = (p.x - (cx as f64 + 0.5)).abs().max((p.y - (cy as f64 + 0.5)).abs());
    let mut best = f64::INFINITY;
    for r in 0..=(w.max(h) + 2) {
        if r as f64 - offset - 0.5 > best {
            break;
        }
        let mut visit = |x: i64, y: i64| {
            if x >= 0 && y >= 0 && x < w && y < h && map.zone(Cell::new(x as i32, y as i32)) == Zone::Obstacle {
                best = best.min((Vec2::new(x as f64 + 0.5, y as f64 + 0.5) - p).length());
            }
        };
        if r == 0 {
            visit(cx, cy);
            continue;
        }
        for x in (cx - r)..=(cx + r) {
            visit(x, cy - r);
            visit(x, cy + r);
        }
        for y in (cy - r + 1)..=(cy + r - 1) {
            visit(cx - r, y);
            visit(cx + r, y);
        }
    }
    best
}

/// A deterministic xorshift generator (no global random source in the benches either).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n.max(1)
    }
}

/// The map of a kind: `open` (no obstacle), `random` (square blobs of 1–16 cells over about 10 %
/// of the map, with the two corners kept free), `maze` (a perfect maze of 6-cell corridors and
/// 2-cell walls, carved by a depth-first search).
fn generate(kind: &str, size: u32, seed: u64) -> Result<OccupancyGrid, amrplan::grid::GridError> {
    let n = size as usize;
    let mut rng = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let blocked = match kind {
        "random" => {
            let mut b = vec![false; n * n];
            let mut covered = 0usize;
            while covered * 10 < n * n {
                let s = 1 + rng.below(16) as usize;
                let (x0, y0) = (rng.below(n as u64) as usize, rng.below(n as u64) as usize);
                for y in y0..(y0 + s).min(n) {
                    for x in x0..(x0 + s).min(n) {
                        covered += usize::from(!b[y * n + x]);
                        b[y * n + x] = true;
                    }
                }
            }
            // Keep the start and goal corners free (beyond the risk zones).
            for (cx, cy) in [(0, 0), (n - 1, n - 1)] {
                for y in cy.saturating_sub(8)..(cy + 9).min(n) {
                    for x in cx.saturating_sub(8)..(cx + 9).min(n) {
                        b[y * n + x] = false;
                    }
                }
            }
            b
        }
        "maze" => maze(n, &mut rng),
        _ => vec![false; n * n],
    };
    OccupancyGrid::from_blocked(size, size, blocked)
}

/// A perfect maze: nodes are 6×6 free squares on a lattice of period 8 (walls 2 cells thick),
/// joined by a randomised depth-first search.
fn maze(n: usize, rng: &mut Rng) -> Vec<bool> {
    const PERIOD: usize = 8;
    const ROOM: usize = 6;
    let mut b = vec![true; n * n];
    let k = (n.saturating_sub(2)) / PERIOD;
    if k == 0 {
        return vec![false; n * n];
    }
    let carve = |x0: usize, y0: usize, w: usize, h: usize, b: &mut Vec<bool>| {
        for y in y0..(y0 + h).min(n) {
            for x in x0..(x0 + w).min(n) {
                b[y * n + x] = false;
            }
        }
    };
    let origin = |i: usize| 1 + i * PERIOD;
    let mut seen = vec![false; k * k];
    let mut stack = vec![(0usize, 0usize)];
    seen[0] = true;
    carve(origin(0), origin(0), ROOM, ROOM, &mut b);
    while let Some(&(i, j)) = stack.last() {
        let mut next = Vec::with_capacity(4);
        if i > 0 && !seen[j * k + i - 1] {
            next.push((i - 1, j));
        }
        if i + 1 < k && !seen[j * k + i + 1] {
            next.push((i + 1, j));
        }
        if j > 0 && !seen[(j - 1) * k + i] {
            next.push((i, j - 1));
        }
        if j + 1 < k && !seen[(j + 1) * k + i] {
            next.push((i, j + 1));
        }
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (ni, nj) = next[rng.below(next.len() as u64) as usize];
        seen[nj * k + ni] = true;
        carve(origin(ni), origin(nj), ROOM, ROOM, &mut b);
        // The wall between the two rooms.
        let (x0, y0) = (origin(i.min(ni)), origin(j.min(nj)));
        if ni != i {
            carve(x0 + ROOM, y0, PERIOD - ROOM, ROOM, &mut b);
        } else {
            carve(x0, y0 + ROOM, ROOM, PERIOD - ROOM, &mut b);
        }
        stack.push((ni, nj));
    }
    b
}

/// Resets the kernel's peak-RSS counter of this process (Linux: `5` to `/proc/self/clear_refs`);
/// false where that is not possible (the peak then covers the whole run).
fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// The process's peak resident memory (`VmHWM`), where the platform reports it.
///
/// # Units
/// Bytes.
fn peak_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
