//! Closed line segments and their intersection.

use crate::predicates::point_on_segment;
use crate::tolerance::EPS;
use crate::{Aabb, Point, Vector};

/// The closed segment from `a` to `b`. A segment may be degenerate (`a == b`),
/// in which case it behaves as the single point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// First end point.
    pub a: Point,
    /// Second end point.
    pub b: Point,
}

/// How two closed segments meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SegmentIntersection {
    /// They share no point.
    None,
    /// They cross at one point interior to both: each segment has an end
    /// point strictly on either side of the other's line.
    Proper(Point),
    /// They share exactly one point, and it is an end point of at least one
    /// of them (within [`EPS`](crate::tolerance::EPS)).
    Touch(Point),
    /// They are collinear and share a piece of positive length (longer than
    /// `EPS`), given here from its first to its last point along the first
    /// segment's direction.
    Overlap(Segment),
}

impl SegmentIntersection {
    /// Whether the segments share any point.
    #[inline]
    pub fn is_some(&self) -> bool {
        !matches!(self, SegmentIntersection::None)
    }
}

impl Segment {
    /// The segment from `a` to `b`.
    #[inline]
    pub const fn new(a: Point, b: Point) -> Self {
        Segment { a, b }
    }

    /// `b - a`.
    #[inline]
    pub fn direction(&self) -> Vector {
        self.b - self.a
    }

    /// Euclidean length.
    #[inline]
    pub fn length(&self) -> f64 {
        self.direction().norm()
    }

    /// The middle point.
    #[inline]
    pub fn midpoint(&self) -> Point {
        Point::from((self.a.coords + self.b.coords) * 0.5)
    }

    /// The point `a + t (b - a)`.
    #[inline]
    pub fn at(&self, t: f64) -> Point {
        self.a + self.direction() * t
    }

    /// The same segment traversed from `b` to `a`.
    #[inline]
    pub fn reversed(&self) -> Self {
        Segment::new(self.b, self.a)
    }

    /// The bounding box.
    #[inline]
    pub fn aabb(&self) -> Aabb {
        Aabb {
            min: Point::new(self.a.x.min(self.b.x), self.a.y.min(self.b.y)),
            max: Point::new(self.a.x.max(self.b.x), self.a.y.max(self.b.y)),
        }
    }

    /// The parameter `t ∈ [0, 1]` of the point of the segment closest to `p`.
    #[inline]
    pub fn closest_parameter(&self, p: Point) -> f64 {
        let d = self.direction();
        let len2 = d.norm_squared();
        if len2 == 0.0 {
            return 0.0;
        }
        ((p - self.a).dot(&d) / len2).clamp(0.0, 1.0)
    }

    /// The point of the segment closest to `p`.
    #[inline]
    pub fn closest_point(&self, p: Point) -> Point {
        self.at(self.closest_parameter(p))
    }

    /// How `self` and `other` meet; see [`SegmentIntersection`].
    ///
    /// The result is symmetric: swapping the segments gives the same kind and
    /// the same point (an overlap comes back along the other direction).
    /// Tolerances follow [`crate::tolerance`]: end points within `EPS` of the
    /// other segment count as touching it, which takes precedence over a
    /// proper crossing.
    pub fn intersect(&self, other: &Segment) -> SegmentIntersection {
        if !self.aabb().inflated(EPS).intersects(&other.aabb()) {
            return SegmentIntersection::None;
        }
        // Collinear overlap: every end point within EPS of the other segment's
        // supporting line. Use the longer segment as the reference line.
        let (long, short) = if self.length() >= other.length() {
            (self, other)
        } else {
            (other, self)
        };
        let long_len = long.length();
        if long_len > EPS {
            let dir = long.direction() / long_len;
            let off = |p: Point| {
                let v = p - long.a;
                (v.x * dir.y - v.y * dir.x).abs()
            };
            if off(short.a) <= EPS && off(short.b) <= EPS {
                let proj = |p: Point| (p - long.a).dot(&dir);
                let (s0, s1) = (proj(short.a), proj(short.b));
                let lo = s0.min(s1).max(0.0);
                let hi = s0.max(s1).min(long_len);
                if hi - lo > EPS {
                    // Report the shared piece along self's direction.
                    let p = long.a + dir * lo;
                    let q = long.a + dir * hi;
                    let sd = self.direction();
                    let piece = if (q - p).dot(&sd) >= 0.0 {
                        Segment::new(p, q)
                    } else {
                        Segment::new(q, p)
                    };
                    return SegmentIntersection::Overlap(piece);
                }
                if hi - lo >= -EPS {
                    return SegmentIntersection::Touch(long.a + dir * ((lo + hi) * 0.5));
                }
                return SegmentIntersection::None;
            }
        }
        // End point touches, checked in a fixed order of the four end points.
        // Checking both segments' ends makes the kind symmetric.
        for (p, seg) in [
            (self.a, other),
            (self.b, other),
            (other.a, self),
            (other.b, self),
        ] {
            if point_on_segment(p, seg) {
                return SegmentIntersection::Touch(p);
            }
        }
        // Strict crossing: each segment's ends on opposite sides of the other.
        let d1 = crate::predicates::cross(self.a, self.b, other.a);
        let d2 = crate::predicates::cross(self.a, self.b, other.b);
        let d3 = crate::predicates::cross(other.a, other.b, self.a);
        let d4 = crate::predicates::cross(other.a, other.b, self.b);
        if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
            // Intersection point, computed from self's parameter.
            let t = d3 / (d3 - d4);
            return SegmentIntersection::Proper(self.at(t));
        }
        SegmentIntersection::None
    }

    /// Whether the two closed segments share a point.
    #[inline]
    pub fn intersects(&self, other: &Segment) -> bool {
        self.intersect(other).is_some()
    }

    /// Whether the segments cross at a point interior to both.
    #[inline]
    pub fn crosses_properly(&self, other: &Segment) -> bool {
        matches!(self.intersect(other), SegmentIntersection::Proper(_))
    }
}
