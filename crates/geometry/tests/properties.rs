//! Invariants that must hold for all inputs: symmetries of the predicates,
//! invariance under rigid motions (away from degeneracies, where the
//! tolerance rather than the geometry decides), and facts about simple
//! polygons. Every case is seeded; see `common::config`.

mod common;

use std::f64::consts::{PI, TAU};

use common::{dist_to_boundary, rigid, segment_distance, winding_number};
use geometry::tolerance::EPS;
use geometry::{
    Location, Orientation, Point, Polygon, Segment, SegmentIntersection, orientation,
    point_segment_distance, polygons_overlap, pt,
};
use proptest::prelude::*;

fn coord() -> impl Strategy<Value = f64> {
    -1.0e4..1.0e4f64
}

fn point() -> impl Strategy<Value = Point> {
    (coord(), coord()).prop_map(|(x, y)| pt(x, y))
}

/// Triples of points that are often collinear, nearly so, or coincident:
/// `c` is placed at parameter `t` along `ab` and then lifted by a height
/// chosen from exact zero, rounding-level noise, and clear turns.
fn triple() -> impl Strategy<Value = (Point, Point, Point)> {
    (
        point(),
        point(),
        -2.0..3.0f64,
        prop_oneof![
            Just(0.0),
            Just(1e-13),
            Just(-1e-13),
            Just(1e-6),
            Just(-1e-6),
            -10.0..10.0f64
        ],
        prop::bool::weighted(0.1),
    )
        .prop_map(|(a, b, t, h, same)| {
            let b = if same { a } else { b };
            let d = b - a;
            let n = if d.norm() > 0.0 {
                pt(-d.y, d.x) - pt(0.0, 0.0)
            } else {
                d
            };
            let n = if n.norm() > 0.0 { n / n.norm() } else { n };
            (a, b, a + d * t + n * h)
        })
}

/// Whether the height of triangle `abc` over its longest side is so close to
/// `EPS` that either answer would be right.
fn near_collinear_threshold(a: Point, b: Point, c: Point) -> bool {
    let longest = (b - a).norm().max((c - b).norm()).max((a - c).norm());
    if longest == 0.0 {
        return false;
    }
    let h = geometry::predicates::cross(a, b, c).abs() / longest;
    (0.5 * EPS..2.0 * EPS).contains(&h)
}

/// Pairs of segments built to meet in every way: random, sharing an end
/// point, a T-junction, a collinear overlap, and a zero-length segment.
fn segment_pair() -> impl Strategy<Value = (Segment, Segment)> {
    (
        point(),
        point(),
        point(),
        0.0..1.0f64,
        0.0..1.0f64,
        -0.5..1.5f64,
        0..5u8,
    )
        .prop_map(|(a, b, c, u, v, w, kind)| {
            let s = Segment::new(a, b);
            let t = match kind {
                0 => Segment::new(c, s.at(u)),
                1 => Segment::new(s.b, c),
                2 => Segment::new(s.at(u), c),
                3 => Segment::new(s.at(w), s.at(v)),
                _ => Segment::new(s.at(w), s.at(w)),
            };
            (s, t)
        })
}

fn close(p: Point, q: Point, tol: f64) -> bool {
    (p - q).norm() <= tol
}

fn scale_of(s: &Segment, t: &Segment) -> f64 {
    [s.a, s.b, t.a, t.b]
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .fold(1.0, f64::max)
}

fn same_kind(x: &SegmentIntersection, y: &SegmentIntersection) -> bool {
    std::mem::discriminant(x) == std::mem::discriminant(y)
}

/// Whether some end point is so close to the other segment (or the two
/// segments so close to parallel and near each other) that the tolerance
/// decides the intersection kind.
fn near_degenerate(s: &Segment, t: &Segment) -> bool {
    let tol = 1e-6;
    [(s.a, t), (s.b, t), (t.a, s), (t.b, s)]
        .iter()
        .any(|(p, seg)| point_segment_distance(*p, seg) < tol)
}

/// A rigid motion: rotation by `angle` about the origin, then a shift.
fn motion() -> impl Strategy<Value = (f64, (f64, f64))> {
    (0.0..TAU, (coord(), coord()))
}

