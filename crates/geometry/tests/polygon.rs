//! `Polygon`: validation, orientation, point location, vertex angles,
//! segment queries, overlap, interior points and area.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use common::{FRAMES, Grid, dist_to_boundary, winding_number};
use geometry::tolerance::EPS;
use geometry::{
    Location, Point, Polygon, PolygonError, Segment, Vector, VertexKind, polygons_overlap, pt,
};
use proptest::prelude::*;

fn poly(vs: &[(f64, f64)]) -> Result<Polygon, PolygonError> {
    Polygon::new(vs.iter().map(|&(x, y)| pt(x, y)).collect())
}

fn square(x0: f64, y0: f64, side: f64) -> Polygon {
    Polygon::rectangle(x0, y0, x0 + side, y0 + side).unwrap()
}

/// A U open to the top: outer box [0,6]×[0,4], notch [2,4]×[1,4].
const U: [Grid; 8] = [
    (0, 0),
    (6, 0),
    (6, 4),
    (4, 4),
    (4, 1),
    (2, 1),
    (2, 4),
    (0, 4),
];

/// An L: [0,4]×[0,4] minus [2,4]×[2,4]; vertex 3, (2, 2), is reflex.
const L: [Grid; 6] = [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)];

/// A comb with three teeth pointing up, non-convex with several reflex
/// vertices at the same height (a ray through them must not be confused).
const COMB: [Grid; 12] = [
    (0, 0),
    (7, 0),
    (7, 3),
    (6, 3),
    (6, 1),
    (4, 1),
    (4, 3),
    (3, 3),
    (3, 1),
    (1, 1),
    (1, 3),
    (0, 3),
];

// ---------------------------------------------------------------- validation

#[test]
fn fewer_than_three_vertices_are_rejected() {
    assert_eq!(poly(&[]), Err(PolygonError::TooFewVertices(0)));
    assert_eq!(poly(&[(0.0, 0.0)]), Err(PolygonError::TooFewVertices(1)));
    assert_eq!(
        poly(&[(0.0, 0.0), (1.0, 0.0)]),
        Err(PolygonError::TooFewVertices(2))
    );
}

#[test]
fn non_finite_coordinates_are_rejected_with_the_vertex_index() {
    let r = poly(&[(0.0, 0.0), (1.0, 0.0), (f64::NAN, 1.0), (0.0, 1.0)]);
    assert_eq!(r, Err(PolygonError::NonFinite { vertex: 2 }));
    let r = poly(&[(0.0, 0.0), (1.0, f64::INFINITY), (0.0, 1.0)]);
    assert_eq!(r, Err(PolygonError::NonFinite { vertex: 1 }));
    let r = poly(&[(f64::NEG_INFINITY, 0.0), (1.0, 0.0), (0.0, 1.0)]);
    assert_eq!(r, Err(PolygonError::NonFinite { vertex: 0 }));
}

#[test]
fn repeated_consecutive_vertex_is_rejected_with_its_index() {
    let r = poly(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (1.0, 1.0)]);
    assert_eq!(r, Err(PolygonError::RepeatedVertex { vertex: 2 }));
}

#[test]
fn closing_vertex_equal_to_the_first_is_a_repeat_of_vertex_zero() {
    // Callers often close the ring explicitly; that is rejected, not
    // silently accepted as a zero-length edge.
    let r = poly(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 0.0)]);
    assert_eq!(r, Err(PolygonError::RepeatedVertex { vertex: 0 }));
}

#[test]
fn vertices_within_eps_count_as_repeated_at_large_coordinates_too() {
    for o in [0.0, 1.0e4] {
        let r = poly(&[(o, o), (o + 1.0, o), (o + 1.0, o + 0.5 * EPS), (o, o + 1.0)]);
        assert_eq!(r, Err(PolygonError::RepeatedVertex { vertex: 2 }), "{o}");
    }
}

#[test]
fn repeated_vertex_index_refers_to_the_input_order_for_clockwise_input() {
    let r = poly(&[(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 1.0), (1.0, 0.0)]);
    assert_eq!(r, Err(PolygonError::RepeatedVertex { vertex: 3 }));
}

#[test]
fn collinear_vertices_have_zero_area() {
    for frame in FRAMES {
        let vs = |g: &[Grid]| g.iter().map(|&g| frame.map(g)).collect::<Vec<_>>();
        assert_eq!(
            Polygon::new(vs(&[(0, 0), (1, 1), (3, 3)])),
            Err(PolygonError::ZeroArea),
            "{frame:?}"
        );
        assert_eq!(
            Polygon::new(vs(&[(0, 0), (2, 1), (6, 3), (4, 2)])),
            Err(PolygonError::ZeroArea),
            "{frame:?}"
        );
    }
}

