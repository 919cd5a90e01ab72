//! The true world the simulated robot lives in: the static map, static obstacles the planner's map
//! does not contain (optionally appearing at a given time, the paper's Fig. 8), and disc obstacles
//! moving at constant velocity.
//!
//! The world answers two questions exactly: where a lidar ray first meets an obstacle
//! ([`World::cast`], a cell walk after Amanatides & Woo, "A Fast Voxel Traversal Algorithm", 1987,
//! plus a ray–circle test per moving disc), and how far a point is from the nearest obstacle
//! surface ([`World::clearance_m`], the exact distance to the blocked cell squares, narrowed down
//! with the exact distance transform, and to the moving discs). Collisions are judged on these
//! answers, never on the robot's own belief.

use crate::distance::DistanceField;
use crate::geom::{Cell, Point, Pose, Vec2};
use crate::grid::{GridFrame, OccupancyGrid};
use crate::robot::Footprint;
use serde::{Deserialize, Serialize};

/// A static obstacle unknown to the planner's map: a rectangle of cells, a list of cells, or both,
/// present in the true world from `appear_s` on.
///
/// In scenario files: `{"rect": [x, y, w, h]}` (top-left cell, width and height in cells),
/// `{"cells": [[x, y], ...]}`, and optionally `"appear_s": 12.5`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct UnknownObstacle {
    /// `[x, y, w, h]`: the `w × h` cells whose top-left cell is `(x, y)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rect: Option<[i32; 4]>,
    /// Single cells `[x, y]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub cells: Vec<[i32; 2]>,
    /// Time from which the obstacle exists (0 = from the start).
    ///
    /// # Units
    /// Seconds of simulated time.
    pub appear_s: f64,
}

impl UnknownObstacle {
    /// Every cell of the obstacle (rectangle first, then the listed cells).
    pub fn cell_list(&self) -> Vec<Cell> {
        let mut out = Vec::new();
        if let Some([x, y, w, h]) = self.rect {
            for yy in y..y.saturating_add(h.max(0)) {
                for xx in x..x.saturating_add(w.max(0)) {
                    out.push(Cell::new(xx, yy));
                }
            }
        }
        out.extend(self.cells.iter().map(|&[x, y]| Cell::new(x, y)));
        out
    }
}

/// A disc moving at constant velocity: present from `appear_s` on, at rest at `start_m` until
/// `start_s`, then moving with `velocity_mps`, and at rest again from `stop_s` (if given).
///
/// # Units
/// Metres, metres per second, seconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MovingObstacle {
    /// Position at time 0, `[x, y]` in metres (world frame, y up).
    pub start_m: [f64; 2],
    /// Velocity `[vx, vy]`, m/s.
    pub velocity_mps: [f64; 2],
    /// Disc radius, m.
    pub radius_m: f64,
    /// When the motion starts, s.
    pub start_s: f64,
    /// When the motion stops, s (`None`: never).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop_s: Option<f64>,
    /// From when the disc exists, s (default 0: from the start; before it, rays pass and nothing
    /// collides with it).
    pub appear_s: f64,
}

impl Default for MovingObstacle {
    fn default() -> Self {
        Self { start_m: [0.0, 0.0], velocity_mps: [0.0, 0.0], radius_m: 0.2, start_s: 0.0, stop_s: None, appear_s: 0.0 }
    }
}

impl MovingObstacle {
    /// Centre of the disc at time `t_s`.
    ///
    /// # Units
    /// Seconds in, metres out.
    pub fn position(&self, t_s: f64) -> Point {
        let end = self.stop_s.unwrap_or(f64::INFINITY).max(self.start_s);
        let moving = (t_s.min(end) - self.start_s).max(0.0);
        Point::new(self.start_m[0] + self.velocity_mps[0] * moving, self.start_m[1] + self.velocity_mps[1] * moving)
    }

    fn is_valid(&self) -> bool {
        let [vx, vy] = self.velocity_mps;
        self.start_m.iter().chain(&self.velocity_mps).all(|v| v.is_finite())
            && vx.hypot(vy) <= MAX_OBSTACLE_SPEED_MPS
            && self.radius_m.is_finite()
            && self.radius_m >= 0.0
            && self.start_s.is_finite()
            && self.stop_s.is_none_or(f64::is_finite)
            && self.appear_s.is_finite()
    }

