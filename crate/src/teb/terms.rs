//! The penalty terms f_k of the TEB objective (Eq. 9–10), each a small pure function returning its
//! residual(s) and the analytic gradient with respect to its local inputs.
//!
//! The objective is `Σ γ_k Σ e²`; every function here returns `e` (not `e²`) so the
//! Levenberg–Marquardt solver sees a least-squares problem. Local input orders follow the band's
//! layout: one segment is `[x₁, y₁, θ₁, ΔT, x₂, y₂, θ₂]`, two segments are
//! `[x₁, y₁, θ₁, ΔT₁, x₂, y₂, θ₂, ΔT₂, x₃, y₃, θ₃]`.
//!
//! Velocities and accelerations follow Rösmann et al. (2012, 2013) and teb_local_planner:
//! `v = sign · |Δp| / ΔT`, `ω = Δθ / ΔT`, `a = 2 (v₂ − v₁) / (ΔT₁ + ΔT₂)`, with the sign of the
//! motion smoothed by `tanh(Δp·h₁ / σ)` (teb_local_planner uses `x/(1+|x|)` on `100·Δp·h₁`;
//! `tanh` is as smooth and is within 10⁻¹⁰ of ±1 once the step exceeds 2.5 mm, so a velocity bound
//! is not silently loosened by the sign factor).

use crate::distance::ClearanceField;
use crate::geom::{Pose, normalize_angle};
use crate::robot::Footprint;

/// Distance over which the smoothed motion sign goes from −1 to +1.
///
/// # Units
/// Metres.
pub const SIGN_SMOOTHING_M: f64 = 1e-4;

/// A pose as `[x, y, θ]`.
///
/// # Units
/// Metres, metres, radians.
pub type PoseVec = [f64; 3];

/// A residual and its gradient with respect to the term's `N` local inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residual<const N: usize> {
    /// Residual value `e` (the cost is `γ e²`).
    pub value: f64,
    /// `∂e/∂input`.
    pub grad: [f64; N],
}

impl<const N: usize> Residual<N> {
    const ZERO: Self = Residual { value: 0.0, grad: [0.0; N] };

    fn scaled(value: f64, d: f64, g: &[f64; N]) -> Self {
        let mut grad = [0.0; N];
        for (o, v) in grad.iter_mut().zip(g) {
            *o = d * v;
        }
        Residual { value, grad }
    }
}

/// The bound penalty e_Γ(x, x_r, ε, S, n) of the paper: zero while `x` stays `ε` inside the bound
/// `x_r`, `((excess)/S)^n` beyond. The functions return its square root (the residual), so that
/// with the default `n = 2`, `S = 1` they give teb_local_planner's one-sided linear residual
/// (`penaltyBoundFromBelow` and friends) whose square is the cost.
///
/// # Units
/// `epsilon` in the unit of the bounded quantity; `scale` likewise; `exponent` dimensionless.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundPenalty {
    /// ε: margin inside the bound where the penalty starts.
    pub epsilon: f64,
    /// S: scale of the excess.
    pub scale: f64,
    /// n: exponent of the scaled excess in the cost (≥ 2).
    pub exponent: f64,
}

impl Default for BoundPenalty {
    fn default() -> Self {
        BoundPenalty { epsilon: 0.1, scale: 1.0, exponent: 2.0 }
    }
}

impl BoundPenalty {
    /// Same shape with another ε.
    pub fn with_epsilon(self, epsilon: f64) -> Self {
        BoundPenalty { epsilon, ..self }
    }

    /// `(e, de/dexcess)` for a non-negative excess.
    #[inline]
    fn shape(&self, excess: f64) -> (f64, f64) {
        if excess <= 0.0 {
            return (0.0, 0.0);
        }
        let u = excess / self.scale;
        let half = 0.5 * self.exponent;
        if half == 1.0 { (u, 1.0 / self.scale) } else { (u.powf(half), half * u.powf(half - 1.0) / self.scale) }
    }