#[test]
fn triangle_thinner_than_eps_has_zero_area() {
    for o in [0.0, 1.0e4] {
        let r = poly(&[(o, o), (o + 5.0, o), (o + 2.0, o + 0.5 * EPS)]);
        assert_eq!(r, Err(PolygonError::ZeroArea), "{o}");
    }
}

/// The zero-area test measures heights from the line through the two
/// vertices farthest apart. (Measured from vertex 0 instead, a flat triangle
/// listed apex first came out twice as thick, and was reported as a
/// `SelfIntersection` of its overlapping edges rather than `ZeroArea`.)
#[test]
fn zero_area_does_not_depend_on_which_vertex_comes_first() {
    for o in [0.0, 1.0e4] {
        let flat = [(o, o), (o + 10.0, o), (o + 5.0, o + 0.8 * EPS)];
        for start in 0..3 {
            let mut vs = flat.to_vec();
            vs.rotate_left(start);
            assert_eq!(poly(&vs), Err(PolygonError::ZeroArea), "{o} {start}");
            vs.reverse();
            assert_eq!(
                poly(&vs),
                Err(PolygonError::ZeroArea),
                "{o} {start} reversed"
            );
        }
    }
}

#[test]
fn bow_tie_is_a_self_intersection_of_its_crossing_edges() {
    // Edges 0 and 2 cross at (1, 0.5).
    let r = poly(&[(0.0, 0.0), (2.0, 1.0), (2.0, 0.0), (0.0, 2.0)]);
    assert_eq!(
        r,
        Err(PolygonError::SelfIntersection {
            edge_a: 0,
            edge_b: 2
        })
    );
}

/// Regression: a bow-tie whose two lobes have equal area has a signed area
/// of zero; it used to be reported as `ZeroArea` although it encloses two
/// lobes of area 1/4 each.
#[test]
fn bow_tie_with_equal_lobes_is_a_self_intersection_not_zero_area() {
    for frame in FRAMES {
        let vs = [(0, 0), (1, 1), (1, 0), (0, 1)]
            .map(|g| frame.map(g))
            .to_vec();
        assert_eq!(
            Polygon::new(vs),
            Err(PolygonError::SelfIntersection {
                edge_a: 0,
                edge_b: 2
            }),
            "{frame:?}"
        );
    }
}

#[test]
fn vertex_touching_a_non_adjacent_edge_is_a_self_intersection() {
    // Vertex 1, (2, 4), lies on edge 3, (4, 4)–(0, 4), which edge 0 meets.
    for frame in FRAMES {
        let vs = [(0, 0), (2, 4), (4, 0), (4, 4), (0, 4)]
            .map(|g| frame.map(g))
            .to_vec();
        assert_eq!(
            Polygon::new(vs),
            Err(PolygonError::SelfIntersection {
                edge_a: 0,
                edge_b: 3
            }),
            "{frame:?}"
        );
    }
}

#[test]
fn vertex_within_eps_of_a_non_adjacent_edge_is_a_self_intersection() {
    let r = poly(&[
        (0.0, 0.0),
        (2.0, 4.0 - 0.5 * EPS),
        (4.0, 0.0),
        (4.0, 4.0),
        (0.0, 4.0),
    ]);
    assert_eq!(
        r,
        Err(PolygonError::SelfIntersection {
            edge_a: 0,
            edge_b: 3
        })
    );
    // 1e-6 below the edge is a genuine (if narrow) polygon.
    assert!(
        poly(&[
            (0.0, 0.0),
            (2.0, 4.0 - 1e-6),
            (4.0, 0.0),
            (4.0, 4.0),
            (0.0, 4.0)
        ])
        .is_ok()
    );
}

#[test]
fn spike_folding_back_on_itself_is_a_self_intersection_of_adjacent_edges() {
    // The spike (4,2) → (6,2) → (5,2) retraces part of edge 2 along edge 3.
    for frame in FRAMES {
        let vs = [(0, 0), (4, 0), (4, 2), (6, 2), (5, 2), (4, 4)]
            .map(|g| frame.map(g))
            .to_vec();
        assert_eq!(
            Polygon::new(vs),
            Err(PolygonError::SelfIntersection {
                edge_a: 2,
                edge_b: 3
            }),
            "{frame:?}"
        );
    }
    // A fold at the last vertex: edge 1 goes up to (4, 4), edge 2 comes back
    // down to (4, 2).
    let r = poly(&[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (4.0, 2.0)]);
    assert_eq!(
        r,
        Err(PolygonError::SelfIntersection {
            edge_a: 1,
            edge_b: 2
        })
    );
}

