//! The TEB optimisation loop (Rösmann et al. 2013, §III; teb_local_planner's `optimizeTEB`):
//! `no_outer_iterations` times — resize the band, re-associate path and via-points, run
//! `no_inner_iterations` Levenberg–Marquardt iterations — with the obstacle weight multiplied by
//! `weight_adapt_factor` after each outer iteration, so obstacles dominate progressively instead
//! of a huge weight spoiling the conditioning from the start. Where teb_local_planner always runs
//! every iteration, this loop stops an outer iteration's LM once a step gains less than
//! [`CONVERGED_RELATIVE_DECREASE`], and skips the remaining outer iterations once LM converged,
//! the resize changed nothing and a higher obstacle weight could not matter (every pose within
//! half the feasibility tolerance of `min_obstacle_dist`, or the weighted obstacle cost below
//! [`CONVERGED_WEIGHT_SHARE`] of the objective). Its LM also starts less optimistic
//! ([`INITIAL_DAMPING_FACTOR`]), which saves the rejected first steps of a fresh band. [`LoopVariant::Reference`] keeps
//! the previous behaviour for the bench's baseline.

use super::band::Band;
use super::config::{TebConfig, TebError};
use super::obstacles::MovingDisc;
use super::problem::{self, TebProblem, TermCosts};
use super::time_scaling::{TimeScaling, scale_to_limits};
use super::trajectory::{Feasibility, Trajectory, feasibility, moving_clearance_m};
use crate::distance::ClearanceField;
use crate::geom::{Point, Pose};
use crate::optim::{LmConfig, LmWorkspace, Termination, minimize};
use crate::robot::Twist;
use serde::{Deserialize, Serialize};

/// What to optimise: the fixed ends, the global path and the obstacles.
pub struct TebInput<'a> {
    /// Current robot pose (fixed start of the band).
    pub start: Pose,
    /// Current robot velocity (bounds the first acceleration).
    pub start_twist: Twist,
    /// Goal pose (fixed end of the band).
    pub goal: Pose,
    /// Velocity wanted at the goal (usually zero); None leaves it free.
    pub goal_twist: Option<Twist>,
    /// The smoothed global path, metres in the world frame (may be empty).
    pub path: &'a [Point],
    /// Obstacle clearance (the grid's distance field, or an [`super::ObstacleSet`]).
    pub field: &'a dyn ClearanceField,
    /// Moving obstacles as sensed now, predicted at constant velocity over the band's time
    /// stamps when `include_dynamic_obstacles` is on (may be empty).
    pub moving: &'a [MovingDisc],
}

/// Whether [`optimize`] keeps the band after every iteration (for the page's animation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Record {
    /// Keep only the result (what a controller wants).
    #[default]
    None,
    /// Keep the band after each resize and each LM iteration in [`TebResult::history`].
    History,
}

/// The band at one moment of the optimisation, for the page to replay.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BandSnapshot {
    /// 0-based outer iteration.
    pub outer: usize,
    /// 0 right after resizing (before any LM step), then the 1-based LM iteration.
    pub inner: usize,
    /// Objective f(B) at this band (with this outer iteration's obstacle weight).
    pub cost: f64,
    /// The band.
    pub band: Band,
}

/// Counters of one optimisation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TebStats {
    /// Outer iterations run.
    pub outer_iterations: usize,
    /// LM iterations (accepted steps) over all outer iterations.
    pub lm_iterations: usize,
    /// Problem evaluations over all outer iterations.
    pub lm_evaluations: usize,
    /// How LM stopped in each outer iteration.
    pub terminations: Vec<Termination>,
    /// Obstacle weight used in the last outer iteration.
    pub final_weight_obstacle: f64,
    /// What the final time scaling did (travel time before and after; all zero when
    /// `time_scale_to_limits` is off).
    pub time_scaling: TimeScaling,
}

