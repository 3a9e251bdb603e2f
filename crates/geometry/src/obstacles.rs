//! A set of obstacles laid out for fast collision queries.
//!
//! The planner's genetic algorithm checks every candidate arm configuration
//! against every obstacle, so this is the hot loop of the whole system. The
//! edges of all obstacles are stored in one flat array with a bounding box per
//! obstacle, queries allocate nothing, and the common case (a link far from an
//! obstacle) costs four comparisons.

use parry2d_f64::math::{Pose, Vector as PVector};
use parry2d_f64::query;
use parry2d_f64::shape::{Polyline, Segment as PSegment};

use crate::predicates::cross;
use crate::tolerance::EPS;
use crate::{Aabb, Point, Polygon, Segment};

/// Obstacles (closed simple polygons) with precomputed query data.
#[derive(Clone, Debug)]
pub struct ObstacleSet {
    polygons: Vec<Polygon>,
    /// Per obstacle: bounding box grown by `EPS`, and its edge range in `edges`.
    entries: Vec<(Aabb, std::ops::Range<usize>)>,
    /// All edges, obstacle after obstacle, as `[ax, ay, bx, by]`.
    edges: Vec<[f64; 4]>,
    /// Boundaries as parry polylines, for distance queries (thick links).
    boundaries: Vec<Polyline>,
    /// Per obstacle: whether it is an axis-aligned rectangle. For those the
    /// bounding box already is the obstacle, and the separating-axis test
    /// against a segment needs only the four corners (see [`segment_hits_rect`]).
    is_rect: Vec<bool>,
}

impl ObstacleSet {
    /// Prepares `polygons` for queries.
    pub fn new(polygons: Vec<Polygon>) -> Self {
        let mut entries = Vec::with_capacity(polygons.len());
        let mut edges = Vec::new();
        let mut boundaries = Vec::with_capacity(polygons.len());
        for poly in &polygons {
            let start = edges.len();
            edges.extend(poly.edges().map(|e| [e.a.x, e.a.y, e.b.x, e.b.y]));
            entries.push((poly.aabb().inflated(EPS), start..edges.len()));
            let n = poly.len() as u32;
            let vertices = poly
                .vertices()
                .iter()
                .map(|p| PVector::new(p.x, p.y))
                .collect();
            let indices = (0..n).map(|i| [i, (i + 1) % n]).collect();
            boundaries.push(Polyline::new(vertices, Some(indices)));
        }
        let is_rect = polygons.iter().map(is_axis_aligned_rectangle).collect();
        ObstacleSet {
            polygons,
            entries,
            edges,
            boundaries,
            is_rect,
        }
    }

    /// The obstacles.
    #[inline]
    pub fn polygons(&self) -> &[Polygon] {
        &self.polygons
    }

    /// Number of obstacles.
    #[inline]
    pub fn len(&self) -> usize {
        self.polygons.len()
    }