#[test]
fn spike_retracing_to_its_root_meets_the_edge_before_it() {
    // (4,2) → (6,2) → (4,2): the spike's return edge 3 ends on edge 1's end
    // point, a non-adjacent contact found before the fold of edges 2 and 3.
    let r = poly(&[
        (0.0, 0.0),
        (4.0, 0.0),
        (4.0, 2.0),
        (6.0, 2.0),
        (4.0, 2.0),
        (0.0, 4.0),
    ]);
    assert_eq!(
        r,
        Err(PolygonError::SelfIntersection {
            edge_a: 1,
            edge_b: 3
        })
    );
}

#[test]
fn pinched_polygon_touching_itself_at_a_vertex_is_a_self_intersection() {
    // Two triangles joined at (2, 2), which appears twice.
    let r = poly(&[
        (0.0, 0.0),
        (2.0, 2.0),
        (4.0, 0.0),
        (4.0, 4.0),
        (2.0, 2.0),
        (0.0, 4.0),
    ]);
    assert!(
        matches!(r, Err(PolygonError::SelfIntersection { .. })),
        "{r:?}"
    );
}

#[test]
fn pentagram_is_a_self_intersection() {
    let vs: Vec<Point> = (0..5)
        .map(|k| {
            let a = FRAC_PI_2 + f64::from(k * 2) * 2.0 * PI / 5.0;
            pt(a.cos(), a.sin())
        })
        .collect();
    assert!(matches!(
        Polygon::new(vs),
        Err(PolygonError::SelfIntersection { .. })
    ));
}

#[test]
fn errors_display_the_offending_index() {
    let shown = PolygonError::RepeatedVertex { vertex: 7 }.to_string();
    assert!(shown.contains('7'), "{shown}");
    let shown = PolygonError::SelfIntersection {
        edge_a: 3,
        edge_b: 5,
    }
    .to_string();
    assert!(shown.contains('3') && shown.contains('5'), "{shown}");
    assert!(PolygonError::TooFewVertices(2).to_string().contains('2'));
    assert!(!PolygonError::ZeroArea.to_string().is_empty());
}

#[test]
fn counter_clockwise_input_is_kept_as_given() {
    for vs in [&U[..], &L[..], &COMB[..]] {
        let input: Vec<Point> = vs.iter().map(|&g| FRAMES[4].map(g)).collect();
        let p = Polygon::new(input.clone()).unwrap();
        assert_eq!(p.vertices(), &input[..]);
    }
}

#[test]
fn clockwise_input_comes_out_counter_clockwise_with_the_same_vertices() {
    for vs in [&U[..], &L[..], &COMB[..]] {
        let mut input: Vec<Point> = vs.iter().map(|&g| FRAMES[4].map(g)).collect();
        input.reverse();
        let p = Polygon::new(input.clone()).unwrap();
        // Counter-clockwise by the shoelace sum, computed here independently.
        let n = p.len();
        let signed: f64 = (0..n)
            .map(|i| {
                let (a, b) = (p.vertex(i) - p.vertex(0), p.vertex(i + 1) - p.vertex(0));
                a.x * b.y - a.y * b.x
            })
            .sum();
        assert!(signed > 0.0);
        // The same cyclic sequence, traversed the other way.
        let mut back = p.vertices().to_vec();
        back.reverse();
        let start = back.iter().position(|&v| v == input[0]).unwrap();
        back.rotate_left(start);
        assert_eq!(back, input);
    }
}

#[test]
fn rectangle_is_counter_clockwise_from_its_lower_left_corner() {
    let r = Polygon::rectangle(1.0, 2.0, 4.0, 6.0).unwrap();
    assert_eq!(
        r.vertices(),
        &[pt(1.0, 2.0), pt(4.0, 2.0), pt(4.0, 6.0), pt(1.0, 6.0)]
    );
    // Swapped corners give the same rectangle, still counter-clockwise.
    let s = Polygon::rectangle(4.0, 6.0, 1.0, 2.0).unwrap();
    assert_eq!(s.area(), 12.0);
    assert!(s.vertices().contains(&pt(1.0, 2.0)));
}

#[test]
fn degenerate_rectangle_is_rejected() {
    assert_eq!(
        Polygon::rectangle(1.0, 2.0, 1.0, 6.0),
        Err(PolygonError::RepeatedVertex { vertex: 1 })
    );
}

/// Regression: the zero-area threshold was `EPS × (largest coordinate)`,
/// compared with twice the area, so a 1e-3 square valid at the origin was
/// rejected as `ZeroArea` once moved to (1e4, 1e4).
#[test]
fn small_polygon_far_from_the_origin_is_valid() {
    for o in [0.0, 1.0e4, -1.0e4] {
        let p = Polygon::rectangle(o, o, o + 1e-3, o + 1e-3);
        assert!(p.is_ok(), "{o}: {p:?}");
    }
}

