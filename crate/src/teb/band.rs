//! The band itself, B = [S₁, ΔT₁, S₂, …, ΔT_{n−1}, S_n] (Eq. 7–8): poses and the time steps
//! between them; initialisation from a global path, the dt_ref ± dt_hysteresis resizing rule of
//! Rösmann et al. (2013, §III), and pruning for a warm start.

use super::config::TebConfig;
use crate::geom::{Point, Pose, normalize_angle};
use serde::{Deserialize, Serialize};

/// Shortest time step the optimiser lets a ΔT shrink to; keeps velocities finite.
///
/// # Units
/// Seconds.
pub const MIN_DT_S: f64 = 0.01;

/// A timed elastic band: `poses[0]` is the start, the last pose the goal, and `dts_s[k]` the time
/// to drive from `poses[k]` to `poses[k + 1]` (so `dts_s.len() == poses.len() − 1`).
///
/// # Units
/// Poses in metres/radians, time steps in seconds.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Poses S₁ … S_n.
    pub poses: Vec<Pose>,
    /// Time steps ΔT₁ … ΔT_{n−1}, seconds.
    pub dts_s: Vec<f64>,
}

/// teb_local_planner's estimate of the time between two poses: long enough for the distance at
/// `max_vel_x` and the turn at `max_vel_theta`, never below [`MIN_DT_S`].
fn estimate_dt(a: Pose, b: Pose, cfg: &TebConfig) -> f64 {
    let t_lin = a.pos.distance(b.pos) / cfg.max_vel_x;
    let t_rot = normalize_angle(b.theta_rad - a.theta_rad).abs() / cfg.max_vel_theta;
    t_lin.max(t_rot).max(MIN_DT_S)
}

/// The chord's midpoint with the mean heading (teb_local_planner's split).
fn chord_mid_pose(a: Pose, b: Pose) -> Pose {
    let th = a.theta_rad + 0.5 * normalize_angle(b.theta_rad - a.theta_rad);
    Pose { pos: a.pos.lerp(b.pos, 0.5), theta_rad: normalize_angle(th) }
}

/// The pose halfway along the circular arc from `a` to `b` (the arc a differential drive turning
/// at a constant rate drives): the chord's midpoint moved sideways by the arc's sagitta
/// `(L/2)·tan(Δθ/4)`, towards the outside of the turn, heading `θ_a + Δθ/2`. When `a` and `b`
/// lie on one arc (the non-holonomic term satisfied), both halves do too, so a split made by
/// [`Band::resize`] adds no kinematics residual for the optimiser to undo (the chord midpoint
/// would, on every curved segment).
fn mid_pose(a: Pose, b: Pose) -> Pose {
    let dth = normalize_angle(b.theta_rad - a.theta_rad);
    let th = a.theta_rad + 0.5 * dth;
    let d = b.pos - a.pos;
    // −(left normal of the chord) · (L/2)·tan(Δθ/4), with the chord's length L cancelled
    let s = 0.5 * (0.25 * dth).tan();
    let offset = crate::geom::Vec2::new(d.y * s, -d.x * s);
    Pose { pos: a.pos.lerp(b.pos, 0.5) + offset, theta_rad: normalize_angle(th) }
}

impl Band {
    /// Number of poses.
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    /// True when the band has no pose.
    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// Sum of the time steps.
    ///
    /// # Units
    /// Seconds.
    pub fn total_time_s(&self) -> f64 {
        crate::geom::sum(self.dts_s.iter().copied())
    }

    /// A band along `path` from `start` to `goal`: poses every `dt_ref · max_vel_x` metres of arc
    /// length on the polyline `start → path → goal`, headings along the polyline (start and goal
    /// keep theirs), time steps long enough for the distance at `max_vel_x` and the turn at
    /// `max_vel_theta` (teb_local_planner's estimate). At least `min_samples` poses are made
    /// (interpolated when the path is shorter than that, e.g. start == goal).
    ///
    /// `path` may or may not repeat the start and goal positions; non-finite points are skipped.
    pub fn from_path(start: Pose, goal: Pose, path: &[Point], cfg: &TebConfig) -> Band {
        let mut pts: Vec<Point> = Vec::with_capacity(path.len() + 2);
        for p in std::iter::once(start.pos).chain(path.iter().copied().filter(|p| p.is_finite())).chain([goal.pos]) {
            if pts.last().is_none_or(|q| q.distance(p) > 1e-9) {
                pts.push(p);
            }
        }
        let spacing = (cfg.dt_ref * cfg.max_vel_x).max(1e-3);
        let total: f64 = pts.windows(2).map(|w| w[0].distance(w[1])).sum();
        let mut poses = vec![start];
        if total > 0.0 {
            let count = ((total / spacing).round() as usize).max(1).min(cfg.max_samples.saturating_sub(1).max(1));
            let step = total / count as f64;
            let mut seg = 0;
            let mut seg_start = 0.0;
            for k in 1..count {
                let s = k as f64 * step;
                while seg + 2 < pts.len() && seg_start + pts[seg].distance(pts[seg + 1]) < s {
                    seg_start += pts[seg].distance(pts[seg + 1]);
                    seg += 1;
                }
                let (a, b) = (pts[seg], pts[seg + 1]);
                let len = a.distance(b);
                let t = if len > 0.0 { ((s - seg_start) / len).clamp(0.0, 1.0) } else { 0.0 };
                let d = b - a;
                poses.push(Pose { pos: a.lerp(b, t), theta_rad: d.y.atan2(d.x) });
            }
        }
        poses.push(goal);
        let mut band = Band { poses, dts_s: Vec::new() };
        band.ensure_min_samples(cfg.min_samples);
        band.recompute_dts(cfg);
        band
    }

