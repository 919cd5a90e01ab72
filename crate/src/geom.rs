//! The shared vocabulary of the planner: grid cells, world points and vectors, robot poses.
//!
//! Two coordinate systems meet here and nowhere else are they mixed:
//! - [`Cell`]: integer grid coordinates, `x` = column, `y` = row counted from the *top*, exactly as in
//!   MovingAI map files and on the canvas.
//! - [`Point`] / [`Vec2`]: metres in the world frame, `y` pointing *up* (ROS convention).
//!
//! The only crossings between the two are [`crate::grid::GridFrame::cell_center`] and
//! [`crate::grid::GridFrame::cell_of`].

use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::{Add, AddAssign, Sub, SubAssign};

/// A displacement in the world frame, in metres (or metres per second when it is a velocity).
pub type Vec2 = glam::DVec2;

/// A grid cell: `x` is the column, `y` the row counted from the top of the map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Cell {
    /// Column, from 0 at the left edge.
    pub x: i32,
    /// Row, from 0 at the top edge.
    pub y: i32,
}

impl Cell {
    /// Makes a cell from its column and row.
    pub const fn new(x: i32, y: i32) -> Self {
        Self { x, y }
    }

    /// The cell displaced by `(dx, dy)` cells.
    pub const fn offset(self, dx: i32, dy: i32) -> Self {
        Self { x: self.x + dx, y: self.y + dy }
    }
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// A position in the world frame.
///
/// # Units
/// Metres; `y` points up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// East coordinate in metres.
    pub x: f64,
    /// North coordinate in metres.
    pub y: f64,
}

impl Point {
    /// The world origin.
    pub const ORIGIN: Point = Point { x: 0.0, y: 0.0 };

    /// Makes a point from its coordinates in metres.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// The vector from the origin to this point.
    pub fn to_vec2(self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// Euclidean distance to `other`, in metres.
    pub fn distance(self, other: Point) -> f64 {
        (self - other).length()
    }

    /// The point a fraction `t` of the way from `self` to `other` (`t = 0` gives `self`).
    pub fn lerp(self, other: Point, t: f64) -> Point {
        self + (other - self) * t
    }

    /// True when both coordinates are finite numbers.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Sub for Point {
    type Output = Vec2;
    fn sub(self, rhs: Point) -> Vec2 {
        Vec2::new(self.x - rhs.x, self.y - rhs.y)
    }
}

impl Add<Vec2> for Point {
    type Output = Point;
    fn add(self, rhs: Vec2) -> Point {
        Point::new(self.x + rhs.x, self.y + rhs.y)
    }
}

impl AddAssign<Vec2> for Point {
    fn add_assign(&mut self, rhs: Vec2) {
        self.x += rhs.x;
        self.y += rhs.y;
    }
}

impl Sub<Vec2> for Point {
    type Output = Point;
    fn sub(self, rhs: Vec2) -> Point {
        Point::new(self.x - rhs.x, self.y - rhs.y)
    }
}

impl SubAssign<Vec2> for Point {
    fn sub_assign(&mut self, rhs: Vec2) {
        self.x -= rhs.x;
        self.y -= rhs.y;
    }
}

/// A robot pose: position and heading.
///
/// # Units
/// `pos` in metres (world frame), `theta_rad` in radians counter-clockwise from the +x axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position of the robot's reference point (the wheel-axle centre).
    pub pos: Point,
    /// Heading, radians counter-clockwise from +x.
    pub theta_rad: f64,
}

impl Pose {
    /// Makes a pose from coordinates in metres and a heading in radians.
    pub const fn new(x: f64, y: f64, theta_rad: f64) -> Self {
        Self { pos: Point::new(x, y), theta_rad }
    }

    /// Unit vector along the heading.
    pub fn heading(self) -> Vec2 {
        Vec2::new(self.theta_rad.cos(), self.theta_rad.sin())
    }
}

/// Euclidean length of a polyline (a path of points in any one frame).
///
/// # Units
/// Those of the points.
pub fn polyline_length(points: &[Vec2]) -> f64 {
    sum(points.windows(2).map(|w| (w[1] - w[0]).length()))
}

/// The sum of `values` from +0. The standard library's float sum starts from −0 (so that a sum
/// of negative zeros stays one), which makes the length of a one-point path −0 and prints it
/// as "-0.00". The two differ only when there is no term or every term is −0; otherwise they are
/// equal, bit for bit.
pub fn sum(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, |a, b| a + b)
}

/// Wraps an angle into `(-π, π]`.
///
/// # Units
/// Radians in, radians out.
pub fn normalize_angle(a_rad: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let mut a = a_rad % TAU;
    if a <= -PI {
        a += TAU;
    } else if a > PI {
        a -= TAU;
    }
    a
}

/// A number as error messages show it: plain for everyday magnitudes, scientific beyond them, so
/// a rejected `1e300` reads as `1e300` and not as 301 digits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShownNumber(pub f64);

impl fmt::Display for ShownNumber {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v.is_finite() && v != 0.0 && !(1e-4..1e9).contains(&v.abs()) { write!(f, "{v:e}") } else { write!(f, "{v}") }
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn shown_numbers_stay_short() {
        assert_eq!(ShownNumber(1e300).to_string(), "1e300");
        assert_eq!(ShownNumber(-2.5e-7).to_string(), "-2.5e-7");
        assert_eq!(ShownNumber(0.5).to_string(), "0.5");
        assert_eq!(ShownNumber(-5.0).to_string(), "-5");
        assert_eq!(ShownNumber(f64::NAN).to_string(), "NaN");
        assert_eq!(ShownNumber(0.0).to_string(), "0");
    }
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn point_vector_algebra() {
        let a = Point::new(1.0, 2.0);
        let b = Point::new(4.0, 6.0);
        assert_eq!(b - a, Vec2::new(3.0, 4.0));
        assert_eq!(a.distance(b), 5.0);
        assert_eq!(a + (b - a), b);
        assert_eq!(a.lerp(b, 0.5), Point::new(2.5, 4.0));
    }

    #[test]
    fn angles_wrap_into_half_open_interval() {
        assert!((normalize_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(-PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(-0.5) + 0.5).abs() < 1e-12);
        assert!((normalize_angle(2.0 * PI + 0.25) - 0.25).abs() < 1e-12);
    }
}