#[test]
fn validity_does_not_depend_on_position() {
    // Thin but genuine: height 1e-6, length 10.
    for frame in [FRAMES[0], FRAMES[3], FRAMES[6]] {
        let vs = vec![
            frame.map_f((0.0, 0.0)),
            frame.map_f((10.0, 0.0)),
            frame.map_f((5.0, 1e-6 / frame.scale)),
        ];
        assert!(Polygon::new(vs).is_ok(), "{frame:?}");
    }
}

// ----------------------------------------------------------- point location

#[test]
fn square_locates_inside_boundary_and_outside() {
    let s = square(0.0, 0.0, 2.0);
    assert_eq!(s.locate(pt(1.0, 1.0)), Location::Inside);
    assert_eq!(s.locate(pt(1.0, 0.0)), Location::Boundary);
    assert_eq!(s.locate(pt(2.0, 2.0)), Location::Boundary);
    assert_eq!(s.locate(pt(3.0, 1.0)), Location::Outside);
    assert_eq!(s.locate(pt(-1.0, -1.0)), Location::Outside);
}

#[test]
fn boundary_counts_as_inside_for_contains_but_not_contains_strictly() {
    let s = square(0.0, 0.0, 2.0);
    for p in [pt(0.0, 0.0), pt(1.0, 2.0), pt(2.0, 0.5)] {
        assert!(s.contains(p) && !s.contains_strictly(p), "{p:?}");
    }
    assert!(s.contains(pt(1.0, 1.0)) && s.contains_strictly(pt(1.0, 1.0)));
    assert!(!s.contains(pt(2.5, 1.0)) && !s.contains_strictly(pt(2.5, 1.0)));
}

#[test]
fn boundary_is_a_band_of_eps_at_any_position() {
    for o in [0.0, 1.0e4, -1.0e4] {
        let s = square(o, o, 2.0);
        assert_eq!(
            s.locate(pt(o + 1.0, o - 0.5 * EPS)),
            Location::Boundary,
            "{o}"
        );
        assert_eq!(
            s.locate(pt(o + 1.0, o + 0.5 * EPS)),
            Location::Boundary,
            "{o}"
        );
        assert_eq!(
            s.locate(pt(o + 1.0, o - 3.0 * EPS)),
            Location::Outside,
            "{o}"
        );
        assert_eq!(
            s.locate(pt(o + 1.0, o + 3.0 * EPS)),
            Location::Inside,
            "{o}"
        );
        // Near a corner, diagonally outside.
        assert_eq!(
            s.locate(pt(o - 3.0 * EPS, o - 3.0 * EPS)),
            Location::Outside,
            "{o}"
        );
    }
}

#[test]
fn non_convex_u_shape_excludes_its_notch() {
    for frame in FRAMES {
        let u = frame.polygon(&U);
        let at = |x, y| u.locate(frame.map_f((x, y)));
        assert_eq!(at(1.0, 2.0), Location::Inside, "left arm {frame:?}");
        assert_eq!(at(5.0, 3.5), Location::Inside, "right arm {frame:?}");
        assert_eq!(at(3.0, 0.5), Location::Inside, "bottom {frame:?}");
        assert_eq!(at(3.0, 2.0), Location::Outside, "notch {frame:?}");
        assert_eq!(at(3.0, 1.0), Location::Boundary, "notch floor {frame:?}");
        assert_eq!(at(4.0, 4.0), Location::Boundary, "arm tip {frame:?}");
        assert_eq!(at(3.0, 4.0), Location::Outside, "notch mouth {frame:?}");
    }
}

#[test]
fn ray_through_vertices_at_the_query_height_is_counted_once() {
    // y = 1 and y = 3 pass through several vertices of the comb; points at
    // those heights must still be located correctly.
    let comb = FRAMES[0].polygon(&COMB);
    assert_eq!(comb.locate(pt(0.5, 1.0)), Location::Inside);
    assert_eq!(comb.locate(pt(2.0, 1.0)), Location::Boundary);
    assert_eq!(comb.locate(pt(2.0, 3.0)), Location::Outside);
    assert_eq!(comb.locate(pt(-1.0, 3.0)), Location::Outside);
    assert_eq!(comb.locate(pt(-1.0, 1.0)), Location::Outside);
    assert_eq!(comb.locate(pt(3.5, 2.5)), Location::Inside);
    assert_eq!(comb.locate(pt(5.0, 2.0)), Location::Outside);
    assert_eq!(comb.locate(pt(5.0, 0.5)), Location::Inside);
}