/// Everything an optimisation produces.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TebResult {
    /// The optimised band (warm start for the next call).
    pub band: Band,
    /// Poses, times, velocities and wheel speeds.
    pub trajectory: Trajectory,
    /// Weighted cost of each term at the result.
    pub costs: TermCosts,
    /// Limits and clearance measured on the result.
    pub feasibility: Feasibility,
    /// Iteration counters.
    pub stats: TebStats,
    /// The band after resizing and after every LM iteration (empty unless recording).
    pub history: Vec<BandSnapshot>,
}

/// How [`optimize_band`] runs its loop; only the bench's baseline row changes it.
#[doc(hidden)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LoopVariant {
    /// This crate's loop: LM and the outer iterations stop once converged, splits on the arc.
    #[default]
    Converging,
    /// teb_local_planner's loop: every outer and inner iteration runs, splits at the chord's
    /// midpoint (what this crate did before; the bench prints it beside the current figures).
    Reference,
}

/// Reusable memory of the optimiser; keep one per planner to avoid allocation per call.
#[derive(Clone, Debug, Default)]
pub struct TebWorkspace {
    /// The loop variant (the bench's baseline only).
    #[doc(hidden)]
    pub variant: LoopVariant,
    lm: LmWorkspace,
    x: Vec<f64>,
    path: Vec<[f64; 2]>,
    windows: Vec<(usize, usize)>,
    via: Vec<[f64; 2]>,
    via_assoc: Vec<(usize, [f64; 2])>,
}

/// LM stops an outer iteration once an accepted step lowers the objective by less than this
/// fraction of it (teb_local_planner always runs `no_inner_iterations`).
pub const CONVERGED_RELATIVE_DECREASE: f64 = 1e-2;

/// The remaining outer iterations are skipped when raising the obstacle weights by
/// `weight_adapt_factor` would add less than this fraction to the objective (and LM converged
/// and the band keeps its size).
pub const CONVERGED_WEIGHT_SHARE: f64 = 5e-2;

/// τ of the starting damping `τ · max diag(JᵀJ)` of each outer iteration's first LM step (later
/// outer iterations start from the damping the previous one ended with). g2o's default, which
/// teb_local_planner keeps and the reference loop uses, is 10⁻⁵; Madsen, Nielsen & Tingleff
/// (2004, §3.2) advise 10⁻³ when the start is not known to be close to the solution, as a band
/// from the global path at `dt_ref` is not: measured on the bench's `dense100` band, 10⁻⁵ had
/// three steps rejected before the first was accepted, at 64 times that damping.
pub const INITIAL_DAMPING_FACTOR: f64 = 1e-3;

/// A band whose every free pose keeps `min_obstacle_dist` to within this needs no higher
/// obstacle weight (half the feasibility report's [`super::trajectory::CLEARANCE_TOLERANCE_M`]).
///
/// # Units
/// Metres.
const CONVERGED_CLEARANCE_SHORTFALL_M: f64 = 0.5 * super::trajectory::CLEARANCE_TOLERANCE_M;

/// True when no free pose of `band` comes closer to the static obstacles than
/// `min_obstacle_dist − CONVERGED_CLEARANCE_SHORTFALL_M` and no moving obstacle is predicted
/// (their clearance depends on the time steps too, so the cost test decides for them): raising
/// the obstacle weight would then only move poses within the feasibility tolerance.
fn clear_enough(cfg: &TebConfig, input: &TebInput<'_>, band: &Band) -> bool {
    if cfg.include_dynamic_obstacles && !input.moving.is_empty() {
        return false;
    }
    let need = cfg.min_obstacle_dist - CONVERGED_CLEARANCE_SHORTFALL_M;
    let n = band.len();
    band.poses[1..n.saturating_sub(1).max(1)]
        .iter()
        .all(|&p| cfg.footprint_model.clearance_with_gradient_below(input.field, p, need).clearance_m >= need)
}

/// Path vertices searched on each side of a pose's nearest vertex during inner iterations.
const PATH_WINDOW: usize = 4;

/// Path vertices searched on each side of the previous pose's vertex during association.
const ASSOCIATION_REACH: usize = 24;

