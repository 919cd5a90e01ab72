//! [`ObstacleSet`]: discs and axis-aligned boxes with an exact signed distance, a
//! [`ClearanceField`] that needs no grid (for tests, benchmarks and hand-made scenes).

use crate::distance::ClearanceField;
use crate::geom::{Point, Vec2};
use serde::{Deserialize, Serialize};

/// A disc obstacle.
///
/// # Units
/// Metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Disc {
    /// Centre, metres.
    pub center: Point,
    /// Radius, metres.
    pub radius_m: f64,
}

/// An axis-aligned box obstacle.
///
/// # Units
/// Metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    /// Corner with the smallest coordinates, metres.
    pub min: Point,
    /// Corner with the largest coordinates, metres.
    pub max: Point,
}

/// A disc obstacle moving at constant velocity, as the robot senses it at the start of the band
/// (time 0 = the band's start); the TEB predicts it at `center + velocity · t`
/// (teb_local_planner's constant-velocity model of `include_dynamic_obstacles`).
///
/// # Units
/// Metres, metres per second.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MovingDisc {
    /// Centre now, metres.
    pub center: Point,
    /// Velocity, m/s.
    pub velocity: Vec2,
    /// Radius, metres.
    pub radius_m: f64,
}

impl MovingDisc {
    /// Predicted centre after `t_s` seconds.
    ///
    /// # Units
    /// Seconds in, metres out.
    pub fn position_at(&self, t_s: f64) -> Point {
        self.center + self.velocity * t_s
    }

    /// True when every number is finite and the radius is not negative.
    pub fn is_valid(&self) -> bool {
        self.center.is_finite()
            && self.velocity.x.is_finite()
            && self.velocity.y.is_finite()
            && self.radius_m.is_finite()
            && self.radius_m >= 0.0
    }
}

/// A set of disc and box obstacles; clearance is the exact signed Euclidean distance to the
/// nearest one (negative inside), and the gradient is that distance's gradient.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ObstacleSet {
    /// Disc obstacles.
    pub discs: Vec<Disc>,
    /// Box obstacles.
    pub rects: Vec<Rect>,
}

impl ObstacleSet {
    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.discs.len() + self.rects.len()
    }

    /// True when there is no obstacle.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Signed distance to the nearest obstacle and its gradient; `(∞, 0)` when empty.
    ///
    /// # Units
    /// Metres and metres per metre.
    pub fn distance_and_gradient(&self, p: Point) -> (f64, Vec2) {
        self.distance_and_gradient_below(p, f64::INFINITY)
    }

    /// [`ObstacleSet::distance_and_gradient`] where the distance is below `limit_m`; `(∞, 0)`
    /// where it is not (obstacles farther than the limit cost no square root).
    ///
    /// # Units
    /// Metres and metres per metre.
    pub fn distance_and_gradient_below(&self, p: Point, limit_m: f64) -> (f64, Vec2) {
        // nearest disc first, without a square root for the discs that cannot be nearer: a disc
        // beats the best so far only if |v| < best + r, so |v|² ≥ (best + r)² (with a relative
        // margin far above rounding, so no candidate is ever skipped by it) rules it out
        let mut best = limit_m;
        let mut nearest: Option<(Vec2, f64)> = None;
        for d in &self.discs {
            let v = p - d.center;
            let reach = best + d.radius_m;
            if best.is_finite() && (reach <= 0.0 || v.length_squared() > reach * reach * (1.0 + 1e-9)) {
                continue;
            }
            let len = v.length();
            let s = len - d.radius_m;
            if s < best {
                best = s;
                nearest = Some((v, len));
            }
        }
        // at the exact centre any direction is a gradient; pick +x
        let grad = |(v, len): (Vec2, f64)| if len > 1e-12 { v / len } else { Vec2::X };
        let mut best = (best, nearest.map_or(Vec2::ZERO, grad));
        let mut found = nearest.is_some();
        for r in &self.rects {
            let c = Point::new(0.5 * (r.min.x + r.max.x), 0.5 * (r.min.y + r.max.y));
            let h = Vec2::new(0.5 * (r.max.x - r.min.x).abs(), 0.5 * (r.max.y - r.min.y).abs());
            let rel = p - c;
            let q = rel.abs() - h;
            let sgn = Vec2::new(if rel.x < 0.0 { -1.0 } else { 1.0 }, if rel.y < 0.0 { -1.0 } else { 1.0 });
            let (s, g) = if q.x > 0.0 || q.y > 0.0 {
                let o = q.max(Vec2::ZERO);
                let len = o.length();
                (len, (o / len) * sgn)
            } else if q.x > q.y {
                (q.x, Vec2::new(sgn.x, 0.0))
            } else {
                (q.y, Vec2::new(0.0, sgn.y))
            };
            if s < best.0 {
                best = (s, g);
                found = true;
            }
        }
        if found { best } else { (f64::INFINITY, Vec2::ZERO) }
    }
}

