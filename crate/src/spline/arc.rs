//! Arc length of a [`BSpline`]: a table per knot span, and samples at equal arc-length steps.
//!
//! Every knot span of positive width is turned into its power form ([`SpanPoly`]) once. A span
//! whose derivative keeps one direction and never reverses (a straight leg of the corner mode,
//! whatever the spacing of its control points) has the arc length `g(t)` of its cubic along that
//! direction in closed form, and a sample's parameter is the root of that cubic. Any other span
//! keeps a table of [`ARC_STEPS_PER_SPAN`] sub-intervals (half as many where its speed varies
//! by less than a factor of 2) integrated by the five-point Gauss–Legendre rule, and a sample's
//! parameter solves `s(u) = s` by Newton steps from a cubic Hermite guess (the table holds the
//! speed at its nodes), the steps after the first integrating only the short stretch they move.

use super::{ARC_STEPS_PER_SPAN, BSpline, GL_W, GL_X, Sample, eval_in_span};
use crate::geom::{Point, Vec2};
use crate::threads;

/// Samples from which a curve is sampled in two halves side by side (see [`threads::join`]):
/// a sample costs about a quarter of a microsecond, so this is a few milliseconds of work.
const PARALLEL_MIN_SAMPLES: usize = 8_192;

/// Knot spans from which a curve's arc-length table is built in two halves side by side (about
/// half a microsecond a span: a millisecond of work).
const PARALLEL_MIN_SPANS: usize = 2_048;

/// Three-point Gauss–Legendre rule on [-1, 1] (exact for degree 5): for the short stretches a
/// Newton step moves, where it is exact to rounding.
const GL3_X: [f64; 3] = [0.0, -0.774_596_669_241_483_4, 0.774_596_669_241_483_4];
const GL3_W: [f64; 3] = [8.0 / 9.0, 5.0 / 9.0, 5.0 / 9.0];

/// Relative size of the component of a span's coefficients across its chord below which the
/// span counts as straight: the arc length then differs from the chord's by the square of it.
const STRAIGHT_TOL: f64 = 1e-9;

/// Sub-intervals of the arc-length table of a bending span whose speed varies little.
const COARSE_STEPS: usize = 8;

/// One knot span of a curve in power form: with `t = (u − a) / h` in `[0, 1]`, the point is
/// `c0 + c1 t + c2 t² + c3 t³`. Horner's rule on it costs a few multiplications where de Boor's
/// algorithm costs six divisions, which is what sampling a long curve spends its time on.
#[derive(Clone, Copy, Debug)]
pub(super) struct SpanPoly {
    /// The span's first parameter.
    a: f64,
    /// One over the span's parameter width.
    inv_h: f64,
    /// Power-form coefficients in `t`.
    ///
    /// # Units
    /// Metres.
    c: [Vec2; 4],
}

impl SpanPoly {
    /// The local parameter of `u`.
    fn t(&self, u: f64) -> f64 {
        (u - self.a) * self.inv_h
    }

    fn point(&self, t: f64) -> Vec2 {
        let c = &self.c;
        ((c[3] * t + c[2]) * t + c[1]) * t + c[0]
    }

    /// dC/du at local parameter `t`.
    fn d1(&self, t: f64) -> Vec2 {
        let c = &self.c;
        ((c[3] * (3.0 * t) + c[2] * 2.0) * t + c[1]) * self.inv_h
    }

    /// d²C/du² at local parameter `t`.
    fn d2(&self, t: f64) -> Vec2 {
        let c = &self.c;
        (c[3] * (6.0 * t) + c[2] * 2.0) * (self.inv_h * self.inv_h)
    }

    /// |dC/du| at `u`.
    fn speed(&self, u: f64) -> f64 {
        self.d1(self.t(u)).length()
    }

    /// ∫ₐᵇ |C′(u)| du by the five-point Gauss–Legendre rule.
    fn speed_integral(&self, a: f64, b: f64) -> f64 {
        let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
        GL_X.iter().zip(GL_W).map(|(x, w)| w * self.speed(m + h * x)).sum::<f64>() * h
    }

    /// ∫ₐᵇ |C′(u)| du by the three-point rule, for stretches far shorter than the span.
    fn short_speed_integral(&self, a: f64, b: f64) -> f64 {
        let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
        GL3_X.iter().zip(GL3_W).map(|(x, w)| w * self.speed(m + h * x)).sum::<f64>() * h
    }