fn check_input(input: &TebInput<'_>) -> Result<(), TebError> {
    let pose_ok = |p: Pose| p.pos.is_finite() && p.theta_rad.is_finite();
    let twist_ok = |t: Twist| t.v_mps.is_finite() && t.omega_radps.is_finite();
    if !pose_ok(input.start) {
        return Err(TebError::NonFiniteInput { what: "start pose" });
    }
    if !pose_ok(input.goal) {
        return Err(TebError::NonFiniteInput { what: "goal pose" });
    }
    if !twist_ok(input.start_twist) {
        return Err(TebError::NonFiniteInput { what: "start velocity" });
    }
    if input.goal_twist.is_some_and(|t| !twist_ok(t)) {
        return Err(TebError::NonFiniteInput { what: "goal velocity" });
    }
    if input.path.iter().any(|p| !p.is_finite()) {
        return Err(TebError::NonFiniteInput { what: "global path" });
    }
    if input.moving.iter().any(|m| !m.is_valid()) {
        return Err(TebError::NonFiniteInput { what: "moving obstacle (or its radius is negative)" });
    }
    Ok(())
}

fn band_ok(b: &Band) -> bool {
    b.len() >= 2
        && b.dts_s.len() + 1 == b.len()
        && b.poses.iter().all(|p| p.pos.is_finite() && p.theta_rad.is_finite())
        && b.dts_s.iter().all(|t| t.is_finite() && *t > 0.0)
}

/// Optimises a band from `input`: a fresh band along `input.path`, or `warm` (a previous
/// result's band, pruned to the new start and goal). With [`Record::History`], the band after
/// every resize and LM iteration is kept in [`TebResult::history`].
///
/// Errors only on an invalid configuration or non-finite input; non-convergence shows in
/// [`TebResult::feasibility`] and [`TebStats::terminations`].
pub fn optimize(
    cfg: &TebConfig,
    input: &TebInput<'_>,
    warm: Option<Band>,
    record: Record,
    ws: &mut TebWorkspace,
) -> Result<TebResult, TebError> {
    cfg.validate()?;
    check_input(input)?;
    let mut band = initial_band(cfg, input, warm);
    let mut history = Vec::new();
    let stats = optimize_band(cfg, input, &mut band, (record == Record::History).then_some(&mut history), ws)?;
    let w_ob = stats.final_weight_obstacle;
    Ok(finish(cfg, input, band, stats, history, w_ob, ws))
}

/// The band [`optimize`] starts from: `warm` pruned to the new ends, or a fresh one along the
/// path when there is none (or it is malformed).
pub(crate) fn initial_band(cfg: &TebConfig, input: &TebInput<'_>, warm: Option<Band>) -> Band {
    match warm {
        Some(mut b) if band_ok(&b) => {
            b.update_and_prune(input.start, input.goal, cfg);
            b
        }
        _ => Band::from_path(input.start, input.goal, input.path, cfg),
    }
}

/// What [`optimize`] does after the iterations: the time scaling to the limits, the costs (with
/// the obstacle weight `cost_weight_obstacle`, [`TebStats::final_weight_obstacle`] there), the
/// trajectory and the feasibility report of the result.
pub(crate) fn finish(
    cfg: &TebConfig,
    input: &TebInput<'_>,
    mut band: Band,
    mut stats: TebStats,
    history: Vec<BandSnapshot>,
    cost_weight_obstacle: f64,
    ws: &mut TebWorkspace,
) -> TebResult {
    if cfg.time_scale_to_limits {
        let unscaled = band.dts_s.clone();
        stats.time_scaling = scale_to_limits(&mut band, cfg, input.start_twist, input.goal_twist);
        // slower poses meet a moving obstacle at other places: keep the stretch only when it
        // leaves the predicted clearance as good as before or at least min_obstacle_dist
        if stats.time_scaling.stretched_steps > 0 && cfg.include_dynamic_obstacles && !input.moving.is_empty() {
            let fp = &cfg.footprint_model;
            let after = moving_clearance_m(&band, fp, input.moving);
            if after < cfg.min_obstacle_dist {
                let before =
                    moving_clearance_m(&Band { poses: band.poses.clone(), dts_s: unscaled.clone() }, fp, input.moving);
                if after < before {
                    band.dts_s = unscaled;
                    stats.time_scaling.time_after_s = stats.time_scaling.time_before_s;
                    stats.time_scaling.stretched_steps = 0;
                    stats.time_scaling.kept_for_moving_obstacles = true;
                }
            }
        }
    }
    // the path of this input (a homotopy class's guide), whatever the workspace held last
    prepare_path(cfg, input.path, ws);
    let costs = final_costs(cfg, input, &band, cost_weight_obstacle, ws);
    let trajectory = Trajectory::from_band(&band, cfg, input.goal_twist);
    let feasibility = feasibility(&band, cfg, input.field, input.moving, input.start_twist, input.goal_twist);
    TebResult { band, trajectory, costs, feasibility, stats, history }
}