impl ClearanceField for ObstacleSet {
    fn clearance_m(&self, p: Point) -> f64 {
        self.distance_and_gradient(p).0
    }

    fn gradient(&self, p: Point) -> Vec2 {
        self.distance_and_gradient(p).1
    }

    fn clearance_and_gradient(&self, p: Point) -> (f64, Vec2) {
        self.distance_and_gradient(p)
    }

    fn clearance_and_gradient_below(&self, p: Point, limit_m: f64) -> (f64, Vec2) {
        self.distance_and_gradient_below(p, limit_m)
    }
}

/// An [`ObstacleSet`] with a bucket grid over its extent, so that a clearance query below a
/// limit (what the TEB's obstacle terms ask) looks only at the obstacles near the point and
/// costs the same however many obstacles the scene has — the role of teb_local_planner's
/// association of obstacles to poses by distance. Answers equal the set's own, bit for bit.
///
/// # Units
/// Metres.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct IndexedObstacles {
    set: ObstacleSet,
    origin: Point,
    cell_m: f64,
    reach_m: f64,
    width: usize,
    height: usize,
    /// Per cell, the obstacles within `reach_m` of the cell.
    cells: Vec<ObstacleSet>,
}

/// Most cells of an [`IndexedObstacles`] grid (the cells grow beyond that).
const MAX_INDEX_CELLS: usize = 1 << 16;

impl IndexedObstacles {
    /// Indexes `set` for queries below `reach_m` (larger limits fall back to the whole set)
    /// with square cells of about `cell_m`.
    pub fn new(set: &ObstacleSet, cell_m: f64, reach_m: f64) -> Self {
        let pmin = |a: Point, b: Point| Point::new(a.x.min(b.x), a.y.min(b.y));
        let pmax = |a: Point, b: Point| Point::new(a.x.max(b.x), a.y.max(b.y));
        let boxes: Vec<(Point, Point)> = set
            .discs
            .iter()
            .map(|d| (d.center - Vec2::splat(d.radius_m), d.center + Vec2::splat(d.radius_m)))
            .chain(set.rects.iter().map(|r| (pmin(r.min, r.max), pmax(r.min, r.max))))
            .collect();
        let valid = cell_m.is_finite() && cell_m > 0.0 && reach_m.is_finite() && reach_m >= 0.0;
        if boxes.is_empty() || !valid || boxes.iter().any(|(a, b)| !a.is_finite() || !b.is_finite()) {
            return IndexedObstacles { set: set.clone(), ..IndexedObstacles::default() };
        }
        let lo =
            boxes.iter().fold(Point::new(f64::INFINITY, f64::INFINITY), |m, b| pmin(m, b.0)) - Vec2::splat(reach_m);
        let hi = boxes.iter().fold(Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY), |m, b| pmax(m, b.1))
            + Vec2::splat(reach_m);
        let ext = hi - lo;
        let mut cell = cell_m;
        while (ext.x / cell).ceil() * (ext.y / cell).ceil() > MAX_INDEX_CELLS as f64 {
            cell *= 2.0;
        }
        let (width, height) = (((ext.x / cell).ceil() as usize).max(1), ((ext.y / cell).ceil() as usize).max(1));
        let mut cells = vec![ObstacleSet::default(); width * height];
        let span = |a: f64, b: f64, o: f64, n: usize| {
            let i0 = (((a - reach_m - o) / cell).floor().max(0.0) as usize).min(n - 1);
            let i1 = (((b + reach_m - o) / cell).floor().max(0.0) as usize).min(n - 1);
            i0..=i1
        };
        for (k, (a, b)) in boxes.iter().enumerate() {
            for y in span(a.y, b.y, lo.y, height) {
                for x in span(a.x, b.x, lo.x, width) {
                    let c = &mut cells[y * width + x];
                    match set.discs.get(k) {
                        Some(d) => c.discs.push(*d),
                        None => c.rects.push(set.rects[k - set.discs.len()]),
                    }
                }
            }
        }
        IndexedObstacles { set: set.clone(), origin: lo, cell_m: cell, reach_m, width, height, cells }
    }

    /// The indexed set.
    pub fn set(&self) -> &ObstacleSet {
        &self.set
    }

    /// The obstacles that can be within the reach of `p`, or None outside the grid.
    fn near(&self, p: Point) -> Option<&ObstacleSet> {
        let d = (p - self.origin) / self.cell_m;
        if !(d.x >= 0.0 && d.y >= 0.0) {
            return None;
        }
        let (x, y) = (d.x as usize, d.y as usize);
        (x < self.width && y < self.height).then(|| &self.cells[y * self.width + x])
    }
}

