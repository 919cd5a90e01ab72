//! `amrplan bench teb [--json] [--runs N]`: times the TEB optimiser on the fixed scenarios of
//! [`amrplan::teb::bench`] and prints the quality figures next to the timings.

use crate::args::Args;
use crate::out::outln;
use amrplan::limits::CountRange;
use amrplan::optim::{LeastSquaresProblem, NormalEquations};
use amrplan::robot::Twist;
use amrplan::teb::bench::ScenarioSummary;
use amrplan::teb::bench::{
    Scenario, dense_with_poses, four_classes, input as bench_input, run as run_scenario, scenarios, summarize,
};
use amrplan::teb::homotopy::{Blob, HomotopyPlanner, REFINE_AFTER_OUTER, REFINE_COST_RATIO};
use amrplan::teb::problem::{self, TebProblem};
use amrplan::teb::{Band, IndexedObstacles, LoopVariant, TebConfig, TebError, TebResult, TebWorkspace};
use std::time::Instant;

/// Runs the subcommand.
pub fn run(argv: &[String]) -> Result<(), String> {
    let args = Args::parse(argv, &["runs", "poses", "loop"], &["json"])?;
    let runs = args.count("runs", 31, amrplan::limits::BENCH_RUNS)? as usize;
    let json = args.has("json");
    if args.get("poses").is_some() {
        // one scaling row only (for profiling one band length)
        const POSES: CountRange = CountRange { min: 3, max: 5000, unit: "poses" };
        let n = args.count("poses", 100, POSES)? as usize;
        let loops = match args.get("loop") {
            None | Some("both") => Loops::Both,
            Some("current") => Loops::Current,
            Some("old") => Loops::Old,
            Some(other) => return Err(format!("--loop {other}: give current, old or both")),
        };
        return scaling(runs, &[n], loops, &mut TebWorkspace::default());
    }
    if args.get("loop").is_some() {
        return Err("--loop selects the loop of one scaling row: give it with --poses N".into());
    }
    if !json {
        outln!(
            "{:<10} {:>5} {:>4} {:>7} {:>10} {:>9} {:>10} {:>8} {:>6} {:>6} {:>11} {:>6} {:>7} {:>7} {:>7} {:>8}",
            "scenario",
            "poses",
            "obst",
            "it/ev",
            "median_us",
            "us/iter",
            "cost",
            "clear_m",
            "v/max",
            "w/max",
            "|VL,VR|/lim",
            "a/max",
            "nh_rad",
            "time_s",
            "min_t_s",
            "scaled_s"
        );
    }
    let mut ws = TebWorkspace::default();
    let mut old_ws = TebWorkspace::default();
    old_ws.variant = LoopVariant::Reference;
    for s in scenarios() {
        // the baseline first: the previous loop (every iteration, chord splits, soft limits only)
        let old = reference(&s);
        let [(old_median, old_fastest, old_r), (median, fastest, r)] = time_alternating(
            runs,
            [&mut || run_scenario(&old, &mut old_ws), &mut || run_scenario(&s, &mut ws)],
            s.name,
        )?;
        let sum = summarize(&s, &r);
        let per_iter = median / sum.lm_iterations.max(1) as f64;
        if json {
            let line = serde_json::json!({
                "scenario": sum.scenario,
                "poses": sum.poses,
                "obstacles": sum.obstacles,
                "median_micros": median,
                "micros_per_iteration": per_iter,
                "lm_iterations": sum.lm_iterations,
                "final_cost": sum.final_cost,
                "min_clearance_m": sum.min_clearance_m,
                "min_obstacle_dist_m": sum.min_obstacle_dist_m,
                "max_v_ratio": sum.max_v_ratio,
                "max_omega_ratio": sum.max_omega_ratio,
                "max_wheel_mps": sum.max_wheel_mps,
                "max_wheel_speed_mps": sum.max_wheel_speed_mps,
                "max_acc_ratio": sum.max_acc_ratio,
                "time_s": sum.time_s,
                "min_time_s": sum.min_time_s,
            });
            outln!("{line}");
        } else {
            let old_sum = summarize(&old, &old_r);
            table_row(sum.scenario, &sum, &r, median);
            table_row("  old", &old_sum, &old_r, old_median);
            outln!(
                "{:<10} fastest run {fastest:.1} us (old {old_fastest:.1} us); median {:.2}x faster",
                "",
                old_median / median
            );
        }
    }
    if !json {
        if let Some(s) = scenarios().last() {
            solver_baseline(s, runs)?;
        }
        scaling(runs, &[25, 50, 100, 200, 400], Loops::Both, &mut ws)?;
        homotopy_cycle(runs)?;
        outln!(
            "(median of {runs} runs, native; us/iter = median / LM iterations; time_s vs min_t_s = forward-backward profile on the same path)"
        );
    }
    Ok(())
}