#[test]
fn point_location_matches_an_independent_winding_number_on_the_comb_grid() {
    // Every point of a fine lattice, in every frame. Lattice points are on
    // the boundary or at least 1/8 of a unit from it.
    for frame in FRAMES {
        let comb = frame.polygon(&COMB);
        for i in -8..=64 {
            for j in -8..=32 {
                let g = (f64::from(i) / 8.0, f64::from(j) / 8.0);
                let p = frame.map_f(g);
                let on_boundary = dist_to_boundary(comb.vertices(), p) <= 1e-3 * frame.scale;
                let want = if on_boundary {
                    Location::Boundary
                } else if winding_number(comb.vertices(), p) != 0 {
                    Location::Inside
                } else {
                    Location::Outside
                };
                assert_eq!(comb.locate(p), want, "{frame:?} {g:?}");
            }
        }
    }
}

// ------------------------------------------------------------ vertex angles

#[test]
fn square_vertices_are_convex_right_angles() {
    let s = square(3.0, -2.0, 5.0);
    for i in 0..4 {
        assert!((s.interior_angle(i) - FRAC_PI_2).abs() < 1e-12);
        assert_eq!(s.vertex_kind(i), VertexKind::Convex);
    }
    assert!(s.is_convex());
}

#[test]
fn l_shape_has_one_reflex_vertex_of_three_quarter_turn() {
    for frame in FRAMES {
        let l = frame.polygon(&L);
        for i in 0..6 {
            let (want_angle, want_kind) = if i == 3 {
                (3.0 * FRAC_PI_2, VertexKind::Reflex)
            } else {
                (FRAC_PI_2, VertexKind::Convex)
            };
            assert!(
                (l.interior_angle(i) - want_angle).abs() < 1e-9,
                "{frame:?} {i}"
            );
            assert_eq!(l.vertex_kind(i), want_kind, "{frame:?} {i}");
        }
        assert!(!l.is_convex());
    }
}

#[test]
fn vertex_on_the_line_of_its_neighbours_is_straight() {
    for frame in FRAMES {
        let p = frame.polygon(&[(0, 0), (1, 0), (2, 0), (2, 1), (0, 1)]);
        assert_eq!(p.vertex_kind(1), VertexKind::Straight, "{frame:?}");
        assert!((p.interior_angle(1) - PI).abs() <= 1e-9, "{frame:?}");
        assert!(p.is_convex(), "straight vertices do not break convexity");
    }
}

#[test]
fn slightly_bent_vertex_is_convex_or_reflex_by_the_side_it_bends_to() {
    // 1e-6 out of line over unit edges: an angle of 2e-6 off π.
    let out = poly(&[(0.0, 0.0), (1.0, -1e-6), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)]).unwrap();
    assert_eq!(out.vertex_kind(1), VertexKind::Convex);
    let inward = poly(&[(0.0, 0.0), (1.0, 1e-6), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)]).unwrap();
    assert_eq!(inward.vertex_kind(1), VertexKind::Reflex);
}

/// `vertex_kind` compares the angle with `ANGLE_EPS`, as documented, not
/// the height with `EPS` as `orientation` does: over edges 5e3 long, a vertex
/// 1e-7 off its neighbours' line (an angle 4e-11 off π) is straight, although
/// `orientation` of the three points is a turn.
#[test]
fn vertex_kind_uses_the_angle_tolerance_not_the_height() {
    let p = poly(&[
        (0.0, 0.0),
        (5.0e3, -1e-7),
        (1.0e4, 0.0),
        (1.0e4, 1.0),
        (0.0, 1.0),
    ])
    .unwrap();
    assert_eq!(p.vertex_kind(1), VertexKind::Straight);
    assert_ne!(
        geometry::orientation(p.vertex(0), p.vertex(1), p.vertex(2)),
        geometry::Orientation::Collinear
    );
}

#[test]
fn interior_angle_index_is_cyclic() {
    let l = FRAMES[0].polygon(&L);
    assert_eq!(l.interior_angle(9), l.interior_angle(3));
    assert_eq!(l.vertex_kind(9), VertexKind::Reflex);
    assert_eq!(l.vertex(7), l.vertex(1));
    assert_eq!(l.edge(6), l.edge(0));
}

#[test]
fn triangle_angles_are_interior_for_clockwise_input_too() {
    // The 3-4-5 triangle given clockwise.
    let t = poly(&[(0.0, 0.0), (0.0, 3.0), (4.0, 0.0)]).unwrap();
    let sum: f64 = (0..3).map(|i| t.interior_angle(i)).sum();
    assert!((sum - PI).abs() < 1e-12);
    let right = t
        .vertices()
        .iter()
        .position(|&v| v == pt(0.0, 0.0))
        .unwrap();
    assert!((t.interior_angle(right) - FRAC_PI_2).abs() < 1e-12);
}