impl ClearanceField for IndexedObstacles {
    fn clearance_m(&self, p: Point) -> f64 {
        // an obstacle closer than the reach is listed in p's cell, so a nearest one found there
        // below the reach is the nearest of the whole set, at the same distance (the minimum of
        // the same per-obstacle distances); only points with nothing that close scan every
        // obstacle. The feasibility report asks this at four points per segment, which would
        // otherwise cost time linear in the number of obstacles for every one of them.
        if !self.cells.is_empty() {
            if let Some(near) = self.near(p) {
                let (d, _) = near.distance_and_gradient_below(p, self.reach_m);
                if d < self.reach_m {
                    return d;
                }
            }
        }
        self.set.clearance_m(p)
    }

    fn gradient(&self, p: Point) -> Vec2 {
        self.set.gradient(p)
    }

    fn clearance_and_gradient(&self, p: Point) -> (f64, Vec2) {
        self.set.clearance_and_gradient(p)
    }

    fn clearance_and_gradient_below(&self, p: Point, limit_m: f64) -> (f64, Vec2) {
        // every obstacle closer to p than the reach is listed in p's cell (it is closer than the
        // reach to the cell), and only those can be below a limit within the reach; outside the
        // grid nothing is within the reach
        if limit_m <= self.reach_m && !self.cells.is_empty() {
            return match self.near(p) {
                Some(near) => near.distance_and_gradient_below(p, limit_m),
                None if p.is_finite() => (f64::INFINITY, Vec2::ZERO),
                None => self.set.distance_and_gradient_below(p, limit_m),
            };
        }
        self.set.distance_and_gradient_below(p, limit_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_distances() {
        let s = ObstacleSet {
            discs: vec![Disc { center: Point::new(0.0, 0.0), radius_m: 1.0 }],
            rects: vec![Rect { min: Point::new(4.0, -1.0), max: Point::new(6.0, 1.0) }],
        };
        assert!((s.clearance_m(Point::new(2.0, 0.0)) - 1.0).abs() < 1e-12);
        assert!((s.clearance_m(Point::new(0.0, 0.5)) + 0.5).abs() < 1e-12);
        // corner region of the box: distance to (4, 1) from (3, 2) is √2 (disc is farther)
        assert!((s.clearance_m(Point::new(3.0, 2.0)) - 2f64.sqrt()).abs() < 1e-12);
        assert!((s.clearance_m(Point::new(5.0, 0.8)) + 0.2).abs() < 1e-12);
        assert_eq!(s.gradient(Point::new(5.0, 0.8)), Vec2::Y);
        let h = 1e-6;
        for p in [Point::new(3.0, 2.0), Point::new(2.0, 0.3), Point::new(5.1, 1.4), Point::new(4.5, -0.1)] {
            let g = s.gradient(p);
            let fx = (s.clearance_m(p + Vec2::X * h) - s.clearance_m(p - Vec2::X * h)) / (2.0 * h);
            let fy = (s.clearance_m(p + Vec2::Y * h) - s.clearance_m(p - Vec2::Y * h)) / (2.0 * h);
            assert!((g.x - fx).abs() < 1e-6 && (g.y - fy).abs() < 1e-6, "{p:?}");
        }
        assert_eq!(ObstacleSet::default().clearance_m(Point::ORIGIN), f64::INFINITY);
    }

    #[test]
    fn indexed_queries_equal_the_sets_own() {
        let discs: Vec<Disc> = (0..40)
            .map(|k| Disc {
                center: Point::new(0.37 * k as f64, (k as f64 * 1.3).sin()),
                radius_m: 0.05 + 0.01 * k as f64,
            })
            .collect();
        let rects = vec![Rect { min: Point::new(2.0, 1.5), max: Point::new(3.0, 2.5) }];
        let s = ObstacleSet { discs, rects };
        let idx = IndexedObstacles::new(&s, 0.5, 1.0);
        for i in 0..2000 {
            let p = Point::new(-2.0 + 0.0093 * i as f64, 3.5 * ((i * 7) as f64).cos());
            for limit in [0.05, 0.3, 1.0, 2.0, f64::INFINITY] {
                let want = s.distance_and_gradient_below(p, limit);
                let got = idx.clearance_and_gradient_below(p, limit);
                if want.0 < limit {
                    assert_eq!(got, want, "{p:?} below {limit}");
                } else {
                    assert!(got.0 >= limit, "{p:?}: {got:?} for {want:?} ≥ {limit}");
                }
            }
            assert_eq!(idx.clearance_m(p), s.clearance_m(p));
        }
        // no obstacles, or a bad cell size: the set's own answers
        let empty = IndexedObstacles::new(&ObstacleSet::default(), 0.5, 1.0);
        assert_eq!(empty.clearance_and_gradient_below(Point::ORIGIN, 0.5).0, f64::INFINITY);
        let bad = IndexedObstacles::new(&s, f64::NAN, 1.0);
        assert_eq!(
            bad.clearance_and_gradient_below(Point::ORIGIN, 0.5),
            s.distance_and_gradient_below(Point::ORIGIN, 0.5)
        );
    }

    #[test]
    fn pruned_queries_agree_with_brute_force() {
        let discs: Vec<Disc> = (0..12)
            .map(|k| Disc { center: Point::new(0.7 * k as f64, (k as f64).sin()), radius_m: 0.1 + 0.03 * k as f64 })
            .collect();
        let rects = vec![Rect { min: Point::new(2.0, 1.5), max: Point::new(3.0, 2.5) }];
        let s = ObstacleSet { discs: discs.clone(), rects: rects.clone() };
        // brute force: every obstacle's own exact distance, smallest wins
        let brute = |p: Point| {
            let d = discs.iter().map(|d| p.distance(d.center) - d.radius_m);
            let r = rects.iter().map(|r| {
                let q = Vec2::new((p.x - r.min.x).min(r.max.x - p.x), (p.y - r.min.y).min(r.max.y - p.y));
                if q.x >= 0.0 && q.y >= 0.0 { -q.x.min(q.y) } else { Vec2::new(q.x.min(0.0), q.y.min(0.0)).length() }
            });
            d.chain(r).fold(f64::INFINITY, f64::min)
        };
        for i in 0..400 {
            let p = Point::new(-1.0 + 0.023 * i as f64, 2.6 * ((i * 7) as f64).cos());
            let want = brute(p);
            let (d, g) = s.clearance_and_gradient(p);
            assert!((d - want).abs() < 1e-12, "{p:?}: {d} vs {want}");
            assert!((g.length() - 1.0).abs() < 1e-12);
            assert_eq!((s.clearance_m(p), s.gradient(p)), (d, g));
            for limit in [0.05, 0.3, 1.0] {
                let (db, gb) = s.clearance_and_gradient_below(p, limit);
                if want < limit {
                    assert_eq!((db, gb), (d, g), "{p:?} below {limit}");
                } else {
                    assert!(db >= limit, "{p:?}: {db} for a clearance {want} ≥ {limit}");
                }
            }
        }
    }
}
