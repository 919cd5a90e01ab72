//! `amrplan bench distance`: the exact distance transform and the risk map on a large grid, with
//! two exact baselines measured in the same run.
//!
//! - `edt` / `edt_into`: [`DistanceField::compute`] (fresh buffers) and `compute_into` (reused).
//! - `costmap_rebuild`: [`CostMap::rebuild`] with the default risk zones.
//! - `row_quadratic`: the same separable split, but each row done by trying every column
//!   (O(W²H) instead of O(WH)) — what the lower envelope saves; on maps of more than 256 rows
//!   timed on 256 of them (`row_quadratic_rows`) and scaled to all.
//! - `brute_force`: nearest obstacle by trying every obstacle, timed on a sample of cells and
//!   scaled to the whole map (the sample is also checked against the EDT).
//!
//! Every figure is the fastest of its repetitions (`--reps`, 3 for the baselines): on a shared
//! machine that is the run least disturbed by other work.

use crate::args::Args;
use crate::limits_opt::read_map;
use crate::out::outln;
use amrplan::distance::DistanceField;
use amrplan::grid::{GridFrame, OccupancyGrid};
use amrplan::limits::{BENCH_MAP_SIDE_CELLS, BENCH_RUNS, BENCH_SAMPLES, DENSITY, Limits};
use amrplan::risk::{CostMap, RiskConfig};
use std::time::Instant;

/// Rows the quadratic baseline computes at most (spread over the map, time scaled to all rows).
const QUADRATIC_ROWS: usize = 256;

/// The checked options of `bench distance`.
pub struct Options {
    /// `--map`: a map file to read instead of generating one.
    pub map: Option<String>,
    /// `--size`: side of the generated map, in cells.
    pub size: u32,
    /// `--density`: fraction of the generated map's cells blocked.
    pub density: f64,
    /// `--seed`.
    pub seed: u64,
    /// `--reps`: timed repetitions.
    pub reps: usize,
    /// `--samples`: cells checked by brute force.
    pub samples: usize,
}

/// Parses and checks the options (nothing is read or built yet).
pub fn options(argv: &[String]) -> Result<Options, String> {
    let args = Args::parse(argv, &["size", "density", "seed", "reps", "map", "samples"], &[])?;
    let map = args.get("map").map(str::to_string);
    if map.is_some() && (args.get("size").is_some() || args.get("density").is_some()) {
        return Err("--map reads a map; --size and --density make one: give either".into());
    }
    Ok(Options {
        map,
        size: args.count("size", 1024, BENCH_MAP_SIDE_CELLS)? as u32,
        density: args.real("density", 0.05, DENSITY)?,
        seed: args.seed("seed", 1)?,
        reps: args.count("reps", 15, BENCH_RUNS)? as usize,
        samples: args.count("samples", 200, BENCH_SAMPLES)? as usize,
    })
}

/// Checks the options and builds (or reads) the map: everything before the timing. Returns the
/// map, its name, the repetitions, the brute-force sample size and the seed.
pub fn prepare(argv: &[String]) -> Result<(OccupancyGrid, String, usize, usize, u64), String> {
    let o = options(argv)?;
    let (grid, name) = match &o.map {
        Some(path) => (read_map(path, &Limits::default())?.0, path.clone()),
        None => {
            (blob_map(o.size, o.density, o.seed).map_err(|e| e.to_string())?, format!("blobs-{}-{}", o.size, o.density))
        }
    };
    Ok((grid, name, o.reps, o.samples, o.seed))
}

