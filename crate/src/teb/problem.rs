//! The band as a least-squares problem for [`crate::optim`]: variable layout, term assembly with
//! weights (Eq. 9: f(B) = Σ γ_k f_k(B)), and per-term cost accounting.
//!
//! Variables are ordered along the band, `[ΔT₀, x₁, y₁, θ₁, ΔT₁, x₂, …, θ_{n−2}, ΔT_{n−2}]` (start
//! and goal poses are fixed), so every term touches a window of at most 11 consecutive variables
//! and JᵀJ has half bandwidth 10.

use super::band::{Band, MIN_DT_S};
use super::config::TebConfig;
use super::obstacles::MovingDisc;
use super::terms::{self, BoundPenalty, PoseVec};
use crate::distance::ClearanceField;
use crate::geom::Pose;
use crate::optim::{BlockRow, LeastSquaresProblem, ResidualSink};
use crate::robot::Twist;
use serde::{Deserialize, Serialize};

/// Half bandwidth of the TEB normal matrix (an acceleration term spans pose i to pose i + 2).
pub const HALF_BANDWIDTH: usize = 10;

/// The penalty terms of the objective, used to tag residuals and report costs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(usize)]
pub enum Term {
    /// Clearance below `min_obstacle_dist`.
    Obstacle,
    /// Clearance below `inflation_dist`.
    Inflation,
    /// Distance to via-points.
    ViaPoint,
    /// Distance to the global path beyond `max_path_dist`.
    PathDistance,
    /// Linear velocity bounds.
    VelocityX,
    /// Angular velocity bound.
    VelocityTheta,
    /// Linear acceleration bound (with start and goal).
    AccelerationX,
    /// Angular acceleration bound (with start and goal).
    AccelerationTheta,
    /// Wheel rim-speed bound on V_L and V_R (Eq. 6).
    WheelSpeed,
    /// Non-holonomic kinematics.
    KinematicsNh,
    /// Forward-drive preference.
    KinematicsForwardDrive,
    /// Σ ΔT².
    TimeOptimal,
    /// Predicted clearance to a moving obstacle below `min_obstacle_dist`.
    DynamicObstacle,
    /// Predicted clearance to a moving obstacle below `dynamic_obstacle_inflation_dist`.
    DynamicObstacleInflation,
}

/// Number of [`Term`]s.
pub const TERM_COUNT: usize = 14;
// the solver keeps every term's cost apart
const _: () = assert!(TERM_COUNT <= crate::optim::GROUPS);

/// Weighted cost `γ_k Σ e²` of each term at one band, and their sum.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TermCosts {
    /// [`Term::Obstacle`].
    pub obstacle: f64,
    /// [`Term::Inflation`].
    pub inflation: f64,
    /// [`Term::ViaPoint`].
    pub via_point: f64,
    /// [`Term::PathDistance`].
    pub path_distance: f64,
    /// [`Term::VelocityX`].
    pub velocity_x: f64,
    /// [`Term::VelocityTheta`].
    pub velocity_theta: f64,
    /// [`Term::AccelerationX`].
    pub acceleration_x: f64,
    /// [`Term::AccelerationTheta`].
    pub acceleration_theta: f64,
    /// [`Term::WheelSpeed`].
    pub wheel_speed: f64,
    /// [`Term::KinematicsNh`].
    pub kinematics_nh: f64,
    /// [`Term::KinematicsForwardDrive`].
    pub kinematics_forward_drive: f64,
    /// [`Term::TimeOptimal`].
    pub time_optimal: f64,
    /// [`Term::DynamicObstacle`].
    pub dynamic_obstacle: f64,
    /// [`Term::DynamicObstacleInflation`].
    pub dynamic_obstacle_inflation: f64,
    /// Sum of all terms: the objective f(B).
    pub total: f64,
}

impl TermCosts {
    fn from_array(a: &[f64; TERM_COUNT]) -> Self {
        TermCosts {
            obstacle: a[0],
            inflation: a[1],
            via_point: a[2],
            path_distance: a[3],
            velocity_x: a[4],
            velocity_theta: a[5],
            acceleration_x: a[6],
            acceleration_theta: a[7],
            wheel_speed: a[8],
            kinematics_nh: a[9],
            kinematics_forward_drive: a[10],
            time_optimal: a[11],
            dynamic_obstacle: a[12],
            dynamic_obstacle_inflation: a[13],
            total: a.iter().sum(),
        }
    }
}

