//! Simple polygons: validation, point location, vertex angles, overlap.

use std::f64::consts::PI;

use crate::predicates::{cross, point_on_segment};
use crate::tolerance::{ANGLE_EPS, EPS};
use crate::{Aabb, Point, Segment, SegmentIntersection};

/// A simple polygon with counter-clockwise vertices.
///
/// Built only by [`Polygon::new`], which checks that the vertices form a
/// simple polygon; every `Polygon` value is therefore valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<Point>,
    aabb: Aabb,
}

/// Why a vertex list is not a simple polygon. Vertex indices refer to the
/// list as given (before any reordering), counted from 0.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than three vertices.
    #[error("a polygon needs at least 3 vertices, found {0}")]
    TooFewVertices(usize),
    /// A coordinate is NaN or infinite.
    #[error("vertex {vertex} has a coordinate that is not finite")]
    NonFinite {
        /// The vertex, counted from 0.
        vertex: usize,
    },
    /// Vertex `vertex` repeats the one before it (cyclically).
    #[error("vertex {vertex} repeats the previous vertex")]
    RepeatedVertex {
        /// The vertex, counted from 0.
        vertex: usize,
    },
    /// The enclosed area is zero: every vertex lies within
    /// [`EPS`](crate::tolerance::EPS) of one line.
    #[error("the polygon has zero area")]
    ZeroArea,
    /// Two non-adjacent edges meet, or adjacent edges fold back on each other.
    #[error(
        "the polygon intersects itself: the edge from vertex {edge_a} meets the edge from vertex {edge_b}"
    )]
    SelfIntersection {
        /// Index of the first vertex of the first edge.
        edge_a: usize,
        /// Index of the first vertex of the second edge.
        edge_b: usize,
    },
}

/// Where a point lies relative to a closed region.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Location {
    /// Strictly inside.
    Inside,
    /// On the boundary, within [`EPS`](crate::tolerance::EPS).
    Boundary,
    /// Strictly outside.
    Outside,
}

/// The kind of a polygon vertex, by its interior angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VertexKind {
    /// Interior angle below 180°.
    Convex,
    /// Interior angle of 180° (within `ANGLE_EPS`): the vertex lies on the
    /// line through its neighbours.
    Straight,
    /// Interior angle above 180°.
    Reflex,
}

impl Polygon {
    /// Validates `vertices` as a simple polygon and stores them
    /// counter-clockwise. Either input orientation is accepted.
    pub fn new(vertices: Vec<Point>) -> Result<Self, PolygonError> {
        let n = vertices.len();
        if n < 3 {
            return Err(PolygonError::TooFewVertices(n));
        }
        if let Some(i) = vertices
            .iter()
            .position(|p| !p.x.is_finite() || !p.y.is_finite())
        {
            return Err(PolygonError::NonFinite { vertex: i });
        }
        for i in 0..n {
            let prev = vertices[(i + n - 1) % n];
            if (vertices[i] - prev).norm() <= EPS {
                return Err(PolygonError::RepeatedVertex { vertex: i });
            }
        }
        // Crossing edges first: "intersects itself" is the most useful
        // message for a bow-tie, whatever else is wrong with it.
        check_simple(&vertices, true)?;
        // Degeneracy is a matter of heights, like every other predicate here,
        // so that whether a polygon is valid does not depend on where it is.
        if all_on_one_line(&vertices) {
            return Err(PolygonError::ZeroArea);
        }
        check_simple(&vertices, false)?;
        // A simple polygon whose vertices are not all on one line has an
        // area far above the rounding noise of `signed_area2`.
        let area2 = signed_area2(&vertices);
        if area2 == 0.0 {
            return Err(PolygonError::ZeroArea);
        }
        let mut vertices = vertices;
        if area2 < 0.0 {
            vertices.reverse();
        }
        let aabb = Aabb::from_points(vertices.iter().copied()).expect("n >= 3");
        Ok(Polygon { vertices, aabb })
    }

    /// The axis-aligned rectangle `[x0, x1] × [y0, y1]`.
    pub fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Result<Self, PolygonError> {
        Polygon::new(vec![
            Point::new(x0, y0),
            Point::new(x1, y0),
            Point::new(x1, y1),
            Point::new(x0, y1),
        ])
    }

