//! `SweptRegion`: the loop traced by an arm in two configurations, used to
//! reject motions that pass through an obstacle (paper, Fig. 7 and 8).
//!
//! The paper says only that the planner "constructs a polygonal shape (not
//! necessarily convex) using the manipulator in the two adjacent
//! configurations" and rejects the motion "if this polygonal shape contains
//! an obstacle vertex". For a loop that crosses itself the paper does not say
//! what "contains" means; the library fixes the even-odd rule, and the tests
//! below pin that choice, including its consequence that a doubly covered
//! lobe counts as outside.

mod common;

use common::winding_number;
use geometry::tolerance::EPS;
use geometry::{ObstacleSet, Point, Polygon, SweptRegion, pt};

fn pts(v: &[(f64, f64)]) -> Vec<Point> {
    v.iter().map(|&(x, y)| pt(x, y)).collect()
}

#[test]
fn loop_runs_from_the_base_along_a_then_back_along_b() {
    let a = pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]);
    let b = pts(&[(0.0, 0.0), (0.0, 1.0), (0.0, 2.0)]);
    let r = SweptRegion::new(&a, &b);
    // Base, A's joints to A's tip, B's tip, B's joints back; the loop closes
    // onto the base without repeating it.
    assert_eq!(
        r.ring(),
        &pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (0.0, 2.0), (0.0, 1.0)])[..]
    );
}

#[test]
fn single_link_rotation_covers_the_triangle_between_its_positions() {
    // The polygonal shape is the chord triangle, not the circular sector the
    // link actually sweeps: points between chord and arc are outside.
    let a = pts(&[(0.0, 0.0), (4.0, 0.0)]);
    let b = pts(&[(0.0, 0.0), (0.0, 4.0)]);
    let r = SweptRegion::new(&a, &b);
    assert!(r.contains(pt(1.0, 1.0)));
    assert!(r.contains(pt(0.1, 3.8)));
    assert!(!r.contains(pt(2.5, 2.5)), "beyond the chord");
    assert!(!r.contains(pt(-1.0, 1.0)));
    assert!(!r.contains(pt(1.0, -0.1)));
}

#[test]
fn points_on_either_arm_or_on_the_closing_edge_count_as_inside() {
    let a = pts(&[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0)]);
    let b = pts(&[(0.0, 0.0), (-4.0, 0.0), (-4.0, 4.0)]);
    let r = SweptRegion::new(&a, &b);
    for p in [
        pt(2.0, 0.0),
        pt(4.0, 4.0),
        pt(-4.0, 2.0),
        pt(0.0, 4.0),
        pt(0.0, 0.0),
    ] {
        assert!(r.contains(p), "{p:?}");
    }
    // Within EPS of an arm still counts; farther does not.
    assert!(r.contains(pt(4.0 + 0.5 * EPS, 2.0)));
    assert!(!r.contains(pt(4.0 + 3.0 * EPS, 2.0)));
}

