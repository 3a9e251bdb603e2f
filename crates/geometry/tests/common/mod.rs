//! Helpers shared by the integration tests.
//!
//! The oracles here decide predicates exactly, with `i128` arithmetic on
//! integer grid points, so they do not share the library's floating-point
//! tolerance. Tests place grid points in the plane through a [`Frame`]
//! (scale, rotation, offset) to probe the library at large coordinates while
//! the oracle still knows the exact answer: grid points that are not
//! collinear stay at least `scale / 12` away from each other's lines, far
//! beyond `EPS`, so rounding in the frame map cannot change the answer.

#![allow(dead_code)]

use geometry::{Point, Polygon, Segment, pt};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// A point of the integer grid.
pub type Grid = (i64, i64);

/// Proptest settings: a fixed seed (reproducible runs), no regression files,
/// `cases` cases.
pub fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(0x4847_5050),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A similarity map from the grid into the plane.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    pub scale: f64,
    pub angle: f64,
    pub offset: (f64, f64),
}

/// Frames that cover small and large coordinates (up to about 1e4), with and
/// without rotation. Grid coordinates in tests stay within ±8.
pub const FRAMES: [Frame; 7] = [
    Frame {
        scale: 1.0,
        angle: 0.0,
        offset: (0.0, 0.0),
    },
    Frame {
        scale: 0.01,
        angle: 0.0,
        offset: (0.0, 0.0),
    },
    Frame {
        scale: 1000.0,
        angle: 0.0,
        offset: (0.0, 0.0),
    },
    Frame {
        scale: 1.0,
        angle: 0.0,
        offset: (1.0e4, -1.0e4),
    },
    Frame {
        scale: 0.37,
        angle: 0.7,
        offset: (-9999.7, 9876.5),
    },
    Frame {
        scale: 1000.0,
        angle: 1.1,
        offset: (0.0, 0.0),
    },
    Frame {
        scale: 3.3,
        angle: -2.4,
        offset: (9999.9, 9999.9),
    },
];

impl Frame {
    /// The image of the (possibly fractional) grid point `(x, y)`.
    pub fn map_f(&self, (x, y): (f64, f64)) -> Point {
        let (s, c) = self.angle.sin_cos();
        let (x, y) = (x * self.scale, y * self.scale);
        pt(self.offset.0 + c * x - s * y, self.offset.1 + s * x + c * y)
    }

    /// The image of a grid point.
    pub fn map(&self, g: Grid) -> Point {
        self.map_f((g.0 as f64, g.1 as f64))
    }

    /// The image of a grid segment.
    pub fn segment(&self, [a, b]: [Grid; 2]) -> Segment {
        Segment::new(self.map(a), self.map(b))
    }

    /// The image of a grid polygon.
    pub fn polygon(&self, vs: &[Grid]) -> Polygon {
        Polygon::new(vs.iter().map(|&g| self.map(g)).collect()).expect("test polygon is valid")
    }

    /// Magnitude of the coordinates this frame produces for grid points
    /// within ±8, for scaling point-comparison tolerances.
    pub fn magnitude(&self) -> f64 {
        (self.offset.0.abs().max(self.offset.1.abs()) + 12.0 * self.scale).max(1.0)
    }

    /// Tolerance for comparing computed points: 1e-9 times the magnitude.
    pub fn point_tol(&self) -> f64 {
        1e-9 * self.magnitude()
    }
}

/// Twice the signed area of grid triangle `abc`, exactly.
pub fn orient(a: Grid, b: Grid, c: Grid) -> i128 {
    (b.0 - a.0) as i128 * (c.1 - a.1) as i128 - (b.1 - a.1) as i128 * (c.0 - a.0) as i128
}

/// Whether grid point `p` lies on the closed grid segment `ab`, exactly.
pub fn on_grid_segment(p: Grid, a: Grid, b: Grid) -> bool {
    orient(a, b, p) == 0
        && a.0.min(b.0) <= p.0
        && p.0 <= a.0.max(b.0)
        && a.1.min(b.1) <= p.1
        && p.1 <= a.1.max(b.1)
}

