//! Cubic B-spline smoothing of a pruned path (the paper's section 2.4, Eq. 5, Fig. 5), kept out of
//! the inner risk zone.
//!
//! # Two modes
//! - [`SplineMode::Corners`] (default), the paper's Fig. 5: every corner P1 P2 P3 of the pruned
//!   polyline gets a cubic B-spline *transition* and the legs between corners stay straight. The
//!   transition of a corner at `P2` with unit leg directions `u1` (towards P1) and `u3` (towards
//!   P3) and size `L` has the five control points of Eq. 5, `Q0 = P2 + L·u1`, `Q1 = P2 + ½L·u1`,
//!   `Q2 = P2`, `Q3 = P2 + ½L·u3`, `Q4 = P2 + L·u3`: it leaves leg 1 at `P2 + ½L·u1`, passes
//!   `P2 + (L/12)(u1 + u3)` and joins leg 2 at `P2 + ½L·u3`. `L` is at most half of each leg
//!   (so neighbouring transitions never overlap) and at most [`SplineConfig::max_transition_m`].
//!   All control points go into one clamped cubic B-spline with uniform interior knots (plus
//!   two points at the thirds of each end leg, so that the non-uniform end spans stay on the
//!   straight end legs): four consecutive control points on one leg give an exactly straight span, the two spans around each `P2` are the transition, and
//!   the curve is C² everywhere, so its curvature is continuous and 0 where it meets a leg.
//! - [`SplineMode::Global`]: one clamped cubic B-spline whose control points are the pruned
//!   waypoints themselves (the curve cuts every corner, no straight legs).
//!
//! # The curve
//! The control points are the pruned waypoints in metres. The curve is a *clamped uniform* cubic
//! B-spline: knot vector `[0, 0, 0, 0, 1/(n−3), 2/(n−3), …, 1, 1, 1, 1]` for `n` control points, so it
//! starts at the first waypoint tangent to the first leg and ends at the last waypoint tangent to
//! the last leg. Away from the clamped ends (spans whose knots are all simple) every span is exactly
//! the paper's uniform matrix form, Eq. 5:
//! `C(t) = ⅙ [(1−t)³ P₀ + (3t³ − 6t² + 4) P₁ + (−3t³ + 3t² + 3t + 1) P₂ + t³ P₃]`, `t ∈ [0, 1]`.
//! With fewer than four control points the degree drops to `n − 1` (a segment, a parabola).
//! Interior knots are simple, so the curve is C² in its parameter. It is evaluated with de Boor's
//! algorithm; derivatives are the B-splines of the differenced control points (the hodograph).
//!
//! # What it does at each corner
//! At an interior waypoint `Pᵢ` with neighbours `Pᵢ₋₁`, `Pᵢ₊₁` (uniform interior), the curve passes
//! through `(Pᵢ₋₁ + 4Pᵢ + Pᵢ₊₁)/6`: it cuts the corner by `|Pᵢ₋₁ − 2Pᵢ + Pᵢ₊₁| / 6`, one third of the
//! way from `Pᵢ` to the midpoint of its neighbours, so long legs and sharp turns cut deepest.
//!
//! # Keeping clear of the inner zone
//! The curve is sampled by arc length and every sample's clearance is read from a
//! [`ClearanceField`]. Where a sample is closer to an obstacle than required, the waypoint nearest
//! to it is *tightened*. In corner mode its transition size `L` is halved (a sample on a straight
//! leg lies on the pruned polyline itself and tightens nothing); after
//! [`SplineConfig::max_tighten_steps`] halvings the corner is made sharp as below. In global
//! mode two control points are inserted on its legs, at a fraction β of each leg
//! from the corner (β = ¼ at the first step, halved at every further step), which shrinks the cut
//! to `β·|(Pᵢ₋₁ − Pᵢ) + (Pᵢ₊₁ − Pᵢ)| / 6`. After [`SplineConfig::max_tighten_steps`] steps the corner is
//! made a triple control point: the curve then passes through `Pᵢ` along the straight legs (a
//! sharp corner, velocity zero there), so a clear polyline always yields a clear curve. The final
//! minimum clearance over the samples is reported in [`SmoothPath::min_clearance_m`].

use crate::distance::ClearanceField;
use crate::geom::{Point, Vec2};
use crate::threads;
use serde::{Deserialize, Serialize};

mod arc;

/// Why a spline could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SplineError {
    /// No waypoints were given.
    #[error("the spline needs at least one waypoint; the path is empty")]
    NoPoints,
    /// A waypoint is not a finite point.
    #[error("waypoint {index} is not finite ({x}, {y}); check the map frame and resolution")]
    NonFinite {
        /// Index of the waypoint.
        index: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// The sample spacing is not a positive number.
    #[error("spline.sample_spacing_m is {0}; it must be a positive number of metres (e.g. 0.01)")]
    BadSpacing(f64),
    /// The curve is too long for the sample spacing.
    #[error(
        "the path is {length_m:.3} m long, which at spline.sample_spacing_m = {spacing_m} m needs more than {limit} samples; increase the spacing"
    )]
    TooManySamples {
        /// Length of the control polygon (an upper bound of the curve length).
        length_m: f64,
        /// The requested spacing.
        spacing_m: f64,
        /// [`SplineConfig::max_samples`].
        limit: usize,
    },
    /// Too many tightening steps asked for.
    #[error("spline.max_tighten_steps is {0}; use at most {MAX_TIGHTEN_STEPS} (each step halves the corner cut)")]
    BadTightenSteps(u32),
    /// A sample cap of 0 or past [`MAX_SAMPLES_CEILING`].
    #[error("spline.max_samples is {0}; give 1 to {MAX_SAMPLES_CEILING} samples")]
    BadMaxSamples(usize),
    /// The largest transition size is negative or not a number.
    #[error(
        "spline.max_transition_m is {0}; give 0 (sharp corners) or a positive number of metres, or null for no limit"
    )]
    BadTransition(f64),
    /// The required clearance is negative or not a number.
    #[error("the required clearance is {0} m; it must be 0 or a positive number of metres")]
    BadClearance(f64),
}