impl TermCosts {
    /// The costs from per-group sums of squares indexed by [`Term`] (as
    /// [`crate::optim::LmWorkspace::group_costs`] keeps them), equal to [`TebProblem::term_costs`]
    /// at the same point when the sums were taken in the same order.
    pub(crate) fn from_groups(groups: &[f64]) -> Self {
        let mut a = [0.0; TERM_COUNT];
        for (t, g) in a.iter_mut().zip(groups) {
            *t = *g;
        }
        TermCosts::from_array(&a)
    }
}

struct CostSink([f64; TERM_COUNT]);

impl ResidualSink for CostSink {
    fn push(&mut self, group: usize, r: f64, _jac: &[(usize, f64)]) {
        if let Some(c) = self.0.get_mut(group) {
            *c += r * r;
        }
    }
}

/// One outer iteration's problem: the band's fixed ends, the scene, the associations.
pub struct TebProblem<'a> {
    /// Configuration.
    pub cfg: &'a TebConfig,
    /// Obstacles.
    pub field: &'a dyn ClearanceField,
    /// Fixed start pose.
    pub start: Pose,
    /// Fixed goal pose.
    pub goal: Pose,
    /// Start twist (fixed).
    pub start_twist: Twist,
    /// Goal twist; None leaves the goal velocity free.
    pub goal_twist: Option<Twist>,
    /// Number of poses n ≥ 2.
    pub n: usize,
    /// Obstacle weight of this outer iteration.
    pub weight_obstacle: f64,
    /// Global path as `[x, y]`.
    pub path: &'a [[f64; 2]],
    /// For each pose, the window `[lo, hi)` of path points searched for the nearest point.
    pub path_window: &'a [(usize, usize)],
    /// Via-points attached to poses: `(pose index, [x, y])`.
    pub via_points: &'a [(usize, [f64; 2])],
    /// Moving obstacles predicted over the band's time stamps (empty: none, or
    /// `include_dynamic_obstacles` off).
    pub moving: &'a [MovingDisc],
    /// Weight of the moving-obstacle distance in this outer iteration.
    pub weight_dynamic_obstacle: f64,
}

/// Index of pose `i`'s x in the variable vector (None for the fixed start and goal).
#[inline]
pub fn pose_var(n: usize, i: usize) -> Option<usize> {
    if i >= 1 && i + 1 < n { Some(4 * (i - 1) + 1) } else { None }
}

/// Index of ΔT_k in the variable vector.
#[inline]
pub fn dt_var(k: usize) -> usize {
    4 * k
}

/// Number of variables of an `n`-pose band.
pub fn num_vars(n: usize) -> usize {
    if n < 2 { 0 } else { 4 * n - 7 }
}

/// Writes the band's free poses and time steps into `x`.
pub fn pack(band: &Band, x: &mut Vec<f64>) {
    let n = band.len();
    x.clear();
    x.resize(num_vars(n), 0.0);
    for k in 0..n.saturating_sub(1) {
        x[dt_var(k)] = band.dts_s[k];
        if let Some(v) = pose_var(n, k + 1) {
            let p = band.poses[k + 1];
            x[v] = p.pos.x;
            x[v + 1] = p.pos.y;
            x[v + 2] = p.theta_rad;
        }
    }
}

/// Reads `x` back into the band's free poses and time steps.
pub fn unpack(x: &[f64], band: &mut Band) {
    let n = band.len();
    for k in 0..n.saturating_sub(1) {
        band.dts_s[k] = x[dt_var(k)];
        if let Some(v) = pose_var(n, k + 1) {
            band.poses[k + 1] = Pose::new(x[v], x[v + 1], terms::wrap(x[v + 2]));
        }
    }
}

/// Pushes `√γ · e` with Jacobian `√γ · ∂e/∂local` mapped through `idx` (None = fixed input).
#[inline]
fn emit<S: ResidualSink, const N: usize>(
    sink: &mut S,
    term: Term,
    sw: f64,
    r: &terms::Residual<N>,
    idx: &[Option<usize>; N],
) {
    if r.is_zero() {
        return;
    }
    if idx.iter().all(|i| i.is_some()) {
        // interior terms (all inputs free) take the unrolled paths, zero partials included;
        // most take consecutive variables (a pose, a segment, two segments)
        let vars = idx.map(|i| i.unwrap_or(0));
        let jac = r.grad.map(|g| sw * g);
        if vars.iter().enumerate().all(|(k, &v)| v == vars[0] + k) {
            sink.push_block(term as usize, sw * r.value, vars[0], &jac);
        } else {
            sink.push_fixed(term as usize, sw * r.value, &vars, &jac);
        }
        return;
    }
    let mut jac = [(0usize, 0.0f64); 11];
    let mut m = 0;
    for (g, i) in r.grad.iter().zip(idx) {
        if let Some(i) = *i {
            if *g != 0.0 {
                jac[m] = (i, sw * g);
                m += 1;
            }
        }
    }
    sink.push(term as usize, sw * r.value, &jac[..m]);
}