    /// The span as a straight run, when it is one: `C(t) = c0 + e·g(t)` with `e` a unit vector and
    /// `g(t) = g1 t + g2 t² + g3 t³` non-decreasing on `[0, 1]`, so that its arc length from the
    /// span's start is `g(t)`. `None` for a span that bends or turns back.
    fn as_line(&self) -> Option<Line> {
        let c = &self.c;
        let chord = c[1] + c[2] + c[3];
        let len = chord.length();
        let scale = c[1].length().max(c[2].length()).max(c[3].length());
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        let e = chord / len;
        if [c[1], c[2], c[3]].iter().any(|v| e.perp_dot(*v).abs() > STRAIGHT_TOL * scale) {
            return None;
        }
        let g = [e.dot(c[1]), e.dot(c[2]), e.dot(c[3])];
        // g'(t) = g1 + 2 g2 t + 3 g3 t² must not go below 0 (beyond rounding) on [0, 1].
        let slope = |t: f64| g[0] + (2.0 * g[1] + 3.0 * g[2] * t) * t;
        let mut lowest = slope(0.0).min(slope(1.0));
        if g[2] != 0.0 {
            let t = -g[1] / (3.0 * g[2]);
            if t > 0.0 && t < 1.0 {
                lowest = lowest.min(slope(t));
            }
        }
        (lowest >= -STRAIGHT_TOL * scale).then_some(Line { g, len })
    }
}

/// A straight span's arc length along its direction (see [`SpanPoly::as_line`]).
#[derive(Clone, Copy, Debug)]
struct Line {
    /// Coefficients of `g(t) = g1 t + g2 t² + g3 t³`.
    ///
    /// # Units
    /// Metres.
    g: [f64; 3],
    /// `g(1)`, the span's length.
    ///
    /// # Units
    /// Metres.
    len: f64,
}

impl Line {
    /// The `t ∈ [0, 1]` with `g(t) = target`: Newton steps on the cubic from an inverse cubic
    /// Hermite guess, kept inside a bracket that bisection shrinks where a step would leave it
    /// (near a stop, where `g′` vanishes). Done when `g(t) − target` is down to the rounding of
    /// its own evaluation, or when the last Newton step was so short that the error it leaves
    /// (its square times `|g″| / 2g′`) is below an ulp of `t`.
    fn solve(&self, target: f64) -> f64 {
        let [g1, g2, g3] = self.g;
        let len = self.len;
        if len.is_nan() || len <= 0.0 || target <= 0.0 {
            return 0.0;
        }
        if target >= len {
            return 1.0;
        }
        let slope = |t: f64| (3.0 * g3 * t + 2.0 * g2) * t + g1;
        let (v0, v1) = (g1, slope(1.0));
        let w = target / len;
        // t(w) with t(0) = 0, t(1) = 1 and dt/dw = len / g′ at both ends.
        let hermite = if v0 > 0.1 * len && v1 > 0.1 * len {
            let (w2, w3) = (w * w, w * w * w);
            (w3 - 2.0 * w2 + w) * (len / v0) + (-2.0 * w3 + 3.0 * w2) + (w3 - w2) * (len / v1)
        } else {
            w
        };
        let mut t = if hermite > 0.0 && hermite < 1.0 { hermite } else { w };
        let bend = g2.abs() + 3.0 * g3.abs();
        let tol_f = 8.0 * f64::EPSILON * (g1.abs() + g2.abs() + g3.abs() + target);
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..100 {
            let f = ((g3 * t + g2) * t + g1) * t - target;
            if f.abs() <= tol_f {
                return t;
            }
            if f < 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let d = slope(t);
            let newton = t - f / d;
            if d > 0.0 && newton > lo && newton < hi {
                let step = newton - t;
                if step * step * bend <= 1e-17 * d {
                    return newton;
                }
                t = newton;
            } else {
                t = 0.5 * (lo + hi);
                if hi - lo <= 4.0 * f64::EPSILON {
                    return t;
                }
            }
        }
        t
    }
}

/// How the arc length grows over one span.
#[derive(Clone, Copy, Debug)]
enum Shape {
    /// A straight span: closed form.
    Line(Line),
    /// A bending span: its table of `steps` sub-intervals starts at node `first` of
    /// [`ArcTable`]'s nodes.
    Curve { first: usize, steps: usize },
}

