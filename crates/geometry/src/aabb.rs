//! Axis-aligned bounding boxes, for cheap early-outs.

use crate::Point;

/// A closed axis-aligned box `[min.x, max.x] × [min.y, max.y]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower-left corner.
    pub min: Point,
    /// Upper-right corner.
    pub max: Point,
}

impl Aabb {
    /// The smallest box holding all `points`; `None` when there are none.
    pub fn from_points(points: impl IntoIterator<Item = Point>) -> Option<Self> {
        let mut it = points.into_iter();
        let first = it.next()?;
        let mut b = Aabb {
            min: first,
            max: first,
        };
        for p in it {
            b.min.x = b.min.x.min(p.x);
            b.min.y = b.min.y.min(p.y);
            b.max.x = b.max.x.max(p.x);
            b.max.y = b.max.y.max(p.y);
        }
        Some(b)
    }

    /// The box grown by `margin` on every side.
    pub fn inflated(&self, margin: f64) -> Self {
        Aabb {
            min: Point::new(self.min.x - margin, self.min.y - margin),
            max: Point::new(self.max.x + margin, self.max.y + margin),
        }
    }

    /// Whether the two closed boxes share a point.
    #[inline]
    pub fn intersects(&self, other: &Aabb) -> bool {
        self.min.x <= other.max.x
            && other.min.x <= self.max.x
            && self.min.y <= other.max.y
            && other.min.y <= self.max.y
    }

    /// Whether the segment from `a` to `b` meets the closed box (slab
    /// clipping, Liang and Barsky): exact up to rounding, so callers test
    /// against a box grown by their tolerance.
    #[inline]
    pub fn meets_segment(&self, a: Point, b: Point) -> bool {
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (p, d, lo, hi) in [
            (a.x, b.x - a.x, self.min.x, self.max.x),
            (a.y, b.y - a.y, self.min.y, self.max.y),
        ] {
            if d == 0.0 {
                if p < lo || p > hi {
                    return false;
                }
            } else {
                let (mut u, mut v) = ((lo - p) / d, (hi - p) / d);
                if u > v {
                    std::mem::swap(&mut u, &mut v);
                }
                t0 = t0.max(u);
                t1 = t1.min(v);
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }

    /// Whether `p` is in the closed box.
    #[inline]
    pub fn contains(&self, p: Point) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// Euclidean distance from the box to the box `other` (0 when they meet).
    #[inline]
    pub fn distance(&self, other: &Aabb) -> f64 {
        let dx = (other.min.x - self.max.x)
            .max(self.min.x - other.max.x)
            .max(0.0);
        let dy = (other.min.y - self.max.y)
            .max(self.min.y - other.max.y)
            .max(0.0);
        // (Not `hypot`: its guard against overflow costs a fifth of a
        // long arm's clearance queries, and these distances are small.)
        (dx * dx + dy * dy).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pt;

    #[test]
    fn a_segment_meets_a_box_when_it_crosses_touches_or_lies_in_it() {
        let b = Aabb {
            min: pt(0.0, 0.0),
            max: pt(2.0, 1.0),
        };
        // Crossing, inside, touching a corner, along a side.
        assert!(b.meets_segment(pt(-1.0, 0.5), pt(3.0, 0.5)));
        assert!(b.meets_segment(pt(0.5, 0.5), pt(1.0, 0.6)));
        assert!(b.meets_segment(pt(-1.0, -1.0), pt(0.0, 0.0)));
        assert!(b.meets_segment(pt(-1.0, 1.0), pt(3.0, 1.0)));
        // Passing by a corner, short of the box, parallel outside.
        assert!(!b.meets_segment(pt(-1.0, 0.5), pt(0.5, 2.0)));
        assert!(!b.meets_segment(pt(-3.0, 0.5), pt(-0.1, 0.5)));
        assert!(!b.meets_segment(pt(-1.0, 1.1), pt(3.0, 1.1)));
    }
}
