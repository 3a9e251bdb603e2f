//! Issue 20 item 8: a single polygon of 10⁴ to 10⁵ vertices. The
//! decomposition was quadratic in a single polygon's vertices (each
//! vertex's sectors scanned every vertex, each candidate every edge and
//! every link, and the fallback paired every vertex with every node) and
//! unwatched by the deadline. The deadline is the product's promise, so it
//! is asserted, with a margin far above any machine's jitter; the speed is
//! measured by `cargo run --release -p hgpp-maklink --example
//! huge_polygon` (docs/performance.md), not asserted.

use std::time::{Duration, Instant};

use geometry::{Point, Polygon, Workspace};
use maklink::{Decomposition, MaklinkError};

/// A star of `n` vertices round the middle of a 67 × 53 workspace, its
/// radius alternating 12 and 10: every other vertex a spike.
fn star(n: usize) -> Polygon {
    fixtures::star(n, Point::new(33.5, 26.5), 12.0)
}

/// Before the fix, 20,000 vertices took minutes (4,000 took 6.6 s in a
/// release build); now this runs in seconds even unoptimised. The links
/// are checked against the polygon by the geometry crate: a sample of
/// them meets the polygon only at its ends and stays outside it.
#[test]
fn item8_a_polygon_of_20000_vertices_is_decomposed_with_every_vertex_convex() {
    let workspace = Workspace::new(67.0, 53.0);
    let polygon = star(20_000);
    let d = Decomposition::build(&workspace, std::slice::from_ref(&polygon))
        .expect("a valid scene decomposes");
    assert!(d.unresolved_vertices().is_empty());
    // Each of the 10,000 spikes needs a link; none is shared by more than two.
    assert!(d.free_links().len() >= 5_000, "{}", d.free_links().len());
    for link in d.free_links().iter().step_by(97) {
        let s = link.segment;
        assert!(
            !polygon.segment_enters_interior(&s),
            "{s:?} enters the polygon"
        );
        for e in polygon.edges() {
            if let geometry::SegmentIntersection::Proper(x) = s.intersect(&e) {
                panic!("{s:?} crosses the edge {e:?} at {x:?}");
            }
        }
    }
}

#[test]
fn huge_polygons_the_decomposition_keeps_its_time_limit() {
    let workspace = Workspace::new(67.0, 53.0);
    let polygon = star(100_000);
    let limit = Duration::from_millis(200);
    let t0 = Instant::now();
    let built = Decomposition::build_within(&workspace, &[polygon], Some(t0 + limit));
    let took = t0.elapsed();
    assert!(
        matches!(built, Err(MaklinkError::TimeLimit)),
        "a 10⁵-vertex polygon decomposed in {took:?}"
    );
    assert!(
        took < limit + Duration::from_secs(2),
        "a {limit:?} limit took {took:?}"
    );
}