/// One knot span of positive width with its arc length.
#[derive(Clone, Copy, Debug)]
struct ArcSpan {
    poly: SpanPoly,
    /// The span's parameter range.
    u_a: f64,
    u_b: f64,
    /// Arc length from the curve's start at `u_a` and `u_b`.
    ///
    /// # Units
    /// Metres.
    s_a: f64,
    s_b: f64,
    shape: Shape,
}

impl ArcSpan {
    /// The heading of a straight span (the direction of its chord), `None` for a bending one.
    ///
    /// # Units
    /// Radians.
    fn line_heading(&self) -> Option<f64> {
        match self.shape {
            Shape::Line(_) => {
                let c = &self.poly.c;
                let chord = c[1] + c[2] + c[3];
                Some(chord.y.atan2(chord.x))
            }
            Shape::Curve { .. } => None,
        }
    }
}

/// The arc-length table of a curve (see [`BSpline::arc_table`]).
pub(super) struct ArcTable {
    /// The spans of positive width, in order.
    spans: Vec<ArcSpan>,
    /// For each bending span, its steps + 1 nodes `(u, s, speed)`: equally spaced
    /// parameters, the arc length there, and `|dC/du|` there.
    nodes: Vec<(f64, f64, f64)>,
}

impl ArcTable {
    /// The curve's total length.
    ///
    /// # Units
    /// Metres.
    pub(super) fn total(&self) -> f64 {
        self.spans.last().map_or(0.0, |s| s.s_b)
    }

    /// The parameter of arc length `s` (`s_a ≤ s ≤ s_b`) in `span`.
    fn invert(&self, span: &ArcSpan, s: f64) -> f64 {
        match span.shape {
            Shape::Line(line) => {
                let t = line.solve(s - span.s_a);
                span.u_a + (span.u_b - span.u_a) * t
            }
            Shape::Curve { first, steps } => {
                let nodes = &self.nodes[first..=first + steps];
                // The first interval whose end reaches s (as the table walk of the samples does).
                let j = nodes[1..].partition_point(|n| n.1 < s).min(steps - 1);
                let ((u0, s0, v0), (u1, s1, v1)) = (nodes[j], nodes[j + 1]);
                invert_in_interval(&span.poly, (u0, s0, v0), (u1, s1, v1), s)
            }
        }
    }
}

/// The `u ∈ [u0, u1]` with `s(u) = s` inside one table interval of a bending span.
fn invert_in_interval(poly: &SpanPoly, n0: (f64, f64, f64), n1: (f64, f64, f64), s: f64) -> f64 {
    let ((u0, s0, v0), (u1, s1, v1)) = (n0, n1);
    let (du, ds) = (u1 - u0, s1 - s0);
    if ds.is_nan() || ds <= 0.0 {
        return u0;
    }
    let w = ((s - s0) / ds).clamp(0.0, 1.0);
    let linear = u0 + du * w;
    // Cubic Hermite in s: u(s0) = u0, u(s1) = u1, du/ds = 1/speed at both ends.
    let mut u = if v0 > 1e-12 && v1 > 1e-12 {
        let (w2, w3) = (w * w, w * w * w);
        let h = (2.0 * w3 - 3.0 * w2 + 1.0) * u0
            + (w3 - 2.0 * w2 + w) * (ds / v0)
            + (-2.0 * w3 + 3.0 * w2) * u1
            + (w3 - w2) * (ds / v1);
        if h >= u0 && h <= u1 { h } else { linear }
    } else {
        linear
    };
    // Newton steps on s(u) − s = 0; `err` is kept equal to s(u) − s. Where the speed changes
    // much inside the interval (near a cusp) the integrand is far from a low-degree polynomial:
    // every step then integrates from the node with the table's own rule.
    let smooth = v0.min(v1) >= 0.5 * v0.max(v1);
    let mut err = s0 + poly.speed_integral(u0, u) - s;
    for _ in 0..8 {
        let speed = poly.speed(u);
        if speed < 1e-12 {
            break;
        }
        let next = (u - err / speed).clamp(u0, u1);
        let step = next - u;
        if step == 0.0 {
            break;
        }
        // A step this small leaves an error of the order of its square: below rounding.
        if step.abs() <= 1e-9 * du {
            u = next;
            break;
        }
        err += if smooth && step.abs() <= 1e-3 * du {
            poly.short_speed_integral(u, next)
        } else {
            s0 + poly.speed_integral(u0, next) - s - err
        };
        u = next;
    }
    u
}

