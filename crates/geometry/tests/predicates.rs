//! Orientation, point–segment distance and segment–segment intersection.
//!
//! Every degenerate case is checked in several [`common::FRAMES`]: at unit
//! scale, tiny and large scales, and translated and rotated to coordinates of
//! about 1e4, where the tolerance policy of `geometry::tolerance` must still
//! give the exact answer.

mod common;

use common::{ExactMeet, FRAMES, Frame, Grid, exact_meet, orient};
use geometry::predicates::{cross, point_on_segment};
use geometry::tolerance::EPS;
use geometry::{
    Orientation, Point, Segment, SegmentIntersection, orientation, point_segment_distance, pt,
};
use proptest::prelude::*;

fn close(p: Point, q: Point, tol: f64) -> bool {
    (p - q).norm() <= tol
}

// ---------------------------------------------------------------- orientation

#[test]
fn orientation_of_a_left_turn_is_counter_clockwise() {
    assert_eq!(
        orientation(pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0)),
        Orientation::CounterClockwise
    );
}

#[test]
fn orientation_of_a_right_turn_is_clockwise() {
    assert_eq!(
        orientation(pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, -1.0)),
        Orientation::Clockwise
    );
}

#[test]
fn orientation_of_collinear_points_is_collinear_wherever_the_third_point_lies() {
    for frame in FRAMES {
        let (a, b) = (frame.map((0, 0)), frame.map((2, 1)));
        // Between, beyond either end, and on an end point.
        for c in [(4, 2), (-2, -1), (6, 3), (2, 1), (0, 0)] {
            assert_eq!(
                orientation(a, b, frame.map(c)),
                Orientation::Collinear,
                "{frame:?} {c:?}"
            );
        }
    }
}

#[test]
fn orientation_of_coincident_points_is_collinear() {
    let p = pt(1.0e4, -1.0e4);
    assert_eq!(orientation(p, p, p), Orientation::Collinear);
    assert_eq!(orientation(p, p, pt(3.0, 4.0)), Orientation::Collinear);
}

#[test]
fn orientation_matches_the_exact_sign_for_grid_points_in_every_frame() {
    let pts: Vec<Grid> = (-2..=2)
        .flat_map(|x| (-2..=2).map(move |y| (x, y)))
        .collect();
    for frame in FRAMES {
        for &a in &pts {
            for &b in &pts {
                for &c in &pts {
                    let expected = match orient(a, b, c).signum() {
                        1 => Orientation::CounterClockwise,
                        -1 => Orientation::Clockwise,
                        _ => Orientation::Collinear,
                    };
                    let got = orientation(frame.map(a), frame.map(b), frame.map(c));
                    assert_eq!(got, expected, "{frame:?} {a:?} {b:?} {c:?}");
                }
            }
        }
    }
}

#[test]
fn orientation_tolerance_is_a_height_of_eps_over_the_longest_side() {
    // Over a side of length 1 and of length 1e4 alike, a height of EPS / 2 is
    // collinear and a height of 2 EPS is a turn: the test is on the height,
    // not on the (scale-dependent) area.
    for len in [1.0, 1.0e4] {
        let (a, b) = (pt(0.0, 0.0), pt(len, 0.0));
        let mid = len / 2.0;
        assert_eq!(
            orientation(a, b, pt(mid, 0.5 * EPS)),
            Orientation::Collinear
        );
        assert_eq!(
            orientation(a, b, pt(mid, -0.5 * EPS)),
            Orientation::Collinear
        );
        assert_eq!(
            orientation(a, b, pt(mid, 2.0 * EPS)),
            Orientation::CounterClockwise
        );
        assert_eq!(
            orientation(a, b, pt(mid, -2.0 * EPS)),
            Orientation::Clockwise
        );
    }
}

#[test]
fn orientation_far_from_the_origin_sees_a_micrometre_turn() {
    let o = pt(1.0e4, 1.0e4);
    let (a, b) = (o, pt(o.x + 1.0, o.y + 1.0));
    assert_eq!(
        orientation(a, b, pt(o.x + 2.0, o.y + 2.0 + 1e-6)),
        Orientation::CounterClockwise
    );
    assert_eq!(
        orientation(a, b, pt(o.x + 2.0, o.y + 2.0 - 1e-6)),
        Orientation::Clockwise
    );
    // A line from (-1e4, ·) to (1e4, ·) and its midpoint, which is not
    // exactly representable on the line: rounding noise is far below EPS.
    let (p, q) = (pt(-1.0e4, -1.0e4 + 0.3), pt(1.0e4, 1.0e4 + 0.3));
    assert_eq!(orientation(p, q, pt(0.0, 0.3)), Orientation::Collinear);
}