/// The weighted costs of `band` for `input` with the obstacle weights reached after
/// `final_weight_obstacle` (as [`TebStats::final_weight_obstacle`]): the costs a result reports,
/// which the homotopy planner compares between classes.
pub fn band_costs(
    cfg: &TebConfig,
    input: &TebInput<'_>,
    band: &Band,
    final_weight_obstacle: f64,
    ws: &mut TebWorkspace,
) -> TermCosts {
    prepare_path(cfg, input.path, ws);
    final_costs(cfg, input, band, final_weight_obstacle, ws)
}

fn final_costs(cfg: &TebConfig, input: &TebInput<'_>, band: &Band, w_ob: f64, ws: &mut TebWorkspace) -> TermCosts {
    associate(band, ws);
    let w_dyn = dynamic_weight(cfg, w_ob);
    let p = TebProblem {
        cfg,
        field: input.field,
        start: input.start,
        goal: input.goal,
        start_twist: input.start_twist,
        goal_twist: input.goal_twist,
        n: band.len(),
        weight_obstacle: w_ob,
        path: &ws.path,
        path_window: &ws.windows,
        via_points: &ws.via_assoc,
        moving: input.moving,
        weight_dynamic_obstacle: w_dyn,
    };
    problem::pack(band, &mut ws.x);
    p.term_costs(&ws.x)
}

/// The moving-obstacle weight adapted like the static one: `weight_dynamic_obstacle` times the
/// factor by which `weight_obstacle` has grown.
fn dynamic_weight(cfg: &TebConfig, weight_obstacle: f64) -> f64 {
    if cfg.weight_obstacle > 0.0 {
        cfg.weight_dynamic_obstacle * weight_obstacle / cfg.weight_obstacle
    } else {
        cfg.weight_dynamic_obstacle
    }
}

/// Nearest decimated-path vertex per pose (its search window) and nearest free pose per
/// via-point, as teb_local_planner re-associates before each outer iteration.
fn associate(band: &Band, ws: &mut TebWorkspace) {
    ws.windows.clear();
    let m = ws.path.len();
    let nearest = |p: &Pose, lo: usize, hi: usize| {
        let mut best = (lo, f64::INFINITY);
        for (j, q) in ws.path[lo..hi].iter().enumerate() {
            let d2 = (p.pos.x - q[0]).powi(2) + (p.pos.y - q[1]).powi(2);
            if d2 < best.1 {
                best = (lo + j, d2);
            }
        }
        best
    };
    // consecutive poses are close, so search near the previous pose's vertex first and fall
    // back to the whole path only when that finds nothing as close as the previous match
    let mut prev: Option<(usize, f64)> = None;
    for p in &band.poses {
        let best = match prev {
            Some((j, d2)) => {
                let local = nearest(p, j.saturating_sub(ASSOCIATION_REACH), (j + ASSOCIATION_REACH + 1).min(m));
                let reach = d2.sqrt() + 0.5;
                if local.1 <= reach * reach { local } else { nearest(p, 0, m) }
            }
            None => nearest(p, 0, m),
        };
        prev = (m > 0).then_some(best);
        ws.windows.push((best.0.saturating_sub(PATH_WINDOW), (best.0 + PATH_WINDOW + 1).min(m)));
    }
    ws.via_assoc.clear();
    let n = band.len();
    if n > 2 {
        for v in &ws.via {
            let i = (1..n - 1)
                .min_by(|&a, &b| {
                    let da = (band.poses[a].pos.x - v[0]).powi(2) + (band.poses[a].pos.y - v[1]).powi(2);
                    let db = (band.poses[b].pos.x - v[0]).powi(2) + (band.poses[b].pos.y - v[1]).powi(2);
                    da.total_cmp(&db)
                })
                .unwrap_or(1);
            ws.via_assoc.push((i, *v));
        }
    }
}