    /// Whether the disc exists at time `t_s`.
    pub fn is_present(&self, t_s: f64) -> bool {
        self.appear_s <= t_s
    }
}

/// What stopped a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RayHit {
    /// A blocked cell of the static world.
    Cell(Cell),
    /// Moving obstacle number `i`.
    Moving(usize),
}

/// What appeared in the world when its clock moved on ([`World::advance`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Appeared {
    /// Cells of unknown obstacles that became blocked.
    pub cells: Vec<Cell>,
    /// Indices (into [`World::moving`]) of moving obstacles that came into existence.
    pub moving: Vec<usize>,
}

impl Appeared {
    /// True when nothing appeared.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty() && self.moving.is_empty()
    }
}

/// The true world at one moment of simulated time.
#[derive(Clone, Debug)]
pub struct World {
    frame: GridFrame,
    grid: OccupancyGrid,
    field: DistanceField,
    /// Unknown obstacles not yet in `grid`, ordered by appearance time.
    pending: Vec<(f64, Vec<Cell>)>,
    moving: Vec<MovingObstacle>,
    /// Per moving obstacle, whether it exists by `time_s` (to report each appearance once).
    present: Vec<bool>,
    time_s: f64,
}

/// The fastest a moving obstacle may go, in scenario files and on the page alike (a fast car;
/// anything faster crosses a map between two ticks).
///
/// # Units
/// Metres per second.
pub const MAX_OBSTACLE_SPEED_MPS: f64 = 50.0;

/// Why a world could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorldError {
    /// A moving obstacle with a NaN, infinite or negative number.
    #[error(
        "moving obstacle {} (of dynamic_obstacles, from 1) has a non-finite position/velocity/time, a negative radius or a speed over {MAX_OBSTACLE_SPEED_MPS} m/s; fix it in the scenario",
        .index + 1
    )]
    BadMovingObstacle {
        /// 0-based index in the scenario's list.
        index: usize,
    },
    /// An unknown obstacle with a non-finite appearance time.
    #[error("unknown obstacle {} (of unknown_obstacles, from 1) has appear_s = {value}; give a finite time in seconds", .index + 1)]
    BadAppearTime {
        /// 0-based index in the scenario's list.
        index: usize,
        /// The value given.
        value: f64,
    },
    /// The frame's cell size cannot place the map.
    #[error("the map resolution is {0} m per cell; it must be a positive number")]
    BadResolution(f64),
}

impl World {
    /// The world of `map` (the static map the planner also knows) plus obstacles it does not know.
    /// Cells of `unknown` outside the map are ignored.
    pub fn new(
        map: &OccupancyGrid,
        frame: GridFrame,
        unknown: &[UnknownObstacle],
        moving: &[MovingObstacle],
    ) -> Result<Self, WorldError> {
        if !(frame.resolution_m.is_finite() && frame.resolution_m > 0.0) {
            return Err(WorldError::BadResolution(frame.resolution_m));
        }
        if let Some(index) = moving.iter().position(|m| !m.is_valid()) {
            return Err(WorldError::BadMovingObstacle { index });
        }
        for (index, u) in unknown.iter().enumerate() {
            if !u.appear_s.is_finite() {
                return Err(WorldError::BadAppearTime { index, value: u.appear_s });
            }
        }
        let mut w = World {
            frame,
            grid: map.clone(),
            field: DistanceField::default(),
            pending: Vec::with_capacity(unknown.len()),
            moving: Vec::with_capacity(moving.len()),
            present: Vec::with_capacity(moving.len()),
            time_s: f64::NEG_INFINITY,
        };
        for u in unknown {
            w.schedule(u);
        }
        for m in moving {
            w.moving.push(*m);
            w.present.push(false);
        }
        w.advance(0.0);
        w.field = DistanceField::compute(&w.grid, frame);
        Ok(w)
    }