/// How two grid segments meet, decided exactly. Points are in (fractional)
/// grid coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ExactMeet {
    None,
    Proper((f64, f64)),
    Touch((f64, f64)),
    /// The shared piece, ordered along the first segment.
    Overlap((f64, f64), (f64, f64)),
}

fn gf(g: Grid) -> (f64, f64) {
    (g.0 as f64, g.1 as f64)
}

/// The exact answer to `Segment::intersect` for grid segments.
pub fn exact_meet([a, b]: [Grid; 2], [c, d]: [Grid; 2]) -> ExactMeet {
    if a == b && c == d {
        return if a == c {
            ExactMeet::Touch(gf(a))
        } else {
            ExactMeet::None
        };
    }
    if a == b {
        return if on_grid_segment(a, c, d) {
            ExactMeet::Touch(gf(a))
        } else {
            ExactMeet::None
        };
    }
    if c == d {
        return if on_grid_segment(c, a, b) {
            ExactMeet::Touch(gf(c))
        } else {
            ExactMeet::None
        };
    }
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if o1 == 0 && o2 == 0 {
        // Collinear: parameters along ab, scaled by |ab|².
        let dir = ((b.0 - a.0) as i128, (b.1 - a.1) as i128);
        let len2 = dir.0 * dir.0 + dir.1 * dir.1;
        let param = |p: Grid| (p.0 - a.0) as i128 * dir.0 + (p.1 - a.1) as i128 * dir.1;
        let (pc, pd) = (param(c), param(d));
        let lo = pc.min(pd).max(0);
        let hi = pc.max(pd).min(len2);
        let at = |t: i128| {
            let t = t as f64 / len2 as f64;
            (a.0 as f64 + dir.0 as f64 * t, a.1 as f64 + dir.1 as f64 * t)
        };
        return match hi.cmp(&lo) {
            std::cmp::Ordering::Greater => ExactMeet::Overlap(at(lo), at(hi)),
            std::cmp::Ordering::Equal => ExactMeet::Touch(at(lo)),
            std::cmp::Ordering::Less => ExactMeet::None,
        };
    }
    if o1.signum() * o2.signum() < 0 && o3.signum() * o4.signum() < 0 {
        let t = o3 as f64 / (o3 - o4) as f64;
        return ExactMeet::Proper((
            a.0 as f64 + (b.0 - a.0) as f64 * t,
            a.1 as f64 + (b.1 - a.1) as f64 * t,
        ));
    }
    for (p, (u, v)) in [(a, (c, d)), (b, (c, d)), (c, (a, b)), (d, (a, b))] {
        if on_grid_segment(p, u, v) {
            return ExactMeet::Touch(gf(p));
        }
    }
    ExactMeet::None
}

/// Whether the closed grid segment meets the closed axis-aligned grid
/// rectangle `[x0, x1] × [y0, y1]`, exactly.
pub fn exact_segment_meets_rect(s: [Grid; 2], (x0, y0, x1, y1): (i64, i64, i64, i64)) -> bool {
    let inside = |p: Grid| x0 <= p.0 && p.0 <= x1 && y0 <= p.1 && p.1 <= y1;
    let corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
    inside(s[0])
        || (0..4).any(|i| exact_meet(s, [corners[i], corners[(i + 1) % 4]]) != ExactMeet::None)
}

/// Distance from `p` to the closed segment `ab`, written out independently
/// of the library.
pub fn dist_to_segment(p: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 == 0.0 {
        0.0
    } else {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    };
    (p - (a + ab * t)).norm()
}