impl BSpline {
    /// The polynomial of knot span `k` (`knots[k] < knots[k + 1]`) in power form, from the curve
    /// and its derivatives at the span's ends (de Boor's algorithm in that span).
    fn span_poly(&self, k: usize) -> SpanPoly {
        let (p, len) = (self.degree, self.knots.len());
        let (a, b) = (self.knots[k], self.knots[k + 1]);
        let h = b - a;
        // A cubic span whose six knots are all interior ones is the uniform matrix form (Eq. 5)
        // whatever the knot width: its coefficients without de Boor's divisions.
        if p == 3 && k >= p + 2 && k + 3 <= self.control.len() {
            let q = &self.control[k - 3..=k];
            let c0 = (q[0] + q[1] * 4.0 + q[2]) * (1.0 / 6.0);
            let c1 = (q[2] - q[0]) * 0.5;
            let c2 = (q[0] - q[1] * 2.0 + q[2]) * 0.5;
            let c3 = (q[3] - q[0] + (q[1] - q[2]) * 3.0) * (1.0 / 6.0);
            return SpanPoly { a, inv_h: 1.0 / h, c: [c0, c1, c2, c3] };
        }
        let c0 = eval_in_span(p, &self.control, &self.knots, a, k);
        let c1 = if p >= 1 { eval_in_span(p - 1, &self.d1, &self.knots[1..len - 1], a, k - 1) * h } else { Vec2::ZERO };
        let (c2, c3) = if p >= 2 {
            let knots = &self.knots[2..len - 2];
            let (s0, s1) =
                (eval_in_span(p - 2, &self.d2, knots, a, k - 2), eval_in_span(p - 2, &self.d2, knots, b, k - 2));
            (s0 * (0.5 * h * h), (s1 - s0) * (h * h / 6.0))
        } else {
            (Vec2::ZERO, Vec2::ZERO)
        };
        SpanPoly { a, inv_h: 1.0 / h, c: [c0, c1, c2, c3] }
    }

    /// The arc-length table: every span of positive width with its arc length, straight spans in
    /// closed form, bending ones by [`ARC_STEPS_PER_SPAN`] (or [`COARSE_STEPS`]) Gauss–Legendre
    /// sub-intervals.
    pub(super) fn arc_table(&self) -> ArcTable {
        self.arc_table_split(PARALLEL_MIN_SPANS)
    }

    /// [`BSpline::arc_table`], in two halves of the knot spans side by side from `parallel_min`
    /// spans: the second half's arc lengths are measured from its own start and then offset by
    /// the first half's total (the same table up to the rounding of that one addition, and the
    /// same in the browser, which builds the two halves in turn).
    pub(super) fn arc_table_split(&self, parallel_min: usize) -> ArcTable {
        let n = self.control.len();
        let spans = n.saturating_sub(self.degree);
        if spans < parallel_min.max(2) {
            return self.arc_table_of(self.degree..n);
        }
        let mid = self.degree + spans / 2;
        let (mut table, rest) = threads::join(|| self.arc_table_of(self.degree..mid), || self.arc_table_of(mid..n));
        let (offset, first) = (table.total(), table.nodes.len());
        table.spans.extend(rest.spans.into_iter().map(|mut sp| {
            sp.s_a += offset;
            sp.s_b += offset;
            if let Shape::Curve { first: f, steps } = sp.shape {
                sp.shape = Shape::Curve { first: f + first, steps };
            }
            sp
        }));
        table.nodes.extend(rest.nodes.into_iter().map(|(u, s, v)| (u, s + offset, v)));
        table
    }

