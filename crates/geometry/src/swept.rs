//! The region swept by an arm between two configurations (paper Fig. 7–8).

use crate::polygon::crossing_parity;
use crate::predicates::point_on_segment;
use crate::{Point, Segment};

/// The closed loop formed by two arm polylines that share their base.
///
/// The loop runs from the base along arm `A`'s joints to `A`'s tip, jumps to
/// `B`'s tip, and returns along `B`'s joints to the base. It is a polygon that
/// need not be convex and may cross itself; the even-odd rule decides what is
/// inside. A motion whose loop holds an obstacle vertex passed through the
/// obstacle (or went around it the wrong way) and is rejected by the planner.
#[derive(Clone, Debug, PartialEq)]
pub struct SweptRegion {
    ring: Vec<Point>,
}

impl SweptRegion {
    /// The loop of the motion from polyline `a` to polyline `b`, which must
    /// both start at the base.
    ///
    /// An empty `a` stands for the bare base `b[0]`, so the loop is `b`
    /// closed by the chord from its tip to its base; an empty `b` likewise.
    /// With both empty the loop is empty and contains no point.
    pub fn new(a: &[Point], b: &[Point]) -> Self {
        let mut ring = Vec::with_capacity(a.len() + b.len());
        ring.extend_from_slice(a);
        // B reversed, dropping its base when A supplies it (the loop closes
        // onto a[0]).
        let skip = usize::from(!a.is_empty());
        ring.extend(b.iter().skip(skip).rev());
        SweptRegion { ring }
    }

    /// The loop's vertices: base, A's joints, then B's joints in reverse.
    pub fn ring(&self) -> &[Point] {
        &self.ring
    }

    /// Whether `p` is inside by the even-odd rule. A point on the loop itself
    /// (within `EPS`) counts as inside: the check is conservative.
    pub fn contains(&self, p: Point) -> bool {
        let n = self.ring.len();
        if n < 3 {
            return (0..n).any(|i| point_on_segment(p, &self.edge(i)));
        }
        (0..n).any(|i| point_on_segment(p, &self.edge(i))) || crossing_parity(&self.ring, p)
    }

    /// Whether any of `points` is inside.
    pub fn contains_any(&self, points: impl IntoIterator<Item = Point>) -> bool {
        points.into_iter().any(|p| self.contains(p))
    }

    fn edge(&self, i: usize) -> Segment {
        let n = self.ring.len();
        Segment::new(self.ring[i], self.ring[(i + 1) % n])
    }
}