// ---------------------------------------------------------- segment queries

#[test]
fn intersects_segment_counts_crossing_containment_and_touching() {
    for frame in FRAMES {
        let u = frame.polygon(&U);
        let seg = |a: (f64, f64), b: (f64, f64)| Segment::new(frame.map_f(a), frame.map_f(b));
        let yes = [
            ("crosses", seg((-1.0, 2.0), (7.0, 2.0))),
            ("inside", seg((0.5, 0.5), (5.5, 0.5))),
            ("ends inside", seg((-1.0, -1.0), (1.0, 1.0))),
            ("touches a vertex", seg((-1.0, 5.0), (0.0, 4.0))),
            ("touches an edge", seg((3.0, 2.0), (3.0, 1.0))),
            ("runs along an edge", seg((-1.0, 0.0), (7.0, 0.0))),
            ("zero length inside", seg((1.0, 1.0), (1.0, 1.0))),
            ("zero length on the boundary", seg((0.0, 2.0), (0.0, 2.0))),
        ];
        for (what, s) in yes {
            assert!(u.intersects_segment(&s), "{what} {frame:?}");
        }
        let no = [
            ("inside the notch", seg((3.0, 1.5), (3.0, 3.9))),
            ("across the notch mouth above", seg((2.5, 4.5), (3.5, 4.5))),
            ("outside", seg((7.0, -1.0), (8.0, 5.0))),
            ("zero length outside", seg((3.0, 3.0), (3.0, 3.0))),
        ];
        for (what, s) in no {
            assert!(!u.intersects_segment(&s), "{what} {frame:?}");
        }
    }
}

#[test]
fn segment_enters_interior_only_through_a_strictly_inside_point() {
    for frame in FRAMES {
        let u = frame.polygon(&U);
        let seg = |a: (f64, f64), b: (f64, f64)| Segment::new(frame.map_f(a), frame.map_f(b));
        let yes = [
            ("crosses", seg((-1.0, 2.0), (7.0, 2.0))),
            ("inside", seg((0.5, 0.5), (5.5, 0.5))),
            ("from a vertex inwards", seg((0.0, 0.0), (1.0, 1.0))),
            ("through a reflex vertex", seg((1.0, 2.0), (3.0, 0.0))),
            (
                "vertex to vertex through the inside",
                seg((0.0, 0.0), (2.0, 1.0)),
            ),
            (
                "ends on the boundary from inside",
                seg((1.0, 2.0), (0.0, 2.0)),
            ),
        ];
        for (what, s) in yes {
            assert!(u.segment_enters_interior(&s), "{what} {frame:?}");
        }
        let no = [
            ("runs along an edge", seg((-1.0, 0.0), (7.0, 0.0))),
            ("along the notch floor", seg((2.0, 1.0), (4.0, 1.0))),
            (
                "over the arm tips and the notch",
                seg((-1.0, 4.0), (7.0, 4.0)),
            ),
            ("touches an edge from outside", seg((3.0, 2.0), (3.0, 1.0))),
            ("grazes a convex corner", seg((-1.0, 3.0), (1.0, 5.0))),
            ("from a vertex outwards", seg((6.0, 0.0), (8.0, -2.0))),
            ("inside the notch", seg((3.0, 1.5), (3.0, 3.9))),
            ("outside", seg((7.0, -1.0), (8.0, 5.0))),
        ];
        for (what, s) in no {
            assert!(!u.segment_enters_interior(&s), "{what} {frame:?}");
        }
    }
}

// ------------------------------------------------------------------ overlap

#[test]
fn disjoint_polygons_do_not_overlap() {
    assert!(!polygons_overlap(
        &square(0.0, 0.0, 1.0),
        &square(2.0, 0.0, 1.0)
    ));
}

#[test]
fn polygons_touching_along_an_edge_do_not_overlap() {
    for frame in FRAMES {
        let a = frame.polygon(&[(0, 0), (2, 0), (2, 2), (0, 2)]);
        let full = frame.polygon(&[(2, 0), (4, 0), (4, 2), (2, 2)]);
        let part = frame.polygon(&[(2, 1), (4, 1), (4, 5), (2, 5)]);
        assert!(!polygons_overlap(&a, &full), "{frame:?}");
        assert!(!polygons_overlap(&a, &part), "{frame:?}");
    }
}

#[test]
fn polygons_touching_at_a_vertex_do_not_overlap() {
    for frame in FRAMES {
        let a = frame.polygon(&[(0, 0), (2, 0), (2, 2), (0, 2)]);
        let corner = frame.polygon(&[(2, 2), (4, 2), (4, 4), (2, 4)]);
        let on_edge = frame.polygon(&[(2, 1), (4, 0), (4, 2)]);
        assert!(!polygons_overlap(&a, &corner), "{frame:?}");
        assert!(!polygons_overlap(&a, &on_edge), "{frame:?}");
    }
}