#[test]
fn orientation_reversed_swaps_the_turns_and_keeps_collinear() {
    assert_eq!(
        Orientation::CounterClockwise.reversed(),
        Orientation::Clockwise
    );
    assert_eq!(
        Orientation::Clockwise.reversed(),
        Orientation::CounterClockwise
    );
    assert_eq!(Orientation::Collinear.reversed(), Orientation::Collinear);
}

#[test]
fn cross_is_twice_the_signed_triangle_area() {
    assert_eq!(cross(pt(0.0, 0.0), pt(4.0, 0.0), pt(0.0, 3.0)), 12.0);
    assert_eq!(cross(pt(0.0, 0.0), pt(0.0, 3.0), pt(4.0, 0.0)), -12.0);
    assert_eq!(cross(pt(1.0, 1.0), pt(2.0, 2.0), pt(3.0, 3.0)), 0.0);
}

// ----------------------------------------------------------- point to segment

#[test]
fn point_segment_distance_is_perpendicular_within_the_segment() {
    let s = Segment::new(pt(0.0, 0.0), pt(10.0, 0.0));
    assert_eq!(point_segment_distance(pt(3.0, 4.0), &s), 4.0);
    assert_eq!(point_segment_distance(pt(3.0, -4.0), &s), 4.0);
    assert_eq!(point_segment_distance(pt(7.0, 0.0), &s), 0.0);
}

#[test]
fn point_segment_distance_beyond_an_end_is_to_that_end() {
    let s = Segment::new(pt(0.0, 0.0), pt(10.0, 0.0));
    assert_eq!(point_segment_distance(pt(-3.0, 4.0), &s), 5.0);
    assert_eq!(point_segment_distance(pt(13.0, -4.0), &s), 5.0);
}

#[test]
fn point_segment_distance_to_a_zero_length_segment_is_to_its_point() {
    let s = Segment::new(pt(1.0, 1.0), pt(1.0, 1.0));
    assert_eq!(point_segment_distance(pt(4.0, 5.0), &s), 5.0);
}

#[test]
fn point_on_segment_accepts_eps_and_rejects_more_at_large_coordinates() {
    for o in [0.0, 1.0e4] {
        let s = Segment::new(pt(o, o), pt(o + 5.0, o));
        assert!(point_on_segment(pt(o + 2.5, o + 0.5 * EPS), &s));
        assert!(point_on_segment(pt(o + 5.0, o), &s));
        assert!(!point_on_segment(pt(o + 2.5, o + 3.0 * EPS), &s));
        assert!(!point_on_segment(pt(o + 5.0 + 3.0 * EPS, o), &s));
    }
}

// --------------------------------------------------------- segment basics

#[test]
fn segment_basics_length_midpoint_and_parameter() {
    let s = Segment::new(pt(1.0, 2.0), pt(4.0, 6.0));
    assert_eq!(s.length(), 5.0);
    assert_eq!(s.midpoint(), pt(2.5, 4.0));
    assert_eq!(s.at(0.0), s.a);
    assert_eq!(s.at(1.0), s.b);
    assert_eq!(s.direction(), pt(4.0, 6.0) - pt(1.0, 2.0));
    assert_eq!(s.reversed(), Segment::new(pt(4.0, 6.0), pt(1.0, 2.0)));
    let bb = s.reversed().aabb();
    assert_eq!((bb.min, bb.max), (pt(1.0, 2.0), pt(4.0, 6.0)));
}