/// Decimates the global path to about half the pose spacing (so association stays cheap for
/// dense spline samples) and samples via-points every `global_plan_viapoint_sep` metres.
fn prepare_path(cfg: &TebConfig, path: &[Point], ws: &mut TebWorkspace) {
    ws.path.clear();
    let min_gap = 0.5 * cfg.dt_ref * cfg.max_vel_x;
    for (k, p) in path.iter().enumerate() {
        let keep = ws.path.last().is_none_or(|q| (p.x - q[0]).hypot(p.y - q[1]) >= min_gap) || k + 1 == path.len();
        if keep {
            ws.path.push([p.x, p.y]);
        }
    }
    ws.via.clear();
    if cfg.global_plan_viapoint_sep > 0.0 {
        let mut since = 0.0;
        for w in path.windows(2) {
            since += w[0].distance(w[1]);
            if since >= cfg.global_plan_viapoint_sep {
                ws.via.push([w[1].x, w[1].y]);
                since = 0.0;
            }
        }
        // the goal is fixed anyway; a via-point on it only fights the last free pose
        ws.via.pop();
    }
}

/// Runs the outer/inner iterations on `band` in place (its first and last poses are replaced by
/// `input.start` and `input.goal`). Snapshots go to `history` when given.
pub fn optimize_band(
    cfg: &TebConfig,
    input: &TebInput<'_>,
    band: &mut Band,
    history: Option<&mut Vec<BandSnapshot>>,
    ws: &mut TebWorkspace,
) -> Result<TebStats, TebError> {
    let mut progress = OuterProgress::new(cfg);
    run_outer_iterations(cfg, input, band, history, ws, &mut progress, cfg.no_outer_iterations)?;
    Ok(progress.stats)
}

/// Where [`run_outer_iterations`] stopped, so that a later call goes on from there (the homotopy
/// planner runs every class's first outer iterations before it refines the promising ones).
#[derive(Clone, Debug)]
pub(crate) struct OuterProgress {
    /// The next outer iteration's 0-based number.
    next_outer: usize,
    /// Its obstacle weight.
    weight_obstacle: f64,
    /// Its LM configuration (the damping carried over from the last one).
    lm: LmConfig,
    /// The last outer iteration's verdict that another one could not matter (checked with the
    /// resize at the start of the next one).
    converged: bool,
    /// True once the loop stopped early (converged) or ran every outer iteration.
    done: bool,
    /// The counters so far.
    pub(crate) stats: TebStats,
}

impl OuterProgress {
    /// Before the first outer iteration.
    pub(crate) fn new(cfg: &TebConfig) -> Self {
        OuterProgress {
            next_outer: 0,
            weight_obstacle: cfg.weight_obstacle,
            lm: LmConfig { max_iterations: cfg.no_inner_iterations, ..LmConfig::default() },
            converged: false,
            done: false,
            stats: TebStats { final_weight_obstacle: cfg.weight_obstacle, ..TebStats::default() },
        }
    }

    /// True when no outer iteration is left: every one ran, or the loop stopped early.
    pub(crate) fn done(&self) -> bool {
        self.done
    }
}

