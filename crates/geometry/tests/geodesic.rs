//! `GeodesicField`: its lower bound against shortest paths found
//! independently, by Dijkstra on a visibility graph whose edges are judged by
//! `Polygon::segment_enters_interior` (another predicate, written for the
//! swept-region check).

mod common;

use geometry::{GeodesicField, Point, Polygon, Segment, pt};
use proptest::prelude::*;

/// Three disjoint rectangles and a triangle in a 40 × 30 field.
fn obstacles() -> Vec<Polygon> {
    vec![
        Polygon::rectangle(8.0, 4.0, 12.0, 26.0).unwrap(),
        Polygon::rectangle(18.0, 0.0, 22.0, 14.0).unwrap(),
        Polygon::rectangle(18.0, 18.0, 30.0, 21.0).unwrap(),
        Polygon::new(vec![pt(30.0, 4.0), pt(37.0, 6.0), pt(32.0, 12.0)]).unwrap(),
    ]
}

fn free(obstacles: &[Polygon], p: Point) -> bool {
    obstacles.iter().all(|o| !o.contains(p))
}

/// The exact shortest path from `a` to `b` round the obstacles' interiors.
fn shortest(obstacles: &[Polygon], a: Point, b: Point) -> f64 {
    let mut nodes = vec![a, b];
    nodes.extend(obstacles.iter().flat_map(|o| o.vertices()).copied());
    let sees = |p: Point, q: Point| {
        let s = Segment::new(p, q);
        obstacles.iter().all(|o| !o.segment_enters_interior(&s))
    };
    let n = nodes.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    for _ in 0..n {
        let Some(u) = (0..n)
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&x, &y| dist[x].total_cmp(&dist[y]))
        else {
            break;
        };
        done[u] = true;
        for v in 0..n {
            let d = dist[u] + (nodes[v] - nodes[u]).norm();
            if !done[v] && d < dist[v] && sees(nodes[u], nodes[v]) {
                dist[v] = d;
            }
        }
    }
    dist[1]
}

fn field_point() -> impl Strategy<Value = Point> {
    (0.0..40.0f64, 0.0..30.0f64).prop_map(|(x, y)| pt(x, y))
}

proptest! {
    #![proptest_config(common::config(128))]

    /// From a free point with no radius the bound is the shortest path
    /// itself (both are exact, up to rounding).
    #[test]
    fn the_bound_of_a_point_is_its_shortest_path(a in field_point(), b in field_point()) {
        let obs = obstacles();
        prop_assume!(free(&obs, a) && free(&obs, b));
        let field = GeodesicField::new(&obs, b).unwrap();
        let exact = shortest(&obs, a, b);
        let bound = field.lower_bound(a, 0.0);
        prop_assert!((bound - exact).abs() <= 1e-6 * exact.max(1.0), "bound {} exact {}", bound, exact);
    }

    /// For a disk, never above the shortest path from any free point of it.
    #[test]
    fn the_bound_of_a_disk_is_below_every_point_of_it(
        a in field_point(),
        b in field_point(),
        r in 0.0..3.0f64,
        angle in 0.0..std::f64::consts::TAU,
        along in 0.0..=1.0f64,
    ) {
        let obs = obstacles();
        let p = pt(a.x + r * along * angle.cos(), a.y + r * along * angle.sin());
        prop_assume!(free(&obs, p) && free(&obs, b));
        let field = GeodesicField::new(&obs, b).unwrap();
        let exact = shortest(&obs, p, b);
        let bound = field.lower_bound(a, r);
        prop_assert!(bound <= exact + 1e-9 * exact.max(1.0), "bound {} above the path {} from {:?}", bound, exact, p);
    }

    /// For a disk round the target too: never above the shortest path from
    /// a free point of the start disk to a free point of the target disk.
    #[test]
    fn the_bound_between_two_disks_is_below_every_path_between_them(
        a in field_point(),
        b in field_point(),
        r in 0.0..3.0f64,
        rt in 0.0..3.0f64,
        angles in (0.0..std::f64::consts::TAU, 0.0..std::f64::consts::TAU),
        along in (0.0..=1.0f64, 0.0..=1.0f64),
    ) {
        let obs = obstacles();
        let p = pt(a.x + r * along.0 * angles.0.cos(), a.y + r * along.0 * angles.0.sin());
        let e = pt(b.x + rt * along.1 * angles.1.cos(), b.y + rt * along.1 * angles.1.sin());
        prop_assume!(free(&obs, p) && free(&obs, e));
        let field = GeodesicField::around(&obs, b, rt).unwrap();
        let exact = shortest(&obs, p, e);
        let bound = field.lower_bound(a, r);
        prop_assert!(bound <= exact + 1e-9 * exact.max(1.0), "bound {} above the path {} from {:?} to {:?}", bound, exact, p, e);
    }
}