#[test]
fn closest_parameter_is_clamped_to_the_segment() {
    let s = Segment::new(pt(0.0, 0.0), pt(10.0, 0.0));
    assert_eq!(s.closest_parameter(pt(2.5, 7.0)), 0.25);
    assert_eq!(s.closest_parameter(pt(-5.0, 1.0)), 0.0);
    assert_eq!(s.closest_parameter(pt(50.0, 1.0)), 1.0);
    assert_eq!(s.closest_point(pt(2.5, 7.0)), pt(2.5, 0.0));
    let dot = Segment::new(pt(3.0, 3.0), pt(3.0, 3.0));
    assert_eq!(dot.closest_parameter(pt(9.0, 9.0)), 0.0);
    assert_eq!(dot.closest_point(pt(9.0, 9.0)), pt(3.0, 3.0));
}

// --------------------------------------------------- segment intersection
//
// Each helper checks both argument orders in every frame. Expected points
// are given in grid coordinates.

fn both_orders(frame: Frame, s: [Grid; 2], t: [Grid; 2]) -> [SegmentIntersection; 2] {
    let (s, t) = (frame.segment(s), frame.segment(t));
    [s.intersect(&t), t.intersect(&s)]
}

fn assert_proper(s: [Grid; 2], t: [Grid; 2], at: (f64, f64)) {
    for frame in FRAMES {
        for hit in both_orders(frame, s, t) {
            match hit {
                SegmentIntersection::Proper(p) => assert!(
                    close(p, frame.map_f(at), frame.point_tol()),
                    "{frame:?}: {p:?} is not {at:?}"
                ),
                other => panic!("{frame:?}: expected a proper crossing, got {other:?}"),
            }
        }
    }
}

fn assert_touch(s: [Grid; 2], t: [Grid; 2], at: (f64, f64)) {
    for frame in FRAMES {
        for hit in both_orders(frame, s, t) {
            match hit {
                SegmentIntersection::Touch(p) => assert!(
                    close(p, frame.map_f(at), frame.point_tol()),
                    "{frame:?}: {p:?} is not {at:?}"
                ),
                other => panic!("{frame:?}: expected a touch, got {other:?}"),
            }
        }
    }
}

/// `from → to` is the shared piece along `s`; swapped, it comes back along `t`.
fn assert_overlap(s: [Grid; 2], t: [Grid; 2], from: Grid, to: Grid) {
    for frame in FRAMES {
        let [st, ts] = both_orders(frame, s, t);
        let tol = frame.point_tol();
        let SegmentIntersection::Overlap(piece) = st else {
            panic!("{frame:?}: expected an overlap, got {st:?}")
        };
        assert!(close(piece.a, frame.map(from), tol), "{frame:?}: {piece:?}");
        assert!(close(piece.b, frame.map(to), tol), "{frame:?}: {piece:?}");
        let SegmentIntersection::Overlap(back) = ts else {
            panic!("{frame:?}: expected an overlap, got {ts:?}")
        };
        let t_dir = frame.segment(t).direction();
        assert!(
            back.direction().dot(&t_dir) > 0.0,
            "{frame:?}: not along t: {back:?}"
        );
        let same = close(back.a, piece.a, tol) && close(back.b, piece.b, tol);
        let flipped = close(back.a, piece.b, tol) && close(back.b, piece.a, tol);
        assert!(same || flipped, "{frame:?}: {back:?} vs {piece:?}");
    }
}

fn assert_disjoint(s: [Grid; 2], t: [Grid; 2]) {
    for frame in FRAMES {
        for hit in both_orders(frame, s, t) {
            assert_eq!(hit, SegmentIntersection::None, "{frame:?}");
        }
    }
}

#[test]
fn crossing_segments_meet_properly_at_their_crossing_point() {
    assert_proper([(0, 0), (4, 4)], [(0, 4), (4, 0)], (2.0, 2.0));
    // Off-centre crossing with a fractional crossing point.
    assert_proper(
        [(-3, -1), (5, 2)],
        [(0, 3), (1, -4)],
        (23.0 / 59.0, 16.0 / 59.0),
    );
}

#[test]
fn crossing_at_a_shallow_angle_is_still_proper() {
    assert_proper([(-8, 0), (8, 1)], [(-8, 1), (8, 0)], (0.0, 0.5));
}

#[test]
fn t_junction_is_a_touch_at_the_stem_end() {
    assert_touch([(0, 0), (4, 0)], [(2, 0), (2, 3)], (2.0, 0.0));
    assert_touch([(2, -3), (2, 0)], [(-1, 0), (4, 0)], (2.0, 0.0));
}