    /// The table of the knot spans `ks` (span k = [knots[k], knots[k + 1]]), arc length from
    /// the first one's start.
    fn arc_table_of(&self, ks: std::ops::Range<usize>) -> ArcTable {
        let mut table = ArcTable { spans: Vec::with_capacity(ks.len()), nodes: Vec::new() };
        let mut s = 0.0;
        for k in ks {
            let (a, b) = (self.knots[k], self.knots[k + 1]);
            if b <= a {
                continue;
            }
            let poly = self.span_poly(k);
            let s_a = s;
            let shape = match poly.as_line() {
                Some(line) => {
                    s += line.len;
                    Shape::Line(line)
                }
                None => {
                    // Half the sub-intervals where the speed stays within a factor of 2 over the
                    // span (at the nodes of the coarse table): the five-point rule is then exact
                    // to rounding on an eighth of the span. Elsewhere (near a cusp) all of them.
                    let coarse: Vec<f64> =
                        (0..=COARSE_STEPS).map(|i| poly.speed(a + (b - a) * i as f64 / COARSE_STEPS as f64)).collect();
                    let (lo, hi) = coarse.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
                    let steps = if lo >= 0.5 * hi { COARSE_STEPS } else { ARC_STEPS_PER_SPAN };
                    let first = table.nodes.len();
                    table.nodes.push((a, s, coarse[0]));
                    let mut prev_u = a;
                    for i in 1..=steps {
                        let u = a + (b - a) * i as f64 / steps as f64;
                        s += poly.speed_integral(prev_u, u);
                        prev_u = u;
                        let v =
                            coarse.get(i).filter(|_| steps == COARSE_STEPS).copied().unwrap_or_else(|| poly.speed(u));
                        table.nodes.push((u, s, v));
                    }
                    Shape::Curve { first, steps }
                }
            };
            table.spans.push(ArcSpan { poly, u_a: a, u_b: b, s_a, s_b: s, shape });
        }
        table
    }

    /// Samples at equal arc-length steps (see [`BSpline::sample_by_arc_length`]).
    pub(super) fn samples_from_table(&self, table: &ArcTable, spacing_m: f64) -> Vec<Sample> {
        self.samples_split(table, spacing_m, PARALLEL_MIN_SAMPLES)
    }