    /// Queues an unknown obstacle behind every one due at the same time or earlier, so that
    /// obstacles added one by one keep the order of a list given at once.
    fn schedule(&mut self, u: &UnknownObstacle) {
        let cells: Vec<Cell> = u.cell_list().into_iter().filter(|&c| self.grid.in_bounds(c)).collect();
        let at = self.pending.partition_point(|(t, _)| *t <= u.appear_s);
        self.pending.insert(at, (u.appear_s, cells));
    }

    /// Adds a static obstacle while the world runs: it appears at its `appear_s`, or at once
    /// ([`World::advance`] to the current time) when that is not later than now. Cells off the
    /// map are ignored. The result is the same as if the obstacle had been given to
    /// [`World::new`].
    pub fn add_unknown(&mut self, u: &UnknownObstacle) -> Result<Appeared, WorldError> {
        if !u.appear_s.is_finite() {
            return Err(WorldError::BadAppearTime { index: self.pending.len(), value: u.appear_s });
        }
        self.schedule(u);
        Ok(self.advance(self.time_s))
    }

    /// Adds a moving obstacle while the world runs (times are absolute: it exists from its
    /// `appear_s`, or from now if that has passed). Returns what appeared now.
    pub fn add_moving(&mut self, m: &MovingObstacle) -> Result<Appeared, WorldError> {
        if !m.is_valid() {
            return Err(WorldError::BadMovingObstacle { index: self.moving.len() });
        }
        self.moving.push(*m);
        self.present.push(false);
        Ok(self.advance(self.time_s))
    }

    /// Moves the world's clock to `t_s`, adding every unknown obstacle due by then. Returns the
    /// cells that appeared (empty when nothing changed).
    pub fn advance_to(&mut self, t_s: f64) -> Vec<Cell> {
        self.advance(t_s).cells
    }

    /// Moves the world's clock to `t_s`: every unknown obstacle due by then is added, every
    /// moving obstacle whose time has come exists. Returns what appeared.
    pub fn advance(&mut self, t_s: f64) -> Appeared {
        self.time_s = t_s;
        let mut appeared = Appeared::default();
        for (i, m) in self.moving.iter().enumerate() {
            if !self.present[i] && m.is_present(t_s) {
                self.present[i] = true;
                appeared.moving.push(i);
            }
        }
        let due = self.pending.iter().take_while(|(t, _)| *t <= t_s).count();
        if due == 0 {
            return appeared;
        }
        for (_, cells) in self.pending.drain(..due) {
            for c in cells {
                if !self.grid.is_blocked(c) {
                    self.grid.set_blocked(c, true);
                    appeared.cells.push(c);
                }
            }
        }
        if !appeared.cells.is_empty() && !self.field.squared().is_empty() {
            self.field.compute_into(&self.grid, self.frame);
        }
        appeared
    }

    /// The current time of the world, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The frame placing the grid in the world.
    pub fn frame(&self) -> GridFrame {
        self.frame
    }

    /// The true static occupancy now (the map plus the unknown obstacles that exist by now).
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The moving obstacles (present or still to appear).
    pub fn moving(&self) -> &[MovingObstacle] {
        &self.moving
    }

    /// The moving obstacles that exist now.
    pub fn present_moving(&self) -> impl Iterator<Item = &MovingObstacle> {
        self.moving.iter().zip(&self.present).filter(|(_, p)| **p).map(|(m, _)| m)
    }

    /// Distance from `p` to the nearest obstacle surface at the current time: the exact distance
    /// to the nearest blocked cell square, or to the nearest moving disc, whichever is smaller
    /// (negative inside a moving disc, 0 inside a blocked cell). `f64::INFINITY` in an empty world.
    ///
    /// # Units
    /// Metres.
    pub fn clearance_m(&self, p: Point) -> f64 {
        let mut best = self.static_clearance_m(p);
        for m in self.present_moving() {
            best = best.min(m.position(self.time_s).distance(p) - m.radius_m);
        }
        best
    }