    /// Residual for an upper bound: positive when `x > upper − ε`; returns `(e, de/dx)`.
    #[inline]
    pub fn above(&self, x: f64, upper: f64) -> (f64, f64) {
        self.shape(x - (upper - self.epsilon))
    }

    /// Residual for a lower bound: positive when `x < lower + ε`; returns `(e, de/dx)`.
    #[inline]
    pub fn below(&self, x: f64, lower: f64) -> (f64, f64) {
        let (e, d) = self.shape((lower + self.epsilon) - x);
        (e, -d)
    }

    /// Residual for the interval `[lo, hi]`; returns `(e, de/dx)`.
    #[inline]
    pub fn interval(&self, x: f64, lo: f64, hi: f64) -> (f64, f64) {
        let (e, d) = self.above(x, hi);
        if e > 0.0 { (e, d) } else { self.below(x, lo) }
    }
}

/// The velocity and acceleration limits the bound terms enforce (teb_local_planner's names).
///
/// # Units
/// m/s, rad/s, m/s², rad/s².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest forward speed, m/s.
    pub max_vel_x: f64,
    /// Largest backward speed (magnitude), m/s.
    pub max_vel_x_backwards: f64,
    /// Largest turn rate, rad/s.
    pub max_vel_theta: f64,
    /// Largest linear acceleration, m/s².
    pub acc_lim_x: f64,
    /// Largest angular acceleration, rad/s².
    pub acc_lim_theta: f64,
}

/// `normalize_angle` without the division when the angle is already in range (the common case).
#[inline]
pub(crate) fn wrap(a: f64) -> f64 {
    if a > -std::f64::consts::PI && a <= std::f64::consts::PI { a } else { normalize_angle(a) }
}

/// The linear and angular velocity of one segment with their gradients: computed once per
/// segment and shared by the velocity term and the (up to three) acceleration terms that use it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentRates {
    /// [`segment_velocity`].
    pub v: Residual<7>,
    /// [`segment_omega`].
    pub w: Residual<7>,
}

/// [`SegmentRates`] of the segment `[x₁, y₁, θ₁, ΔT, x₂, y₂, θ₂]`.
pub fn segment_rates(p1: PoseVec, dt: f64, p2: PoseVec) -> SegmentRates {
    segment_rates_trig(p1, p1[2].sin_cos(), dt, p2)
}

/// [`segment_rates`] with `(sin θ₁, cos θ₁)` given: the band computes each pose's sine and
/// cosine once per evaluation and shares them between this and [`kinematics_trig`].
///
/// # Units
/// m/s and rad/s.
pub fn segment_rates_trig(p1: PoseVec, sc1: (f64, f64), dt: f64, p2: PoseVec) -> SegmentRates {
    // one division for both rates (a division costs several multiplications)
    let inv_dt = 1.0 / dt;
    SegmentRates { v: segment_velocity_trig(p1, sc1, inv_dt, p2), w: segment_omega_inv(p1, inv_dt, p2) }
}

/// Signed velocity of one segment `[x₁, y₁, θ₁, ΔT, x₂, y₂, θ₂]` with its gradient.
///
/// # Units
/// m/s.
pub fn segment_velocity(p1: PoseVec, dt: f64, p2: PoseVec) -> Residual<7> {
    segment_velocity_trig(p1, p1[2].sin_cos(), 1.0 / dt, p2)
}