/// [`optimize_band`]'s loop from where `progress` stopped up to (not including) outer iteration
/// `until`: the same iterations, in the same order, as one uninterrupted run.
pub(crate) fn run_outer_iterations(
    cfg: &TebConfig,
    input: &TebInput<'_>,
    band: &mut Band,
    mut history: Option<&mut Vec<BandSnapshot>>,
    ws: &mut TebWorkspace,
    progress: &mut OuterProgress,
    until: usize,
) -> Result<(), TebError> {
    cfg.validate()?;
    check_input(input)?;
    if !band_ok(band) {
        *band = Band::from_path(input.start, input.goal, input.path, cfg);
    }
    band.poses[0] = input.start;
    let last = band.len() - 1;
    band.poses[last] = input.goal;
    prepare_path(cfg, input.path, ws);
    let reference = ws.variant == LoopVariant::Reference;
    let lm_cfg = &mut progress.lm;
    lm_cfg.relative_decrease_tolerance = if reference { 0.0 } else { CONVERGED_RELATIVE_DECREASE };
    lm_cfg.initial_damping_factor =
        if reference { LmConfig::default().initial_damping_factor } else { INITIAL_DAMPING_FACTOR };
    let stats = &mut progress.stats;
    let mut weight_obstacle = progress.weight_obstacle;
    let mut converged = progress.converged;
    let end = until.min(cfg.no_outer_iterations);
    let mut outer = progress.next_outer;
    while outer < end && !progress.done {
        let resized = cfg.teb_autosize && band.resize_with(cfg, !reference);
        // Early stop (not in teb_local_planner, which always runs every outer iteration): the
        // last outer iteration's LM converged, the band keeps its size, and raising the obstacle
        // weight would change the objective by a negligible fraction, so another outer
        // iteration would start where this one ended and return the same band.
        if converged && !resized {
            progress.done = true;
            break;
        }
        associate(band, ws);
        let p = TebProblem {
            cfg,
            field: input.field,
            start: input.start,
            goal: input.goal,
            start_twist: input.start_twist,
            goal_twist: input.goal_twist,
            n: band.len(),
            weight_obstacle,
            path: &ws.path,
            path_window: &ws.windows,
            via_points: &ws.via_assoc,
            moving: input.moving,
            weight_dynamic_obstacle: dynamic_weight(cfg, weight_obstacle),
        };
        problem::pack(band, &mut ws.x);
        if let Some(h) = history.as_deref_mut() {
            h.push(BandSnapshot { outer, inner: 0, cost: p.term_costs(&ws.x).total, band: band.clone() });
        }
        let template: &Band = band;
        let report = minimize(&p, &mut ws.x, lm_cfg, &mut ws.lm, |info, x| {
            if let Some(h) = history.as_deref_mut() {
                let mut b = template.clone();
                problem::unpack(x, &mut b);
                h.push(BandSnapshot { outer, inner: info.iteration, cost: info.cost, band: b });
            }
        });
        problem::unpack(&ws.x, band);
        stats.outer_iterations += 1;
        stats.lm_iterations += report.iterations;
        stats.lm_evaluations += report.evaluations;
        stats.terminations.push(report.termination);
        // the next outer problem is a small change of this one: start from the damping LM ended
        // with instead of re-learning it (saves rejected steps)
        lm_cfg.initial_damping = report.final_damping;
        stats.final_weight_obstacle = weight_obstacle;
        weight_obstacle *= cfg.weight_adapt_factor;
        converged = !reference
            && report.termination != Termination::MaxIterations
            && outer + 1 < cfg.no_outer_iterations
            && (clear_enough(cfg, input, band) || {
                // the costs of LM's last evaluation, which is the result's (summed in the
                // evaluation's order, so equal to evaluating the problem again)
                let c = if matches!(
                    report.termination,
                    Termination::NonFinite | Termination::BandwidthViolated | Termination::NoVariables
                ) {
                    p.term_costs(&ws.x)
                } else {
                    TermCosts::from_groups(ws.lm.group_costs())
                };
                let adaptive = c.obstacle + c.dynamic_obstacle;
                adaptive * (cfg.weight_adapt_factor - 1.0) <= CONVERGED_WEIGHT_SHARE * c.total
            });
        outer += 1;
    }
    progress.next_outer = outer;
    progress.weight_obstacle = weight_obstacle;
    progress.converged = converged;
    if outer >= cfg.no_outer_iterations {
        progress.done = true;
    }
    Ok(())
}
