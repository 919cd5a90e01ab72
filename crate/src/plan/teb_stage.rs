//! The TEB stage of the pipeline: the leg's smoothed path optimised as a timed band (section
//! 2.5). The TEB is a local planner, so a long leg is covered by consecutive bands of at most
//! [`super::Stages::teb_window_m`], each starting at the pose and velocity where the last ended;
//! time grows linearly with the path and map size does not matter. Like the robot's own local
//! planner, the plan's TEB looks only [`super::Stages::teb_horizon_m`] ahead: a longer leg is
//! covered from its start to the horizon and says so ([`TebLeg::covered_m`] of
//! [`TebLeg::path_m`]), so a 1024² maze's kilometre of corridor costs what its first metres do.
//!
//! Nothing infeasible passes silently: before optimising, a robot wider than the room the path
//! leaves is refused ([`TebStageError::DoesNotFit`]); after, every broken limit is listed in
//! [`TebLeg::problems`] with where it happens.

use super::{PlannerConfig, TebStageError};
use crate::distance::{ClearanceField, DistanceField};
use crate::geom::{Point, Pose};
use crate::robot::Twist;
use crate::teb::{self, BandSnapshot, Feasibility, Record, TebInput, TebWorkspace, Trajectory, trajectory};

/// The TEB stage's result for one leg.
#[derive(Clone, Debug)]
pub enum TebOutcome {
    /// The stage is switched off (`stages.teb` false).
    Off,
    /// Nothing to drive: the leg starts at its goal.
    Skipped,
    /// A trajectory (which may break limits: see [`TebLeg::problems`]).
    Ran(TebLeg),
    /// No trajectory, and why.
    Failed(TebStageError),
}

/// A leg's timed trajectory.
#[derive(Clone, Debug)]
pub struct TebLeg {
    /// Poses, times from the leg's start, twists and wheel speeds, window after window.
    pub trajectory: Trajectory,
    /// Limits and clearance measured on the trajectory (over all windows).
    pub feasibility: Feasibility,
    /// Number of bands the leg was cut into.
    pub windows: usize,
    /// Length of the leg's path the trajectory covers, from the leg's start (the whole of
    /// [`TebLeg::path_m`] unless the leg is longer than the horizon).
    ///
    /// # Units
    /// Metres.
    pub covered_m: f64,
    /// Length of the leg's whole path (the smoothed curve the TEB follows).
    ///
    /// # Units
    /// Metres.
    pub path_m: f64,
    /// The first band after every resize and LM iteration (empty unless recorded).
    pub history: Vec<BandSnapshot>,
    /// What broke, in words a user can act on (empty when feasible).
    pub problems: Vec<String>,
}

/// Runs the TEB along `path` (metres, world frame) with obstacles from `field`.
pub(super) fn run(
    cfg: &PlannerConfig,
    field: &DistanceField,
    path: &[Point],
    ws: &mut TebWorkspace,
    record_history: bool,
) -> TebOutcome {
    let path = dedup(path);
    if path.len() < 2 {
        return TebOutcome::Skipped;
    }
    let teb_cfg = &cfg.teb;
    if let Err(e) = fits(teb_cfg.footprint_model.bounding_radius_m(), field, &path) {
        return TebOutcome::Failed(e);
    }
    let path_m = length_m(&path);
    let horizon_m = cfg.stages.teb_horizon_m;
    let whole = horizon_m <= 0.0 || path_m <= horizon_m;
    let path = if whole { path } else { cut_at(&path, horizon_m) };
    let covered_m = if whole { path_m } else { length_m(&path) };
    let windows = split(&path, cfg.stages.teb_window_m);
    let mut trajectory = Trajectory::default();
    let mut history = Vec::new();
    let mut feas: Option<Feasibility> = None;
    let mut start = Pose { pos: path[0], theta_rad: heading(path[0], path[1]) };
    let mut start_twist = Twist::default();
    let n_windows = windows.len();
    for (wi, w) in windows.iter().enumerate() {
        let pts = &path[w.0..=w.1];
        let last = wi + 1 == n_windows;
        // Only the leg's real end is a stop; a horizon's end is driven through.
        let stop_here = last && whole;
        let end = w.1;
        let goal_heading = if end + 1 < path.len() {
            heading(path[end - 1], path[end + 1])
        } else {
            heading(path[end - 1], path[end])
        };
        let input = TebInput {
            start,
            start_twist,
            goal: Pose { pos: path[end], theta_rad: goal_heading },
            goal_twist: stop_here.then_some(Twist::default()),
            path: pts,
            field,
            // A global plan knows only the map: moving obstacles are the robot's to meet.
            moving: &[],
        };
        let record = if record_history && wi == 0 { Record::History } else { Record::None };
        let out = match teb::optimize(teb_cfg, &input, None, record, ws) {
            Ok(o) => o,
            Err(e) => return TebOutcome::Failed(TebStageError::Optimizer(e)),
        };
        if wi == 0 {
            history = out.history;
        }
        feas = Some(match feas {
            None => out.feasibility,
            Some(f) => combine(f, out.feasibility),
        });
        let t0 = trajectory.duration_s();
        let mut pts_out = out.trajectory.points;
        if !last && pts_out.len() >= 2 {
            // The window's goal is the next window's start: its twist is that of the last segment,
            // and the next band's first point takes its place.
            start_twist = pts_out[pts_out.len() - 2].twist;
        }
        if !trajectory.points.is_empty() {
            trajectory.points.pop();
        }
        for mut p in pts_out.drain(..) {
            p.time_s += t0;
            trajectory.points.push(p);
        }
        start = input.goal;
    }
    let feasibility = feas.unwrap_or_default();
    let problems = problems(cfg, field, &trajectory, &feasibility);
    TebOutcome::Ran(TebLeg { trajectory, feasibility, windows: n_windows, covered_m, path_m, history, problems })
}