/// The largest accepted [`SplineConfig::max_tighten_steps`]: after 30 halvings the inserted points
/// sit a billionth of a leg from the corner, closer than any map can resolve.
pub const MAX_TIGHTEN_STEPS: u32 = 30;

/// The largest [`SplineConfig::max_samples`] accepted: 10 million samples (≈ 500 MB of samples)
/// is already past what any page or report can use.
pub const MAX_SAMPLES_CEILING: usize = 10_000_000;

/// Settings of the smoothing stage.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SplineConfig {
    /// Distance between consecutive samples along the curve (the last gap may be shorter so the
    /// goal is always the last sample). Default 0.01 m.
    ///
    /// # Units
    /// Metres.
    pub sample_spacing_m: f64,
    /// Tighten corners until every sample keeps the required clearance. Default true.
    pub enforce_clearance: bool,
    /// Tightening steps per corner before it is made sharp (a triple control point). Default 8
    /// (the last inserted points sit at 1/512 of the legs).
    pub max_tighten_steps: u32,
    /// Upper bound on the number of samples, so a tiny spacing cannot exhaust memory. Default 1 000 000.
    pub max_samples: usize,
    /// Smooth the pruned path after corner pulling ([`crate::prune::taut`]) rather than its cell-centre
    /// version. Default false: a pulled path bends right beside the inner zone, which leaves the
    /// curve no room to round its corners (it is tightened into near-sharp ones: maximum
    /// curvature 2.0 per cell instead of 0.09 on the Fig. 10b map), and a robot tracking it no
    /// room for tracking error (the preview tracker then meets the moving obstacle of
    /// `maps/moving-obstacle.json`).
    pub over_pulled_path: bool,
    /// Corner transitions with straight legs (the paper's Fig. 5, default) or one global curve.
    pub mode: SplineMode,
    /// Largest corner transition size `L` in [`SplineMode::Corners`] (see the module docs); `null`
    /// (default) leaves only the leg limit: half of each leg.
    ///
    /// # Units
    /// Metres.
    pub max_transition_m: Option<f64>,
}

/// How the spline follows the pruned polyline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SplineMode {
    /// A cubic B-spline transition at every corner, straight legs between (Fig. 5). Written
    /// `"corners"`.
    #[default]
    Corners,
    /// One clamped cubic B-spline over all waypoints. Written `"global"`.
    Global,
}

impl Default for SplineConfig {
    fn default() -> Self {
        Self {
            sample_spacing_m: 0.01,
            enforce_clearance: true,
            max_tighten_steps: 8,
            max_samples: 1_000_000,
            over_pulled_path: false,
            mode: SplineMode::Corners,
            max_transition_m: None,
        }
    }
}

impl SplineConfig {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), SplineError> {
        if !(self.sample_spacing_m.is_finite() && self.sample_spacing_m > 0.0) {
            return Err(SplineError::BadSpacing(self.sample_spacing_m));
        }
        if self.max_tighten_steps > MAX_TIGHTEN_STEPS {
            return Err(SplineError::BadTightenSteps(self.max_tighten_steps));
        }
        if !(1..=MAX_SAMPLES_CEILING).contains(&self.max_samples) {
            return Err(SplineError::BadMaxSamples(self.max_samples));
        }
        if let Some(l) = self.max_transition_m
            && !(l.is_finite() && l >= 0.0)
        {
            return Err(SplineError::BadTransition(l));
        }
        Ok(())
    }
}

/// A clamped B-spline curve in the plane with its first two derivative curves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BSpline {
    degree: usize,
    control: Vec<Vec2>,
    knots: Vec<f64>,
    d1: Vec<Vec2>,
    d2: Vec<Vec2>,
}

fn de_boor(p: usize, ctrl: &[Vec2], knots: &[f64], u: f64) -> Vec2 {
    let n = ctrl.len();
    if n == 0 {
        return Vec2::ZERO;
    }
    // The span k with knots[k] <= u < knots[k+1], clamped to the valid range [p, n-1].
    let count = knots[p..=n].partition_point(|&t| t <= u);
    de_boor_in_span(p, ctrl, knots, u, count)
}

/// De Boor's algorithm in the span found by the search (`count` knots of `knots[p..=n]` at or
/// below `u`), unrolled for each degree the curves have (the same operations in the same order
/// as the loop over any degree).
fn de_boor_in_span(p: usize, ctrl: &[Vec2], knots: &[f64], u: f64, count: usize) -> Vec2 {
    let n = ctrl.len();
    let k = (p + count).saturating_sub(1).clamp(p, n - 1);
    eval_in_span(p, ctrl, knots, u, k)
}

fn de_boor_fixed<const P: usize>(ctrl: &[Vec2], knots: &[f64], u: f64, k: usize) -> Vec2 {
    let mut d = [Vec2::ZERO; 4];
    d[..=P].copy_from_slice(&ctrl[k - P..=k]);
    for r in 1..=P {
        for j in (r..=P).rev() {
            let i = j + k - P;
            let denom = knots[i + P + 1 - r] - knots[i];
            let a = if denom > 0.0 { (u - knots[i]) / denom } else { 0.0 };
            d[j] = d[j - 1] * (1.0 - a) + d[j] * a;
        }
    }
    d[P]
}

fn hodograph(p: usize, ctrl: &[Vec2], knots: &[f64]) -> Vec<Vec2> {
    if p == 0 {
        return Vec::new();
    }
    (0..ctrl.len() - 1)
        .map(|i| {
            let dt = knots[i + p + 1] - knots[i + 1];
            if dt > 0.0 { (ctrl[i + 1] - ctrl[i]) * (p as f64 / dt) } else { Vec2::ZERO }
        })
        .collect()
}