impl<const N: usize> terms::Residual<N> {
    /// True when the value and every partial are zero (±0): the residual adds nothing. One
    /// test of the bits instead of a branch per partial (NaN is not zero either way).
    #[inline]
    fn is_zero(&self) -> bool {
        let bits = self.grad.iter().fold(self.value.to_bits(), |a, g| a | g.to_bits());
        bits << 1 == 0
    }
}

/// The residuals of one place on the band that share its consecutive variables, collected so
/// that the sink assembles them in one pass ([`ResidualSink::push_blocks`]); pushed in the order
/// they were added, the sums equal those of [`emit`]'s one by one.
/// `M` is the most rows it takes (a segment's velocity, turn rate, two wheel speeds and two
/// kinematics residuals: 6).
struct Batch<const N: usize, const M: usize> {
    rows: [BlockRow<N>; M],
    len: usize,
}

impl<const N: usize, const M: usize> Batch<N, M> {
    fn new() -> Self {
        Batch { rows: [BlockRow { group: 0, r: 0.0, jac: [0.0; N] }; M], len: 0 }
    }

    /// Adds `√γ · e` with Jacobian `√γ · ∂e/∂local`, skipping an all-zero residual as [`emit`]
    /// does.
    #[inline]
    fn add(&mut self, term: Term, sw: f64, r: &terms::Residual<N>) {
        if r.is_zero() {
            return;
        }
        if let Some(row) = self.rows.get_mut(self.len) {
            *row = BlockRow { group: term as usize, r: sw * r.value, jac: r.grad.map(|g| sw * g) };
            self.len += 1;
        }
    }

    #[inline]
    fn push<S: ResidualSink>(&self, sink: &mut S, first: usize) {
        sink.push_blocks(first, &self.rows[..self.len]);
    }
}

/// A term of `[x₁, y₁, θ₁, x₂, y₂, θ₂]` as one of the segment's `[x₁, y₁, θ₁, ΔT, x₂, y₂, θ₂]`.
#[inline]
fn with_dt_gap(r: &terms::Residual<6>) -> terms::Residual<7> {
    let g = &r.grad;
    terms::Residual { value: r.value, grad: [g[0], g[1], g[2], 0.0, g[3], g[4], g[5]] }
}

fn pose_idx(v: Option<usize>) -> [Option<usize>; 3] {
    match v {
        Some(v) => [Some(v), Some(v + 1), Some(v + 2)],
        None => [None; 3],
    }
}

impl TebProblem<'_> {
    #[inline]
    fn pose(&self, x: &[f64], i: usize) -> PoseVec {
        match pose_var(self.n, i) {
            Some(v) => [x[v], x[v + 1], x[v + 2]],
            None => {
                let p = if i == 0 { self.start } else { self.goal };
                [p.pos.x, p.pos.y, p.theta_rad]
            }
        }
    }

    fn penalty(&self) -> BoundPenalty {
        BoundPenalty {
            epsilon: self.cfg.penalty_epsilon,
            scale: self.cfg.penalty_scale,
            exponent: self.cfg.penalty_exponent,
        }
    }

    /// Weighted cost of every term at `x`.
    pub fn term_costs(&self, x: &[f64]) -> TermCosts {
        let mut s = CostSink([0.0; TERM_COUNT]);
        self.evaluate(x, &mut s);
        TermCosts::from_array(&s.0)
    }
}