    /// Smallest distance from the footprint at `pose` to an obstacle (negative or 0 = overlap).
    ///
    /// # Units
    /// Metres.
    pub fn footprint_clearance_m(&self, footprint: &Footprint, pose: Pose) -> f64 {
        let (discs, n) = footprint.discs();
        let h = pose.heading();
        discs[..n].iter().map(|&(o, r)| self.clearance_m(pose.pos + h * o) - r).fold(f64::INFINITY, f64::min)
    }

    /// Exact distance from `p` to the nearest blocked cell square.
    ///
    /// The distance transform gives the centre distance `D` (cells) from the cell holding `p`
    /// (clamped onto the map) to the nearest obstacle centre; the nearest square is then within
    /// `D + 1 + off-map gap` cells of that cell, so only that box is scanned.
    fn static_clearance_m(&self, p: Point) -> f64 {
        if !p.is_finite() {
            return 0.0;
        }
        if !self.field.has_obstacles() {
            return f64::INFINITY;
        }
        let res = self.frame.resolution_m;
        let (w, h) = (self.grid.width() as i32, self.grid.height() as i32);
        let c = self.frame.cell_of(p);
        let cc = Cell::new(c.x.clamp(0, w - 1), c.y.clamp(0, h - 1));
        let gap = (c.x - cc.x).abs().max((c.y - cc.y).abs());
        let d = self.field.cell_distance(cc);
        let r = (d.ceil() as i32).saturating_add(1 + gap);
        let g = self.frame.world_to_grid(p);
        let mut best2 = f64::INFINITY;
        for y in (cc.y - r).max(0)..=(cc.y + r).min(h - 1) {
            let dy = (y as f64 - g.y).max(0.0).max(g.y - (y as f64 + 1.0));
            if dy * dy >= best2 {
                continue;
            }
            for x in (cc.x - r).max(0)..=(cc.x + r).min(w - 1) {
                if self.grid.is_blocked(Cell::new(x, y)) {
                    let dx = (x as f64 - g.x).max(0.0).max(g.x - (x as f64 + 1.0));
                    best2 = best2.min(dx * dx + dy * dy);
                }
            }
        }
        best2.sqrt() * res
    }

    /// Casts a ray from `origin` along the unit vector `dir` over at most `range_m`: the distance
    /// to the first obstacle surface and what it is, or `None` when nothing is within range (or
    /// the ray leaves the map first). A ray starting inside a blocked cell hits it at distance 0.
    ///
    /// # Units
    /// Metres.
    pub fn cast(&self, origin: Point, dir: Vec2, range_m: f64) -> Option<(f64, RayHit)> {
        let mut best: Option<(f64, RayHit)> = None;
        march(&self.frame, self.grid.width(), self.grid.height(), origin, dir, range_m, |c, t| {
            if self.grid.is_blocked(c) {
                best = Some((t, RayHit::Cell(c)));
                true
            } else {
                false
            }
        });
        for (i, m) in self.moving.iter().enumerate().filter(|(i, _)| self.present[*i]) {
            if let Some(t) = ray_circle(origin, dir, m.position(self.time_s), m.radius_m) {
                if t <= range_m && best.is_none_or(|(b, _)| t < b) {
                    best = Some((t, RayHit::Moving(i)));
                }
            }
        }
        best
    }
}

/// Smallest `t ≥ 0` with `|origin + t·dir − centre| = radius` (0 when the origin is inside).
fn ray_circle(origin: Point, dir: Vec2, centre: Point, radius: f64) -> Option<f64> {
    let oc = origin - centre;
    let c = oc.length_squared() - radius * radius;
    if c <= 0.0 {
        return Some(0.0);
    }
    let b = oc.dot(dir);
    let disc = b * b - c;
    if b > 0.0 || disc < 0.0 {
        return None;
    }
    Some(-b - disc.sqrt())
}