proptest! {
    #![proptest_config(common::config(256))]

    // ------------------------------------------------------- orientation

    #[test]
    fn orientation_reverses_when_two_points_are_swapped((a, b, c) in triple()) {
        prop_assume!(!near_collinear_threshold(a, b, c));
        let o = orientation(a, b, c);
        prop_assert_eq!(orientation(b, a, c), o.reversed());
        prop_assert_eq!(orientation(a, c, b), o.reversed());
        prop_assert_eq!(orientation(c, b, a), o.reversed());
    }

    #[test]
    fn orientation_is_invariant_under_cyclic_permutation((a, b, c) in triple()) {
        prop_assume!(!near_collinear_threshold(a, b, c));
        let o = orientation(a, b, c);
        prop_assert_eq!(orientation(b, c, a), o);
        prop_assert_eq!(orientation(c, a, b), o);
    }

    #[test]
    fn orientation_is_invariant_under_rigid_motions(
        (a, b, c) in triple(),
        (angle, shift) in motion(),
    ) {
        // Rounding in the motion moves points by ~1e-12; keep clear of the
        // threshold by a wide margin.
        let longest = (b - a).norm().max((c - b).norm()).max((a - c).norm());
        let h = if longest == 0.0 { 0.0 } else { geometry::predicates::cross(a, b, c).abs() / longest };
        prop_assume!(!(1e-11..1e-7).contains(&h));
        let m = |p| rigid(p, angle, shift);
        prop_assert_eq!(orientation(m(a), m(b), m(c)), orientation(a, b, c));
    }

    // ------------------------------------------------------ intersection

    #[test]
    fn segment_intersection_is_symmetric((s, t) in segment_pair()) {
        let (st, ts) = (s.intersect(&t), t.intersect(&s));
        prop_assert!(same_kind(&st, &ts), "{:?} vs {:?}", st, ts);
        let tol = 1e-9 * scale_of(&s, &t);
        match (st, ts) {
            (SegmentIntersection::Proper(p), SegmentIntersection::Proper(q))
            | (SegmentIntersection::Touch(p), SegmentIntersection::Touch(q)) => {
                prop_assert!(close(p, q, tol), "{:?} vs {:?}", p, q);
            }
            (SegmentIntersection::Overlap(p), SegmentIntersection::Overlap(q)) => {
                let same = close(p.a, q.a, tol) && close(p.b, q.b, tol);
                let flipped = close(p.a, q.b, tol) && close(p.b, q.a, tol);
                prop_assert!(same || flipped, "{:?} vs {:?}", p, q);
            }
            _ => {}
        }
    }

    #[test]
    fn intersection_point_lies_on_both_segments((s, t) in segment_pair()) {
        let tol = 1e-9 * scale_of(&s, &t);
        match s.intersect(&t) {
            SegmentIntersection::Proper(p) | SegmentIntersection::Touch(p) => {
                prop_assert!(point_segment_distance(p, &s) <= tol);
                prop_assert!(point_segment_distance(p, &t) <= tol);
            }
            SegmentIntersection::Overlap(piece) => {
                for p in [piece.a, piece.b, piece.midpoint()] {
                    prop_assert!(point_segment_distance(p, &s) <= tol);
                    prop_assert!(point_segment_distance(p, &t) <= tol);
                }
                prop_assert!(piece.direction().dot(&s.direction()) > 0.0);
            }
            SegmentIntersection::None => {
                prop_assert!(segment_distance(&s, &t) > 0.0);
            }
        }
    }

    #[test]
    fn segment_intersection_kind_is_invariant_under_rigid_motions(
        a in point(), b in point(), c in point(), d in point(),
        (angle, shift) in motion(),
    ) {
        let (s, t) = (Segment::new(a, b), Segment::new(c, d));
        prop_assume!(!near_degenerate(&s, &t));
        let m = |p| rigid(p, angle, shift);
        let (ms, mt) = (Segment::new(m(a), m(b)), Segment::new(m(c), m(d)));
        prop_assert!(same_kind(&s.intersect(&t), &ms.intersect(&mt)));
    }

    #[test]
    fn point_segment_distance_is_invariant_under_rigid_motions(
        p in point(), a in point(), b in point(),
        (angle, shift) in motion(),
    ) {
        let m = |q| rigid(q, angle, shift);
        let d = point_segment_distance(p, &Segment::new(a, b));
        let md = point_segment_distance(m(p), &Segment::new(m(a), m(b)));
        prop_assert!((d - md).abs() <= 1e-9 * (1.0 + d));
    }

    // ---------------------------------------------------------- polygons

    #[test]
    fn point_location_is_invariant_under_rigid_motions(
        vs in common::star_polygon(1.0e4, 5.0),
        probes in proptest::collection::vec((-6.0..6.0f64, -6.0..6.0f64), 16),
        (angle, shift) in motion(),
    ) {
        let p = Polygon::new(vs.clone()).expect("star polygons are simple");
        let moved = Polygon::new(vs.iter().map(|&v| rigid(v, angle, shift)).collect())
            .expect("a moved simple polygon is simple");
        let c = vs[0];
        for (dx, dy) in probes {
            let q = pt(c.x + dx, c.y + dy);
            if dist_to_boundary(&vs, q) < 1e-6 {
                continue;
            }
            prop_assert_eq!(p.locate(q), moved.locate(rigid(q, angle, shift)), "{:?}", q);
        }
    }

    #[test]
    fn segment_polygon_queries_are_invariant_under_rigid_motions(
        vs in common::star_polygon(100.0, 5.0),
        ends in ((-110.0..110.0f64, -110.0..110.0f64), (-8.0..8.0f64, -8.0..8.0f64)),
        (angle, shift) in motion(),
    ) {
        let p = Polygon::new(vs.clone()).unwrap();
        let moved = Polygon::new(vs.iter().map(|&v| rigid(v, angle, shift)).collect()).unwrap();
        let ((x, y), (dx, dy)) = ends;
        let s = Segment::new(pt(x, y), pt(x + dx, y + dy));
        // Skip segments whose ends, or the polygon's vertices, are near the
        // other's boundary.
        let n = p.len();
        let near = dist_to_boundary(&vs, s.a) < 1e-6
            || dist_to_boundary(&vs, s.b) < 1e-6
            || (0..n).any(|i| point_segment_distance(p.vertex(i), &s) < 1e-6);
        prop_assume!(!near);
        let ms = Segment::new(rigid(s.a, angle, shift), rigid(s.b, angle, shift));
        prop_assert_eq!(p.intersects_segment(&s), moved.intersects_segment(&ms));
        prop_assert_eq!(p.segment_enters_interior(&s), moved.segment_enters_interior(&ms));
        // Without degeneracies, meeting the closed polygon means entering it.
        prop_assert_eq!(p.intersects_segment(&s), p.segment_enters_interior(&s));
        prop_assert_eq!(p.intersects_segment(&s), p.intersects_segment(&s.reversed()));
    }

    #[test]
    fn convex_combination_of_a_convex_polygons_vertices_is_inside(
        vs in common::convex_polygon(1.0e4, 10.0),
        weights in proptest::collection::vec(0.0..1.0f64, 12),
    ) {
        let p = Polygon::new(vs.clone()).unwrap();
        prop_assert!(p.is_convex());
        let w = &weights[..vs.len()];
        let total: f64 = w.iter().sum();
        prop_assume!(total > 1e-3);
        let base = vs[0];
        let q = base + vs.iter().zip(w).map(|(v, wi)| (v - base) * (wi / total)).sum::<geometry::Vector>();
        prop_assert!(p.contains(q), "{:?}", q);
    }

    #[test]
    fn interior_angles_of_a_simple_polygon_sum_to_n_minus_2_half_turns(
        vs in common::star_polygon(1.0e4, 5.0),
        clockwise in any::<bool>(),
    ) {
        let n = vs.len();
        let mut vs = vs;
        if clockwise {
            vs.reverse();
        }
        let p = Polygon::new(vs).unwrap();
        let sum: f64 = (0..n).map(|i| p.interior_angle(i)).sum();
        prop_assert!((sum - (n as f64 - 2.0) * PI).abs() < 1e-9 * n as f64, "{} for n = {}", sum, n);
        for i in 0..n {
            let a = p.interior_angle(i);
            prop_assert!(a > 0.0 && a < TAU);
        }
    }

    #[test]
    fn area_is_invariant_under_rigid_motions(
        vs in common::star_polygon(10.0, 5.0),
        (angle, shift) in motion(),
    ) {
        let a = Polygon::new(vs.clone()).unwrap().area();
        let moved = Polygon::new(vs.iter().map(|&v| rigid(v, angle, shift)).collect()).unwrap();
        prop_assert!(a > 0.0);
        prop_assert!((moved.area() - a).abs() <= 1e-10 * a, "{} vs {}", moved.area(), a);
    }

    #[test]
    fn area_does_not_depend_on_the_input_orientation(vs in common::star_polygon(1.0e4, 5.0)) {
        let ccw = Polygon::new(vs.clone()).unwrap();
        let mut rev = vs;
        rev.reverse();
        let cw = Polygon::new(rev).unwrap();
        prop_assert!((ccw.area() - cw.area()).abs() <= 1e-12 * ccw.area());
        prop_assert!(cw.area() > 0.0);
    }

    #[test]
    fn interior_point_is_strictly_inside(vs in common::star_polygon(1.0e4, 5.0)) {
        let p = Polygon::new(vs.clone()).unwrap();
        let q = p.interior_point();
        prop_assert_eq!(p.locate(q), Location::Inside);
        prop_assert_eq!(winding_number(&vs, q), 1);
        prop_assert!(dist_to_boundary(&vs, q) > EPS);
    }

    #[test]
    fn interior_point_is_strictly_inside_thin_polygons(
        vs in common::star_polygon(1.0e4, 5.0),
        squash in 1e-4..1e-2f64,
    ) {
        // The star flattened vertically, down to 1e-3 high.
        let c = vs[0];
        let thin: Vec<Point> = vs.iter().map(|v| pt(v.x, c.y + (v.y - c.y) * squash)).collect();
        let p = Polygon::new(thin.clone()).unwrap();
        let q = p.interior_point();
        prop_assert_eq!(p.locate(q), Location::Inside);
        prop_assert_eq!(winding_number(&thin, q), 1);
    }

    #[test]
    fn polygons_overlap_is_symmetric(
        a in common::star_polygon(6.0, 5.0),
        b in common::star_polygon(6.0, 5.0),
    ) {
        let (p, q) = (Polygon::new(a).unwrap(), Polygon::new(b).unwrap());
        prop_assert_eq!(polygons_overlap(&p, &q), polygons_overlap(&q, &p));
    }

    #[test]
    fn polygons_overlap_when_a_point_is_inside_both(
        a in common::star_polygon(6.0, 5.0),
        b in common::star_polygon(6.0, 5.0),
        probes in proptest::collection::vec((-12.0..12.0f64, -12.0..12.0f64), 64),
    ) {
        let (p, q) = (Polygon::new(a).unwrap(), Polygon::new(b).unwrap());
        let overlap = polygons_overlap(&p, &q);
        for (x, y) in probes {
            let r = pt(x, y);
            if p.contains_strictly(r) && q.contains_strictly(r) {
                prop_assert!(overlap, "{:?} is inside both", r);
            }
        }
        prop_assert!(polygons_overlap(&p, &p));
    }

    #[test]
    fn polygons_overlap_is_invariant_under_rigid_motions(
        a in common::star_polygon(6.0, 5.0),
        b in common::star_polygon(6.0, 5.0),
        (angle, shift) in motion(),
    ) {
        // Skip pairs where a vertex of one is within 1e-6 of the other.
        let near = a.iter().any(|&v| dist_to_boundary(&b, v) < 1e-6)
            || b.iter().any(|&v| dist_to_boundary(&a, v) < 1e-6);
        prop_assume!(!near);
        let m = |vs: &[Point]| Polygon::new(vs.iter().map(|&v| rigid(v, angle, shift)).collect()).unwrap();
        let (p, q) = (Polygon::new(a.clone()).unwrap(), Polygon::new(b.clone()).unwrap());
        prop_assert_eq!(polygons_overlap(&p, &q), polygons_overlap(&m(&a), &m(&b)));
    }

    #[test]
    fn translated_copy_touching_along_an_edge_does_not_overlap(
        (x, y, w, h) in (coord(), coord(), 0.01..50.0f64, 0.01..50.0f64),
    ) {
        let r = Polygon::rectangle(x, y, x + w, y + h).unwrap();
        let right = r.translated(geometry::Vector::new(w, 0.0));
        let up = r.translated(geometry::Vector::new(0.0, h));
        let diagonal = r.translated(geometry::Vector::new(w, h));
        let half = r.translated(geometry::Vector::new(0.5 * w, 0.5 * h));
        prop_assert!(!polygons_overlap(&r, &right));
        prop_assert!(!polygons_overlap(&r, &up));
        prop_assert!(!polygons_overlap(&r, &diagonal));
        prop_assert!(polygons_overlap(&r, &half));
    }

    #[test]
    fn clockwise_and_counter_clockwise_input_give_the_same_polygon(
        vs in common::star_polygon(1.0e4, 5.0),
        probes in proptest::collection::vec((-6.0..6.0f64, -6.0..6.0f64), 16),
    ) {
        let ccw = Polygon::new(vs.clone()).unwrap();
        let mut rev = vs.clone();
        rev.reverse();
        let cw = Polygon::new(rev).unwrap();
        let mut a = ccw.vertices().to_vec();
        let mut b = cw.vertices().to_vec();
        a.sort_by(|p, q| p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y)));
        b.sort_by(|p, q| p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y)));
        prop_assert_eq!(a, b);
        for (dx, dy) in probes {
            let q = pt(vs[0].x + dx, vs[0].y + dy);
            prop_assert_eq!(ccw.locate(q), cw.locate(q));
        }
    }
}

#[test]
fn orientation_answers_are_the_three_turns() {
    // A sanity anchor for the properties above: all three answers occur.
    let (a, b) = (pt(0.0, 0.0), pt(1.0, 0.0));
    assert_eq!(
        orientation(a, b, pt(0.5, 1.0)),
        Orientation::CounterClockwise
    );
    assert_eq!(orientation(a, b, pt(0.5, -1.0)), Orientation::Clockwise);
    assert_eq!(orientation(a, b, pt(0.5, 0.0)), Orientation::Collinear);
}