    /// The vertices, counter-clockwise.
    #[inline]
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// Number of vertices.
    #[inline]
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always false: a polygon has at least three vertices.
    #[inline]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Vertex `i`, cyclically.
    #[inline]
    pub fn vertex(&self, i: usize) -> Point {
        self.vertices[i % self.vertices.len()]
    }

    /// The edge from vertex `i` to vertex `i + 1`, cyclically.
    #[inline]
    pub fn edge(&self, i: usize) -> Segment {
        let n = self.vertices.len();
        Segment::new(self.vertices[i % n], self.vertices[(i + 1) % n])
    }

    /// The edges, counter-clockwise, edge `i` starting at vertex `i`.
    pub fn edges(&self) -> impl Iterator<Item = Segment> + '_ {
        (0..self.vertices.len()).map(move |i| self.edge(i))
    }

    /// The bounding box.
    #[inline]
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    /// The enclosed area (positive).
    pub fn area(&self) -> f64 {
        signed_area2(&self.vertices) * 0.5
    }

    /// Where `p` lies: inside, on the boundary (within `EPS`), or outside.
    ///
    /// Works for non-convex polygons. The inside test casts a ray towards +x
    /// and counts edge crossings with the half-open rule (an edge counts when
    /// exactly one of its end points is strictly above `p.y`), so a ray through
    /// a vertex is counted once.
    pub fn locate(&self, p: Point) -> Location {
        if !self.aabb.inflated(EPS).contains(p) {
            return Location::Outside;
        }
        if self.edges().any(|e| point_on_segment(p, &e)) {
            return Location::Boundary;
        }
        if crossing_parity(&self.vertices, p) {
            Location::Inside
        } else {
            Location::Outside
        }
    }

    /// Whether `p` is in the closed polygon (the boundary counts as inside).
    #[inline]
    pub fn contains(&self, p: Point) -> bool {
        self.locate(p) != Location::Outside
    }

    /// Whether `p` is strictly inside (farther than `EPS` from the boundary).
    #[inline]
    pub fn contains_strictly(&self, p: Point) -> bool {
        self.locate(p) == Location::Inside
    }

    /// The interior angle at vertex `i`, in `(0, 2π)`.
    pub fn interior_angle(&self, i: usize) -> f64 {
        let n = self.vertices.len();
        let v = self.vertices[i % n];
        let prev = self.vertices[(i + n - 1) % n];
        let next = self.vertices[(i + 1) % n];
        // Counter-clockwise from the outgoing edge to the incoming edge
        // reversed: the interior lies to the left of a CCW boundary.
        ccw_angle(next - v, prev - v)
    }

    /// Whether vertex `i` is convex, straight or reflex.
    pub fn vertex_kind(&self, i: usize) -> VertexKind {
        let a = self.interior_angle(i);
        if a < PI - ANGLE_EPS {
            VertexKind::Convex
        } else if a > PI + ANGLE_EPS {
            VertexKind::Reflex
        } else {
            VertexKind::Straight
        }
    }

    /// Whether no vertex is reflex.
    pub fn is_convex(&self) -> bool {
        (0..self.len()).all(|i| self.vertex_kind(i) != VertexKind::Reflex)
    }

    /// Whether the closed segment shares a point with the closed polygon
    /// (touching the boundary counts).
    pub fn intersects_segment(&self, s: &Segment) -> bool {
        if !self.aabb.inflated(EPS).intersects(&s.aabb()) {
            return false;
        }
        self.edges().any(|e| e.intersects(s)) || self.contains(s.a)
    }

    /// Whether some point of the segment lies strictly inside the polygon.
    ///
    /// Touching the boundary, running along an edge or passing through a
    /// vertex from outside does not count. The segment is split where it meets
    /// the boundary and the middle of each piece is located.
    pub fn segment_enters_interior(&self, s: &Segment) -> bool {
        if !self.aabb.inflated(EPS).intersects(&s.aabb()) {
            return false;
        }
        let meets = self.edges().map(|e| s.intersect(&e));
        pieces_enter(s, meets, |p| self.contains_strictly(p))
    }

    /// A point strictly inside the polygon, found on a horizontal line between
    /// two distinct vertex heights. Deterministic for a given polygon.
    ///
    /// Tries the middle lines of the slabs between consecutive vertex
    /// heights, tallest first, and on each the middle of the widest inside
    /// interval; the first candidate strictly inside is returned (for almost
    /// every polygon, the first one tried). Only a polygon with features
    /// thinner than about `2 EPS` can leave every candidate within `EPS` of
    /// the boundary; it gets the first candidate, which lies in the closed
    /// polygon.
    pub fn interior_point(&self) -> Point {
        let mut ys: Vec<f64> = self.vertices.iter().map(|p| p.y).collect();
        ys.sort_by(f64::total_cmp);
        ys.dedup_by(|a, b| (*a - *b).abs() <= EPS);
        // A tall slab keeps its middle line far from every vertex.
        let mut slabs: Vec<(f64, f64)> = ys.windows(2).map(|w| (w[0], w[1])).collect();
        slabs.sort_by(|a, b| (b.1 - b.0).total_cmp(&(a.1 - a.0)));
        let mut first = None;
        for (lo, hi) in slabs {
            let y = (lo + hi) * 0.5;
            let mut xs: Vec<f64> = self
                .edges()
                .filter(|e| (e.a.y > y) != (e.b.y > y))
                .map(|e| e.a.x + (y - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y))
                .collect();
            xs.sort_by(f64::total_cmp);
            // Inside lies between crossings 0 and 1, 2 and 3, and so on.
            let Some(widest) = xs
                .chunks_exact(2)
                .max_by(|a, b| (a[1] - a[0]).total_cmp(&(b[1] - b[0])))
            else {
                continue;
            };
            let p = Point::new((widest[0] + widest[1]) * 0.5, y);
            if self.contains_strictly(p) {
                return p;
            }
            first.get_or_insert(p);
        }
        // Only for polygons thinner than the tolerance; a valid polygon has
        // two distinct vertex heights, so `first` is set.
        first.unwrap_or(self.vertices[0])
    }

    /// The polygon moved by `v`.
    pub fn translated(&self, v: crate::Vector) -> Polygon {
        let vertices: Vec<Point> = self.vertices.iter().map(|p| p + v).collect();
        let aabb = Aabb::from_points(vertices.iter().copied()).expect("non-empty");
        Polygon { vertices, aabb }
    }
}

