//! Invariants of the decomposition and the graph on random scenes: a grid of
//! cells holding at most one obstacle each (rectangles, convex polygons,
//! triangles), on a coarse lattice so that obstacles share coordinates.

mod common;

use common::*;
use geometry::{Polygon, pt};
use maklink::{Decomposition, VisibilityGraph};
use proptest::prelude::*;
use proptest::sample::Index;

const COLS: usize = 4;
const ROWS: usize = 3;

fn fail(e: String) -> TestCaseError {
    TestCaseError::fail(e)
}

proptest! {
    #![proptest_config(config(64))]

    /// Obstacles apart from each other and from the walls: every invariant,
    /// including connectivity (free space is connected in these scenes).
    #[test]
    fn separated_scenes_give_convex_cells_and_a_connected_graph(
        specs in prop::collection::vec(separated_cell(), COLS * ROWS),
        picks in prop::collection::vec((any::<Index>(), any::<Index>()), 3),
        scale in prop::sample::select(vec![1.0, 0.37, 3.3, 17.9]),
    ) {
        let (ws, obstacles) = scaled(grid_scene(COLS, ROWS, &specs), scale);
        let d = Decomposition::build(&ws, &obstacles).map_err(|e| fail(e.to_string()))?;
        check_all(&d).map_err(fail)?;
        check_vertices_convex(&d).map_err(fail)?;
        let g = VisibilityGraph::new(&d);
        prop_assert!(graph_is_connected(&g), "graph not connected");
        let free = free_sample_points(&d, 5.0 * scale);
        prop_assume!(free.len() >= 2);
        for (a, b) in picks {
            let (start, goal) = (*a.get(&free), *b.get(&free));
            let q = g.with_query(start, goal).map_err(|e| fail(e.to_string()))?;
            check_edges_free(&d, q.nodes(), q.edges().iter().map(|e| (e.a, e.b, e.length)))
                .map_err(fail)?;
            prop_assert!(query_connects(&q), "no path from {:?} to {:?}", start, goal);
        }
    }

    /// Obstacles touching each other (along edges, at corners, vertex on
    /// edge) and the walls: links, cells and graph edges stay valid.
    #[test]
    fn touching_scenes_give_convex_cells_and_free_graph_edges(
        specs in prop::collection::vec(touching_cell(), COLS * ROWS),
        scale in prop::sample::select(vec![1.0, 0.37, 3.3, 17.9]),
    ) {
        let (ws, obstacles) = scaled(grid_scene(COLS, ROWS, &specs), scale);
        let d = Decomposition::build(&ws, &obstacles).map_err(|e| fail(e.to_string()))?;
        check_all(&d).map_err(fail)?;
    }

    /// Separated scenes rotated about the workspace centre (and shrunk to
    /// stay inside): generic, non-axis-aligned coordinates.
    #[test]
    fn rotated_scenes_give_convex_cells_and_a_connected_graph(
        specs in prop::collection::vec(separated_cell(), COLS * ROWS),
        angle in 0.0f64..std::f64::consts::TAU,
    ) {
        let (ws, obstacles) = grid_scene(COLS, ROWS, &specs);
        let (cx, cy) = (ws.width / 2.0, ws.height / 2.0);
        let (sin, cos) = angle.sin_cos();
        // Half the grid's diagonal times 0.55 is less than half its height.
        let rotated: Vec<Polygon> = obstacles
            .iter()
            .map(|p| {
                let vs = p.vertices().iter().map(|v| {
                    let (x, y) = ((v.x - cx) * 0.55, (v.y - cy) * 0.55);
                    pt(cx + cos * x - sin * y, cy + sin * x + cos * y)
                });
                Polygon::new(vs.collect()).expect("a rotated polygon stays valid")
            })
            .collect();
        let d = Decomposition::build(&ws, &rotated).map_err(|e| fail(e.to_string()))?;
        check_all(&d).map_err(fail)?;
        check_vertices_convex(&d).map_err(fail)?;
        prop_assert!(graph_is_connected(&VisibilityGraph::new(&d)), "graph not connected");
    }
}