/// Walks the cells a segment from `origin` along the unit vector `dir` crosses, in order, up to
/// `len_m` (Amanatides & Woo). `visit(cell, t_enter_m)` is called for each cell on the map, with
/// the distance at which the segment enters it (0 for the first); the walk stops when `visit`
/// returns true, when the length is used up, or when the segment leaves the map.
pub(crate) fn march(
    frame: &GridFrame,
    width: u32,
    height: u32,
    origin: Point,
    dir: Vec2,
    len_m: f64,
    mut visit: impl FnMut(Cell, f64) -> bool,
) {
    if !(origin.is_finite() && dir.is_finite() && len_m.is_finite()) || len_m < 0.0 {
        return;
    }
    let res = frame.resolution_m;
    let g = frame.world_to_grid(origin);
    // grid rows grow downwards, against world y
    let d = Vec2::new(dir.x, -dir.y);
    let (mut cx, mut cy) = (g.x.floor() as i64, g.y.floor() as i64);
    let step_x: i64 = if d.x > 0.0 { 1 } else { -1 };
    let step_y: i64 = if d.y > 0.0 { 1 } else { -1 };
    // metres of ray per cell crossed along each axis
    let dt_x = if d.x != 0.0 { res / d.x.abs() } else { f64::INFINITY };
    let dt_y = if d.y != 0.0 { res / d.y.abs() } else { f64::INFINITY };
    let first = |c: i64, f: f64, dd: f64| {
        if dd > 0.0 {
            (c as f64 + 1.0 - f) * res / dd
        } else if dd < 0.0 {
            (f - c as f64) * res / -dd
        } else {
            f64::INFINITY
        }
    };
    let mut t_x = first(cx, g.x, d.x);
    let mut t_y = first(cy, g.y, d.y);
    let mut t = 0.0;
    let (w, h) = (width as i64, height as i64);
    while t <= len_m {
        if cx < 0 || cy < 0 || cx >= w || cy >= h {
            return;
        }
        if visit(Cell::new(cx as i32, cy as i32), t) {
            return;
        }
        if t_x < t_y {
            t = t_x;
            t_x += dt_x;
            cx += step_x;
        } else {
            t = t_y;
            t_y += dt_y;
            cy += step_y;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world(pic: &str, unknown: &[UnknownObstacle], moving: &[MovingObstacle]) -> World {
        let g = OccupancyGrid::from_picture(pic).unwrap();
        World::new(&g, GridFrame::new(1.0, g.height()), unknown, moving).unwrap()
    }

    /// Brute force: distance to every blocked square.
    fn brute(w: &World, p: Point) -> f64 {
        let mut best = f64::INFINITY;
        for i in 0..w.grid.len() {
            let c = w.grid.cell_at(i);
            if w.grid.is_blocked(c) {
                let cc = w.frame.cell_center(c);
                let dx = ((p.x - cc.x).abs() - 0.5).max(0.0);
                let dy = ((p.y - cc.y).abs() - 0.5).max(0.0);
                best = best.min(dx.hypot(dy));
            }
        }
        best
    }

    #[test]
    fn clearance_equals_brute_force() {
        let w = world("..........\n..#.......\n.......##.\n..........\n#.........\n", &[], &[]);
        for i in 0..60 {
            for j in 0..30 {
                let p = Point::new(-1.0 + i as f64 * 0.2, -0.5 + j as f64 * 0.2);
                assert!((w.clearance_m(p) - brute(&w, p)).abs() < 1e-12, "{p:?}");
            }
        }
    }

    #[test]
    fn rays_hit_the_first_blocked_cell_and_discs() {
        // row 0 is the top: the wall cell (3, 2) covers world x in [3, 4), y in [0, 1)
        let w = world(".....\n.....\n...#.\n", &[], &[]);
        let (t, hit) = w.cast(Point::new(0.5, 0.5), Vec2::X, 10.0).unwrap();
        assert_eq!(hit, RayHit::Cell(Cell::new(3, 2)));
        assert!((t - 2.5).abs() < 1e-12);
        assert!(w.cast(Point::new(0.5, 0.5), Vec2::X, 2.0).is_none());
        assert!(w.cast(Point::new(0.5, 1.5), Vec2::X, 10.0).is_none(), "leaves the map");
        let m = MovingObstacle { start_m: [1.0, 2.5], velocity_mps: [1.0, 0.0], radius_m: 0.25, ..Default::default() };
        let mut w = world(".....\n.....\n...#.\n", &[], &[m]);
        w.advance_to(2.0);
        let (t, hit) = w.cast(Point::new(0.5, 2.5), Vec2::X, 10.0).unwrap();
        assert_eq!(hit, RayHit::Moving(0));
        assert!((t - 2.25).abs() < 1e-12);
        // disc centre (3, 2.5): 2 − 0.25 away; the wall square is 2.5 away
        assert!((w.clearance_m(Point::new(1.0, 2.5)) - 1.75).abs() < 1e-12);
        assert!((w.clearance_m(Point::new(3.0, 1.5)) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn unknown_obstacles_appear_on_time() {
        let u = UnknownObstacle { rect: Some([1, 0, 2, 1]), cells: vec![], appear_s: 5.0 };
        let mut w = world("....\n....\n", &[u], &[]);
        assert!(!w.grid().is_blocked(Cell::new(1, 0)));
        assert!(w.advance_to(4.9).is_empty());
        assert_eq!(w.advance_to(5.0), vec![Cell::new(1, 0), Cell::new(2, 0)]);
        assert_eq!(w.clearance_m(Point::new(1.5, 1.5)), 0.0);
    }

    #[test]
    fn obstacles_added_while_running_equal_obstacles_given_at_the_start() {
        let pic = "......\n......\n......\n";
        let u = UnknownObstacle { rect: Some([3, 0, 1, 2]), cells: vec![[0, 2]], appear_s: 2.0 };
        let m = MovingObstacle { start_m: [1.5, 1.5], radius_m: 0.25, appear_s: 2.0, ..Default::default() };
        let mut given = world(pic, std::slice::from_ref(&u), &[m]);
        let mut added = world(pic, &[], &[]);
        assert!(given.cast(Point::new(1.5, 0.5), Vec2::Y, 10.0).is_none(), "the disc is not there yet");
        assert_eq!(given.clearance_m(Point::new(1.5, 1.5)), f64::INFINITY);
        let a = given.advance(2.0);
        assert_eq!((a.cells.len(), a.moving.clone()), (3, vec![0]));
        assert!(given.advance(3.0).is_empty(), "each appearance is reported once");
        added.advance(3.0);
        let b = added.add_unknown(&UnknownObstacle { appear_s: 0.0, ..u.clone() }).unwrap();
        assert_eq!(b.cells, a.cells);
        assert_eq!(added.add_moving(&m).unwrap().moving, vec![0]);
        assert_eq!(added.grid(), given.grid());
        for i in 0..30 {
            let p = Point::new(0.2 * i as f64, 0.1 * i as f64);
            assert_eq!(added.clearance_m(p), given.clearance_m(p), "{p:?}");
        }
        let (t, hit) = added.cast(Point::new(1.5, 0.2), Vec2::Y, 10.0).unwrap();
        assert_eq!(hit, RayHit::Moving(0));
        assert!((t - 1.05).abs() < 1e-12);
        // scheduled for later: nothing now, then at its time
        let later = UnknownObstacle { cells: vec![[5, 2]], appear_s: 9.0, ..Default::default() };
        assert!(added.add_unknown(&later).unwrap().is_empty());
        assert_eq!(added.advance(9.0).cells, vec![Cell::new(5, 2)]);
        let nan = UnknownObstacle { appear_s: f64::NAN, ..Default::default() };
        assert!(matches!(added.add_unknown(&nan), Err(WorldError::BadAppearTime { .. })));
    }

    #[test]
    fn march_visits_cells_in_order() {
        let f = GridFrame::new(1.0, 3);
        let mut seen = Vec::new();
        march(&f, 3, 3, Point::new(0.5, 0.5), Vec2::new(1.0, 1.0).normalize(), 10.0, |c, _| {
            seen.push(c);
            false
        });
        // from the bottom-left cell (0, 2) up-right; ties step along y first
        assert_eq!(seen.first(), Some(&Cell::new(0, 2)));
        assert_eq!(seen.last(), Some(&Cell::new(2, 0)));
        for w in seen.windows(2) {
            assert_eq!((w[0].x - w[1].x).abs() + (w[0].y - w[1].y).abs(), 1);
        }
    }
}