/// One row of the scenario table.
fn table_row(name: &str, sum: &ScenarioSummary, r: &TebResult, median: f64) {
    let ts = &r.stats.time_scaling;
    outln!(
        "{:<10} {:>5} {:>4} {:>7} {:>10.1} {:>9.2} {:>10.4} {:>8.3} {:>6.3} {:>6.3} {:>11} {:>6.3} {:>7.4} {:>7.2} {:>7.2} {:>8}",
        name,
        sum.poses,
        sum.obstacles,
        format!("{}/{}", sum.lm_iterations, r.stats.lm_evaluations),
        median,
        median / sum.lm_iterations.max(1) as f64,
        sum.final_cost,
        sum.min_clearance_m,
        sum.max_v_ratio,
        sum.max_omega_ratio,
        format!("{:.3}/{:.2}", sum.max_wheel_mps, sum.max_wheel_speed_mps),
        sum.max_acc_ratio,
        sum.max_nonholonomic_rad,
        sum.time_s,
        sum.min_time_s,
        if ts.time_before_s > 0.0 { format!("+{:.3}", ts.time_after_s - ts.time_before_s) } else { "off".into() }
    );
}

/// `s` as the previous code optimised it: no time scaling, the obstacles without their index
/// (and, through the workspace, the reference loop).
fn reference(s: &Scenario) -> Scenario {
    Scenario {
        config: TebConfig { time_scale_to_limits: false, ..s.config },
        field: IndexedObstacles::default(),
        ..s.clone()
    }
}

/// Median and fastest of `runs` timed calls of each of the `fs` (µs), with its last result; the
/// calls alternate (first, second, first, …) so that the machine's load, which changes from one
/// moment to the next on a shared machine, weighs on each of them alike.
fn time_alternating<const K: usize>(
    runs: usize,
    mut fs: [&mut dyn FnMut() -> Result<TebResult, TebError>; K],
    name: &str,
) -> Result<[(f64, f64, TebResult); K], String> {
    let mut times: [Vec<f64>; K] = std::array::from_fn(|_| Vec::with_capacity(runs));
    let mut last: [Option<TebResult>; K] = std::array::from_fn(|_| None);
    for _ in 0..runs.max(1) {
        for (k, f) in fs.iter_mut().enumerate() {
            let t0 = Instant::now();
            let r = f().map_err(|e| format!("scenario {name}: {e}"))?;
            times[k].push(t0.elapsed().as_secs_f64() * 1e6);
            last[k] = Some(r);
        }
    }
    let mut out = Vec::with_capacity(K);
    for (mut t, r) in times.into_iter().zip(last) {
        t.sort_by(f64::total_cmp);
        out.push((t[t.len() / 2], t[0], r.ok_or("no run")?));
    }
    out.try_into().map_err(|_| "timing rows lost".to_string())
}

/// Which loops a scaling row times (`--loop`, for profiling one of them alone).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Loops {
    Both,
    Current,
    Old,
}