    /// Whether there are no obstacles.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.polygons.is_empty()
    }

    /// Every obstacle vertex.
    pub fn vertices(&self) -> impl Iterator<Item = Point> + '_ {
        self.polygons
            .iter()
            .flat_map(|p| p.vertices().iter().copied())
    }

    /// Whether `p` lies in some closed obstacle.
    pub fn contains(&self, p: Point) -> bool {
        self.polygons.iter().any(|poly| poly.contains(p))
    }

    /// Whether the closed segment touches some closed obstacle.
    pub fn segment_hits(&self, s: &Segment) -> bool {
        let sb = s.aabb();
        self.entries
            .iter()
            .zip(&self.polygons)
            .any(|((bb, range), poly)| {
                bb.intersects(&sb)
                    && (self.edges[range.clone()]
                        .iter()
                        .any(|e| segments_touch(s, e))
                        || poly.contains(s.a))
            })
    }

    /// Whether the polyline through `points` touches some obstacle, given that
    /// its first point is outside every obstacle (the arm's base, validated
    /// when the scene is loaded).
    ///
    /// Starting outside, a chain can only reach an obstacle by meeting its
    /// boundary, so only edges are tested: no point-in-polygon work at all.
    pub fn chain_hits_from_free_base(&self, points: &[Point]) -> bool {
        for w in points.windows(2) {
            let s = Segment::new(w[0], w[1]);
            let (lo_x, hi_x) = min_max(s.a.x, s.b.x);
            let (lo_y, hi_y) = min_max(s.a.y, s.b.y);
            for (k, (bb, range)) in self.entries.iter().enumerate() {
                // Non-short-circuit `&`: four comparisons without branches;
                // the one branch left is almost always not taken.
                let overlap = (lo_x <= bb.max.x)
                    & (bb.min.x <= hi_x)
                    & (lo_y <= bb.max.y)
                    & (bb.min.y <= hi_y);
                if overlap {
                    let hit = if self.is_rect[k] {
                        segment_hits_rect(&s, bb)
                    } else {
                        self.edges[range.clone()]
                            .iter()
                            .any(|e| segments_touch(&s, e))
                    };
                    if hit {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// A lower bound on the distance from the closed segment `s` to the
    /// nearest obstacle: the exact distance when it is below `limit`, else
    /// some value at least `limit` (`limit` itself when no obstacle is
    /// nearer, so a limit of 0 or less comes back as it is). 0 when `s`
    /// touches an obstacle or starts inside one, for a positive `limit`.
    /// Obstacles whose bounding box lies `limit` or farther away
    /// are skipped, so a small `limit` makes the query cheap.
    pub fn segment_clearance(&self, s: &Segment, limit: f64) -> f64 {
        let sb = s.aabb();
        let mut best = limit;
        for (k, ((bb, range), poly)) in self.entries.iter().zip(&self.polygons).enumerate() {
            if sb.distance(bb) >= best {
                continue;
            }
            if self.is_rect[k] {
                best = best.min(segment_rect_distance(s, bb));
                if best <= 0.0 {
                    return 0.0;
                }
                continue;
            }
            if poly.contains(s.a) {
                return 0.0;
            }
            for e in &self.edges[range.clone()] {
                let edge = Segment::new(Point::new(e[0], e[1]), Point::new(e[2], e[3]));
                best = best.min(crate::predicates::segment_distance(s, &edge));
                if best <= 0.0 {
                    return 0.0;
                }
            }
        }
        best
    }

    /// [`Self::segment_clearance`] of the point `p` (a segment of no
    /// length), to the same bit: a point's distance to a box is its
    /// distance to the box's bounding box, so a box costs two clamps and no
    /// segment tests. A nearby obstacle that is not a box sends the whole
    /// query to `segment_clearance`, boxes included.
    pub fn point_clearance(&self, p: Point, limit: f64) -> f64 {
        let mut best = limit;
        for (k, (bb, _)) in self.entries.iter().enumerate() {
            // (As `Aabb::distance` from the point's box.)
            let dx = (bb.min.x - p.x).max(p.x - bb.max.x).max(0.0);
            let dy = (bb.min.y - p.y).max(p.y - bb.max.y).max(0.0);
            let to_box = (dx * dx + dy * dy).sqrt();
            if to_box >= best {
                continue;
            }
            if !self.is_rect[k] {
                return self.segment_clearance(&Segment::new(p, p), limit);
            }
            best = to_box;
            if best <= 0.0 {
                return 0.0;
            }
        }
        best
    }

    /// Whether a link of thickness `2 * radius` around `s` (a capsule) touches
    /// some obstacle. Uses parry's distance query against each boundary.
    pub fn capsule_hits(&self, s: &Segment, radius: f64) -> bool {
        let sb = s.aabb().inflated(radius);
        let link = PSegment::new(PVector::new(s.a.x, s.a.y), PVector::new(s.b.x, s.b.y));
        let id = Pose::identity();
        self.entries
            .iter()
            .zip(&self.boundaries)
            .zip(&self.polygons)
            .any(|(((bb, _), boundary), poly)| {
                bb.intersects(&sb)
                    && (poly.contains(s.a)
                        || query::distance(&id, &link, &id, boundary)
                            .map(|d| d.distance <= radius + EPS)
                            // parry supports segment–polyline distance; if it
                            // ever did not, be conservative.
                            .unwrap_or(true))
            })
    }
}

#[inline(always)]
fn min_max(a: f64, b: f64) -> (f64, f64) {
    if a <= b { (a, b) } else { (b, a) }
}

/// Whether `p` is an axis-aligned rectangle (four vertices, edges parallel to
/// the axes).
fn is_axis_aligned_rectangle(p: &Polygon) -> bool {
    p.len() == 4
        && p.edges().all(|e| {
            let d = e.direction();
            d.x.abs() <= EPS || d.y.abs() <= EPS
        })
}

/// Whether closed segment `s` meets the closed axis-aligned box `bb` (already
/// grown by `EPS`), given that their bounding boxes overlap.
///
/// By the separating-axis theorem a segment and a box are disjoint iff the
/// x axis, the y axis or the segment's normal separates them. The bounding-box
/// test has settled the first two, so the box is hit unless all four corners
/// lie strictly on one side of the segment's line.
#[inline]
fn segment_hits_rect(s: &Segment, bb: &Aabb) -> bool {
    let tol = EPS * s.length();
    let side = |x: f64, y: f64| cross(s.a, s.b, Point::new(x, y));
    let d = [
        side(bb.min.x, bb.min.y),
        side(bb.max.x, bb.min.y),
        side(bb.max.x, bb.max.y),
        side(bb.min.x, bb.max.y),
    ];
    !(d.iter().all(|&v| v > tol) || d.iter().all(|&v| v < -tol))
}

/// The distance from closed segment `s` to the solid axis-aligned box `bb`
/// (an obstacle's box, grown by `EPS`, so at most the distance to the
/// obstacle itself): 0 when they meet. Disjoint, two convex sets are
/// nearest at a vertex of one, so the distance is the least of the
/// segment's end points to the box and the box's corners to the segment:
/// two clamps and four projections, against sixteen for the four edges.
#[inline]
fn segment_rect_distance(s: &Segment, bb: &Aabb) -> f64 {
    if s.aabb().intersects(bb) && segment_hits_rect(s, bb) {
        return 0.0;
    }
    let to_box = |p: Point| {
        let dx = (bb.min.x - p.x).max(p.x - bb.max.x).max(0.0);
        let dy = (bb.min.y - p.y).max(p.y - bb.max.y).max(0.0);
        dx * dx + dy * dy
    };
    let to_segment = |x: f64, y: f64| {
        let c = Point::new(x, y);
        (c - s.closest_point(c)).norm_squared()
    };
    to_box(s.a)
        .min(to_box(s.b))
        .min(to_segment(bb.min.x, bb.min.y))
        .min(to_segment(bb.max.x, bb.min.y))
        .min(to_segment(bb.max.x, bb.max.y))
        .min(to_segment(bb.min.x, bb.max.y))
        .sqrt()
}

/// Whether closed segment `s` and edge `e` (`[ax, ay, bx, by]`) share a point,
/// conservatively within about `EPS`. The bounding-box test comes first; then
/// the segments meet unless one lies strictly on one side of the other's line.
#[inline]
fn segments_touch(s: &Segment, e: &[f64; 4]) -> bool {
    let (ex0, ex1) = if e[0] <= e[2] {
        (e[0], e[2])
    } else {
        (e[2], e[0])
    };
    let (ey0, ey1) = if e[1] <= e[3] {
        (e[1], e[3])
    } else {
        (e[3], e[1])
    };
    if s.a.x.max(s.b.x) < ex0 - EPS
        || s.a.x.min(s.b.x) > ex1 + EPS
        || s.a.y.max(s.b.y) < ey0 - EPS
        || s.a.y.min(s.b.y) > ey1 + EPS
    {
        return false;
    }
    let c = Point::new(e[0], e[1]);
    let d = Point::new(e[2], e[3]);
    let tol_s = EPS * s.length();
    let tol_e = EPS * (d - c).norm();
    let d1 = cross(s.a, s.b, c);
    let d2 = cross(s.a, s.b, d);
    if (d1 > tol_s && d2 > tol_s) || (d1 < -tol_s && d2 < -tol_s) {
        return false;
    }
    let d3 = cross(c, d, s.a);
    let d4 = cross(c, d, s.b);
    !((d3 > tol_e && d4 > tol_e) || (d3 < -tol_e && d4 < -tol_e))
}