impl TebLeg {
    /// Whether the trajectory covers the leg to its goal (false: it stops at the horizon).
    pub fn is_whole(&self) -> bool {
        self.covered_m >= self.path_m - 1e-9
    }
}

fn length_m(path: &[Point]) -> f64 {
    crate::geom::sum(path.windows(2).map(|w| (w[1] - w[0]).length()))
}

/// The path from its start to `length_m` along it (the point there interpolated on its segment).
fn cut_at(path: &[Point], length_m: f64) -> Vec<Point> {
    let mut out = vec![path[0]];
    let mut acc = 0.0;
    for w in path.windows(2) {
        let step = (w[1] - w[0]).length();
        if acc + step >= length_m {
            let t = if step > 0.0 { (length_m - acc) / step } else { 0.0 };
            let p = w[0] + (w[1] - w[0]) * t;
            if (p - w[0]).length() > 1e-9 {
                out.push(p);
            }
            return out;
        }
        acc += step;
        out.push(w[1]);
    }
    out
}

fn heading(a: Point, b: Point) -> f64 {
    (b.y - a.y).atan2(b.x - a.x)
}

/// The path without repeated points (a zero-length segment has no heading).
fn dedup(path: &[Point]) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::with_capacity(path.len());
    for &p in path {
        if out.last().is_none_or(|q| (*q - p).length() > 1e-9) {
            out.push(p);
        }
    }
    out
}

/// Index ranges `(first, last)` of consecutive windows of at most `window_m` of path each,
/// sharing their end points; every window has at least one segment.
fn split(path: &[Point], window_m: f64) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut from = 0;
    let mut acc = 0.0;
    for i in 1..path.len() {
        acc += (path[i] - path[i - 1]).length();
        if acc >= window_m && i + 1 < path.len() {
            out.push((from, i));
            from = i;
            acc = 0.0;
        }
    }
    out.push((from, path.len() - 1));
    out
}

/// Refuses a robot whose body (`radius_m` around its centre) would touch an obstacle anywhere on
/// the path it is asked to follow.
fn fits(radius_m: f64, field: &DistanceField, path: &[Point]) -> Result<(), TebStageError> {
    if radius_m <= 0.0 {
        return Ok(());
    }
    let (clearance_m, at) = path
        .iter()
        .map(|&p| (field.clearance_m(p), p))
        .fold((f64::INFINITY, path[0]), |a, b| if b.0 < a.0 { b } else { a });
    // A small tolerance: the curve may graze exactly the robot's radius.
    if clearance_m + 1e-6 < radius_m {
        return Err(TebStageError::DoesNotFit { needed_m: radius_m, clearance_m, x_m: at.x, y_m: at.y });
    }
    Ok(())
}

fn combine(a: Feasibility, b: Feasibility) -> Feasibility {
    Feasibility {
        min_clearance_m: a.min_clearance_m.min(b.min_clearance_m),
        max_v_ratio: a.max_v_ratio.max(b.max_v_ratio),
        max_v_backwards_ratio: a.max_v_backwards_ratio.max(b.max_v_backwards_ratio),
        max_omega_ratio: a.max_omega_ratio.max(b.max_omega_ratio),
        max_wheel_ratio: a.max_wheel_ratio.max(b.max_wheel_ratio),
        min_moving_clearance_m: a.min_moving_clearance_m.min(b.min_moving_clearance_m),
        max_acc_x_ratio: a.max_acc_x_ratio.max(b.max_acc_x_ratio),
        max_acc_theta_ratio: a.max_acc_theta_ratio.max(b.max_acc_theta_ratio),
        max_nonholonomic_rad: a.max_nonholonomic_rad.max(b.max_nonholonomic_rad),
        time_s: a.time_s + b.time_s,
        feasible: a.feasible && b.feasible,
    }
}