/// Distance from `p` to the boundary of the polygon through `vs`.
pub fn dist_to_boundary(vs: &[Point], p: Point) -> f64 {
    let n = vs.len();
    (0..n)
        .map(|i| dist_to_segment(p, vs[i], vs[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}

fn side(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Winding number of the closed polyline through `vs` around `p` (Sunday's
/// algorithm). Meaningful only for points off the polyline.
pub fn winding_number(vs: &[Point], p: Point) -> i32 {
    let n = vs.len();
    let mut w = 0;
    for i in 0..n {
        let (a, b) = (vs[i], vs[(i + 1) % n]);
        if a.y <= p.y {
            if b.y > p.y && side(a, b, p) > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && side(a, b, p) < 0.0 {
            w -= 1;
        }
    }
    w
}

/// Distance between two closed segments, from end point distances unless
/// they cross. Independent of the library's predicates.
pub fn segment_distance(s: &Segment, t: &Segment) -> f64 {
    let (d1, d2) = (side(s.a, s.b, t.a), side(s.a, s.b, t.b));
    let (d3, d4) = (side(t.a, t.b, s.a), side(t.a, t.b, s.b));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    dist_to_segment(s.a, t.a, t.b)
        .min(dist_to_segment(s.b, t.a, t.b))
        .min(dist_to_segment(t.a, s.a, s.b))
        .min(dist_to_segment(t.b, s.a, s.b))
}

/// Rotates `p` by `angle` about the origin, then moves it by `(dx, dy)`.
pub fn rigid(p: Point, angle: f64, (dx, dy): (f64, f64)) -> Point {
    let (s, c) = angle.sin_cos();
    pt(c * p.x - s * p.y + dx, s * p.x + c * p.y + dy)
}

/// Vertices of a star-shaped polygon around `center`: strictly increasing
/// angles, every angular gap below π, radii in `[0.25, 1] * radius`. Such a
/// polygon is simple and counter-clockwise; with varied radii it is usually
/// not convex.
pub fn star_vertices(
    center: (f64, f64),
    radius: f64,
    phase: f64,
    gaps: &[f64],
    radii: &[f64],
) -> Vec<Point> {
    let total: f64 = gaps.iter().sum();
    let mut angle = phase;
    gaps.iter()
        .zip(radii)
        .map(|(g, r)| {
            let p = pt(
                center.0 + r * radius * angle.cos(),
                center.1 + r * radius * angle.sin(),
            );
            angle += g / total * std::f64::consts::TAU;
            p
        })
        .collect()
}

/// Strategy for star-shaped polygons (see [`star_vertices`]) with 3 to 12
/// vertices, centre within `±center_range`, size `radius`.
pub fn star_polygon(center_range: f64, radius: f64) -> impl Strategy<Value = Vec<Point>> {
    // Gap weights in [1, 1.8] keep every gap below 1.8 / (1.8 + 2) of a turn,
    // i.e. below π, for any n ≥ 3.
    (3usize..=12)
        .prop_flat_map(move |n| {
            (
                proptest::collection::vec(1.0..1.8f64, n),
                proptest::collection::vec(0.25..1.0f64, n),
                -center_range..=center_range,
                -center_range..=center_range,
                0.0..std::f64::consts::TAU,
            )
        })
        .prop_map(move |(gaps, radii, cx, cy, phase)| {
            star_vertices((cx, cy), radius, phase, &gaps, &radii)
        })
}

/// Strategy for convex polygons: 3 to 12 points on a circle at increasing
/// angles, every gap below π.
pub fn convex_polygon(center_range: f64, radius: f64) -> impl Strategy<Value = Vec<Point>> {
    (3usize..=12)
        .prop_flat_map(move |n| {
            (
                proptest::collection::vec(1.0..1.8f64, n),
                -center_range..=center_range,
                -center_range..=center_range,
                0.0..std::f64::consts::TAU,
            )
        })
        .prop_map(move |(gaps, cx, cy, phase)| {
            let ones = vec![1.0; gaps.len()];
            star_vertices((cx, cy), radius, phase, &gaps, &ones)
        })
}

/// Joint points of a planar arm with relative joint angles: link `k` points
/// along `θ1 + … + θk` from +x.
pub fn forward_kinematics(base: Point, lengths: &[f64], angles: &[f64]) -> Vec<Point> {
    let mut points = vec![base];
    let (mut p, mut heading) = (base, 0.0);
    for (l, a) in lengths.iter().zip(angles) {
        heading += a;
        p = pt(p.x + l * heading.cos(), p.y + l * heading.sin());
        points.push(p);
    }
    points
}