// Five-point Gauss–Legendre rule on [-1, 1]: exact for polynomials of degree 9.
const GL_X: [f64; 5] =
    [0.0, -0.538_469_310_105_683_1, 0.538_469_310_105_683_1, -0.906_179_845_938_664, 0.906_179_845_938_664];
const GL_W: [f64; 5] = [
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_5,
    0.478_628_670_499_366_5,
    0.236_926_885_056_189_1,
    0.236_926_885_056_189_1,
];

/// Sub-intervals per knot span in the arc-length table.
const ARC_STEPS_PER_SPAN: usize = 16;

/// Samples from which [`smooth`] measures a curve's samples in two halves side by side.
const PARALLEL_MIN_SAMPLES: usize = 8_192;

impl BSpline {
    /// The clamped uniform B-spline of degree `min(3, n − 1)` over `n` control points.
    pub fn clamped_uniform(control: &[Point]) -> Result<Self, SplineError> {
        if control.is_empty() {
            return Err(SplineError::NoPoints);
        }
        if let Some((index, p)) = control.iter().enumerate().find(|(_, p)| !p.is_finite()) {
            return Err(SplineError::NonFinite { index, x: p.x, y: p.y });
        }
        let n = control.len();
        let p = 3.min(n - 1);
        let spans = n - p;
        let mut knots = vec![0.0; p + 1];
        knots.extend((1..spans).map(|i| i as f64 / spans as f64));
        knots.extend(std::iter::repeat_n(1.0, p + 1));
        let control: Vec<Vec2> = control.iter().map(|c| c.to_vec2()).collect();
        let d1 = hodograph(p, &control, &knots);
        let d2 = if p >= 1 { hodograph(p - 1, &d1, &knots[1..knots.len() - 1]) } else { Vec::new() };
        Ok(Self { degree: p, control, knots, d1, d2 })
    }

    /// The degree (3 unless there are fewer than four control points).
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The control points.
    ///
    /// # Units
    /// Metres.
    pub fn control_points(&self) -> Vec<Point> {
        self.control.iter().map(|v| Point::new(v.x, v.y)).collect()
    }

    /// The knot vector (clamped, uniform interior knots in `[0, 1]`).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// Index of the knot span containing parameter `u` (the `k` with `knots[k] <= u < knots[k+1]`);
    /// the control points `k − degree ..= k` shape the curve there.
    pub fn span(&self, u: f64) -> usize {
        let (p, n) = (self.degree, self.control.len());
        let count = self.knots[p..=n].partition_point(|&t| t <= u);
        (p + count).saturating_sub(1).clamp(p, n - 1)
    }

    /// [`BSpline::span`] of `u` for a `u` at or after the start of span `from` (a walk forward
    /// over the knots, for parameters visited in increasing order; a search otherwise).
    fn span_after(&self, from: usize, u: f64) -> usize {
        let (p, n) = (self.degree, self.control.len());
        if from < p || from > n - 1 || self.knots[from] > u {
            return self.span(u);
        }
        let mut k = from;
        while k + 1 < n && self.knots[k + 1] <= u {
            k += 1;
        }
        k
    }

    /// The point at parameter `u ∈ [0, 1]`.
    ///
    /// # Units
    /// Metres.
    pub fn point(&self, u: f64) -> Point {
        let v = de_boor(self.degree, &self.control, &self.knots, u);
        Point::new(v.x, v.y)
    }

    /// First derivative with respect to the parameter at `u`.
    ///
    /// # Units
    /// Metres per unit of parameter.
    pub fn first_derivative(&self, u: f64) -> Vec2 {
        if self.degree == 0 {
            return Vec2::ZERO;
        }
        de_boor(self.degree - 1, &self.d1, &self.knots[1..self.knots.len() - 1], u)
    }

    /// Second derivative with respect to the parameter at `u`.
    ///
    /// # Units
    /// Metres per unit of parameter squared.
    pub fn second_derivative(&self, u: f64) -> Vec2 {
        if self.degree < 2 {
            return Vec2::ZERO;
        }
        de_boor(self.degree - 2, &self.d2, &self.knots[2..self.knots.len() - 2], u)
    }

    /// Signed curvature at `u` (positive turning left in the world frame), or `None` where the
    /// curve stops (zero velocity, e.g. at a sharp triple-point corner).
    ///
    /// # Units
    /// 1/metre.
    pub fn curvature(&self, u: f64) -> Option<f64> {
        let (v, a) = (self.first_derivative(u), self.second_derivative(u));
        let speed = v.length();
        if speed < 1e-9 {
            return None;
        }
        Some(v.perp_dot(a) / (speed * speed * speed))
    }

    /// Total arc length of the curve.
    ///
    /// # Units
    /// Metres.
    pub fn length_m(&self) -> f64 {
        self.arc_table().total()
    }

    /// Samples at equal arc-length steps of at most `spacing_m`, from the start to the goal
    /// (both included; a single sample for a curve of zero length).
    ///
    /// Each sample's parameter solves `s(u) = s` in its knot span (in closed form on a straight
    /// span, by Newton steps on a bending one; see the `arc` module), and the curve is evaluated
    /// from its span's power form (`c0 + c1 t + c2 t² + c3 t³`): the same values as de Boor's
    /// algorithm up to rounding, at a fraction of its cost.
    pub fn sample_by_arc_length(&self, spacing_m: f64) -> Vec<Sample> {
        self.samples_from_table(&self.arc_table(), spacing_m)
    }
}