    /// [`BSpline::samples_from_table`], in two halves side by side from `parallel_min` samples.
    pub(super) fn samples_split(&self, table: &ArcTable, spacing_m: f64, parallel_min: usize) -> Vec<Sample> {
        let total = table.total();
        // `line`: the heading of the straight span the sample lies on. There the curve keeps one
        // direction (to within `STRAIGHT_TOL`), so its heading is that direction's and its
        // curvature 0: one `atan2` a span instead of one a sample (a fifth of a sample's cost),
        // and no curvature made of rounding noise divided by a small speed near a stop.
        let sample = |poly: Option<&SpanPoly>, line: Option<f64>, u: f64, s: f64| {
            let (v, pos) = match poly {
                Some(poly) => {
                    let t = poly.t(u);
                    (poly.d1(t), poly.point(t))
                }
                None => (self.first_derivative(u), self.point(u).to_vec2()),
            };
            let speed = v.length();
            let (heading_rad, curvature_per_m) = match line {
                Some(h) => (if speed > 1e-12 { h } else { f64::NAN }, (speed >= 1e-9).then_some(0.0)),
                None => {
                    let a = match poly {
                        Some(poly) => poly.d2(poly.t(u)),
                        None => self.second_derivative(u),
                    };
                    (
                        if speed > 1e-12 { v.y.atan2(v.x) } else { f64::NAN },
                        if speed < 1e-9 { None } else { Some(v.perp_dot(a) / (speed * speed * speed)) },
                    )
                }
            };
            Sample { u, s_m: s, pos: Point::new(pos.x, pos.y), heading_rad, curvature_per_m }
        };
        let first = table.spans.first().map(|s| &s.poly);
        if total.is_nan() || total <= 0.0 || spacing_m.is_nan() || spacing_m <= 0.0 || table.spans.is_empty() {
            return vec![sample(first, None, 0.0, 0.0)];
        }
        let count = (total / spacing_m).ceil().max(1.0) as usize;
        let at = |i: usize| total * i as f64 / count as f64;
        // Samples `lo..hi` (of 0..=count): each depends on its own arc length alone, so any
        // split gives the same samples, bit for bit.
        // The first run gets room for every sample, so the second's are appended without a
        // reallocation (which would hold both copies at once).
        let run = |lo: usize, hi: usize| {
            let mut out = Vec::with_capacity(if lo == 0 { count + 1 } else { hi - lo });
            let last = table.spans.len() - 1;
            // The first span whose end reaches the first sample's arc length (ends never
            // decrease), then walked forward.
            let mut idx = table.spans[..last].partition_point(|sp| sp.s_b < at(lo));
            let mut line = table.spans[idx].line_heading();
            for i in lo..hi {
                let s = at(i);
                let from = idx;
                while idx < last && table.spans[idx].s_b < s {
                    idx += 1;
                }
                let span = &table.spans[idx];
                if idx != from {
                    line = span.line_heading();
                }
                let u = if i == count { 1.0 } else { table.invert(span, s) };
                out.push(sample(Some(&span.poly), line, u, s));
            }
            out
        };
        if count < parallel_min {
            return run(0, count + 1);
        }
        let mid = count.div_ceil(2);
        let (mut out, rest) = threads::join(|| run(0, mid), || run(mid, count + 1));
        out.extend(rest);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::{SplineConfig, control_polygon};
    use super::*;

    #[test]
    fn straight_legs_keep_their_direction_and_zero_curvature() {
        // An L of two long legs: the corner-mode curve runs along each leg, straight, outside its
        // one transition. There every sample's heading is the leg's own direction and its
        // curvature exactly 0; inside the transition it turns through the corner.
        let (a, b, c) = (Point::new(1.0, 2.0), Point::new(7.0, 5.0), Point::new(4.0, 11.0));
        let wp = [a, b, c];
        let (ctrl, _) = control_polygon(&wp, &[0, 0, 0], &SplineConfig::default());
        let curve = BSpline::clamped_uniform(&ctrl).unwrap();
        let table = curve.arc_table();
        let samples = curve.samples_from_table(&table, 0.01);
        let dir = |p: Point, q: Point| (q.y - p.y).atan2(q.x - p.x);
        let (first, second) = (dir(a, b), dir(b, c));
        let (mut on_first, mut on_second, mut turning) = (0, 0, 0);
        for smp in &samples {
            let span = &table.spans[table.spans.partition_point(|sp| sp.s_b < smp.s_m).min(table.spans.len() - 1)];
            match span.line_heading() {
                Some(_) => {
                    assert_eq!(smp.curvature_per_m, Some(0.0), "at s = {}", smp.s_m);
                    let near = |h: f64| (smp.heading_rad - h).abs() < 1e-12;
                    assert!(near(first) || near(second), "heading {} at s = {}", smp.heading_rad, smp.s_m);
                    if near(first) { on_first += 1 } else { on_second += 1 }
                }
                None => {
                    turning += 1;
                    assert!(smp.curvature_per_m.is_some_and(|k| k != 0.0), "at s = {}", smp.s_m);
                }
            }
        }
        assert!(on_first > 100 && on_second > 100 && turning > 10, "{on_first} / {on_second} / {turning}");
    }

    #[test]
    fn an_arc_table_built_in_halves_agrees_with_one_built_whole() {
        // A long corner-mode curve: split at different spans, the same spans and nodes, arc
        // lengths equal to the rounding of the one offset, and samples within that of each other.
        let mut next = crate::prune::test_maps::unit_stream(0x3c6e_f372_fe94_f82bu64);
        let wp: Vec<Point> =
            (0..400).map(|i| Point::new(i as f64 * 0.4 + next() * 0.3, (i % 3) as f64 * 0.7 + next() * 0.3)).collect();
        let (ctrl, _) = control_polygon(&wp, &vec![0u32; wp.len()], &SplineConfig::default());
        let c = BSpline::clamped_uniform(&ctrl).unwrap();
        let whole = c.arc_table_split(usize::MAX);
        let whole_samples = c.samples_split(&whole, 0.01, usize::MAX);
        for parallel_min in [2, 100, ctrl.len() - 4] {
            let split = c.arc_table_split(parallel_min);
            assert_eq!(split.spans.len(), whole.spans.len());
            assert_eq!(split.nodes.len(), whole.nodes.len());
            let tol = 1e-12 * whole.total();
            for (a, b) in split.spans.iter().zip(&whole.spans) {
                assert_eq!((a.u_a, a.u_b), (b.u_a, b.u_b));
                assert!((a.s_a - b.s_a).abs() <= tol && (a.s_b - b.s_b).abs() <= tol, "split from {parallel_min}");
            }
            for (a, b) in split.nodes.iter().zip(&whole.nodes) {
                assert!(a.0 == b.0 && a.2 == b.2 && (a.1 - b.1).abs() <= tol, "split from {parallel_min}");
            }
            let samples = c.samples_split(&split, 0.01, usize::MAX);
            assert_eq!(samples.len(), whole_samples.len());
            for (a, b) in samples.iter().zip(&whole_samples) {
                assert!(a.pos.distance(b.pos) <= 1e-9 && (a.s_m - b.s_m).abs() <= tol, "split from {parallel_min}");
            }
        }
    }
}
