//! `ObstacleSet`: the planner's hot-loop collision queries, checked against
//! the plain `Polygon` predicates, an exact grid oracle and independently
//! computed distances.

mod common;

use common::{exact_segment_meets_rect, forward_kinematics};
use fixtures::narrow_passage;
use geometry::tolerance::EPS;
use geometry::{Aabb, ObstacleSet, Point, Polygon, Segment, point_segment_distance, pt};
use proptest::prelude::*;

fn scene() -> ObstacleSet {
    ObstacleSet::new(narrow_passage().obstacles)
}

fn seg(ax: f64, ay: f64, bx: f64, by: f64) -> Segment {
    Segment::new(pt(ax, ay), pt(bx, by))
}

/// The reference answer: some polygon meets the segment.
fn polygons_hit(set: &ObstacleSet, s: &Segment) -> bool {
    set.polygons().iter().any(|p| p.intersects_segment(s))
}

/// Distance from the segment to the union of the closed obstacles, from the
/// library's point–segment distance on every edge/end point pair (zero when
/// the segment meets an obstacle).
fn distance_to_obstacles(set: &ObstacleSet, s: &Segment) -> f64 {
    if polygons_hit(set, s) {
        return 0.0;
    }
    set.polygons()
        .iter()
        .flat_map(|p| p.edges())
        .map(|e| {
            point_segment_distance(s.a, &e)
                .min(point_segment_distance(s.b, &e))
                .min(point_segment_distance(e.a, s))
                .min(point_segment_distance(e.b, s))
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn set_keeps_its_polygons_and_lists_every_vertex() {
    let set = scene();
    assert_eq!(set.len(), 5);
    assert!(!set.is_empty());
    assert_eq!(set.polygons(), &narrow_passage().obstacles[..]);
    let vertices: Vec<Point> = set.vertices().collect();
    assert_eq!(vertices.len(), 20);
    assert!(vertices.contains(&pt(30.0, 29.0)) && vertices.contains(&pt(56.0, 10.0)));
}

#[test]
fn empty_set_hits_nothing() {
    let set = ObstacleSet::new(vec![]);
    assert!(set.is_empty());
    let s = seg(0.0, 0.0, 10.0, 10.0);
    assert!(!set.contains(pt(1.0, 1.0)));
    assert!(!set.segment_hits(&s));
    assert!(!set.chain_hits_from_free_base(&[s.a, s.b]));
    assert!(!set.capsule_hits(&s, 5.0));
}

#[test]
fn contains_counts_the_closed_obstacles() {
    let set = scene();
    assert!(set.contains(pt(16.0, 20.0)));
    assert!(set.contains(pt(19.0, 20.0)), "on an edge");
    assert!(set.contains(pt(30.0, 29.0)), "a corner");
    assert!(!set.contains(pt(45.0, 26.5)), "in the passage");
    assert!(!set.contains(pt(24.0, 2.0)), "the arm base");
}

#[test]
fn segment_hits_catalogue() {
    let set = scene();
    let hits = [
        ("crosses an obstacle", seg(10.0, 20.0, 25.0, 20.0)),
        ("inside an obstacle", seg(15.0, 20.0, 18.0, 30.0)),
        ("ends on an edge", seg(25.0, 20.0, 19.0, 20.0)),
        ("touches a corner", seg(25.0, 35.0, 30.0, 29.0)),
        ("runs along an edge", seg(35.0, 24.0, 65.0, 24.0)),
        ("zero length on an edge", seg(45.0, 29.0, 45.0, 29.0)),
    ];
    for (what, s) in hits {
        assert!(set.segment_hits(&s), "{what}");
        assert!(polygons_hit(&set, &s), "{what}");
    }
    let misses = [
        ("through the passage", seg(25.0, 26.5, 66.0, 26.5)),
        ("below the obstacles", seg(0.0, 1.0, 67.0, 1.0)),
        ("near miss of a corner", seg(25.0, 35.0, 30.0 - 1e-6, 29.0)),
        (
            "parallel, 1e-7 from an edge",
            seg(35.0, 29.0 - 1e-7, 65.0, 29.0 - 1e-7),
        ),
        ("zero length in the passage", seg(45.0, 26.0, 45.0, 26.0)),
    ];
    for (what, s) in misses {
        assert!(!set.segment_hits(&s), "{what}");
        assert!(!polygons_hit(&set, &s), "{what}");
    }
}

#[test]
fn segment_within_eps_of_an_edge_hits_it_and_farther_does_not() {
    let set = scene();
    assert!(set.segment_hits(&seg(45.0, 24.0 + 0.5 * EPS, 45.0, 26.0)));
    assert!(!set.segment_hits(&seg(45.0, 24.0 + 3.0 * EPS, 45.0, 26.0)));
}

#[test]
fn chain_check_finds_a_collision_in_any_link() {
    let set = scene();
    let base = pt(24.0, 2.0);
    assert!(!set.chain_hits_from_free_base(&[base]));
    assert!(!set.chain_hits_from_free_base(&[]));
    // Into the passage and out again; then two more links, the last of
    // which enters the obstacle above the passage.
    let free = [base, pt(24.0, 26.5), pt(50.0, 26.5), pt(64.0, 26.5)];
    assert!(!set.chain_hits_from_free_base(&free));
    let mut hit = free.to_vec();
    hit.push(pt(64.0, 33.0));
    hit.push(pt(50.0, 33.0));
    assert!(set.chain_hits_from_free_base(&hit));
}

#[test]
fn capsule_of_radius_r_detects_a_corner_within_r_but_not_beyond() {
    let corner = pt(2.0, 2.0);
    let set = ObstacleSet::new(vec![Polygon::rectangle(0.0, 0.0, 2.0, 2.0).unwrap()]);
    let normal = (pt(1.0, 1.0) - pt(0.0, 0.0)).normalize();
    let tangent = (pt(1.0, -1.0) - pt(0.0, 0.0)).normalize();
    for r in [0.01, 0.5, 3.0] {
        for (factor, expected) in [(0.9, true), (0.999, true), (1.001, false), (1.1, false)] {
            let mid = corner + normal * (factor * r);
            let link = Segment::new(mid + tangent * 3.0, mid - tangent * 3.0);
            // Independent check of the geometry: the corner is the closest
            // obstacle point, at factor × r.
            let d = point_segment_distance(corner, &link);
            assert!((d - factor * r).abs() < 1e-12);
            assert_eq!(
                set.capsule_hits(&link, r),
                expected,
                "r = {r}, distance = {d}"
            );
        }
    }
}

#[test]
fn capsule_end_cap_reaches_an_edge() {
    let set = ObstacleSet::new(vec![Polygon::rectangle(0.0, 0.0, 2.0, 2.0).unwrap()]);
    // Pointing at the right edge, ending 0.5 from it.
    let link = seg(5.0, 1.0, 2.5, 1.0);
    assert!(set.capsule_hits(&link, 0.6));
    assert!(!set.capsule_hits(&link, 0.4));
}

#[test]
fn capsule_inside_an_obstacle_hits_it() {
    let set = ObstacleSet::new(vec![Polygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap()]);
    assert!(set.capsule_hits(&seg(4.0, 4.0, 6.0, 6.0), 0.1));
    assert!(set.capsule_hits(&seg(4.0, 4.0, 6.0, 6.0), 0.0));
}

#[test]
fn thick_link_fits_through_the_passage_only_when_thin_enough() {
    // The passage between y = 24 and y = 29 is 5 wide.
    let set = scene();
    let link = seg(32.0, 26.5, 40.0, 26.5);
    assert!(!set.capsule_hits(&link, 0.0));
    assert!(!set.capsule_hits(&link, 2.4));
    assert!(set.capsule_hits(&link, 2.6));
}

// ---------------------------------------------------------------- properties

fn scene_point() -> impl Strategy<Value = Point> {
    (-5.0..72.0f64, -5.0..58.0f64).prop_map(|(x, y)| pt(x, y))
}

/// A point inside obstacle `k` of the scene (fractions of its box).
fn point_in_obstacle() -> impl Strategy<Value = (usize, Point)> {
    let boxes: Vec<Aabb> = narrow_passage()
        .obstacles
        .iter()
        .map(Polygon::aabb)
        .collect();
    (0..boxes.len(), 0.0..=1.0f64, 0.0..=1.0f64).prop_map(move |(k, u, v)| {
        let Aabb { min, max } = boxes[k];
        (
            k,
            pt(min.x + u * (max.x - min.x), min.y + v * (max.y - min.y)),
        )
    })
}

/// A segment between integer points: these touch corners and run along
/// edges of the integer rectangles exactly.
fn grid_segment() -> impl Strategy<Value = [(i64, i64); 2]> {
    ((10i64..=62, 0i64..=52), (10i64..=62, 0i64..=52)).prop_map(|(a, b)| [a, b])
}

fn to_segment([a, b]: [(i64, i64); 2]) -> Segment {
    Segment::new(pt(a.0 as f64, a.1 as f64), pt(b.0 as f64, b.1 as f64))
}

proptest! {
    #![proptest_config(common::config(256))]

    #[test]
    fn segment_hits_agrees_with_polygon_intersects_segment(a in scene_point(), b in scene_point()) {
        let set = scene();
        let s = Segment::new(a, b);
        prop_assert_eq!(set.segment_hits(&s), polygons_hit(&set, &s));
    }

    #[test]
    fn segment_inside_an_obstacle_hits_it((k, a) in point_in_obstacle(), (l, b) in point_in_obstacle()) {
        let set = scene();
        let s = Segment::new(a, b);
        prop_assert!(set.segment_hits(&s));
        prop_assert!(polygons_hit(&set, &s));
        if k == l {
            // Wholly inside one obstacle, touching no edge (unless on one).
            prop_assert!(set.polygons()[k].intersects_segment(&s));
        }
    }

    /// Integer segments against the integer rectangles: both queries must
    /// give the exact answer, touching corners and edges included.
    #[test]
    fn segment_hits_is_exact_on_grid_segments(g in grid_segment()) {
        let set = scene();
        let s = to_segment(g);
        let want = set.polygons().iter().map(Polygon::aabb).any(|Aabb { min, max }| {
            exact_segment_meets_rect(g, (min.x as i64, min.y as i64, max.x as i64, max.y as i64))
        });
        prop_assert_eq!(set.segment_hits(&s), want);
        prop_assert_eq!(polygons_hit(&set, &s), want);
        prop_assert_eq!(set.capsule_hits(&s, 0.0), want);
    }

    /// From the free base, the edge-only chain check agrees with checking
    /// every link on its own.
    #[test]
    fn chain_check_from_a_free_base_agrees_with_per_link_checks(
        angles in proptest::collection::vec(-std::f64::consts::PI..std::f64::consts::PI, 6),
    ) {
        let set = scene();
        let arm = narrow_passage();
        prop_assert!(!set.contains(arm.base));
        let joints = forward_kinematics(arm.base, &arm.links, &angles);
        let per_link = joints.windows(2).any(|w| set.segment_hits(&Segment::new(w[0], w[1])));
        prop_assert_eq!(set.chain_hits_from_free_base(&joints), per_link);
    }

    /// The same from random free starting points, with random joints.
    #[test]
    fn chain_check_from_random_free_points_agrees_with_per_link_checks(
        start in scene_point(),
        rest in proptest::collection::vec(scene_point(), 1..6),
    ) {
        let set = scene();
        prop_assume!(!set.contains(start));
        let mut joints = vec![start];
        joints.extend(rest);
        let per_link = joints.windows(2).any(|w| set.segment_hits(&Segment::new(w[0], w[1])));
        prop_assert_eq!(set.chain_hits_from_free_base(&joints), per_link);
    }

    #[test]
    fn capsule_of_radius_zero_behaves_like_segment_hits(a in scene_point(), b in scene_point()) {
        let set = scene();
        let s = Segment::new(a, b);
        prop_assert_eq!(set.capsule_hits(&s, 0.0), set.segment_hits(&s));
    }

    /// The certificate's clearance bound: never above the true distance (it
    /// must be a lower bound), and the distance itself, to within the
    /// boxes' `EPS` growth, below the limit; at least the limit beyond it.
    /// The narrow-passage obstacles are rectangles (the box fast path); the
    /// triangle and the L-shape take the edge loop.
    #[test]
    fn segment_clearance_is_the_distance_below_its_limit(
        a in scene_point(),
        len in 0.0..12.0f64,
        heading in 0.0..std::f64::consts::TAU,
        limit in 0.5..30.0f64,
        mixed in any::<bool>(),
    ) {
        let set = if mixed {
            let mut polygons = narrow_passage().obstacles;
            polygons.push(Polygon::new(vec![pt(2.0, 44.0), pt(10.0, 44.0), pt(6.0, 50.0)]).unwrap());
            polygons.push(Polygon::new(vec![
                pt(22.0, 44.0), pt(32.0, 44.0), pt(32.0, 46.0), pt(24.0, 46.0), pt(24.0, 51.0), pt(22.0, 51.0),
            ]).unwrap());
            ObstacleSet::new(polygons)
        } else {
            scene()
        };
        let s = Segment::new(a, pt(a.x + len * heading.cos(), a.y + len * heading.sin()));
        let d = distance_to_obstacles(&set, &s);
        let c = set.segment_clearance(&s, limit);
        prop_assert!(c <= d + 1e-9, "clearance {} above the distance {}", c, d);
        if d < limit {
            prop_assert!(c >= d - 2.0 * EPS, "clearance {} far below the distance {}", c, d);
        } else {
            prop_assert!(c >= limit - 2.0 * EPS, "clearance {} below the limit {} (distance {})", c, limit, d);
        }
    }

    /// A point's clearance (a zero-length segment, as the backbone's
    /// meander asks for it) is its distance below the limit.
    #[test]
    fn a_points_clearance_is_its_distance_below_its_limit(
        a in scene_point(),
        limit in 0.5..30.0f64,
    ) {
        let set = scene();
        let s = Segment::new(a, a);
        let d = distance_to_obstacles(&set, &s);
        let c = set.segment_clearance(&s, limit);
        prop_assert!(c <= d + 1e-9, "clearance {} above the distance {}", c, d);
        prop_assert!(c >= d.min(limit) - 2.0 * EPS, "clearance {} below {} (limit {})", c, d, limit);
    }

    /// `point_clearance` is `segment_clearance` of a segment of no length,
    /// bit for bit, among boxes (its fast path) and among a triangle and
    /// an L-shape too (which it measures as segments), for limits below
    /// and above the distance.
    #[test]
    fn a_points_clearance_is_the_clearance_of_a_segment_of_no_length(
        a in scene_point(),
        limit in -1.0..30.0f64,
        mixed in any::<bool>(),
    ) {
        let mut polygons = narrow_passage().obstacles;
        if mixed {
            polygons.push(Polygon::new(vec![pt(2.0, 44.0), pt(10.0, 44.0), pt(6.0, 50.0)]).unwrap());
            polygons.push(Polygon::new(vec![
                pt(22.0, 44.0), pt(32.0, 44.0), pt(32.0, 46.0), pt(24.0, 46.0), pt(24.0, 51.0), pt(22.0, 51.0),
            ]).unwrap());
        }
        let set = ObstacleSet::new(polygons);
        let by_segment = set.segment_clearance(&Segment::new(a, a), limit);
        prop_assert_eq!(set.point_clearance(a, limit).to_bits(), by_segment.to_bits());
    }

    /// A capsule hits exactly when the link passes within its radius of an
    /// obstacle, by an independently computed distance. Cases within 1e-6 of
    /// the radius are left to the tolerance and skipped.
    #[test]
    fn capsule_hits_iff_the_link_passes_within_its_radius(
        a in scene_point(),
        len in 0.0..12.0f64,
        heading in 0.0..std::f64::consts::TAU,
        r in 0.0..4.0f64,
    ) {
        let set = scene();
        let s = Segment::new(a, pt(a.x + len * heading.cos(), a.y + len * heading.sin()));
        let d = distance_to_obstacles(&set, &s);
        prop_assume!((d - r).abs() > 1e-6);
        prop_assert_eq!(set.capsule_hits(&s, r), d <= r, "distance {}", d);
    }
}