/// The curve of degree `p` at `u` in span `k` (de Boor's algorithm without the span search).
fn eval_in_span(p: usize, ctrl: &[Vec2], knots: &[f64], u: f64, k: usize) -> Vec2 {
    match p {
        0 => ctrl[k],
        1 => de_boor_fixed::<1>(ctrl, knots, u, k),
        2 => de_boor_fixed::<2>(ctrl, knots, u, k),
        3 => de_boor_fixed::<3>(ctrl, knots, u, k),
        _ => Vec2::ZERO,
    }
}

/// One sample of a curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Curve parameter in `[0, 1]`.
    pub u: f64,
    /// Arc length from the start.
    ///
    /// # Units
    /// Metres.
    pub s_m: f64,
    /// Position.
    ///
    /// # Units
    /// Metres, world frame.
    pub pos: Point,
    /// Direction of travel, counter-clockwise from +x (NaN where the curve stops).
    ///
    /// # Units
    /// Radians.
    pub heading_rad: f64,
    /// Signed curvature, `None` where the curve stops.
    ///
    /// # Units
    /// 1/metre.
    pub curvature_per_m: Option<f64>,
}

/// A smoothed path: the curve, where its control points came from, and its samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SmoothPath {
    /// The B-spline.
    pub spline: BSpline,
    /// For every control point, the index of the waypoint it was made from.
    pub control_source: Vec<usize>,
    /// Tightening step reached at every waypoint (0 = untouched; above
    /// [`SplineConfig::max_tighten_steps`] = made sharp).
    pub tighten: Vec<u32>,
    /// Samples along the curve by arc length.
    pub samples: Vec<Sample>,
    /// Curve length.
    ///
    /// # Units
    /// Metres.
    pub length_m: f64,
    /// Smallest clearance over the samples, read from the field used for smoothing.
    ///
    /// # Units
    /// Metres.
    pub min_clearance_m: f64,
    /// The clearance that was asked for.
    ///
    /// # Units
    /// Metres.
    pub required_clearance_m: f64,
    /// Rounds of sampling and tightening that were run.
    pub rounds: u32,
}

impl SmoothPath {
    /// Number of corners made sharp because no smooth curve near them kept the clearance.
    pub fn sharp_corners(&self, cfg: &SplineConfig) -> usize {
        self.tighten.iter().filter(|&&t| t > cfg.max_tighten_steps).count()
    }
}

/// The control polygon for given tightening levels, and the waypoint each control point came from.
fn control_polygon(wp: &[Point], level: &[u32], cfg: &SplineConfig) -> (Vec<Point>, Vec<usize>) {
    match cfg.mode {
        SplineMode::Global => global_polygon(wp, level, cfg.max_tighten_steps),
        SplineMode::Corners => corner_polygon(wp, level, cfg),
    }
}

/// The transition size of every corner at tightening level 0: half of each adjacent leg, capped
/// by [`SplineConfig::max_transition_m`] (0 for the ends).
fn transition_sizes(wp: &[Point], cfg: &SplineConfig) -> Vec<f64> {
    let n = wp.len();
    (0..n)
        .map(|i| {
            if i == 0 || i + 1 == n {
                return 0.0;
            }
            let leg = 0.5 * wp[i].distance(wp[i - 1]).min(wp[i].distance(wp[i + 1]));
            cfg.max_transition_m.map_or(leg, |cap| leg.min(cap))
        })
        .collect()
}

/// Corner mode: for every interior waypoint the five control points of its transition (see the
/// module docs), shrunk by ½ per tightening level, a triple point when sharp.
fn corner_polygon(wp: &[Point], level: &[u32], cfg: &SplineConfig) -> (Vec<Point>, Vec<usize>) {
    let n = wp.len();
    let sizes = transition_sizes(wp, cfg);
    let mut pts = Vec::with_capacity(n * 5);
    let mut src = Vec::with_capacity(n * 5);
    for i in 0..n {
        let t = level[i];
        let size = if t <= cfg.max_tighten_steps { sizes[i] * 0.5f64.powi(t as i32) } else { 0.0 };
        if i == 0 || i + 1 == n {
            pts.push(wp[i]);
            src.push(i);
        } else if size > 1e-12 {
            let u1 = (wp[i - 1] - wp[i]).normalize_or_zero();
            let u3 = (wp[i + 1] - wp[i]).normalize_or_zero();
            pts.extend([
                wp[i] + u1 * size,
                wp[i] + u1 * (0.5 * size),
                wp[i],
                wp[i] + u3 * (0.5 * size),
                wp[i] + u3 * size,
            ]);
            src.extend([i; 5]);
        } else {
            pts.extend([wp[i]; 3]);
            src.extend([i; 3]);
        }
    }
    // Two more control points on each end leg, at its thirds: they keep the clamped (non-uniform)
    // end spans on the straight leg, so the first and last transitions are the uniform form too.
    if n >= 3 {
        let (a, b) = (pts[0], pts[1]);
        pts.splice(1..1, [a + (b - a) * (1.0 / 3.0), a + (b - a) * (2.0 / 3.0)]);
        src.splice(1..1, [0, 0]);
        let m = pts.len();
        let (a, b) = (pts[m - 2], pts[m - 1]);
        pts.splice(m - 1..m - 1, [a + (b - a) * (1.0 / 3.0), a + (b - a) * (2.0 / 3.0)]);
        src.splice(m - 1..m - 1, [n - 1, n - 1]);
    }
    (pts, src)
}

/// True when the four control points shaping span `k` lie on one line: the span is straight.
fn span_is_straight(ctrl: &[Point], k: usize, degree: usize) -> bool {
    if degree < 3 || k < degree {
        return true;
    }
    let q = &ctrl[k - degree..=k];
    let (a, d) = (q[0], q[3] - q[0]);
    let scale = d.length().max((q[1] - a).length()).max((q[2] - a).length()).max(1e-12);
    [q[1], q[2], q[3]].iter().all(|p| d.perp_dot(*p - a).abs() <= 1e-9 * scale * scale)
        && (q[1] - a).perp_dot(q[2] - a).abs() <= 1e-9 * scale * scale
}