/// Time per pose against band length on the `dense` scene stretched to 25 … 400 poses, and time
/// per pose and LM iteration: the latter is flat when every LM iteration is linear in the band
/// length (the banded solve), whatever number of iterations each scene needs.
fn scaling(runs: usize, sizes: &[usize], loops: Loops, ws: &mut TebWorkspace) -> Result<(), String> {
    outln!("scaling (the dense100 scene continued, 20 discs per 12 m), current vs old loop:");
    outln!(
        "  us/pose = time / poses; us/pose/it and us/pose/ev = time / poses / LM iterations and / problem evaluations (one iteration's and one evaluation's cost per pose); each median / fastest of {runs} runs"
    );
    let mut old_ws = TebWorkspace::default();
    old_ws.variant = LoopVariant::Reference;
    // one loop's figures: µs per pose and per pose and LM iteration (median / fastest), counts
    let figures = |median: f64, fastest: f64, r: &TebResult| {
        let (poses, it) = (r.band.len() as f64, r.stats.lm_iterations.max(1) as f64);
        let ev = r.stats.lm_evaluations.max(1) as f64;
        format!(
            "{:>6.2} / {:>6.2} us/pose, {:>5.3} / {:>5.3} us/pose/it, {:>5.3} / {:>5.3} us/pose/ev, {:>2} LM it. / {:>2} ev.",
            median / poses,
            fastest / poses,
            median / poses / it,
            fastest / poses / it,
            median / poses / ev,
            fastest / poses / ev,
            r.stats.lm_iterations,
            r.stats.lm_evaluations,
        )
    };
    for &n in sizes {
        let s = dense_with_poses(n);
        let old = reference(&s);
        let mut current = || run_scenario(&s, ws);
        let mut previous = || run_scenario(&old, &mut old_ws);
        let timed = match loops {
            Loops::Both => time_alternating(runs, [&mut current, &mut previous], "scaling")?.map(Some),
            Loops::Current => {
                let [c] = time_alternating(runs, [&mut current], "scaling")?;
                [Some(c), None]
            }
            Loops::Old => {
                let [o] = time_alternating(runs, [&mut previous], "scaling")?;
                [None, Some(o)]
            }
        };
        let mut line = String::new();
        if let [Some((median, fastest, r)), _] = &timed {
            line += &format!("{:>4} poses {:>3} discs: ", r.band.len(), s.obstacles.len());
            line += &figures(*median, *fastest, r);
            line += &format!(" ({median:.1} us)");
        }
        if let [current, Some((old_median, old_fastest, old_r))] = &timed {
            if current.is_none() {
                line += &format!("{:>4} poses {:>3} discs: ", old_r.band.len(), s.obstacles.len());
            } else {
                line += " | ";
            }
            line += "old ";
            line += &figures(*old_median, *old_fastest, old_r);
        }
        outln!("  {line}");
        if loops == Loops::Both {
            // The same work at every length: the old loop's fixed 4 × 5 iterations over the
            // obstacle index the current loop uses, so time per pose itself shows the linear
            // solve (the rows above need a different number of iterations per scene).
            let fixed = Scenario { config: TebConfig { time_scale_to_limits: false, ..s.config }, ..s.clone() };
            let mut fixed_run = || run_scenario(&fixed, &mut old_ws);
            let [(median, fastest, r)] = time_alternating(runs, [&mut fixed_run], "scaling")?;
            outln!("  {:>4} poses, fixed iterations: {}", r.band.len(), figures(median, fastest, &r));
        }
    }
    Ok(())
}