impl LeastSquaresProblem for TebProblem<'_> {
    fn num_params(&self) -> usize {
        num_vars(self.n)
    }

    fn half_bandwidth(&self) -> usize {
        HALF_BANDWIDTH
    }

    fn evaluate<S: ResidualSink>(&self, x: &[f64], sink: &mut S) {
        let cfg = self.cfg;
        let n = self.n;
        if n < 2 || x.len() < num_vars(n) {
            return;
        }
        let pen = self.penalty();
        let lim = terms::Limits {
            max_vel_x: cfg.max_vel_x,
            max_vel_x_backwards: cfg.max_vel_x_backwards,
            max_vel_theta: cfg.max_vel_theta,
            acc_lim_x: cfg.acc_lim_x,
            acc_lim_theta: cfg.acc_lim_theta,
        };
        let sq = |w: f64| w.max(0.0).sqrt();
        let (w_ob, w_inf) = (sq(self.weight_obstacle), sq(cfg.weight_inflation));
        let (w_v, w_w) = (sq(cfg.weight_max_vel_x), sq(cfg.weight_max_vel_theta));
        let (w_a, w_aw) = (sq(cfg.weight_acc_lim_x), sq(cfg.weight_acc_lim_theta));
        let (w_nh, w_fd) = (sq(cfg.weight_kinematics_nh), sq(cfg.weight_kinematics_forward_drive));
        let w_t = sq(cfg.weight_optimaltime);
        let w_path = sq(cfg.weight_path_dist);
        let w_via = sq(cfg.weight_viapoint);
        let w_wheel = sq(cfg.weight_wheel_speed);
        let (w_dyn, w_dyn_inf) = (sq(self.weight_dynamic_obstacle), sq(cfg.weight_dynamic_obstacle_inflation));
        let moving = if cfg.include_dynamic_obstacles { self.moving } else { &[] };
        // time at which pose i is reached: Σ_{k<i} ΔT_k, accumulated along the loop below
        let mut t_pose = 0.0;

        // per-pose terms on the free poses
        for i in 1..n - 1 {
            let p = self.pose(x, i);
            let idx = pose_idx(pose_var(n, i));
            t_pose += x[dt_var(i - 1)];
            if w_dyn > 0.0 || w_dyn_inf > 0.0 {
                // the time input maps onto the step into this pose only: the earlier steps shift
                // the time just as much, but coupling them would break the band structure (the
                // value stays exact, so LM's accepted steps still lower the true cost)
                let didx = [idx[0], idx[1], idx[2], Some(dt_var(i - 1))];
                for m in moving {
                    let [d, di] = terms::dynamic_obstacle(
                        &cfg.footprint_model,
                        p,
                        t_pose,
                        [m.center.x, m.center.y],
                        [m.velocity.x, m.velocity.y],
                        m.radius_m,
                        cfg.min_obstacle_dist,
                        cfg.dynamic_obstacle_inflation_dist,
                        &pen,
                    );
                    emit(sink, Term::DynamicObstacle, w_dyn, &d, &didx);
                    emit(sink, Term::DynamicObstacleInflation, w_dyn_inf, &di, &didx);
                }
            }
            if w_ob > 0.0 || w_inf > 0.0 {
                let [ob, inf] = terms::obstacle(
                    self.field,
                    &cfg.footprint_model,
                    p,
                    cfg.min_obstacle_dist,
                    cfg.inflation_dist,
                    &pen,
                );
                // a free pose's three variables are consecutive: one batch
                let mut batch = Batch::<3, 2>::new();
                batch.add(Term::Obstacle, w_ob, &ob);
                batch.add(Term::Inflation, w_inf, &inf);
                batch.push(sink, pose_var(n, i).unwrap_or(0));
            }
            if w_path > 0.0 && !self.path.is_empty() {
                let (lo, hi) = self.path_window.get(i).copied().unwrap_or((0, self.path.len()));
                let win = &self.path[lo.min(self.path.len())..hi.min(self.path.len())];
                // any vertex closer than the point where the penalty starts bounds the polyline
                // distance from above, so the (zero) residual need not be computed
                let start = cfg.max_path_dist - pen.epsilon;
                let near = win.iter().any(|q| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) < start * start);
                if !near {
                    let r = terms::path_distance([p[0], p[1]], win, cfg.max_path_dist, &pen);
                    emit(sink, Term::PathDistance, w_path, &r, &[idx[0], idx[1]]);
                }
            }
            if sink.saturated() {
                return;
            }
        }
        if w_via > 0.0 {
            for &(i, via) in self.via_points {
                if i >= 1 && i + 1 < n {
                    let p = self.pose(x, i);
                    let idx = pose_idx(pose_var(n, i));
                    for r in terms::via_point([p[0], p[1]], via) {
                        emit(sink, Term::ViaPoint, w_via, &r, &[idx[0], idx[1]]);
                    }
                }
            }
        }

        // per-segment terms; each pose's sine and cosine and each segment's rates are computed
        // once and shared by the velocity, kinematics and the acceleration terms on either side
        let trig = |k: usize| self.pose(x, k)[2].sin_cos();
        let mut sc1 = trig(0);
        let mut rates = terms::segment_rates_trig(self.pose(x, 0), sc1, x[dt_var(0)], self.pose(x, 1));
        for k in 0..n - 1 {
            let (p1, p2) = (self.pose(x, k), self.pose(x, k + 1));
            let sc2 = trig(k + 1);
            let dt = x[dt_var(k)];
            let (i1, i2) = (pose_idx(pose_var(n, k)), pose_idx(pose_var(n, k + 1)));
            let seg = [i1[0], i1[1], i1[2], Some(dt_var(k)), i2[0], i2[1], i2[2]];
            // a segment between two free poses spans 7 consecutive variables from pose k's x:
            // its residuals go to the sink as one batch, in the order emit would push them
            let interior = seg.iter().all(|v| v.is_some());
            let mut batch = Batch::<7, 6>::new();
            let mut put = |sink: &mut S, term: Term, sw: f64, r: &terms::Residual<7>| {
                if interior { batch.add(term, sw, r) } else { emit(sink, term, sw, r, &seg) }
            };
            let [ev, ew] = terms::velocity_of(&rates, &lim, &pen);
            put(sink, Term::VelocityX, w_v, &ev);
            put(sink, Term::VelocityTheta, w_w, &ew);
            if w_wheel > 0.0 {
                let [el, er] = terms::wheel_speeds_of(&rates, cfg.track_width, cfg.max_wheel_speed, &pen);
                put(sink, Term::WheelSpeed, w_wheel, &el);
                put(sink, Term::WheelSpeed, w_wheel, &er);
            }
            // the kinematics leave ΔT out: with a zero partial for it they span the segment's
            // consecutive variables like the other segment terms (zeros add nothing)
            let [nh, fd] = terms::kinematics_trig(p1, sc1, p2, sc2);
            put(sink, Term::KinematicsNh, w_nh, &with_dt_gap(&nh));
            put(sink, Term::KinematicsForwardDrive, w_fd, &with_dt_gap(&fd));
            if interior {
                batch.push(sink, seg[0].unwrap_or(0));
            }
            emit(sink, Term::TimeOptimal, w_t, &terms::time_optimal(dt), &[Some(dt_var(k))]);

            if k == 0 {
                let st = [self.start_twist.v_mps, self.start_twist.omega_radps];
                let [a, aw] = terms::acceleration_start_of(st, &rates, dt, &lim, &pen);
                emit(sink, Term::AccelerationX, w_a, &a, &seg);
                emit(sink, Term::AccelerationTheta, w_aw, &aw, &seg);
            }
            if k + 2 == n {
                if let Some(g) = self.goal_twist {
                    let [a, aw] = terms::acceleration_goal_of(&rates, dt, [g.v_mps, g.omega_radps], &lim, &pen);
                    emit(sink, Term::AccelerationX, w_a, &a, &seg);
                    emit(sink, Term::AccelerationTheta, w_aw, &aw, &seg);
                }
            } else {
                let dt2 = x[dt_var(k + 1)];
                let next = terms::segment_rates_trig(p2, sc2, dt2, self.pose(x, k + 2));
                let i3 = pose_idx(pose_var(n, k + 2));
                let idx = [
                    i1[0],
                    i1[1],
                    i1[2],
                    Some(dt_var(k)),
                    i2[0],
                    i2[1],
                    i2[2],
                    Some(dt_var(k + 1)),
                    i3[0],
                    i3[1],
                    i3[2],
                ];
                let [a, aw] = terms::acceleration_of(&rates, dt, &next, dt2, &lim, &pen);
                if idx.iter().all(|v| v.is_some()) {
                    let mut batch = Batch::<11, 2>::new();
                    batch.add(Term::AccelerationX, w_a, &a);
                    batch.add(Term::AccelerationTheta, w_aw, &aw);
                    batch.push(sink, idx[0].unwrap_or(0));
                } else {
                    emit(sink, Term::AccelerationX, w_a, &a, &idx);
                    emit(sink, Term::AccelerationTheta, w_aw, &aw, &idx);
                }
                rates = next;
            }
            sc1 = sc2;
            if sink.saturated() {
                return;
            }
        }
    }

    fn retract(&self, x: &mut [f64]) {
        let n = self.n;
        for k in 0..n.saturating_sub(1) {
            let t = &mut x[dt_var(k)];
            *t = if t.is_finite() { t.max(MIN_DT_S) } else { MIN_DT_S };
            if let Some(v) = pose_var(n, k + 1) {
                x[v + 2] = terms::wrap(x[v + 2]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::NormalEquations;
    use crate::teb::bench;

    /// The `dense100` scene's initial band with every free pose and step shaken by a fixed
    /// pattern, so that bounds are active, inactive and near activation along it.
    fn shaken_problem_input() -> (bench::Scenario, Band) {
        let s = bench::scenarios().pop().unwrap_or_else(|| bench::dense_with_poses(100));
        let mut band = Band::from_path(s.start, s.goal, &s.path, &s.config);
        let n = band.len();
        for k in 1..n - 1 {
            let w = (k as f64 * 1.7).sin();
            band.poses[k] = Pose::new(
                band.poses[k].pos.x + 0.03 * w,
                band.poses[k].pos.y - 0.02 * (k as f64 * 0.9).cos(),
                band.poses[k].theta_rad + 0.2 * w,
            );
            band.dts_s[k] *= 1.0 + 0.4 * (k as f64 * 2.3).sin();
        }
        (s, band)
    }

    fn problem(s: &bench::Scenario, n: usize) -> TebProblem<'_> {
        TebProblem {
            cfg: &s.config,
            field: &s.field,
            start: s.start,
            goal: s.goal,
            start_twist: Twist::default(),
            goal_twist: Some(Twist::default()),
            n,
            weight_obstacle: s.config.weight_obstacle,
            path: &[],
            path_window: &[],
            via_points: &[],
            moving: &[],
            weight_dynamic_obstacle: 0.0,
        }
    }

    fn normal_equations(p: &TebProblem<'_>, x: &[f64]) -> NormalEquations {
        let mut ne = NormalEquations::default();
        ne.reset(p.num_params(), p.half_bandwidth());
        p.evaluate(x, &mut ne);
        ne
    }

    #[test]
    fn solver_group_costs_equal_the_term_costs_bit_for_bit() {
        // the loop's convergence test reads the term costs from LM's last evaluation instead of
        // evaluating the problem again: both must sum the same squares in the same order
        let (s, band) = shaken_problem_input();
        let p = problem(&s, band.len());
        let mut x = Vec::new();
        pack(&band, &mut x);
        let ne = normal_equations(&p, &x);
        let want = p.term_costs(&x);
        assert_eq!(TermCosts::from_groups(&ne.group_costs), want);
        assert!(want.obstacle > 0.0 && want.velocity_x > 0.0 && want.kinematics_nh > 0.0, "{want:?}");
    }

    #[test]
    fn assembled_gradient_matches_finite_differences_of_the_cost() {
        // Σ r² has gradient 2·Jᵀr: an independent check of every term's Jacobian as the solver
        // assembles it (index mapping, weights, the shared per-segment rates)
        let (s, band) = shaken_problem_input();
        let p = problem(&s, band.len());
        let mut x = Vec::new();
        pack(&band, &mut x);
        let ne = normal_equations(&p, &x);
        let cost = |x: &[f64]| normal_equations(&p, x).cost;
        let mut checked = 0;
        for k in 0..x.len() {
            let h = 1e-6 * x[k].abs().max(1.0);
            let (mut a, mut b) = (x.clone(), x.clone());
            a[k] += h;
            b[k] -= h;
            let (fwd, bwd) = ((cost(&a) - ne.cost) / h, (ne.cost - cost(&b)) / h);
            let central = 0.5 * (fwd + bwd);
            // skip coordinates where a penalty switches on within the step (a kink)
            if (fwd - bwd).abs() > 1e-3 * (1.0 + central.abs()) {
                continue;
            }
            checked += 1;
            let analytic = 2.0 * ne.g[k];
            assert!(
                (analytic - central).abs() <= 1e-4 * (1.0 + central.abs()),
                "variable {k}: 2Jᵀr = {analytic}, finite difference {central}"
            );
        }
        assert!(checked > x.len() / 2, "only {checked} of {} variables were smooth", x.len());
    }
}