#[test]
fn identical_polygons_overlap() {
    for frame in FRAMES {
        let u = frame.polygon(&U);
        assert!(polygons_overlap(&u, &u.clone()), "{frame:?}");
        // The same region with an extra vertex on an edge.
        let a = frame.polygon(&[(0, 0), (2, 0), (2, 2), (0, 2)]);
        let b = frame.polygon(&[(0, 0), (1, 0), (2, 0), (2, 2), (0, 2)]);
        assert!(
            polygons_overlap(&a, &b) && polygons_overlap(&b, &a),
            "{frame:?}"
        );
    }
}

#[test]
fn nested_polygons_overlap() {
    for frame in FRAMES {
        let outer = frame.polygon(&[(0, 0), (8, 0), (8, 8), (0, 8)]);
        let inner = frame.polygon(&[(2, 2), (4, 2), (4, 4), (2, 4)]);
        let corner = frame.polygon(&[(0, 0), (3, 0), (3, 3), (0, 3)]);
        for small in [&inner, &corner] {
            assert!(polygons_overlap(&outer, small), "{frame:?}");
            assert!(polygons_overlap(small, &outer), "{frame:?}");
        }
    }
}

#[test]
fn crossing_bars_overlap_although_no_vertex_is_inside_the_other() {
    let wide = Polygon::rectangle(0.0, 2.0, 6.0, 4.0).unwrap();
    let tall = Polygon::rectangle(2.0, 0.0, 4.0, 6.0).unwrap();
    assert!(polygons_overlap(&wide, &tall) && polygons_overlap(&tall, &wide));
}

#[test]
fn box_fitting_the_notch_of_a_u_does_not_overlap_it_but_a_larger_box_does() {
    for frame in FRAMES {
        let u = frame.polygon(&U);
        let fits = frame.polygon(&[(2, 1), (4, 1), (4, 4), (2, 4)]);
        let sticks_out = frame.polygon(&[(2, 1), (4, 1), (4, 6), (2, 6)]);
        let too_wide = frame.polygon(&[(1, 2), (5, 2), (5, 6), (1, 6)]);
        assert!(
            !polygons_overlap(&u, &fits) && !polygons_overlap(&fits, &u),
            "{frame:?}"
        );
        assert!(!polygons_overlap(&u, &sticks_out), "{frame:?}");
        assert!(
            polygons_overlap(&u, &too_wide) && polygons_overlap(&too_wide, &u),
            "{frame:?}"
        );
    }
}

// ------------------------------------------------------ interior point, area

#[test]
fn interior_point_is_strictly_inside_shapes_with_notches_and_slivers() {
    let sliver = [(0, 0), (8, 0), (8, 1)];
    for frame in FRAMES {
        for shape in [&U[..], &L[..], &COMB[..], &sliver[..]] {
            let p = frame.polygon(shape);
            let q = p.interior_point();
            assert!(p.contains_strictly(q), "{frame:?} {shape:?}");
            assert_eq!(winding_number(p.vertices(), q), 1);
            assert!(dist_to_boundary(p.vertices(), q) > 10.0 * EPS);
        }
    }
}

/// Regression: `interior_point` only tried the middle of the tallest slab
/// between vertex heights, and there the first two crossings. When that
/// line meets only a spike narrower than `2 EPS`, the point it returned was
/// on the boundary, although the body of the polygon has room to spare.
#[test]
fn interior_point_avoids_a_hair_thin_spike() {
    let d = 1.5 * EPS;
    let spiked = poly(&[
        (-10.0, -10.0),
        (10.0, -10.0),
        (10.0, 0.0),
        (d, 0.0),
        (0.0, 100.0),
        (-d, 0.0),
        (-10.0, 0.0),
    ])
    .unwrap();
    let q = spiked.interior_point();
    assert!(spiked.contains_strictly(q), "{q:?}");
    assert!(dist_to_boundary(spiked.vertices(), q) > EPS);
}

#[test]
fn area_of_simple_shapes() {
    assert_eq!(square(0.0, 0.0, 3.0).area(), 9.0);
    assert_eq!(FRAMES[0].polygon(&L).area(), 12.0);
    assert_eq!(FRAMES[0].polygon(&U).area(), 18.0);
    assert_eq!(
        poly(&[(0.0, 0.0), (0.0, 3.0), (4.0, 0.0)]).unwrap().area(),
        6.0
    );
}