/// [`segment_velocity`] with `(sin θ₁, cos θ₁)` and `1 / ΔT` given.
fn segment_velocity_trig(p1: PoseVec, (s1, c1): (f64, f64), inv_dt: f64, p2: PoseVec) -> Residual<7> {
    let (dx, dy) = (p2[0] - p1[0], p2[1] - p1[1]);
    let dist = (dx * dx + dy * dy).sqrt();
    let u = (dx * c1 + dy * s1) / SIGN_SMOOTHING_M;
    let sg = smooth_sign(u);
    // d sign / d(dx c1 + dy s1); exactly zero once tanh has saturated (almost every segment)
    let dsg = if sg * sg == 1.0 { 0.0 } else { (1.0 - sg * sg) / SIGN_SMOOTHING_M };
    let k = dist * inv_dt;
    let v = sg * k;
    let (ux, uy) = if dist > 1e-12 {
        let inv = 1.0 / dist;
        (dx * inv, dy * inv)
    } else {
        (0.0, 0.0)
    };
    let gx = dsg * c1 * k + sg * ux * inv_dt;
    let gy = dsg * s1 * k + sg * uy * inv_dt;
    let gth = dsg * (-dx * s1 + dy * c1) * k;
    Residual { value: v, grad: [-gx, -gy, gth, -v * inv_dt, gx, gy, 0.0] }
}

/// `tanh(u)`, without the call where it is ±1 in floating point (|u| ≥ 22: 1 − tanh u < 10⁻¹⁹,
/// below half a unit in the last place of 1), which is almost every segment.
#[inline]
fn smooth_sign(u: f64) -> f64 {
    if u >= SATURATED_TANH {
        1.0
    } else if u <= -SATURATED_TANH {
        -1.0
    } else {
        u.tanh()
    }
}

/// From here on `tanh` rounds to ±1 in `f64` (1 − tanh 22 ≈ 1.6·10⁻¹⁹ < 2⁻⁵³).
const SATURATED_TANH: f64 = 22.0;

/// Angular velocity of one segment, `normalize(θ₂ − θ₁) / ΔT`, as a 7-input residual.
///
/// # Units
/// rad/s.
pub fn segment_omega(p1: PoseVec, dt: f64, p2: PoseVec) -> Residual<7> {
    segment_omega_inv(p1, 1.0 / dt, p2)
}

/// [`segment_omega`] with `1 / ΔT` given.
fn segment_omega_inv(p1: PoseVec, inv_dt: f64, p2: PoseVec) -> Residual<7> {
    let w = wrap(p2[2] - p1[2]) * inv_dt;
    Residual { value: w, grad: [0.0, 0.0, -inv_dt, -w * inv_dt, 0.0, 0.0, inv_dt] }
}

/// Velocity bounds on one segment (teb's EdgeVelocity): `[e_v, e_ω]` with
/// `v ∈ [−max_vel_x_backwards, max_vel_x]`, `|ω| ≤ max_vel_theta`.
pub fn velocity(p1: PoseVec, dt: f64, p2: PoseVec, lim: &Limits, pen: &BoundPenalty) -> [Residual<7>; 2] {
    velocity_of(&segment_rates(p1, dt, p2), lim, pen)
}

/// [`velocity`] from precomputed segment rates.
pub fn velocity_of(s: &SegmentRates, lim: &Limits, pen: &BoundPenalty) -> [Residual<7>; 2] {
    let (ev, dv) = pen.interval(s.v.value, -lim.max_vel_x_backwards, lim.max_vel_x);
    let (ew, dw) = pen.interval(s.w.value, -lim.max_vel_theta, lim.max_vel_theta);
    [Residual::scaled(ev, dv, &s.v.grad), Residual::scaled(ew, dw, &s.w.grad)]
}

/// Wheel rim-speed bounds on one segment (Eq. 6 of the paper; teb_local_planner has no such
/// edge): `[e_L, e_R]` with `V_L = v − ω·D/2`, `V_R = v + ω·D/2` each bounded to
/// `|V| ≤ max_wheel`, from the segment's rates `v`, `ω` and the track width `D`.
///
/// # Units
/// `track_width_m` in metres, `max_wheel_mps` in m/s; residuals in m/s.
pub fn wheel_speeds(
    p1: PoseVec,
    dt: f64,
    p2: PoseVec,
    track_width_m: f64,
    max_wheel_mps: f64,
    pen: &BoundPenalty,
) -> [Residual<7>; 2] {
    wheel_speeds_of(&segment_rates(p1, dt, p2), track_width_m, max_wheel_mps, pen)
}