#[test]
fn segment_passing_through_the_other_segments_end_point_is_a_touch() {
    // The end point (1, 1) of the second segment is interior to the first,
    // which carries on through it: a segment through a polygon vertex.
    assert_touch([(0, 0), (3, 3)], [(1, 1), (4, 0)], (1.0, 1.0));
    assert_touch([(0, 0), (3, 3)], [(-2, 3), (1, 1)], (1.0, 1.0));
}

#[test]
fn segments_sharing_an_end_point_touch_there() {
    assert_touch([(0, 0), (3, 1)], [(3, 1), (5, -2)], (3.0, 1.0));
    assert_touch([(0, 0), (3, 1)], [(0, 0), (-1, 4)], (0.0, 0.0));
}

#[test]
fn collinear_segments_meeting_end_to_end_touch() {
    assert_touch([(0, 0), (2, 1)], [(2, 1), (6, 3)], (2.0, 1.0));
    assert_touch([(0, 0), (2, 1)], [(6, 3), (2, 1)], (2.0, 1.0));
}

#[test]
fn collinear_overlapping_segments_report_the_shared_piece() {
    assert_overlap([(0, 0), (4, 2)], [(2, 1), (8, 4)], (2, 1), (4, 2));
    assert_overlap([(0, 0), (4, 2)], [(8, 4), (2, 1)], (2, 1), (4, 2));
    assert_overlap([(4, 2), (0, 0)], [(2, 1), (8, 4)], (4, 2), (2, 1));
}

#[test]
fn collinear_segment_inside_another_overlaps_over_its_whole_length() {
    assert_overlap([(-4, 0), (4, 0)], [(-1, 0), (2, 0)], (-1, 0), (2, 0));
    assert_overlap([(-1, 0), (2, 0)], [(4, 0), (-4, 0)], (-1, 0), (2, 0));
}

#[test]
fn identical_segments_overlap_over_their_whole_length() {
    assert_overlap([(1, 2), (5, -1)], [(1, 2), (5, -1)], (1, 2), (5, -1));
    assert_overlap([(1, 2), (5, -1)], [(5, -1), (1, 2)], (1, 2), (5, -1));
}

#[test]
fn collinear_but_disjoint_segments_do_not_meet() {
    assert_disjoint([(0, 0), (2, 1)], [(4, 2), (8, 4)]);
    assert_disjoint([(0, 0), (0, 2)], [(0, 3), (0, 7)]);
}

#[test]
fn parallel_segments_do_not_meet() {
    assert_disjoint([(0, 0), (4, 2)], [(0, 1), (4, 3)]);
}

#[test]
fn segments_whose_lines_cross_outside_them_do_not_meet() {
    assert_disjoint([(0, 0), (2, 0)], [(3, -1), (3, 1)]);
    assert_disjoint([(0, 0), (2, 2)], [(4, 0), (3, 1)]);
}

#[test]
fn zero_length_segment_on_a_segment_touches_it() {
    assert_touch([(1, 1), (1, 1)], [(0, 0), (3, 3)], (1.0, 1.0));
    // On an end point.
    assert_touch([(3, 3), (3, 3)], [(0, 0), (3, 3)], (3.0, 3.0));
}

#[test]
fn zero_length_segment_off_a_segment_does_not_meet_it() {
    assert_disjoint([(1, 2), (1, 2)], [(0, 0), (3, 3)]);
    // On the supporting line but beyond the end.
    assert_disjoint([(4, 4), (4, 4)], [(0, 0), (3, 3)]);
}

#[test]
fn two_zero_length_segments_touch_only_when_they_are_the_same_point() {
    assert_touch([(2, 1), (2, 1)], [(2, 1), (2, 1)], (2.0, 1.0));
    assert_disjoint([(2, 1), (2, 1)], [(2, 2), (2, 2)]);
}