/// One homotopy cycle on [`four_classes`]: exploration plus one optimisation per class, from
/// scratch (cold) and warm-started from the previous cycle's bands; with the current loop as it
/// is (only the promising classes refined after their first outer iterations), with every class
/// refined (teb_local_planner's way), and with the old loop.
fn homotopy_cycle(runs: usize) -> Result<(), String> {
    let current = four_classes();
    let old = reference(&current);
    let blobs: Vec<Blob> = current.obstacles.discs.iter().map(|d| Blob::disc(d.center, d.radius_m)).collect();
    let rows = [
        (LoopVariant::Converging, REFINE_COST_RATIO, "current loop"),
        (LoopVariant::Converging, f64::INFINITY, "current loop, every class refined"),
        (LoopVariant::Reference, f64::INFINITY, "old loop"),
    ];
    let mut medians = Vec::new();
    for (variant, ratio, label) in rows {
        let s = if variant == LoopVariant::Reference { &old } else { &current };
        let input = bench_input(s);
        let (mut cold, mut warm) = (Vec::new(), Vec::new());
        let mut classes = 0;
        for _ in 0..runs {
            let mut hp = HomotopyPlanner::default();
            hp.set_loop_variant(variant);
            hp.set_refinement(ratio, REFINE_AFTER_OUTER);
            let t0 = Instant::now();
            let out = hp.plan(&s.config, &input, &blobs).map_err(|e| format!("homotopy: {e}"))?;
            cold.push(t0.elapsed().as_secs_f64() * 1e6);
            classes = out.candidates.len();
            let t0 = Instant::now();
            hp.plan(&s.config, &input, &blobs).map_err(|e| format!("homotopy: {e}"))?;
            warm.push(t0.elapsed().as_secs_f64() * 1e6);
        }
        cold.sort_by(f64::total_cmp);
        warm.sort_by(f64::total_cmp);
        let (c, w) = (cold[cold.len() / 2], warm[warm.len() / 2]);
        medians.push((c, w));
        outln!(
            "homotopy cycle ({}, {classes} classes, {label}): cold median {c:.1} us, warm-started median {w:.1} us",
            s.name
        );
    }
    if let [(c, w), (ca, wa), ..] = medians[..] {
        outln!("  refining only the promising classes: {:.2}x cold, {:.2}x warm-started", ca / c, wa / w);
    }
    Ok(())
}

/// Baseline for the linear algebra, measured in the same run: one factorisation of the damped
/// normal matrix of `s`'s initial band with the banded Cholesky versus a dense Cholesky of the
/// same matrix.
fn solver_baseline(s: &Scenario, runs: usize) -> Result<(), String> {
    let band = Band::from_path(s.start, s.goal, &s.path, &s.config);
    let p = TebProblem {
        cfg: &s.config,
        field: &s.obstacles,
        start: s.start,
        goal: s.goal,
        start_twist: Twist::default(),
        goal_twist: Some(Twist::default()),
        n: band.len(),
        weight_obstacle: s.config.weight_obstacle,
        path: &[],
        path_window: &[],
        via_points: &[],
        moving: &[],
        weight_dynamic_obstacle: s.config.weight_dynamic_obstacle,
    };
    let mut x = Vec::new();
    problem::pack(&band, &mut x);
    let n = p.num_params();
    let b = p.half_bandwidth();
    let mut ne = NormalEquations::default();
    ne.reset(n, b);
    p.evaluate(&x, &mut ne);
    for i in 0..n {
        ne.jtj.add(i, i, 1e-3);
    }
    let mut banded_us = Vec::new();
    let mut work = ne.jtj.clone();
    for _ in 0..runs.max(5) {
        work.copy_from(&ne.jtj);
        let t0 = Instant::now();
        let ok = work.cholesky_in_place();
        banded_us.push(t0.elapsed().as_secs_f64() * 1e6);
        if !ok {
            return Err(format!("{}: damped normal matrix not positive definite", s.name));
        }
    }
    let mut dense_us = Vec::new();
    for _ in 0..5 {
        let mut a: Vec<f64> = (0..n * n).map(|k| ne.jtj.get(k / n, k % n)).collect();
        let t0 = Instant::now();
        dense_cholesky(&mut a, n);
        dense_us.push(t0.elapsed().as_secs_f64() * 1e6);
        std::hint::black_box(&a);
    }
    banded_us.sort_by(f64::total_cmp);
    dense_us.sort_by(f64::total_cmp);
    let (bm, dm) = (banded_us[banded_us.len() / 2], dense_us[dense_us.len() / 2]);
    outln!(
        "baseline ({}, {n} variables, half bandwidth {b}): banded Cholesky {bm:.1} us, dense Cholesky {dm:.1} us, ratio {:.0}x",
        s.name,
        dm / bm
    );
    Ok(())
}

/// Textbook dense Cholesky (lower triangle in place), the baseline of [`solver_baseline`].
fn dense_cholesky(a: &mut [f64], n: usize) {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        let l = d.max(1e-300).sqrt();
        a[j * n + j] = l;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / l;
        }
    }
}