    fn recompute_dts(&mut self, cfg: &TebConfig) {
        self.dts_s = self.poses.windows(2).map(|w| estimate_dt(w[0], w[1], cfg)).collect();
    }

    /// Inserts mid poses into the longest gaps until there are at least `min` poses.
    fn ensure_min_samples(&mut self, min: usize) {
        while self.poses.len() < min.max(2) {
            if self.poses.len() < 2 {
                let p = self.poses.first().copied().unwrap_or_default();
                self.poses.push(p);
                continue;
            }
            let i = (0..self.poses.len() - 1)
                .max_by(|&a, &b| {
                    let la = self.poses[a].pos.distance(self.poses[a + 1].pos);
                    let lb = self.poses[b].pos.distance(self.poses[b + 1].pos);
                    la.total_cmp(&lb)
                })
                .unwrap_or(0);
            let m = mid_pose(self.poses[i], self.poses[i + 1]);
            self.poses.insert(i + 1, m);
            if self.dts_s.len() > i {
                let h = 0.5 * self.dts_s[i];
                self.dts_s[i] = h;
                self.dts_s.insert(i + 1, h);
            }
        }
    }

    /// The resizing rule of teb_local_planner's autoResize: a step longer than
    /// `dt_ref + dt_hysteresis` gets a mid pose (its ΔT halved), one shorter than
    /// `dt_ref − dt_hysteresis` is merged with its neighbour (its inner pose removed), keeping
    /// between `min_samples` and `max_samples` poses; repeated until nothing changes (at most
    /// 100 passes). Returns true when the band changed.
    pub fn resize(&mut self, cfg: &TebConfig) -> bool {
        self.resize_with(cfg, true)
    }

    /// [`Band::resize`] with the split pose on the arc (`arc_midpoints`, as `resize`) or at the
    /// chord's midpoint (the bench's reference loop).
    #[doc(hidden)]
    pub fn resize_with(&mut self, cfg: &TebConfig, arc_midpoints: bool) -> bool {
        let hi = cfg.dt_ref + cfg.dt_hysteresis;
        let lo = cfg.dt_ref - cfg.dt_hysteresis;
        let mut any = false;
        for _ in 0..100 {
            let mut changed = false;
            let mut i = 0;
            while i < self.dts_s.len() {
                if self.dts_s[i] > hi && self.poses.len() < cfg.max_samples {
                    let h = 0.5 * self.dts_s[i];
                    self.dts_s[i] = h;
                    self.dts_s.insert(i + 1, h);
                    let (a, b) = (self.poses[i], self.poses[i + 1]);
                    let m = if arc_midpoints { mid_pose(a, b) } else { chord_mid_pose(a, b) };
                    self.poses.insert(i + 1, m);
                    changed = true;
                } else if self.dts_s[i] < lo && self.poses.len() > cfg.min_samples.max(2) {
                    if i + 1 < self.dts_s.len() {
                        self.dts_s[i + 1] += self.dts_s[i];
                        self.dts_s.remove(i);
                        self.poses.remove(i + 1);
                    } else {
                        // the last step: merge into the previous one, keeping the goal
                        self.dts_s[i - 1] += self.dts_s[i];
                        self.dts_s.remove(i);
                        self.poses.remove(i);
                    }
                    changed = true;
                } else {
                    i += 1;
                }
            }
            any |= changed;
            if !changed {
                break;
            }
        }
        any
    }