/// [`wheel_speeds`] from precomputed segment rates.
pub fn wheel_speeds_of(
    s: &SegmentRates,
    track_width_m: f64,
    max_wheel_mps: f64,
    pen: &BoundPenalty,
) -> [Residual<7>; 2] {
    let half = 0.5 * track_width_m;
    let wheel = |side: f64| {
        let value = s.v.value + side * half * s.w.value;
        let (e, d) = pen.interval(value, -max_wheel_mps, max_wheel_mps);
        if e == 0.0 && d == 0.0 {
            return Residual::ZERO;
        }
        let mut g = [0.0; 7];
        for (o, (gv, gw)) in g.iter_mut().zip(s.v.grad.iter().zip(&s.w.grad)) {
            *o = d * (gv + side * half * gw);
        }
        Residual { value: e, grad: g }
    };
    [wheel(-1.0), wheel(1.0)]
}

/// Acceleration bounds over two segments (teb's EdgeAcceleration): `[e_a, e_α]` with
/// `a = 2(v₂ − v₁)/(ΔT₁ + ΔT₂)`, `α = 2(ω₂ − ω₁)/(ΔT₁ + ΔT₂)`, both bounded symmetrically.
/// Inputs `[x₁, y₁, θ₁, ΔT₁, x₂, y₂, θ₂, ΔT₂, x₃, y₃, θ₃]`.
pub fn acceleration(
    p1: PoseVec,
    dt1: f64,
    p2: PoseVec,
    dt2: f64,
    p3: PoseVec,
    lim: &Limits,
    pen: &BoundPenalty,
) -> [Residual<11>; 2] {
    acceleration_of(&segment_rates(p1, dt1, p2), dt1, &segment_rates(p2, dt2, p3), dt2, lim, pen)
}

/// [`acceleration`] from the precomputed rates of its two segments.
pub fn acceleration_of(
    s1: &SegmentRates,
    dt1: f64,
    s2: &SegmentRates,
    dt2: f64,
    lim: &Limits,
    pen: &BoundPenalty,
) -> [Residual<11>; 2] {
    let t = dt1 + dt2;
    let pair = |r1: &Residual<7>, r2: &Residual<7>, lim: f64| {
        let a = 2.0 * (r2.value - r1.value) / t;
        let (e, d) = pen.interval(a, -lim, lim);
        if e == 0.0 && d == 0.0 {
            // inside the bound (most segments): the gradient would be scaled by zero
            return Residual::ZERO;
        }
        let mut g = [0.0; 11];
        for (k, (g1, g2)) in r1.grad.iter().zip(&r2.grad).enumerate() {
            g[k] -= 2.0 * g1 / t;
            g[k + 4] += 2.0 * g2 / t;
        }
        g[3] -= a / t;
        g[7] -= a / t;
        Residual::scaled(e, d, &g)
    };
    [pair(&s1.v, &s2.v, lim.acc_lim_x), pair(&s1.w, &s2.w, lim.acc_lim_theta)]
}

/// Acceleration bounds on the first segment from the fixed start twist `(v₀, ω₀)`:
/// `a = (v₁ − v₀)/ΔT`, `α = (ω₁ − ω₀)/ΔT` (teb's EdgeAccelerationStart).
pub fn acceleration_start(
    v0: f64,
    w0: f64,
    p1: PoseVec,
    dt: f64,
    p2: PoseVec,
    lim: &Limits,
    pen: &BoundPenalty,
) -> [Residual<7>; 2] {
    acceleration_start_of([v0, w0], &segment_rates(p1, dt, p2), dt, lim, pen)
}