#[test]
fn non_convex_sweep_excludes_its_notch() {
    // Two three-link arms folding the same way: the loop is a U.
    let a = pts(&[(0.0, 0.0), (0.0, 3.0), (1.0, 3.0), (1.0, 1.0)]);
    let b = pts(&[(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (2.0, 1.0)]);
    let r = SweptRegion::new(&a, &b);
    assert!(r.contains(pt(0.5, 2.0)));
    assert!(r.contains(pt(2.5, 2.0)));
    assert!(r.contains(pt(1.5, 0.5)));
    assert!(!r.contains(pt(1.5, 2.5)), "in the notch between the arms");
}

/// The obstacle of the Fig. 7/8 scenes, and the vertices the check looks at.
fn obstacle() -> ObstacleSet {
    ObstacleSet::new(vec![Polygon::rectangle(3.0, 1.0, 5.0, 2.0).unwrap()])
}

#[test]
fn fig7_motion_through_the_obstacle_sweeps_its_vertices() {
    // Two links of length 5 reaching (8, 0): elbow down, then elbow up. Both
    // configurations are collision-free, but flipping the elbow drags the
    // arm through the obstacle.
    let obstacles = obstacle();
    let elbow_down = pts(&[(0.0, 0.0), (4.0, -3.0), (8.0, 0.0)]);
    let elbow_up = pts(&[(0.0, 0.0), (4.0, 3.0), (8.0, 0.0)]);
    assert!(!obstacles.chain_hits_from_free_base(&elbow_down));
    assert!(!obstacles.chain_hits_from_free_base(&elbow_up));
    let r = SweptRegion::new(&elbow_down, &elbow_up);
    for v in obstacles.vertices() {
        assert!(r.contains(v), "{v:?}");
    }
    assert!(r.contains_any(obstacles.vertices()));
}

#[test]
fn fig8_motion_around_the_obstacle_sweeps_no_vertex() {
    // Elbow up to (8, 0), then on to (8, 4) above the obstacle.
    let obstacles = obstacle();
    let start = pts(&[(0.0, 0.0), (4.0, 3.0), (8.0, 0.0)]);
    let next = pts(&[(0.0, 0.0), (3.0, 4.0), (8.0, 4.0)]);
    assert!(!obstacles.chain_hits_from_free_base(&next));
    let r = SweptRegion::new(&start, &next);
    for v in obstacles.vertices() {
        assert!(!r.contains(v), "{v:?}");
    }
    assert!(!r.contains_any(obstacles.vertices()));
    // The sweep is not empty: the region above the obstacle is covered.
    assert!(r.contains(pt(5.0, 3.0)));
}

#[test]
fn sweep_check_is_unchanged_far_from_the_origin() {
    let o = pt(1.0e4, -1.0e4);
    let shift = |v: &[(f64, f64)]| {
        v.iter()
            .map(|&(x, y)| pt(o.x + x, o.y + y))
            .collect::<Vec<_>>()
    };
    let obstacle_vertices = shift(&[(3.0, 1.0), (5.0, 1.0), (5.0, 2.0), (3.0, 2.0)]);
    let through = SweptRegion::new(
        &shift(&[(0.0, 0.0), (4.0, -3.0), (8.0, 0.0)]),
        &shift(&[(0.0, 0.0), (4.0, 3.0), (8.0, 0.0)]),
    );
    let around = SweptRegion::new(
        &shift(&[(0.0, 0.0), (4.0, 3.0), (8.0, 0.0)]),
        &shift(&[(0.0, 0.0), (3.0, 4.0), (8.0, 4.0)]),
    );
    assert!(obstacle_vertices.iter().all(|&v| through.contains(v)));
    assert!(obstacle_vertices.iter().all(|&v| !around.contains(v)));
}

/// Regular pentagon vertex `k` (counter-clockwise, vertex 0 at the top).
fn pentagon(k: u32) -> Point {
    let a = std::f64::consts::FRAC_PI_2 + f64::from(k) * std::f64::consts::TAU / 5.0;
    pt(10.0 * a.cos(), 10.0 * a.sin())
}

#[test]
fn crossing_arms_leave_the_doubly_covered_lobe_outside_by_the_even_odd_rule() {
    // Two 2-link arms with equal links (pentagon diagonals) from the base P0:
    // A = P0 → P2 → P4 and B = P0 → P3 → P1. Their second links cross, and
    // the loop P0 P2 P4 P1 P3 is a pentagram. Its five points are covered
    // once; the central pentagon is covered twice (winding number 2).
    let a = vec![pentagon(0), pentagon(2), pentagon(4)];
    let b = vec![pentagon(0), pentagon(3), pentagon(1)];
    let r = SweptRegion::new(&a, &b);
    let centre = pt(0.0, 0.0);
    assert_eq!(
        winding_number(r.ring(), centre).abs(),
        2,
        "the centre is doubly covered"
    );
    // The paper's rule as implemented: even-odd. The doubly covered centre is
    // OUTSIDE, so an obstacle vertex there would not reject the motion.
    assert!(!r.contains(centre));
    assert!(!r.contains(pt(1.0, -1.0)));
    // Each singly covered point of the star is inside.
    for k in 0..5 {
        let tip = pentagon(k);
        let near_tip = pt(tip.x * 0.8, tip.y * 0.8);
        assert_eq!(winding_number(r.ring(), near_tip).abs(), 1);
        assert!(r.contains(near_tip), "star point {k}");
    }
    // Outside the star altogether.
    assert!(!r.contains(pt(20.0, 0.0)));
}

#[test]
fn arms_crossing_once_make_two_lobes_that_are_both_inside() {
    // A is one link along the diagonal; B's second link crosses it at
    // (2, 2). The loop (0,0) (4,4) (0,4) (4,0) is a figure eight whose lobes,
    // above and below the crossing, are each covered once (winding ±1).
    let a = pts(&[(0.0, 0.0), (4.0, 4.0)]);
    let b = pts(&[(0.0, 0.0), (4.0, 0.0), (0.0, 4.0)]);
    let r = SweptRegion::new(&a, &b);
    for (p, inside) in [
        (pt(2.0, 3.5), true),
        (pt(2.0, 0.5), true),
        (pt(0.5, 2.0), false),
        (pt(3.5, 2.0), false),
    ] {
        assert_eq!(winding_number(r.ring(), p).abs() == 1, inside, "{p:?}");
        assert_eq!(r.contains(p), inside, "{p:?}");
    }
}

#[test]
fn no_motion_sweeps_nothing_but_the_arm_itself() {
    let arm = pts(&[(0.0, 0.0), (3.0, 1.0), (5.0, 4.0)]);
    let r = SweptRegion::new(&arm, &arm);
    assert!(r.contains(pt(1.5, 0.5)));
    assert!(r.contains(pt(5.0, 4.0)));
    assert!(!r.contains(pt(2.0, 2.0)));
    assert!(!r.contains(pt(4.0, 1.0)));
}

#[test]
fn arm_of_a_single_link_in_both_configurations_is_a_segment() {
    let a = pts(&[(0.0, 0.0), (4.0, 0.0)]);
    let r = SweptRegion::new(&a, &a);
    assert!(r.contains(pt(2.0, 0.0)));
    assert!(!r.contains(pt(2.0, 0.1)));
}

/// Regression: `SweptRegion::new` asserted that both polylines were
/// non-empty, a panic on bad input in a public API. An empty polyline now
/// contributes no points, and an empty loop contains nothing.
#[test]
fn empty_polylines_do_not_panic() {
    let arm = pts(&[(0.0, 0.0), (4.0, 0.0)]);
    let empty = SweptRegion::new(&[], &[]);
    assert!(empty.ring().is_empty());
    assert!(!empty.contains(pt(0.0, 0.0)));
    let only_a = SweptRegion::new(&arm, &[]);
    assert!(only_a.contains(pt(2.0, 0.0)));
    assert!(!only_a.contains(pt(2.0, 1.0)));
    let only_b = SweptRegion::new(&[], &arm);
    assert!(only_b.contains(pt(2.0, 0.0)));
    assert!(!only_b.contains(pt(2.0, 1.0)));
}

#[test]
fn contains_any_of_no_points_is_false() {
    let r = SweptRegion::new(
        &pts(&[(0.0, 0.0), (4.0, 0.0)]),
        &pts(&[(0.0, 0.0), (0.0, 4.0)]),
    );
    assert!(!r.contains_any(std::iter::empty()));
    assert!(r.contains_any([pt(9.0, 9.0), pt(1.0, 1.0)]));
}