    /// Prepares a previous band for a warm start: drops the poses the robot has passed (those
    /// before the pose nearest to `start` among the first few), then sets the start and goal
    /// poses. Pose and time steps in between are kept, so the optimiser starts from the last
    /// solution.
    pub fn update_and_prune(&mut self, start: Pose, goal: Pose, cfg: &TebConfig) {
        if self.poses.len() < 2 || self.dts_s.len() + 1 != self.poses.len() {
            *self = Band::from_path(start, goal, &[], cfg);
            return;
        }
        let look = self.poses.len().saturating_sub(1).min(10);
        let nearest = (0..look)
            .min_by(|&a, &b| self.poses[a].pos.distance(start.pos).total_cmp(&self.poses[b].pos.distance(start.pos)))
            .unwrap_or(0);
        let removable = nearest.min(self.poses.len().saturating_sub(cfg.min_samples.max(2)));
        if removable > 0 {
            self.poses.drain(..removable);
            self.dts_s.drain(..removable);
        }
        self.poses[0] = start;
        let last = self.poses.len() - 1;
        self.poses[last] = goal;
        for (k, w) in self.poses.windows(2).enumerate() {
            if !(self.dts_s[k].is_finite() && self.dts_s[k] >= MIN_DT_S) {
                self.dts_s[k] = estimate_dt(w[0], w[1], cfg);
            }
        }
        self.ensure_min_samples(cfg.min_samples);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn init_spacing_and_headings() {
        let cfg = TebConfig::default();
        let path: Vec<Point> = (0..=30).map(|i| Point::new(i as f64 * 0.1, 0.0)).collect();
        let b = Band::from_path(Pose::new(0.0, 0.0, 0.0), Pose::new(3.0, 0.0, 0.0), &path, &cfg);
        assert_eq!(b.len(), 26); // 3 m / 0.12 m = 25 steps
        assert_eq!(b.dts_s.len(), 25);
        for w in b.poses.windows(2) {
            assert!((w[0].pos.distance(w[1].pos) - 0.12).abs() < 1e-9);
        }
        assert!(b.dts_s.iter().all(|&t| (t - 0.3).abs() < 1e-9));
        assert!(b.poses.iter().all(|p| p.theta_rad.abs() < 1e-12));
    }

    #[test]
    fn resize_keeps_total_time_and_hysteresis() {
        let cfg = TebConfig::default();
        let mut b = Band::from_path(Pose::new(0.0, 0.0, 0.0), Pose::new(1.0, 0.0, 0.0), &[], &cfg);
        b.dts_s.iter_mut().for_each(|t| *t = 1.0);
        let before = b.total_time_s();
        assert!(b.resize(&cfg));
        assert!((b.total_time_s() - before).abs() < 1e-9);
        assert!(b.dts_s.iter().all(|&t| t <= cfg.dt_ref + cfg.dt_hysteresis));
        b.dts_s.iter_mut().for_each(|t| *t = 0.05);
        b.resize(&cfg);
        assert!(b.len() >= cfg.min_samples);
        assert_eq!(b.poses.last().unwrap().pos, Point::new(1.0, 0.0));
    }

    #[test]
    fn mid_pose_lies_on_the_arc_through_both_poses() {
        // quarter circle of radius 1 about (0, 1): from (0, 0) heading 0 to (1, 1) heading π/2
        let q = std::f64::consts::FRAC_PI_2;
        let m = mid_pose(Pose::new(0.0, 0.0, 0.0), Pose::new(1.0, 1.0, q));
        let h = std::f64::consts::FRAC_PI_4;
        assert!((m.pos.x - h.sin()).abs() < 1e-12 && (m.pos.y - (1.0 - h.cos())).abs() < 1e-12, "{m:?}");
        assert!((m.theta_rad - h).abs() < 1e-12);
        // a right turn, driven backwards: the same circle traversed the other way
        let m = mid_pose(Pose::new(1.0, 1.0, q), Pose::new(0.0, 0.0, 0.0));
        assert!((m.pos.x - h.sin()).abs() < 1e-12 && (m.pos.y - (1.0 - h.cos())).abs() < 1e-12, "{m:?}");
        // straight: the chord's midpoint
        let m = mid_pose(Pose::new(0.0, 0.0, 0.3), Pose::new(2.0, 0.0, 0.3));
        assert_eq!(m.pos, Point::new(1.0, 0.0));
    }

    #[test]
    fn degenerate_start_equals_goal() {
        let cfg = TebConfig::default();
        let p = Pose::new(1.0, 1.0, 0.0);
        let b = Band::from_path(p, Pose::new(1.0, 1.0, 1.0), &[Point::new(1.0, 1.0)], &cfg);
        assert_eq!(b.len(), cfg.min_samples);
        assert!(b.dts_s.iter().all(|t| t.is_finite() && *t >= MIN_DT_S));
    }
}