/// [`acceleration_start`] from precomputed rates; `start` is `[v₀, ω₀]`.
pub fn acceleration_start_of(
    start: [f64; 2],
    s: &SegmentRates,
    dt: f64,
    lim: &Limits,
    pen: &BoundPenalty,
) -> [Residual<7>; 2] {
    let one = |r: &Residual<7>, r0: f64, lim: f64| {
        let a = (r.value - r0) / dt;
        let (e, d) = pen.interval(a, -lim, lim);
        if e == 0.0 && d == 0.0 {
            return Residual::ZERO;
        }
        let mut g = r.grad.map(|d| d / dt);
        g[3] -= a / dt;
        Residual::scaled(e, d, &g)
    };
    [one(&s.v, start[0], lim.acc_lim_x), one(&s.w, start[1], lim.acc_lim_theta)]
}

/// Acceleration bounds on the last segment into the goal twist `(v_g, ω_g)`:
/// `a = (v_g − v₁)/ΔT`, `α = (ω_g − ω₁)/ΔT` (teb's EdgeAccelerationGoal).
pub fn acceleration_goal(
    p1: PoseVec,
    dt: f64,
    p2: PoseVec,
    vg: f64,
    wg: f64,
    lim: &Limits,
    pen: &BoundPenalty,
) -> [Residual<7>; 2] {
    acceleration_goal_of(&segment_rates(p1, dt, p2), dt, [vg, wg], lim, pen)
}

/// [`acceleration_goal`] from precomputed rates; `goal` is `[v_g, ω_g]`.
pub fn acceleration_goal_of(
    s: &SegmentRates,
    dt: f64,
    goal: [f64; 2],
    lim: &Limits,
    pen: &BoundPenalty,
) -> [Residual<7>; 2] {
    let one = |r: &Residual<7>, rg: f64, lim: f64| {
        let a = (rg - r.value) / dt;
        let (e, d) = pen.interval(a, -lim, lim);
        if e == 0.0 && d == 0.0 {
            return Residual::ZERO;
        }
        let mut g = r.grad.map(|d| -d / dt);
        g[3] -= a / dt;
        Residual::scaled(e, d, &g)
    };
    [one(&s.v, goal[0], lim.acc_lim_x), one(&s.w, goal[1], lim.acc_lim_theta)]
}

/// Differential-drive kinematics on one segment (teb's EdgeKinematicsDiffDrive), inputs
/// `[x₁, y₁, θ₁, x₂, y₂, θ₂]`:
/// - `e_nh = (cos θ₁ + cos θ₂) Δy − (sin θ₁ + sin θ₂) Δx`, zero exactly when the chord points along
///   the mean heading, i.e. both poses lie on one circular arc (Rösmann et al. 2012, Eq. 5);
/// - `e_fd`: the forward-drive preference, `max(0, −Δp·h₁)` (positive when driving backwards).
///
/// # Units
/// Both in metres.
pub fn kinematics(p1: PoseVec, p2: PoseVec) -> [Residual<6>; 2] {
    kinematics_trig(p1, p1[2].sin_cos(), p2, p2[2].sin_cos())
}

/// [`kinematics`] with `(sin θ, cos θ)` of both poses given.
///
/// # Units
/// Both in metres.
pub fn kinematics_trig(p1: PoseVec, (s1, c1): (f64, f64), p2: PoseVec, (s2, c2): (f64, f64)) -> [Residual<6>; 2] {
    let (dx, dy) = (p2[0] - p1[0], p2[1] - p1[1]);
    let (cs, ss) = (c1 + c2, s1 + s2);
    let nh = Residual { value: cs * dy - ss * dx, grad: [ss, -cs, -s1 * dy - c1 * dx, -ss, cs, -s2 * dy - c2 * dx] };
    let dot = dx * c1 + dy * s1;
    let fd = if dot < 0.0 {
        Residual { value: -dot, grad: [c1, s1, dx * s1 - dy * c1, -c1, -s1, 0.0] }
    } else {
        Residual::ZERO
    };
    [nh, fd]
}

/// Time optimality (teb's EdgeTimeOptimal): the residual is ΔT itself, so the cost is Σ ΔT².
///
/// # Units
/// Seconds.
pub fn time_optimal(dt: f64) -> Residual<1> {
    Residual { value: dt, grad: [1.0] }
}