/// Regression: the shoelace sum on absolute coordinates cancels
/// catastrophically far from the origin (terms of 1e8 for an area of 1e-6),
/// which cost about 8 of 16 significant digits.
#[test]
fn area_is_accurate_far_from_the_origin() {
    for o in [1.0e4, -1.0e4] {
        let side = 1e-3;
        let x0 = o + 0.123_456_789;
        let p = Polygon::rectangle(x0, o + 0.3, x0 + side, o + 0.3 + side).unwrap();
        // The exact area of the rectangle as stored (its sides are the
        // rounded differences).
        let v = p.vertices();
        let exact = (v[1].x - v[0].x) * (v[2].y - v[1].y);
        assert!(
            (p.area() - exact).abs() <= 1e-9 * exact,
            "{o}: {} vs {exact}",
            p.area()
        );
    }
}

#[test]
fn area_is_positive_for_clockwise_input() {
    let mut vs: Vec<Point> = U.iter().map(|&g| FRAMES[0].map(g)).collect();
    vs.reverse();
    assert_eq!(Polygon::new(vs).unwrap().area(), 18.0);
}

#[test]
fn translated_moves_every_vertex_and_the_box() {
    let l = FRAMES[0].polygon(&L);
    let v = Vector::new(1.0e4, -3.5);
    let m = l.translated(v);
    for (a, b) in l.vertices().iter().zip(m.vertices()) {
        assert_eq!(a + v, *b);
    }
    assert_eq!(m.aabb().min, l.aabb().min + v);
    assert_eq!(m.aabb().max, l.aabb().max + v);
    assert_eq!(m.area(), l.area());
    assert!(m.contains_strictly(pt(1.0e4 + 1.0, 0.0)));
}

#[test]
fn aabb_and_edges_describe_the_polygon() {
    let u = FRAMES[0].polygon(&U);
    assert_eq!((u.aabb().min, u.aabb().max), (pt(0.0, 0.0), pt(6.0, 4.0)));
    let edges: Vec<Segment> = u.edges().collect();
    assert_eq!(edges.len(), 8);
    assert_eq!(u.len(), 8);
    assert!(!u.is_empty());
    for (i, e) in edges.iter().enumerate() {
        assert_eq!(e.a, u.vertex(i));
        assert_eq!(e.b, u.vertex(i + 1));
    }
}

// ------------------------------------------------- property: oracle checks

fn located_like_the_winding_number(vs: &[Point], p: Point) -> Option<Location> {
    let d = dist_to_boundary(vs, p);
    if d < 1e-6 {
        return None; // Too close for the tolerance not to decide.
    }
    Some(if winding_number(vs, p) != 0 {
        Location::Inside
    } else {
        Location::Outside
    })
}

proptest! {
    #![proptest_config(common::config(256))]

    /// Random star-shaped (mostly non-convex) polygons: location agrees with
    /// an independent winding number for points away from the boundary.
    #[test]
    fn locate_agrees_with_the_winding_number_on_star_polygons(
        vs in common::star_polygon(1.0e4, 5.0),
        probes in proptest::collection::vec((-1.2..1.2f64, -1.2..1.2f64), 32),
    ) {
        let p = Polygon::new(vs.clone()).expect("star polygons are simple");
        let c = p.aabb().min + (p.aabb().max - p.aabb().min) * 0.5;
        for (dx, dy) in probes {
            let q = pt(c.x + 5.0 * dx, c.y + 5.0 * dy);
            if let Some(want) = located_like_the_winding_number(&vs, q) {
                prop_assert_eq!(p.locate(q), want, "{:?}", q);
            }
        }
    }

    /// Axis-aligned grid rectangles overlap exactly when both coordinate
    /// intervals overlap with positive length. Rectangles on a small grid
    /// touch, nest and coincide often; every frame must agree.
    #[test]
    fn rectangle_overlap_matches_interval_arithmetic_in_every_frame(
        a in (0i64..5, 0i64..5, 1i64..4, 1i64..4),
        b in (0i64..5, 0i64..5, 1i64..4, 1i64..4),
    ) {
        let rect = |(x, y, w, h): (i64, i64, i64, i64)| [(x, y), (x + w, y), (x + w, y + h), (x, y + h)];
        let overlaps_1d = |a0: i64, a1: i64, b0: i64, b1: i64| a0.max(b0) < a1.min(b1);
        let want = overlaps_1d(a.0, a.0 + a.2, b.0, b.0 + b.2) && overlaps_1d(a.1, a.1 + a.3, b.1, b.1 + b.3);
        for frame in FRAMES {
            let (p, q) = (frame.polygon(&rect(a)), frame.polygon(&rect(b)));
            prop_assert_eq!(polygons_overlap(&p, &q), want, "{:?}", frame);
        }
    }
}