#[test]
fn end_point_within_eps_of_the_other_segment_is_a_touch() {
    for o in [0.0, 1.0e4] {
        let s = Segment::new(pt(o, o), pt(o + 4.0, o));
        let near = Segment::new(pt(o + 2.0, o + 0.5 * EPS), pt(o + 2.0, o + 3.0));
        let far = Segment::new(pt(o + 2.0, o + 3.0 * EPS), pt(o + 2.0, o + 3.0));
        assert!(
            matches!(s.intersect(&near), SegmentIntersection::Touch(_)),
            "{o}"
        );
        assert!(
            matches!(near.intersect(&s), SegmentIntersection::Touch(_)),
            "{o}"
        );
        assert_eq!(s.intersect(&far), SegmentIntersection::None, "{o}");
        assert_eq!(far.intersect(&s), SegmentIntersection::None, "{o}");
    }
}

#[test]
fn near_collinear_segments_at_large_coordinates_are_told_apart_from_overlaps() {
    let o = 1.0e4;
    let s = Segment::new(pt(o, o), pt(o + 10.0, o));
    // Parallel 1e-7 above: a real gap, far above EPS.
    let above = Segment::new(pt(o + 2.0, o + 1e-7), pt(o + 8.0, o + 1e-7));
    assert_eq!(s.intersect(&above), SegmentIntersection::None);
    // Within EPS: the same line, so an overlap.
    let on = Segment::new(pt(o + 2.0, o + 0.4 * EPS), pt(o + 8.0, o - 0.4 * EPS));
    assert!(matches!(s.intersect(&on), SegmentIntersection::Overlap(_)));
}

#[test]
fn touching_overlap_shorter_than_eps_is_a_touch() {
    let s = Segment::new(pt(0.0, 0.0), pt(1.0, 0.0));
    let t = Segment::new(pt(1.0 - 0.5 * EPS, 0.0), pt(2.0, 0.0));
    assert!(matches!(s.intersect(&t), SegmentIntersection::Touch(_)));
}

#[test]
fn intersects_and_crosses_properly_follow_the_intersection_kind() {
    let s = Segment::new(pt(0.0, 0.0), pt(4.0, 4.0));
    let cross = Segment::new(pt(0.0, 4.0), pt(4.0, 0.0));
    let touch = Segment::new(pt(4.0, 4.0), pt(5.0, 0.0));
    let overlap = Segment::new(pt(2.0, 2.0), pt(6.0, 6.0));
    let apart = Segment::new(pt(5.0, 0.0), pt(6.0, 0.0));
    assert!(s.intersects(&cross) && s.crosses_properly(&cross));
    assert!(s.intersects(&touch) && !s.crosses_properly(&touch));
    assert!(s.intersects(&overlap) && !s.crosses_properly(&overlap));
    assert!(!s.intersects(&apart) && !s.crosses_properly(&apart));
    assert!(SegmentIntersection::Touch(s.a).is_some());
    assert!(!SegmentIntersection::None.is_some());
}

// ------------------------------------------- against the exact grid oracle

fn grid_point() -> impl Strategy<Value = Grid> {
    (-4i64..=4, -4i64..=4)
}

fn grid_segment() -> impl Strategy<Value = [Grid; 2]> {
    (grid_point(), grid_point()).prop_map(|(a, b)| [a, b])
}

fn matches_exact(frame: Frame, got: SegmentIntersection, want: ExactMeet) -> bool {
    let tol = frame.point_tol();
    match (got, want) {
        (SegmentIntersection::None, ExactMeet::None) => true,
        (SegmentIntersection::Proper(p), ExactMeet::Proper(q))
        | (SegmentIntersection::Touch(p), ExactMeet::Touch(q)) => close(p, frame.map_f(q), tol),
        (SegmentIntersection::Overlap(piece), ExactMeet::Overlap(a, b)) => {
            close(piece.a, frame.map_f(a), tol) && close(piece.b, frame.map_f(b), tol)
        }
        _ => false,
    }
}

proptest! {
    #![proptest_config(common::config(256))]

    /// Small grids are dense in degeneracies: shared end points, collinear
    /// pieces, T-junctions, zero-length segments. The library must agree with
    /// exact arithmetic on all of them, in every frame up to 1e4.
    #[test]
    fn intersection_matches_exact_arithmetic_on_grid_segments(s in grid_segment(), t in grid_segment()) {
        let want = exact_meet(s, t);
        for frame in FRAMES {
            let got = frame.segment(s).intersect(&frame.segment(t));
            prop_assert!(matches_exact(frame, got, want), "{frame:?}: {got:?} vs exact {want:?}");
        }
    }
}