/// Via-point attraction (teb's EdgeViaPoint) as the two components of `p − via`, whose squares
/// sum to the squared distance teb_local_planner penalises; inputs `[x, y]`.
///
/// # Units
/// Metres.
pub fn via_point(p: [f64; 2], via: [f64; 2]) -> [Residual<2>; 2] {
    [Residual { value: p[0] - via[0], grad: [1.0, 0.0] }, Residual { value: p[1] - via[1], grad: [0.0, 1.0] }]
}

/// Distance to the global path beyond r_p,max (the paper's f_path, Eq. 10): `e_Γ(d, r_p,max)` with
/// `d` the distance from `(x, y)` to the polyline `path`; inputs `[x, y]`. An empty path gives 0.
///
/// # Units
/// Metres in, residual in metres (with `S = 1`, `n = 2`).
pub fn path_distance(p: [f64; 2], path: &[[f64; 2]], max_dist: f64, pen: &BoundPenalty) -> Residual<2> {
    let Some((q, d)) = nearest_on_polyline(p, path) else { return Residual::ZERO };
    let (e, de) = pen.above(d, max_dist);
    if e == 0.0 || d < 1e-12 {
        return Residual::ZERO;
    }
    Residual { value: e, grad: [de * (p[0] - q[0]) / d, de * (p[1] - q[1]) / d] }
}