/// Whether `s` enters a region, given where it `meets` the region's
/// boundary (each edge's intersection with `s`) and `inside`, the region's
/// strict containment: the segment is split where it meets the boundary
/// and the middle of each piece is located. The rule of
/// [`Polygon::segment_enters_interior`], shared with callers that find the
/// edges near `s` by an index; the split points are sorted by the total
/// order, so the answer does not depend on the order of `meets`.
pub fn pieces_enter(
    s: &Segment,
    meets: impl IntoIterator<Item = SegmentIntersection>,
    inside: impl Fn(Point) -> bool,
) -> bool {
    let mut ts = vec![0.0, 1.0];
    for meet in meets {
        match meet {
            SegmentIntersection::None => {}
            SegmentIntersection::Proper(p) | SegmentIntersection::Touch(p) => {
                ts.push(s.closest_parameter(p));
            }
            SegmentIntersection::Overlap(piece) => {
                ts.push(s.closest_parameter(piece.a));
                ts.push(s.closest_parameter(piece.b));
            }
        }
    }
    ts.sort_by(f64::total_cmp);
    let len = s.length();
    ts.windows(2).any(|w| {
        // Pieces shorter than EPS cannot hold an interior point that is
        // farther than EPS from the boundary.
        (w[1] - w[0]) * len > EPS && inside(s.at((w[0] + w[1]) * 0.5))
    })
}

/// Whether the interiors of two polygons intersect. Touching along an edge or
/// at a vertex is not an overlap.
pub fn polygons_overlap(p: &Polygon, q: &Polygon) -> bool {
    if !p.aabb().intersects(&q.aabb()) {
        return false;
    }
    if p.edges().any(|e| q.segment_enters_interior(&e))
        || q.edges().any(|e| p.segment_enters_interior(&e))
    {
        return true;
    }
    // No boundary enters the other's interior: the interiors are disjoint,
    // unless the two boundaries coincide, i.e. the polygons are equal.
    q.contains_strictly(p.interior_point())
}

/// Twice the signed area, positive for counter-clockwise order.
///
/// Summed over the fan of triangles from vertex 0, on coordinate
/// differences: the shoelace sum on absolute coordinates cancels terms of
/// size |coordinate|², which far from the origin costs most of the digits of
/// a small area.
fn signed_area2(vs: &[Point]) -> f64 {
    let o = vs[0];
    vs.windows(2).skip(1).map(|w| cross(o, w[0], w[1])).sum()
}