/// Global mode: tightening inserts control points on both legs; a triple point when sharp.
fn global_polygon(wp: &[Point], level: &[u32], max_steps: u32) -> (Vec<Point>, Vec<usize>) {
    let n = wp.len();
    let mut pts = Vec::with_capacity(n * 3);
    let mut src = Vec::with_capacity(n * 3);
    for i in 0..n {
        let t = level[i];
        if i == 0 || i + 1 == n || t == 0 {
            pts.push(wp[i]);
            src.push(i);
        } else if t <= max_steps {
            let beta = 0.25 * 0.5f64.powi(t as i32 - 1);
            pts.extend([wp[i] + (wp[i - 1] - wp[i]) * beta, wp[i], wp[i] + (wp[i + 1] - wp[i]) * beta]);
            src.extend([i, i, i]);
        } else {
            pts.extend([wp[i]; 3]);
            src.extend([i, i, i]);
        }
    }
    (pts, src)
}

/// Smooths a waypoint path into a clamped cubic B-spline that keeps `required_clearance_m` from
/// obstacles wherever the `field` says so (see the module docs for the tightening rule). Repeated
/// consecutive waypoints are merged first; a single waypoint gives a one-sample curve.
///
/// ```
/// use amrplan::{distance::ClearanceField, geom::{Point, Vec2}, spline::{smooth, SplineConfig}};
/// struct Open;
/// impl ClearanceField for Open {
///     fn clearance_m(&self, _: Point) -> f64 { f64::INFINITY }
///     fn gradient(&self, _: Point) -> Vec2 { Vec2::ZERO }
/// }
/// let wp = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0)];
/// let path = smooth(&wp, &Open, 0.0, &SplineConfig::default()).unwrap();
/// assert_eq!(path.samples.first().unwrap().pos, wp[0]);
/// assert!(path.samples.last().unwrap().pos.distance(wp[2]) < 1e-12);
/// assert!(path.length_m < 2.0 && path.length_m > 2f64.sqrt());
/// ```
pub fn smooth(
    waypoints: &[Point],
    field: &(dyn ClearanceField + Sync),
    required_clearance_m: f64,
    cfg: &SplineConfig,
) -> Result<SmoothPath, SplineError> {
    smooth_split(waypoints, field, required_clearance_m, cfg, PARALLEL_MIN_SAMPLES)
}

