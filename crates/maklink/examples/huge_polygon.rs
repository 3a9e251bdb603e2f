//! Times MAKLINK on one star-shaped polygon of N vertices (issue 20, item
//! 8): `cargo run --release -p hgpp-maklink --example huge_polygon -- N...`.
//! Prints, for each N, the decomposition's time, its links, and whether
//! every vertex ended convex; with `--graph`, the visibility graph's time,
//! the pairs it tested and the edges it found.

use std::time::Instant;

use geometry::{Point, Polygon, Workspace};
use maklink::{Decomposition, VisibilityGraph};

/// A star of `n` vertices round the middle of a 67 × 53 workspace, its
/// radius alternating 12 and 10: every other vertex a spike.
fn star(n: usize) -> Polygon {
    fixtures::star(n, Point::new(33.5, 26.5), 12.0)
}

fn main() {
    let graph = std::env::args().any(|a| a == "--graph");
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter(|a| a != "--graph")
        .map(|a| a.parse().expect("a vertex count"))
        .collect();
    let workspace = Workspace::new(67.0, 53.0);
    for n in if sizes.is_empty() {
        vec![1_000, 10_000]
    } else {
        sizes
    } {
        let t0 = Instant::now();
        let polygon = star(n);
        let made = t0.elapsed();
        let t1 = Instant::now();
        let d = Decomposition::build(&workspace, &[polygon]).expect("a valid scene");
        let built = t1.elapsed();
        println!(
            "{n} vertices: polygon {:.3} s, decomposition {:.3} s, {} links, {} unresolved",
            made.as_secs_f64(),
            built.as_secs_f64(),
            d.free_links().len(),
            d.unresolved_vertices().len()
        );
        if graph {
            let t2 = Instant::now();
            let g = VisibilityGraph::new(&d);
            let nodes = g.node_count();
            println!(
                "  visibility graph {:.3} s: {nodes} nodes, {} pairs tested, {} edges",
                t2.elapsed().as_secs_f64(),
                nodes * nodes.saturating_sub(1) / 2,
                g.edges().len()
            );
        }
    }
}
