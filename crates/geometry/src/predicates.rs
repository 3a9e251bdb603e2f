//! Orientation and distance predicates.

use crate::tolerance::EPS;
use crate::{Point, Segment};

/// The turn made by three points.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Orientation {
    /// `c` is to the left of the directed line `a → b`.
    CounterClockwise,
    /// `c` is to the right of the directed line `a → b`.
    Clockwise,
    /// The three points are collinear within [`EPS`](crate::tolerance::EPS).
    Collinear,
}

impl Orientation {
    /// The orientation of the same points in the opposite sense.
    pub fn reversed(self) -> Self {
        match self {
            Self::CounterClockwise => Self::Clockwise,
            Self::Clockwise => Self::CounterClockwise,
            Self::Collinear => Self::Collinear,
        }
    }
}

/// Twice the signed area of the triangle `abc` (positive when counter-clockwise).
#[inline]
pub fn cross(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// The orientation of `a`, `b`, `c`.
///
/// Collinear when the height of the triangle over its longest side is at most
/// [`EPS`]: `|cross| <= EPS * longest side`. The rule is symmetric, so
/// permuting the arguments permutes the answer exactly as exact arithmetic
/// would (an odd permutation reverses it, an even one keeps it).
pub fn orientation(a: Point, b: Point, c: Point) -> Orientation {
    let det = cross(a, b, c);
    let longest = (b - a).norm().max((c - b).norm()).max((a - c).norm());
    if det.abs() <= EPS * longest {
        Orientation::Collinear
    } else if det > 0.0 {
        Orientation::CounterClockwise
    } else {
        Orientation::Clockwise
    }
}

/// Euclidean distance from `p` to the closed segment `s`.
#[inline]
pub fn point_segment_distance(p: Point, s: &Segment) -> f64 {
    (p - s.closest_point(p)).norm()
}

/// Euclidean distance between two closed segments: 0 when they meet (within
/// [`EPS`]), else the smallest distance from an end point of one to the other.
pub fn segment_distance(a: &Segment, b: &Segment) -> f64 {
    if a.intersects(b) {
        return 0.0;
    }
    point_segment_distance(a.a, b)
        .min(point_segment_distance(a.b, b))
        .min(point_segment_distance(b.a, a))
        .min(point_segment_distance(b.b, a))
}

/// Whether `p` lies on the closed segment `s`, within [`EPS`].
#[inline]
pub fn point_on_segment(p: Point, s: &Segment) -> bool {
    point_segment_distance(p, s) <= EPS
}