/// [`smooth`], measuring the samples in two halves side by side from `parallel_min` samples.
fn smooth_split(
    waypoints: &[Point],
    field: &(dyn ClearanceField + Sync),
    required_clearance_m: f64,
    cfg: &SplineConfig,
    parallel_min: usize,
) -> Result<SmoothPath, SplineError> {
    cfg.validate()?;
    if !(required_clearance_m.is_finite() && required_clearance_m >= 0.0) {
        return Err(SplineError::BadClearance(required_clearance_m));
    }
    if waypoints.is_empty() {
        return Err(SplineError::NoPoints);
    }
    if let Some((index, p)) = waypoints.iter().enumerate().find(|(_, p)| !p.is_finite()) {
        return Err(SplineError::NonFinite { index, x: p.x, y: p.y });
    }
    // Merge repeated points (zero-length legs), remembering the original indices.
    let mut wp = Vec::with_capacity(waypoints.len());
    let mut orig = Vec::with_capacity(waypoints.len());
    for (i, p) in waypoints.iter().enumerate() {
        if wp.last().is_none_or(|q: &Point| q.distance(*p) > 1e-12) {
            wp.push(*p);
            orig.push(i);
        } else if i + 1 == waypoints.len() {
            // Keep the goal's own index for the last merged point.
            if let Some(o) = orig.last_mut() {
                *o = i;
            }
        }
    }
    let polygon_len: f64 = wp.windows(2).map(|w| w[0].distance(w[1])).sum();
    if polygon_len / cfg.sample_spacing_m > cfg.max_samples as f64 {
        return Err(SplineError::TooManySamples {
            length_m: polygon_len,
            spacing_m: cfg.sample_spacing_m,
            limit: cfg.max_samples,
        });
    }
    let n = wp.len();
    let mut level = vec![0u32; n];
    let mut rounds = 0;
    loop {
        rounds += 1;
        let (ctrl, src) = control_polygon(&wp, &level, cfg);
        let spline = BSpline::clamped_uniform(&ctrl)?;
        let samples = spline.sample_by_arc_length(cfg.sample_spacing_m);
        let mut bump = vec![false; n];
        if cfg.enforce_clearance {
            // The waypoints to tighten because of samples `part` (each sample decides alone).
            let to_tighten = |part: &[Sample]| {
                let mut out = Vec::new();
                // Whether each span is straight, looked at once per span.
                let mut straight: Vec<Option<bool>> = vec![None; ctrl.len()];
                let mut on_straight_leg = |k: usize| {
                    cfg.mode == SplineMode::Corners
                        && *straight[k].get_or_insert_with(|| span_is_straight(&ctrl, k, spline.degree()))
                };
                // The samples' parameters increase: their spans are found by walking forward.
                let mut k = part.first().map_or(spline.degree(), |s| spline.span(s.u));
                for s in part {
                    k = spline.span_after(k, s.u);
                    // A sample on a straight leg counts for nothing whatever its clearance: it
                    // lies on the pruned polyline itself, which no transition changes. Only the
                    // others are measured, exactly only where it matters: below the required
                    // clearance.
                    if on_straight_leg(k) {
                        continue;
                    }
                    let c = field.clearance_and_gradient_below(s.pos, required_clearance_m).0;
                    if c >= required_clearance_m - 1e-9 {
                        continue;
                    }
                    let near = (k.saturating_sub(spline.degree())..=k)
                        .map(|j| src[j])
                        .filter(|&i| i > 0 && i + 1 < n && level[i] <= cfg.max_tighten_steps)
                        .min_by(|&a, &b| wp[a].distance(s.pos).total_cmp(&wp[b].distance(s.pos)));
                    out.extend(near);
                }
                out
            };
            // A long curve's samples in two halves side by side: the same waypoints either way.
            let marked = if samples.len() < parallel_min.max(2) {
                to_tighten(&samples)
            } else {
                let (a, b) = samples.split_at(samples.len() / 2);
                let (mut first, second) = threads::join(|| to_tighten(a), || to_tighten(b));
                first.extend(second);
                first
            };
            for i in marked {
                bump[i] = true;
            }
        }
        if !bump.contains(&true) {
            let positions: Vec<Point> = samples.iter().map(|s| s.pos).collect();
            let min_clearance_m = field.min_clearance_over_m(&positions);
            let length_m = samples.last().map_or(0.0, |s| s.s_m);
            let control_source = src.iter().map(|&i| orig[i]).collect();
            let mut tighten = vec![0u32; waypoints.len()];
            for (i, &o) in orig.iter().enumerate() {
                tighten[o] = level[i];
            }
            return Ok(SmoothPath {
                spline,
                control_source,
                tighten,
                samples,
                length_m,
                min_clearance_m,
                required_clearance_m,
                rounds,
            });
        }
        for (l, b) in level.iter_mut().zip(bump) {
            if b {
                *l += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Open;
    impl ClearanceField for Open {
        fn clearance_m(&self, _: Point) -> f64 {
            f64::INFINITY
        }
        fn gradient(&self, _: Point) -> Vec2 {
            Vec2::ZERO
        }
    }

    /// Clearance from a single point obstacle.
    struct Pole(Point);
    impl ClearanceField for Pole {
        fn clearance_m(&self, p: Point) -> f64 {
            p.distance(self.0)
        }
        fn gradient(&self, p: Point) -> Vec2 {
            (p - self.0).normalize_or_zero()
        }
    }

    #[test]
    fn knots_are_clamped_and_uniform() {
        let pts: Vec<Point> = (0..6).map(|i| Point::new(i as f64, (i % 2) as f64)).collect();
        let s = BSpline::clamped_uniform(&pts).unwrap();
        assert_eq!(s.degree(), 3);
        assert_eq!(s.knots(), &[0.0, 0.0, 0.0, 0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0, 1.0, 1.0, 1.0]);
        assert_eq!(s.point(0.0), pts[0]);
        assert!(s.point(1.0).distance(pts[5]) < 1e-12);
    }

    #[test]
    fn low_degree_cases() {
        let one = BSpline::clamped_uniform(&[Point::new(2.0, 3.0)]).unwrap();
        assert_eq!((one.degree(), one.point(0.7)), (0, Point::new(2.0, 3.0)));
        let two = BSpline::clamped_uniform(&[Point::new(0.0, 0.0), Point::new(2.0, 0.0)]).unwrap();
        assert!(two.point(0.25).distance(Point::new(0.5, 0.0)) < 1e-12);
        assert!((two.length_m() - 2.0).abs() < 1e-12);
        assert!(matches!(BSpline::clamped_uniform(&[]), Err(SplineError::NoPoints)));
    }

    #[test]
    fn arc_length_of_a_quarter_parabola_matches_the_closed_form() {
        // Quadratic Bezier (0,0), (1,0), (1,1): x = 2t − t², y = t²; speed = 2√((1−t)² + t²).
        let s = BSpline::clamped_uniform(&[Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0)]).unwrap();
        // ∫₀¹ 2√(2t² − 2t + 1) dt = 1 + ln(1 + √2)/√2.
        let exact = 1.0 + (2f64.sqrt() + 1.0).ln() / 2f64.sqrt();
        assert!((s.length_m() - exact).abs() < 1e-10, "{} vs {exact}", s.length_m());
    }

    #[test]
    fn tightening_clears_a_pole_inside_the_corner() {
        let wp = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(4.0, 4.0)];
        // A pole just inside the corner: the untightened curve cuts well past it.
        let pole = Pole(Point::new(3.1, 0.9));
        let cfg = SplineConfig { mode: SplineMode::Global, ..SplineConfig::default() };
        let loose = smooth(&wp, &pole, 0.0, &cfg).unwrap();
        assert!(loose.min_clearance_m < 0.3);
        let tight = smooth(&wp, &pole, 0.5, &cfg).unwrap();
        assert!(tight.min_clearance_m >= 0.5 - 1e-9, "{}", tight.min_clearance_m);
        assert!(tight.tighten[1] > 0);
        assert!(tight.spline.control_points().len() > 3);
    }

    /// Arc-length sampling as first written (every evaluation by binary search over the knots,
    /// the table of [`ARC_STEPS_PER_SPAN`] sub-intervals per span) but with its Newton steps run
    /// to convergence: the exact definition of the samples, the reference for the closed form on
    /// straight spans, the Hermite guess and the short integrals. (Its three fixed Newton steps,
    /// as first written and as on main until the closed form, stopped short of the root by up to
    /// 1e-5 m of arc where the speed varies fast inside a table interval.)
    fn samples_reference(c: &BSpline, spacing_m: f64) -> Vec<Sample> {
        let integral = |a: f64, b: f64| {
            let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
            GL_X.iter().zip(GL_W).map(|(x, w)| w * c.first_derivative(m + h * x).length()).sum::<f64>() * h
        };
        let (mut us, mut ss) = (vec![0.0], vec![0.0]);
        for k in c.degree..c.control.len() {
            let (a, b) = (c.knots[k], c.knots[k + 1]);
            if b <= a {
                continue;
            }
            for i in 1..=ARC_STEPS_PER_SPAN {
                let u = a + (b - a) * i as f64 / ARC_STEPS_PER_SPAN as f64;
                let s = ss[ss.len() - 1] + integral(us[us.len() - 1], u);
                us.push(u);
                ss.push(s);
            }
        }
        let total = ss[ss.len() - 1];
        let sample = |u: f64, s: f64| {
            let v = c.first_derivative(u);
            Sample {
                u,
                s_m: s,
                pos: c.point(u),
                heading_rad: if v.length() > 1e-12 { v.y.atan2(v.x) } else { f64::NAN },
                curvature_per_m: c.curvature(u),
            }
        };
        if total <= 0.0 {
            return vec![sample(0.0, 0.0)];
        }
        let count = (total / spacing_m).ceil().max(1.0) as usize;
        let mut idx = 0;
        (0..=count)
            .map(|i| {
                let s = total * i as f64 / count as f64;
                while idx + 2 < ss.len() && ss[idx + 1] < s {
                    idx += 1;
                }
                let (u0, u1, s0, s1) = (us[idx], us[idx + 1], ss[idx], ss[idx + 1]);
                let mut u = if s1 > s0 { u0 + (u1 - u0) * ((s - s0) / (s1 - s0)).clamp(0.0, 1.0) } else { u0 };
                // Newton steps to convergence, bisection where a step would leave the bracket.
                let (mut lo, mut hi) = (u0, u1);
                for _ in 0..200 {
                    let f = s0 + integral(u0, u) - s;
                    if f == 0.0 || s1 <= s0 {
                        break;
                    }
                    if f < 0.0 {
                        lo = u;
                    } else {
                        hi = u;
                    }
                    let speed = c.first_derivative(u).length();
                    let newton = u - f / speed;
                    let next = if speed > 1e-12 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
                    let done = (next - u).abs() <= 1e-16 || hi - lo <= 1e-16;
                    u = next;
                    if done {
                        break;
                    }
                }
                sample(if i == count { 1.0 } else { u }, s)
            })
            .collect()
    }

    #[test]
    fn sampling_equals_the_reference() {
        let mut next = crate::prune::test_maps::unit_stream(0x1234_5678_9abc_def1u64);
        for round in 0..60 {
            let n = 1 + (next() * 30.0) as usize;
            let mut pts: Vec<Point> = (0..n).map(|_| Point::new(next() * 5.0, next() * 5.0)).collect();
            // Repeated points (zero-speed spans) and sharp corners too.
            if n > 3 && round % 4 == 0 {
                pts[2] = pts[1];
                pts[3] = pts[1];
            }
            let c = BSpline::clamped_uniform(&pts).unwrap();
            let spacing = 0.01 + next() * 0.2;
            let (got, want) = (c.sample_by_arc_length(spacing), samples_reference(&c, spacing));
            assert_eq!(got.len(), want.len(), "round {round}");
            // The power form rounds differently from de Boor's algorithm; everything else is
            // the same computation, so the samples agree to rounding.
            let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-9 * scale.max(1.0);
            for (g, w) in got.iter().zip(&want) {
                assert!((g.u - w.u).abs() <= 1e-6, "round {round}: u {} vs {}", g.u, w.u);
                assert!(close(g.s_m, w.s_m, w.s_m), "round {round}");
                assert!(g.pos.distance(w.pos) <= 1e-9, "round {round}: {:?} vs {:?}", g.pos, w.pos);
                match (g.curvature_per_m, w.curvature_per_m) {
                    (Some(a), Some(b)) => assert!(close(a, b, b.abs() * 1e3), "round {round}: κ {a} vs {b}"),
                    (a, b) => assert_eq!(a.is_some(), b.is_some(), "round {round}"),
                }
                if w.heading_rad.is_nan() {
                    assert!(g.heading_rad.is_nan(), "round {round}");
                } else {
                    let dh = (g.heading_rad - w.heading_rad).rem_euclid(std::f64::consts::TAU);
                    assert!(dh.min(std::f64::consts::TAU - dh) < 1e-7, "round {round}");
                }
            }
        }
    }

    /// The largest differences between the samples and the reference's: parameter, arc length
    /// (relative), position, heading, curvature (relative); the counts must agree.
    fn deviation(got: &[Sample], want: &[Sample]) -> [f64; 5] {
        assert_eq!(got.len(), want.len());
        let mut worst = [0.0f64; 5];
        for (g, w) in got.iter().zip(want) {
            let dh = (g.heading_rad - w.heading_rad).rem_euclid(std::f64::consts::TAU);
            let dk = match (g.curvature_per_m, w.curvature_per_m) {
                (Some(a), Some(b)) => (a - b).abs() / b.abs().max(1.0),
                (a, b) => {
                    assert_eq!(a.is_some(), b.is_some());
                    0.0
                }
            };
            let d = [
                (g.u - w.u).abs(),
                (g.s_m - w.s_m).abs() / w.s_m.max(1.0),
                g.pos.distance(w.pos),
                if w.heading_rad.is_nan() { 0.0 } else { dh.min(std::f64::consts::TAU - dh) },
                dk,
            ];
            for (a, b) in worst.iter_mut().zip(d) {
                *a = a.max(b);
            }
        }
        worst
    }

    #[test]
    fn corner_curves_sample_like_the_reference_to_rounding() {
        // Corner-mode polygons (straight legs with transitions, tightened at random levels, some
        // corners sharp) far from the origin, as on a big map: the closed form on the straight
        // spans and the Newton steps on the bending ones agree with the reference to rounding.
        let mut next = crate::prune::test_maps::unit_stream(0x9e37_79b9_7f4a_7c15u64);
        let mut worst = [0.0f64; 5];
        for round in 0..40 {
            let n = 2 + (next() * 25.0) as usize;
            let origin = Point::new(next() * 200.0, next() * 200.0);
            let wp: Vec<Point> = (0..n).map(|_| origin + Vec2::new(next() * 5.0, next() * 5.0)).collect();
            let level: Vec<u32> = (0..n).map(|_| if next() < 0.3 { (next() * 10.0) as u32 } else { 0 }).collect();
            let cfg = SplineConfig { max_transition_m: (round % 3 == 0).then_some(0.3), ..SplineConfig::default() };
            let (ctrl, _) = control_polygon(&wp, &level, &cfg);
            let c = BSpline::clamped_uniform(&ctrl).unwrap();
            let spacing = 0.005 + next() * 0.05;
            let d = deviation(&c.sample_by_arc_length(spacing), &samples_reference(&c, spacing));
            for (a, b) in worst.iter_mut().zip(d) {
                *a = a.max(b);
            }
        }
        eprintln!("worst deviations (u, s rel, pos m, heading rad, κ rel): {worst:?}");
        assert!(worst[0] <= 1e-11 && worst[1] <= 1e-13 && worst[2] <= 1e-11, "{worst:?}");
        assert!(worst[3] <= 1e-9 && worst[4] <= 1e-8, "{worst:?}");
    }

    #[test]
    fn sampling_in_two_halves_equals_sampling_in_one() {
        // A long corner-mode curve (a maze-like zigzag): its samples, split at different points,
        // are the same, bit for bit, as in one run.
        let mut next = crate::prune::test_maps::unit_stream(0x51ed_270b_4b6f_a3c1u64);
        let wp: Vec<Point> =
            (0..300).map(|i| Point::new(i as f64 * 0.3 + next() * 0.2, (i % 2) as f64 + next() * 0.2)).collect();
        let level = vec![0u32; wp.len()];
        let (ctrl, _) = control_polygon(&wp, &level, &SplineConfig::default());
        let c = BSpline::clamped_uniform(&ctrl).unwrap();
        let table = c.arc_table();
        let one = c.samples_split(&table, 0.01, usize::MAX);
        assert!(one.len() > 10_000, "{} samples: too short to split", one.len());
        for parallel_min in [0, 1000, one.len() - 2] {
            assert_eq!(c.samples_split(&table, 0.01, parallel_min), one, "split from {parallel_min}");
        }
        assert_eq!(c.sample_by_arc_length(0.01), one);
    }

    #[test]
    fn long_curves_measured_in_halves_are_tightened_alike() {
        // A long zigzag with a pole inside every corner, some close enough to need tightening:
        // the same curve, tightening levels and rounds whichever way the samples are split.
        struct Poles(Vec<Point>);
        impl ClearanceField for Poles {
            fn clearance_m(&self, p: Point) -> f64 {
                // The poles lie along x in order, 2 m apart: only the nearest two can be nearest.
                let i = ((p.x / 2.0).round() as usize).min(self.0.len() - 1);
                let lo = i.saturating_sub(1);
                self.0[lo..(i + 2).min(self.0.len())].iter().map(|q| q.distance(p)).fold(f64::INFINITY, f64::min)
            }
            fn gradient(&self, _: Point) -> Vec2 {
                Vec2::ZERO
            }
        }
        let mut next = crate::prune::test_maps::unit_stream(0x1f83_d9ab_fb41_bd6bu64);
        let wp: Vec<Point> = (0..200).map(|i| Point::new(i as f64 * 2.0, if i % 2 == 0 { 0.0 } else { 2.0 })).collect();
        let poles = Poles(
            (0..200)
                .map(|i| {
                    let inside = if i % 2 == 0 { 0.3 } else { -0.3 };
                    Point::new(i as f64 * 2.0, wp[i].y + inside + (next() - 0.5) * 0.2)
                })
                .collect(),
        );
        let cfg = SplineConfig::default();
        let whole = smooth_split(&wp, &poles, 0.25, &cfg, usize::MAX).unwrap();
        assert!(whole.samples.len() > 10_000 && whole.tighten.iter().any(|&t| t > 0), "nothing to compare");
        for parallel_min in [2, 5000] {
            assert_eq!(
                smooth_split(&wp, &poles, 0.25, &cfg, parallel_min).unwrap(),
                whole,
                "split from {parallel_min}"
            );
        }
    }

    #[test]
    fn the_forward_span_walk_equals_the_search() {
        let pts: Vec<Point> = (0..12).map(|i| Point::new(i as f64, (i % 3) as f64)).collect();
        for c in [BSpline::clamped_uniform(&pts).unwrap(), BSpline::clamped_uniform(&pts[..3]).unwrap()] {
            let us: Vec<f64> = (0..=1000).map(|i| i as f64 / 1000.0).chain(c.knots().iter().copied()).collect();
            let mut k = c.degree();
            for &u in &us {
                k = c.span_after(k, u);
                assert_eq!(k, c.span(u), "u {u}");
            }
        }
    }

    #[test]
    fn degenerate_inputs() {
        let cfg = SplineConfig::default();
        assert!(matches!(smooth(&[], &Open, 0.0, &cfg), Err(SplineError::NoPoints)));
        let p = Point::new(1.0, 1.0);
        let same = smooth(&[p, p], &Open, 0.0, &cfg).unwrap();
        assert_eq!(same.samples.len(), 1);
        assert_eq!(same.length_m, 0.0);
        let bad = smooth(&[p, Point::new(f64::NAN, 0.0)], &Open, 0.0, &cfg);
        assert!(matches!(bad, Err(SplineError::NonFinite { index: 1, .. })));
        let tiny = SplineConfig { sample_spacing_m: 1e-9, ..cfg };
        assert!(matches!(
            smooth(&[p, Point::new(9.0, 9.0)], &Open, 0.0, &tiny),
            Err(SplineError::TooManySamples { .. })
        ));
        assert!(matches!(
            smooth(&[p], &Open, 0.0, &SplineConfig { sample_spacing_m: 0.0, ..cfg }),
            Err(SplineError::BadSpacing(_))
        ));
    }
}