/// The broken limits of a trajectory, each with its value, the limit and where.
fn problems(cfg: &PlannerConfig, field: &DistanceField, traj: &Trajectory, f: &Feasibility) -> Vec<String> {
    let t = &cfg.teb;
    let mut out = Vec::new();
    if f.min_clearance_m < t.min_obstacle_dist - trajectory::CLEARANCE_TOLERANCE_M {
        let at = traj
            .points
            .iter()
            .map(|p| (t.footprint_model.clearance_m(field, p.pose), p.pose.pos))
            .fold((f64::INFINITY, traj.points[0].pose.pos), |a, b| if b.0 < a.0 { b } else { a });
        out.push(format!(
            "clearance {:.2} m at ({:.2} m, {:.2} m), below min_obstacle_dist {:.2} m",
            f.min_clearance_m, at.1.x, at.1.y, t.min_obstacle_dist
        ));
    }
    // Each measured ratio against its limit: what it is, the ratio, the limit's name and value,
    // its unit and the tolerance the feasibility report allows.
    let (v, a) = (trajectory::VELOCITY_TOLERANCE, trajectory::ACCELERATION_TOLERANCE);
    let limits = [
        ("speed", f.max_v_ratio, "max_vel_x", t.max_vel_x, "m/s", v),
        ("reversing speed", f.max_v_backwards_ratio, "max_vel_x_backwards", t.max_vel_x_backwards, "m/s", v),
        ("turn rate", f.max_omega_ratio, "max_vel_theta", t.max_vel_theta, "rad/s", v),
        ("wheel speed (Eq. 6)", f.max_wheel_ratio, "max_wheel_speed", t.max_wheel_speed, "m/s", v),
        ("acceleration", f.max_acc_x_ratio, "acc_lim_x", t.acc_lim_x, "m/s²", a),
        ("angular acceleration", f.max_acc_theta_ratio, "acc_lim_theta", t.acc_lim_theta, "rad/s²", a),
    ];
    for (what, ratio, name, limit, unit, tol) in limits {
        if ratio > 1.0 + tol {
            out.push(format!("{what} {:.2} {unit} over {name} {limit:.2} {unit}", ratio * limit));
        }
    }
    if f.max_nonholonomic_rad > trajectory::NONHOLONOMIC_TOLERANCE_RAD {
        out.push(format!(
            "sideways motion: a segment {:.1}° off the heading (a differential drive cannot slide)",
            f.max_nonholonomic_rad.to_degrees()
        ));
    }
    let frame = field.frame();
    let (w_m, h_m) = (field.width() as f64 * frame.resolution_m, field.height() as f64 * frame.resolution_m);
    let outside = |p: Point| {
        let d = p - frame.origin;
        d.x < 0.0 || d.y < 0.0 || d.x > w_m || d.y > h_m
    };
    if let Some(p) = traj.points.iter().map(|p| p.pose.pos).find(|&p| outside(p)) {
        out.push(format!("leaves the map at ({:.2} m, {:.2} m)", p.x, p.y));
    }
    if out.is_empty() && !f.feasible {
        out.push("a limit is broken (see the feasibility report)".into());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_cover_the_path_and_share_their_ends() {
        let path: Vec<Point> = (0..=20).map(|i| Point::new(i as f64 * 0.5, 0.0)).collect();
        let w = split(&path, 2.0);
        assert_eq!(w.first().map(|w| w.0), Some(0));
        assert_eq!(w.last().map(|w| w.1), Some(20));
        for pair in w.windows(2) {
            assert_eq!(pair[0].1, pair[1].0);
        }
        assert!(w.iter().all(|(a, b)| b > a && (path[*b] - path[*a]).length() <= 2.0 + 1e-9));
        assert_eq!(split(&path[..2], 2.0), vec![(0, 1)]);
    }

    #[test]
    fn a_cut_path_is_a_prefix_of_the_given_length() {
        let path: Vec<Point> = (0..=20).map(|i| Point::new(i as f64 * 0.5, (i % 2) as f64 * 0.5)).collect();
        for want in [0.3, 0.5, 3.7, 7.0] {
            let cut = cut_at(&path, want);
            assert!((length_m(&cut) - want).abs() < 1e-9, "{want}: {}", length_m(&cut));
            assert_eq!(&cut[..cut.len() - 1], &path[..cut.len() - 1]);
        }
    }
}