/// The point of the polyline nearest to `p` and its distance (None for an empty polyline).
///
/// # Units
/// Metres.
pub fn nearest_on_polyline(p: [f64; 2], path: &[[f64; 2]]) -> Option<([f64; 2], f64)> {
    let first = *path.first()?;
    let mut best = (first, f64::INFINITY);
    let mut consider = |q: [f64; 2]| {
        let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
        if d2 < best.1 {
            best = (q, d2);
        }
    };
    consider(first);
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let l2 = ex * ex + ey * ey;
        let t = if l2 > 0.0 { (((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / l2).clamp(0.0, 1.0) } else { 0.0 };
        consider([a[0] + t * ex, a[1] + t * ey]);
    }
    Some((best.0, best.1.sqrt()))
}

/// Obstacle clearance of the footprint at a pose (teb's EdgeObstacle and EdgeInflatedObstacle):
/// `[e_ob, e_inf]` with `e_ob = e_Γ` below `min_obstacle_dist` and `e_inf` the same below
/// `inflation_dist` without margin; inputs `[x, y, θ]`.
///
/// # Units
/// Distances in metres.
pub fn obstacle(
    field: &dyn ClearanceField,
    footprint: &Footprint,
    p: PoseVec,
    min_obstacle_dist: f64,
    inflation_dist: f64,
    pen: &BoundPenalty,
) -> [Residual<3>; 2] {
    let active = (min_obstacle_dist + pen.epsilon).max(inflation_dist);
    let (clearance, gradient) = footprint_clearance(field, footprint, p, active);
    if !clearance.is_finite() {
        return [Residual::ZERO; 2];
    }
    let (e, d) = pen.below(clearance, min_obstacle_dist);
    let (ei, di) = pen.with_epsilon(0.0).below(clearance, inflation_dist);
    [Residual::scaled(e, d, &gradient), Residual::scaled(ei, di, &gradient)]
}

/// One disc as a [`ClearanceField`]: the field of a moving obstacle frozen at one instant.
struct DiscField {
    center: [f64; 2],
    radius_m: f64,
}

impl ClearanceField for DiscField {
    fn clearance_m(&self, p: crate::geom::Point) -> f64 {
        (p.x - self.center[0]).hypot(p.y - self.center[1]) - self.radius_m
    }

    fn gradient(&self, p: crate::geom::Point) -> crate::geom::Vec2 {
        let (dx, dy) = (p.x - self.center[0], p.y - self.center[1]);
        let l = dx.hypot(dy);
        // at the exact centre any direction is a gradient; pick +x
        if l > 0.0 { crate::geom::Vec2::new(dx / l, dy / l) } else { crate::geom::Vec2::X }
    }
}

/// Clearance to a moving disc predicted at constant velocity (teb's EdgeDynamicObstacle with
/// its time as an input): the disc is at `center + velocity · t` when the pose is reached at
/// time `t`; `[e_dyn, e_dyn_inf]` as [`obstacle`]'s pair, below `min_obstacle_dist` (with
/// margin ε) and below `inflation_dist` (without). Inputs `[x, y, θ, t]`: since moving the
/// disc by δ changes the distance as moving the robot by −δ does, `∂d/∂t = −∇_{xy} d · velocity`.
///
/// # Units
/// Metres, m/s, seconds.
#[allow(clippy::too_many_arguments)]
pub fn dynamic_obstacle(
    footprint: &Footprint,
    p: PoseVec,
    t_s: f64,
    center: [f64; 2],
    velocity_mps: [f64; 2],
    radius_m: f64,
    min_obstacle_dist: f64,
    inflation_dist: f64,
    pen: &BoundPenalty,
) -> [Residual<4>; 2] {
    let at = DiscField { center: [center[0] + velocity_mps[0] * t_s, center[1] + velocity_mps[1] * t_s], radius_m };
    let active = (min_obstacle_dist + pen.epsilon).max(inflation_dist);
    let (clearance, g) = footprint_clearance(&at, footprint, p, active);
    if !clearance.is_finite() || clearance >= active {
        return [Residual::ZERO; 2];
    }
    let grad = [g[0], g[1], g[2], -(g[0] * velocity_mps[0] + g[1] * velocity_mps[1])];
    let (e, d) = pen.below(clearance, min_obstacle_dist);
    let (ei, di) = pen.with_epsilon(0.0).below(clearance, inflation_dist);
    [Residual::scaled(e, d, &grad), Residual::scaled(ei, di, &grad)]
}

/// The footprint's clearance at pose `p` and its gradient by `[x, y, θ]`, exact below
/// `threshold_m` (see [`Footprint::clearance_with_gradient_below`]).
///
/// # Units
/// Metres; `[m/m, m/m, m/rad]`.
pub fn footprint_clearance(
    field: &dyn ClearanceField,
    footprint: &Footprint,
    p: PoseVec,
    threshold_m: f64,
) -> (f64, [f64; 3]) {
    let c = footprint.clearance_with_gradient_below(field, Pose::new(p[0], p[1], p[2]), threshold_m);
    (c.clearance_m, c.gradient)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn penalty_shapes() {
        let p = BoundPenalty::default();
        assert_eq!(p.above(0.25, 0.4), (0.0, 0.0));
        let (e, d) = p.above(0.5, 0.4);
        assert!((e - 0.2).abs() < 1e-12 && d == 1.0);
        let (e, d) = p.below(0.0, 0.5);
        assert!((e - 0.6).abs() < 1e-12 && d == -1.0);
        let q = BoundPenalty { epsilon: 0.0, scale: 2.0, exponent: 4.0 };
        let (e, _) = q.interval(-3.0, -1.0, 1.0);
        assert!((e * e - 1.0).abs() < 1e-12); // ((−1 − (−3))/2)^4 = 1
    }

    #[test]
    fn straight_segment_velocity_and_arc_kinematics() {
        let v = segment_velocity([0.0, 0.0, 0.0], 0.5, [0.2, 0.0, 0.0]);
        assert!((v.value - 0.4).abs() < 1e-12);
        let b = segment_velocity([0.0, 0.0, 0.0], 0.5, [-0.2, 0.0, 0.0]);
        assert!((b.value + 0.4).abs() < 1e-12);
        // two poses on a circle of radius 1 about (0, 1): e_nh = 0
        let a = 0.3f64;
        let k = kinematics([0.0, 0.0, 0.0], [a.sin(), 1.0 - a.cos(), a]);
        assert!(k[0].value.abs() < 1e-12 && k[1].value == 0.0);
    }
}