/// Whether every vertex lies within `EPS` of the line through the two
/// vertices farthest apart. Measuring from the diameter keeps the answer
/// independent of the order of the vertices: for a triangle it is the
/// height over the longest side, as in [`crate::orientation`].
fn all_on_one_line(vs: &[Point]) -> bool {
    if clearly_not_on_one_line(vs) {
        return false;
    }
    let (mut p, mut q, mut d2) = (vs[0], vs[0], 0.0);
    for (i, &a) in vs.iter().enumerate() {
        for &b in &vs[i + 1..] {
            let d = (b - a).norm_squared();
            if d > d2 {
                (p, q, d2) = (a, b, d);
            }
        }
    }
    let len = d2.sqrt();
    len <= EPS || vs.iter().all(|&v| cross(p, q, v).abs() <= EPS * len)
}

/// Whether three vertices span a triangle too wide for every vertex to lie
/// within `EPS` of one line, in O(n): then [`all_on_one_line`] is false
/// without its O(n²) search for the diameter. A set within `EPS` of a line
/// lies in a strip `2 EPS` wide (plus rounding), and so does each of its
/// triangles, whose width is twice its area over its longest side.
fn clearly_not_on_one_line(vs: &[Point]) -> bool {
    let far_from = |o: Point| {
        vs.iter()
            .copied()
            .max_by(|a, b| (a - o).norm_squared().total_cmp(&(b - o).norm_squared()))
            .unwrap_or(o)
    };
    let a = far_from(vs[0]);
    let b = far_from(a);
    let Some(c) = vs
        .iter()
        .copied()
        .max_by(|u, v| cross(a, b, *u).abs().total_cmp(&cross(a, b, *v).abs()))
    else {
        return false;
    };
    let longest = (b - a).norm().max((c - b).norm()).max((a - c).norm());
    let scale = vs
        .iter()
        .fold(0.0_f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    let width = cross(a, b, c).abs() / longest;
    // Comparisons with NaN are false: overflowing input takes the slow way.
    width > 4.0 * EPS + 1e-12 * scale
}

/// Even-odd parity of the crossings of the ray from `p` towards +x with the
/// closed polyline through `vs`, by the half-open rule.
pub(crate) fn crossing_parity(vs: &[Point], p: Point) -> bool {
    let n = vs.len();
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (vs[j], vs[i]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if x > p.x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// The counter-clockwise angle from `u` to `w`, in `[0, 2π)`.
pub(crate) fn ccw_angle(u: crate::Vector, w: crate::Vector) -> f64 {
    let a = (u.x * w.y - u.y * w.x).atan2(u.dot(&w));
    if a < 0.0 { a + 2.0 * PI } else { a }
}

/// Rejects vertex lists whose edges meet anywhere but at shared end points of
/// adjacent edges, or whose adjacent edges fold back onto each other. With
/// `proper_only`, only proper crossings of edges are rejected.
///
/// The error names the first bad pair of edges (lowest `edge_a`, then
/// lowest `edge_b`) for up to [`EXACT_PAIR_UP_TO`] vertices; above that it
/// names the bad pair the sweep found, to keep the check O(n log n).
///
/// A sweep line (Shamos–Hoey, [`crate::simplicity`]) decides in O(n log n)
/// for every polygon whose edges keep a few `EPS` apart; for the rest (edges
/// closer than that which the tolerance does not call touching, or a
/// polygon that touches itself when only crossings are asked for) every
/// pair of edges is tested, O(n²), as the sweep's pairs are: by
/// [`Segment::intersect`] and the same rule.
fn check_simple(vs: &[Point], proper_only: bool) -> Result<(), PolygonError> {
    use crate::simplicity::{Sweep, first_bad_pair, sweep};
    let pair = match sweep(vs, proper_only) {
        Sweep::Clean => None,
        Sweep::Found(a, b) if vs.len() > EXACT_PAIR_UP_TO => Some((a, b)),
        // The first pair, as the quadratic scan orders them.
        Sweep::Found(..) | Sweep::Unsure => first_bad_pair(vs, proper_only),
    };
    match pair {
        None => Ok(()),
        Some((edge_a, edge_b)) => Err(PolygonError::SelfIntersection { edge_a, edge_b }),
    }
}

/// Up to this many vertices, a self-intersection names the first bad pair
/// of edges (found by testing every pair, O(n²)).
pub const EXACT_PAIR_UP_TO: usize = 2000;
