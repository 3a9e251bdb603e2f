//! Issue 20 item 8: a single polygon of 10⁵ vertices. Setting up the
//! decomposition's nodes scans every vertex of the polygon for each vertex
//! (quadratic: 28 s of a 5 s `graph --time-limit` went there), unwatched by
//! the deadline. The deadline is the product's promise, so it is asserted,
//! with a margin far above any machine's jitter; the speed is not.

use std::time::{Duration, Instant};

use geometry::{Point, Polygon, Workspace};
use maklink::{Decomposition, MaklinkError};

/// A star of `n` vertices round the middle of a 67 × 53 workspace, its
/// radius alternating 12 and 10: every other vertex a spike.
fn star(n: usize) -> Polygon {
    let vertices = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let r = if k % 2 == 0 { 12.0 } else { 10.0 };
            Point::new(33.5 + r * a.cos(), 26.5 + r * a.sin())
        })
        .collect();
    Polygon::new(vertices).expect("a star is a simple polygon")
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