/// Runs the subcommand.
pub fn run(argv: &[String]) -> Result<(), String> {
    let (grid, name, reps, samples, seed) = prepare(argv)?;
    let frame = GridFrame::new(0.05, grid.height());
    let cells = grid.len();
    // The fastest of the repetitions: on a shared machine it is the one least disturbed by other
    // work, for ours and the baselines alike.
    let fastest = |t: Vec<f64>| t.into_iter().fold(f64::INFINITY, f64::min);
    let time = |f: &mut dyn FnMut()| {
        let t0 = Instant::now();
        f();
        t0.elapsed().as_secs_f64() * 1e3
    };
    let edt = fastest(
        (0..reps).map(|_| time(&mut || drop(std::hint::black_box(DistanceField::compute(&grid, frame))))).collect(),
    );
    let mut field = DistanceField::compute(&grid, frame);
    let edt_into = fastest((0..reps).map(|_| time(&mut || field.compute_into(&grid, frame))).collect());
    // The one-thread transform beside it (compute_into bands big maps over every core).
    let mut serial_field = DistanceField::compute(&grid, frame);
    let edt_serial =
        fastest((0..reps).map(|_| time(&mut || serial_field.compute_into_on_threads(&grid, frame, 1))).collect());
    if serial_field.squared() != field.squared() {
        return Err("the one-thread transform disagrees with the banded one".into());
    }
    let config = RiskConfig::default();
    let mut map = CostMap::build(&grid, &field, &config).map_err(|e| e.to_string())?;
    let rebuild = fastest(
        (0..reps).map(|_| time(&mut || map.rebuild(&grid, &field, &config).expect("validated above"))).collect(),
    );
    // The quadratic rows take O(W²) each (minutes on a 4096² map): on big maps a spread of rows
    // is timed and checked, and the time scaled to every row.
    let h = grid.height() as usize;
    let rows: Vec<usize> = (0..h).step_by(h.div_ceil(QUADRATIC_ROWS)).collect();
    let mut quad = Vec::new();
    let rows_ms = fastest((0..3).map(|_| time(&mut || quad = row_quadratic_edt(&grid, &rows))).collect());
    let row_quadratic = rows_ms * h as f64 / rows.len() as f64;
    let w = grid.width() as usize;
    if rows.iter().zip(&quad).any(|(&y, got)| got[..] != field.squared()[y * w..(y + 1) * w]) {
        return Err("row_quadratic baseline disagrees with the EDT".into());
    }
    // Brute force on a deterministic sample of cells.
    let obstacles: Vec<(i64, i64)> = (0..cells)
        .filter(|&i| grid.blocked()[i])
        .map(|i| {
            let c = grid.cell_at(i);
            (c.x as i64, c.y as i64)
        })
        .collect();
    let mut rng = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let picks: Vec<usize> = (0..samples.max(1)).map(|_| (xorshift(&mut rng) % cells as u64) as usize).collect();
    let mut brute = Vec::with_capacity(picks.len());
    let sample_ms = fastest(
        (0..3)
            .map(|_| {
                time(&mut || {
                    brute = picks
                        .iter()
                        .map(|&i| {
                            let c = grid.cell_at(i);
                            let (x, y) = (c.x as i64, c.y as i64);
                            obstacles
                                .iter()
                                .map(|&(ox, oy)| (ox - x).pow(2) + (oy - y).pow(2))
                                .min()
                                .map_or(u32::MAX, |d| d as u32)
                        })
                        .collect()
                })
            })
            .collect(),
    );
    let agree = picks.iter().zip(&brute).all(|(&i, &b)| field.squared()[i] == b);
    let brute_ms = sample_ms * cells as f64 / picks.len() as f64;
    outln!(
        "{{\"bench\":\"distance\",\"map\":\"{name}\",\"width\":{},\"height\":{},\"obstacles\":{},\"reps\":{reps},\
\"edt_ms\":{edt:.3},\"edt_into_ms\":{edt_into:.3},\"edt_one_thread_ms\":{edt_serial:.3},\"costmap_rebuild_ms\":{rebuild:.3},\
\"row_quadratic_ms\":{row_quadratic:.1},\"row_quadratic_rows\":{},\"brute_force_ms_extrapolated\":{brute_ms:.0},\"brute_sample_cells\":{},\
\"brute_sample_agrees\":{agree},\"speedup_vs_row_quadratic\":{:.1},\"speedup_vs_brute_force\":{:.0}}}",
        grid.width(),
        grid.height(),
        obstacles.len(),
        rows.len(),
        picks.len(),
        row_quadratic / edt_into,
        brute_ms / edt_into,
    );
    if !agree {
        return Err("brute-force sample disagrees with the EDT".into());
    }
    Ok(())
}

fn xorshift(s: &mut u64) -> u64 {
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    *s
}

/// A map of random rectangular blobs covering roughly `density` of the cells.
fn blob_map(size: u32, density: f64, seed: u64) -> Result<OccupancyGrid, amrplan::grid::GridError> {
    let mut grid = OccupancyGrid::new(size, size)?;
    let mut rng = seed.wrapping_mul(0x2545_F491_4F6C_DD1D) | 1;
    let target = (density.clamp(0.0, 1.0) * grid.len() as f64) as usize;
    let mut placed = 0usize;
    while placed < target {
        let (x, y) = ((xorshift(&mut rng) % size as u64) as i32, (xorshift(&mut rng) % size as u64) as i32);
        let (w, h) = (1 + (xorshift(&mut rng) % 12) as i32, 1 + (xorshift(&mut rng) % 12) as i32);
        for dy in 0..h {
            for dx in 0..w {
                let c = amrplan::geom::Cell::new(x + dx, y + dy);
                if grid.in_bounds(c) && !grid.is_blocked(c) {
                    grid.set_blocked(c, true);
                    placed += 1;
                }
            }
        }
    }
    Ok(grid)
}

/// The squared EDT of the rows `rows` with the column pass done as in the library but each row by
/// a full minimum over its columns.
fn row_quadratic_edt(grid: &OccupancyGrid, rows: &[usize]) -> Vec<Vec<u32>> {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    const FAR: u64 = 1 << 20;
    let mut g = vec![FAR; w * h];
    for x in 0..w {
        let mut d = FAR;
        for y in 0..h {
            d = if grid.blocked()[y * w + x] { 0 } else { (d + 1).min(FAR) };
            g[y * w + x] = d;
        }
        d = FAR;
        for y in (0..h).rev() {
            d = if grid.blocked()[y * w + x] { 0 } else { (d + 1).min(FAR) };
            g[y * w + x] = g[y * w + x].min(d);
        }
    }
    rows.iter()
        .map(|&y| {
            let row = &g[y * w..(y + 1) * w];
            (0..w)
                .map(|x| {
                    (0..w)
                        .filter(|&q| row[q] < FAR)
                        .map(|q| (x.abs_diff(q) as u64).pow(2) + row[q] * row[q])
                        .min()
                        .map_or(u32::MAX, |d| d as u32)
                })
                .collect()
        })
        .collect()
}
