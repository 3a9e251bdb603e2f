//! Simple polygons: validation, point location, vertex angles, overlap.

use std::f64::consts::PI;
use std::fmt;

use crate::predicates::point_on_segment;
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
#[derive(Clone, Debug, PartialEq)]
pub enum PolygonError {
    /// Fewer than three vertices.
    TooFewVertices(usize),
    /// A coordinate is NaN or infinite.
    NonFinite { vertex: usize },
    /// Vertex `vertex` repeats the one before it (cyclically).
    RepeatedVertex { vertex: usize },
    /// The enclosed area is (numerically) zero.
    ZeroArea,
    /// Two non-adjacent edges meet, or adjacent edges fold back on each other.
    SelfIntersection {
        /// Index of the first vertex of the first edge.
        edge_a: usize,
        /// Index of the first vertex of the second edge.
        edge_b: usize,
    },
}

impl fmt::Display for PolygonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PolygonError::TooFewVertices(n) => {
                write!(f, "a polygon needs at least 3 vertices, found {n}")
            }
            PolygonError::NonFinite { vertex } => {
                write!(f, "vertex {vertex} has a coordinate that is not finite")
            }
            PolygonError::RepeatedVertex { vertex } => {
                write!(f, "vertex {vertex} repeats the previous vertex")
            }
            PolygonError::ZeroArea => write!(f, "the polygon has zero area"),
            PolygonError::SelfIntersection { edge_a, edge_b } => write!(
                f,
                "the polygon intersects itself: the edge from vertex {edge_a} meets the edge from vertex {edge_b}"
            ),
        }
    }
}

impl std::error::Error for PolygonError {}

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
        // Crossing edges first: a bow-tie may have zero signed area, and
        // "intersects itself" is the more useful message for it.
        check_simple(&vertices, true)?;
        let area2 = signed_area2(&vertices);
        let scale = vertices
            .iter()
            .map(|p| p.coords.abs().max())
            .fold(1.0_f64, f64::max);
        if area2.abs() <= EPS * scale {
            return Err(PolygonError::ZeroArea);
        }
        check_simple(&vertices, false)?;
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
        let mut ts = vec![0.0, 1.0];
        for e in self.edges() {
            match s.intersect(&e) {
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
            (w[1] - w[0]) * len > EPS && self.contains_strictly(s.at((w[0] + w[1]) * 0.5))
        })
    }

    /// A point strictly inside the polygon, found on a horizontal line between
    /// two distinct vertex heights. Deterministic for a given polygon.
    pub fn interior_point(&self) -> Point {
        let mut ys: Vec<f64> = self.vertices.iter().map(|p| p.y).collect();
        ys.sort_by(f64::total_cmp);
        ys.dedup_by(|a, b| (*a - *b).abs() <= EPS);
        // A polygon of positive area has at least two distinct heights. The
        // widest slab gives the most robust point.
        let (lo, hi) = ys
            .windows(2)
            .map(|w| (w[0], w[1]))
            .max_by(|a, b| (a.1 - a.0).total_cmp(&(b.1 - b.0)))
            .expect("positive area implies two distinct heights");
        let y = (lo + hi) * 0.5;
        let mut xs: Vec<f64> = self
            .edges()
            .filter(|e| (e.a.y > y) != (e.b.y > y))
            .map(|e| e.a.x + (y - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y))
            .collect();
        xs.sort_by(f64::total_cmp);
        // Inside lies between the first and second crossing of the line.
        Point::new((xs[0] + xs[1]) * 0.5, y)
    }

    /// The polygon moved by `v`.
    pub fn translated(&self, v: crate::Vector) -> Polygon {
        let vertices: Vec<Point> = self.vertices.iter().map(|p| p + v).collect();
        let aabb = Aabb::from_points(vertices.iter().copied()).expect("non-empty");
        Polygon { vertices, aabb }
    }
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

/// Twice the signed area (shoelace), positive for counter-clockwise order.
fn signed_area2(vs: &[Point]) -> f64 {
    let n = vs.len();
    (0..n)
        .map(|i| {
            let (a, b) = (vs[i], vs[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum()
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
fn check_simple(vs: &[Point], proper_only: bool) -> Result<(), PolygonError> {
    let n = vs.len();
    let edge = |i: usize| Segment::new(vs[i], vs[(i + 1) % n]);
    for i in 0..n {
        for j in (i + 1)..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let hit = edge(i).intersect(&edge(j));
            let bad = if proper_only {
                matches!(hit, SegmentIntersection::Proper(_))
            } else if adjacent {
                // Adjacent edges share one vertex; anything more is a fold.
                matches!(
                    hit,
                    SegmentIntersection::Overlap(_) | SegmentIntersection::Proper(_)
                )
            } else {
                hit.is_some()
            };
            if bad {
                return Err(PolygonError::SelfIntersection {
                    edge_a: i,
                    edge_b: j,
                });
            }
        }
    }
    Ok(())
}
