//! Hand-made scenes: the paper's two workspaces and the degenerate cases
//! MAKLINK implementations usually get wrong.

mod common;

use common::*;
use fixtures::{large_obstacle, narrow_passage, poly, rect};
use geometry::{Polygon, Segment, Workspace, pt};
use maklink::{
    Decomposition, LinkEnd, MaklinkError, QueryEndpoint, QueryPointError, VisibilityGraph, Wall,
};

fn build(ws: &Workspace, obstacles: &[Polygon]) -> Decomposition {
    let d = Decomposition::build(ws, obstacles).expect("valid scene");
    if let Err(e) = check_all(&d) {
        panic!("{e}\nlinks: {:#?}", d.free_links());
    }
    d
}

fn report(name: &str, d: &Decomposition) {
    let g = VisibilityGraph::new(d);
    println!(
        "{name}: {} free links, {} cells, {} graph nodes, {} graph edges",
        d.free_links().len(),
        d.cells().len(),
        g.node_count(),
        g.edges().len()
    );
}

#[test]
fn narrow_passage_scene_decomposes_into_convex_cells_with_a_connected_graph() {
    let scene = narrow_passage();
    let d = build(&scene.workspace, &scene.obstacles);
    check_vertices_convex(&d).unwrap();
    let g = VisibilityGraph::new(&d);
    assert!(graph_is_connected(&g));
    // Every rectangle corner needs a link, so there are at least as many
    // links as the 20 corners need when links are shared by two corners.
    assert!(d.free_links().len() >= 10);
    // The passage between the two long rectangles is closed by a link at
    // each end, joining their facing corners.
    let across: Vec<_> = d
        .free_links()
        .iter()
        .filter(|l| {
            let obstacles: Vec<usize> = l
                .ends
                .iter()
                .filter_map(|e| match e {
                    LinkEnd::Vertex { obstacle, .. } => Some(*obstacle),
                    LinkEnd::Wall(_) => None,
                })
                .collect();
            obstacles.contains(&1) && obstacles.contains(&2)
        })
        .collect();
    assert_eq!(across.len(), 2, "{across:?}");
    assert!(across.iter().all(|l| (l.length() - 5.0).abs() < 1e-12));
    let q = g.with_query(pt(5.0, 5.0), pt(45.0, 27.0)).unwrap();
    assert!(query_connects(&q));
    report("narrow-passage", &d);
}

#[test]
fn large_obstacle_scene_decomposes_into_convex_cells_with_a_connected_graph() {
    let scene = large_obstacle();
    let d = build(&scene.workspace, &scene.obstacles);
    check_vertices_convex(&d).unwrap();
    let g = VisibilityGraph::new(&d);
    assert!(graph_is_connected(&g));
    let q = g.with_query(pt(10.0, 5.0), pt(50.0, 38.0)).unwrap();
    assert!(query_connects(&q));
    report("large-obstacle", &d);
}

#[test]
fn empty_scene_has_one_cell_no_links_and_the_query_joins_start_and_goal() {
    let ws = Workspace::new(10.0, 8.0);
    let d = build(&ws, &[]);
    assert!(d.free_links().is_empty());
    let cells = d.cells();
    assert_eq!(cells.len(), 1);
    assert_eq!(cells[0].vertices.len(), 4);
    let g = VisibilityGraph::new(&d);
    assert_eq!(g.node_count(), 0);
    assert!(g.edges().is_empty());
    let q = g.with_query(pt(1.0, 1.0), pt(9.0, 7.0)).unwrap();
    assert_eq!((q.start(), q.goal(), q.node_count()), (0, 1, 2));
    assert_eq!(q.edges().len(), 1);
    assert!((q.edges()[0].length - 10.0).abs() < 1e-12);
}

#[test]
fn free_square_gets_one_perpendicular_wall_link_per_corner() {
    let ws = Workspace::new(100.0, 80.0);
    let d = build(&ws, &[rect(40.0, 30.0, 60.0, 50.0)]);
    let links = d.free_links();
    assert_eq!(links.len(), 4);
    // Each corner takes its nearest wall: bottom for the lower corners, top
    // for the upper ones (30 away, against 40 to the side walls).
    for l in links {
        assert!(matches!(l.ends[0], LinkEnd::Vertex { obstacle: 0, .. }));
        let wall = if l.segment.a.y < 40.0 {
            Wall::Bottom
        } else {
            Wall::Top
        };
        assert_eq!(l.ends[1], LinkEnd::Wall(wall));
        assert!((l.length() - 30.0).abs() < 1e-12);
    }
    assert_eq!(d.cells().len(), 4);
    let g = VisibilityGraph::new(&d);
    // The two lower midpoints see each other under the square, the upper
    // ones over it, and each side pair along the square's side (grazing is
    // allowed); the diagonals cross the square.
    assert_eq!(g.edges().len(), 4);
    check_vertices_convex(&d).unwrap();
}

#[test]
fn equal_length_feet_are_chosen_by_wall_order_not_by_float_games() {
    // Corner (30, 30) is 30 from the bottom and from the left wall.
    let ws = Workspace::new(90.0, 90.0);
    let d = build(&ws, &[rect(30.0, 30.0, 60.0, 60.0)]);
    let at = |x: f64, y: f64| {
        d.free_links()
            .iter()
            .find(|l| (l.segment.a - pt(x, y)).norm() < 1e-12)
            .map(|l| l.ends[1])
    };
    assert_eq!(at(30.0, 30.0), Some(LinkEnd::Wall(Wall::Bottom)));
    assert_eq!(at(60.0, 30.0), Some(LinkEnd::Wall(Wall::Bottom)));
    assert_eq!(at(60.0, 60.0), Some(LinkEnd::Wall(Wall::Right)));
    assert_eq!(at(30.0, 60.0), Some(LinkEnd::Wall(Wall::Top)));
    let again = Decomposition::build(&ws, &[rect(30.0, 30.0, 60.0, 60.0)]).unwrap();
    assert_eq!(again.free_links(), d.free_links());
}

#[test]
fn obstacle_standing_on_a_wall_needs_links_only_at_its_free_corners() {
    let ws = Workspace::new(100.0, 80.0);
    let d = build(&ws, &[rect(40.0, 0.0, 60.0, 30.0)]);
    // The corners on the wall have 90° of free space; the top corners link
    // to the side walls (40 away, against 50 to the top).
    assert_eq!(d.free_links().len(), 2);
    for l in d.free_links() {
        assert!((l.segment.a.y - 30.0).abs() < 1e-12);
        assert!(matches!(l.ends[1], LinkEnd::Wall(Wall::Left | Wall::Right)));
    }
    assert_eq!(d.cells().len(), 3);
    assert!(graph_is_connected(&VisibilityGraph::new(&d)));
}

#[test]
fn obstacle_spanning_the_workspace_splits_free_space_in_two() {
    let ws = Workspace::new(100.0, 80.0);
    let d = build(&ws, &[rect(40.0, 0.0, 60.0, 80.0)]);
    assert!(d.free_links().is_empty());
    assert_eq!(d.cells().len(), 2);
    let g = VisibilityGraph::new(&d);
    let apart = g.with_query(pt(10.0, 10.0), pt(90.0, 10.0)).unwrap();
    assert!(!query_connects(&apart));
    let together = g.with_query(pt(10.0, 10.0), pt(30.0, 70.0)).unwrap();
    assert!(query_connects(&together));
}

#[test]
fn rectangles_sharing_an_edge_act_as_one_obstacle() {
    let ws = Workspace::new(100.0, 80.0);
    let d = build(
        &ws,
        &[rect(30.0, 30.0, 50.0, 50.0), rect(50.0, 30.0, 70.0, 50.0)],
    );
    // The ends of the shared edge have a straight free angle: no links there.
    for l in d.free_links() {
        for p in [l.segment.a, l.segment.b] {
            assert!((p.x - 50.0).abs() > 1e-9, "link at the shared edge: {l:?}");
        }
    }
    assert_eq!(d.free_links().len(), 4);
    assert!(graph_is_connected(&VisibilityGraph::new(&d)));
}

#[test]
fn vertex_touching_another_obstacles_edge_is_handled() {
    let ws = Workspace::new(100.0, 80.0);
    // The small rectangle's right corners lie inside the tall one's left edge.
    let d = build(
        &ws,
        &[rect(30.0, 30.0, 50.0, 40.0), rect(50.0, 20.0, 70.0, 50.0)],
    );
    // The touching corners have a 90° free angle and need no link.
    for l in d.free_links() {
        for p in [l.segment.a, l.segment.b] {
            assert!(
                (p - pt(50.0, 30.0)).norm() > 1e-9 && (p - pt(50.0, 40.0)).norm() > 1e-9,
                "link at a touching corner: {l:?}"
            );
        }
    }
    assert!(graph_is_connected(&VisibilityGraph::new(&d)));
}

#[test]
fn graph_never_squeezes_between_obstacles_touching_at_a_corner() {
    let ws = Workspace::new(100.0, 100.0);
    let d = build(
        &ws,
        &[rect(30.0, 30.0, 50.0, 50.0), rect(50.0, 50.0, 70.0, 70.0)],
    );
    // Through the touching point from the upper-left to the lower-right
    // free quadrant: no obstacle interior is entered, yet it is blocked.
    assert!(!d.segment_is_free(&Segment::new(pt(40.0, 60.0), pt(60.0, 40.0))));
    // Touching the pinch point from one side and turning back is fine.
    assert!(d.segment_is_free(&Segment::new(pt(40.0, 60.0), pt(50.0, 50.0))));
    let g = VisibilityGraph::new(&d);
    for e in g.edges() {
        let s = Segment::new(g.nodes()[e.a], g.nodes()[e.b]);
        assert!(d.segment_is_free(&s));
    }
    assert!(graph_is_connected(&g));
}

#[test]
fn graph_never_squeezes_between_an_obstacle_and_the_wall_it_touches() {
    let ws = Workspace::new(100.0, 60.0);
    // A triangle standing on its apex on the bottom wall.
    let tri = poly(&[(50.0, 0.0), (60.0, 20.0), (40.0, 20.0)]);
    let d = build(&ws, &[tri]);
    assert!(!d.segment_is_free(&Segment::new(pt(30.0, 0.0), pt(70.0, 0.0))));
    assert!(d.segment_is_free(&Segment::new(pt(30.0, 0.0), pt(50.0, 0.0))));
    assert!(graph_is_connected(&VisibilityGraph::new(&d)));
}

#[test]
fn links_through_a_third_vertex_of_aligned_rectangles_are_rejected() {
    let ws = Workspace::new(100.0, 80.0);
    // Three rectangles in a row with equal y, and two stacked with equal x:
    // many wall feet and vertex pairs run exactly through other vertices or
    // along edges.
    let obstacles = [
        rect(10.0, 30.0, 20.0, 50.0),
        rect(40.0, 30.0, 50.0, 50.0),
        rect(70.0, 30.0, 80.0, 50.0),
        rect(40.0, 5.0, 50.0, 15.0),
        rect(40.0, 60.0, 50.0, 70.0),
    ];
    let d = build(&ws, &obstacles);
    check_vertices_convex(&d).unwrap();
    // check_links (in build) rejects any link through a third vertex; also
    // make sure the aligned candidates are not silently kept as two links
    // meeting at the middle vertex.
    for l in d.free_links() {
        let horizontal = (l.segment.a.y - l.segment.b.y).abs() < 1e-12;
        if horizontal && (l.segment.a.y - 30.0).abs() < 1e-12 {
            assert!(l.length() <= 20.0 + 1e-9, "long aligned link {l:?}");
        }
    }
    assert!(graph_is_connected(&VisibilityGraph::new(&d)));
}

#[test]
fn straight_polygon_vertex_needs_no_link() {
    let ws = Workspace::new(100.0, 80.0);
    let p = poly(&[
        (30.0, 30.0),
        (40.0, 30.0),
        (50.0, 30.0),
        (50.0, 50.0),
        (30.0, 50.0),
    ]);
    assert_eq!(p.vertex_kind(1), geometry::VertexKind::Straight);
    let d = build(&ws, &[p]);
    check_vertices_convex(&d).unwrap();
    assert!(
        d.free_links()
            .iter()
            .all(|l| !l.ends.contains(&LinkEnd::Vertex {
                obstacle: 0,
                vertex: 1
            }))
    );
    assert_eq!(d.free_links().len(), 4);
}

#[test]
fn l_shaped_obstacle_decomposes_into_convex_cells() {
    let ws = Workspace::new(80.0, 80.0);
    let l = poly(&[
        (20.0, 20.0),
        (60.0, 20.0),
        (60.0, 30.0),
        (30.0, 30.0),
        (30.0, 60.0),
        (20.0, 60.0),
    ]);
    let d = build(&ws, &[l]);
    check_vertices_convex(&d).unwrap();
    assert!(graph_is_connected(&VisibilityGraph::new(&d)));
}

#[test]
fn u_shaped_obstacle_with_a_neighbour_decomposes_into_convex_cells() {
    let ws = Workspace::new(80.0, 60.0);
    let u = poly(&[
        (10.0, 10.0),
        (40.0, 10.0),
        (40.0, 40.0),
        (30.0, 40.0),
        (30.0, 20.0),
        (20.0, 20.0),
        (20.0, 40.0),
        (10.0, 40.0),
    ]);
    let d = build(&ws, &[u, rect(50.0, 20.0, 60.0, 50.0)]);
    check_vertices_convex(&d).unwrap();
    let g = VisibilityGraph::new(&d);
    assert!(graph_is_connected(&g));
    // The pocket is reachable.
    let q = g.with_query(pt(25.0, 25.0), pt(70.0, 5.0)).unwrap();
    assert!(query_connects(&q));
}

#[test]
fn tooth_deep_in_a_pocket_links_to_its_own_obstacle() {
    // A box with a pocket opening through a narrow channel at the upper
    // right, and a tooth pointing into the pocket. The tooth's tip sees no
    // other obstacle and no perpendicular foot, so the paper's candidates
    // cannot make it convex: the fallback links it to the pocket's corners.
    let ws = Workspace::new(80.0, 60.0);
    let pocket = poly(&[
        (10.0, 10.0),
        (50.0, 10.0),
        (50.0, 35.0),
        (40.0, 35.0),
        (40.0, 20.0),
        (20.0, 20.0),
        (20.0, 27.0),
        (30.0, 30.0),
        (20.0, 33.0),
        (20.0, 40.0),
        (50.0, 40.0),
        (50.0, 50.0),
        (10.0, 50.0),
    ]);
    let d = build(&ws, &[pocket]);
    check_vertices_convex(&d).unwrap();
    let tip = LinkEnd::Vertex {
        obstacle: 0,
        vertex: 7,
    };
    let at_tip: Vec<_> = d
        .free_links()
        .iter()
        .filter(|l| l.ends.contains(&tip))
        .collect();
    assert!(at_tip.len() >= 2, "{at_tip:?}");
    assert!(at_tip.iter().all(|l| {
        l.ends
            .iter()
            .all(|e| matches!(e, LinkEnd::Vertex { obstacle: 0, .. }))
    }));
    let g = VisibilityGraph::new(&d);
    assert!(graph_is_connected(&g));
    let q = g.with_query(pt(35.0, 25.0), pt(70.0, 55.0)).unwrap();
    assert!(query_connects(&q));
}

#[test]
fn invalid_scenes_are_rejected() {
    let ws = Workspace::new(50.0, 50.0);
    assert_eq!(
        Decomposition::build(
            &ws,
            &[rect(10.0, 10.0, 30.0, 30.0), rect(20.0, 20.0, 40.0, 40.0)]
        )
        .unwrap_err(),
        MaklinkError::ObstaclesOverlap {
            first: 0,
            second: 1
        }
    );
    assert_eq!(
        Decomposition::build(&ws, &[rect(40.0, 10.0, 60.0, 30.0)]).unwrap_err(),
        MaklinkError::ObstacleOutsideWorkspace { obstacle: 0 }
    );
    assert!(matches!(
        Decomposition::build(&Workspace::new(f64::NAN, 3.0), &[]),
        Err(MaklinkError::InvalidWorkspace { .. })
    ));
    assert!(matches!(
        Decomposition::build(&Workspace::new(0.0, 3.0), &[]),
        Err(MaklinkError::InvalidWorkspace { .. })
    ));
}

#[test]
fn queries_outside_free_space_are_rejected() {
    let ws = Workspace::new(50.0, 50.0);
    let d = build(&ws, &[rect(10.0, 10.0, 30.0, 30.0)]);
    let g = VisibilityGraph::new(&d);
    assert_eq!(
        g.with_query(pt(20.0, 20.0), pt(40.0, 40.0)).unwrap_err(),
        QueryPointError::NotInFreeSpace {
            endpoint: QueryEndpoint::Start,
            point: pt(20.0, 20.0)
        }
    );
    assert!(matches!(
        g.with_query(pt(40.0, 40.0), pt(60.0, 40.0)),
        Err(QueryPointError::NotInFreeSpace {
            endpoint: QueryEndpoint::Goal,
            ..
        })
    ));
    assert!(g.with_query(pt(f64::NAN, 1.0), pt(40.0, 40.0)).is_err());
    // A point on an obstacle's boundary is in the closed free space.
    let q = g.with_query(pt(10.0, 20.0), pt(40.0, 40.0)).unwrap();
    assert!(query_connects(&q));
}

#[test]
fn query_nodes_see_exactly_the_midpoints_they_should() {
    let ws = Workspace::new(100.0, 80.0);
    let d = build(&ws, &[rect(40.0, 30.0, 60.0, 50.0)]);
    let g = VisibilityGraph::new(&d);
    let (start, goal) = (pt(50.0, 10.0), pt(50.0, 70.0));
    let q = g.with_query(start, goal).unwrap();
    let n = g.node_count();
    assert_eq!((q.start(), q.goal()), (n, n + 1));
    // Start and goal are on opposite sides of the square.
    assert!(q.neighbors(q.start()).iter().all(|x| x.node != q.goal()));
    for (end, p) in [(q.start(), start), (q.goal(), goal)] {
        let seen: Vec<usize> = q.neighbors(end).iter().map(|x| x.node).collect();
        let expected: Vec<usize> = (0..n)
            .filter(|&i| {
                let s = Segment::new(p, g.nodes()[i]);
                !d.obstacles()[0].segment_enters_interior(&s)
            })
            .collect();
        assert_eq!(seen, expected);
    }
    assert!(query_connects(&q));
}

#[test]
fn link_that_only_reduced_an_angle_is_removed_once_redundant() {
    // The square's lower-left corner (40, 30) first takes two short links
    // up-left, to the L's convex vertex (38, 35) and to its reflex vertex
    // (35, 35); each only reduces the corner's 270° free angle. The foot
    // link down then makes it convex, and the link to (35, 35) is no longer
    // needed by either end: the reflex vertex has only 90° of free space.
    let ws = Workspace::new(100.0, 80.0);
    let l = poly(&[
        (20.0, 20.0),
        (35.0, 20.0),
        (35.0, 35.0),
        (38.0, 35.0),
        (38.0, 45.0),
        (20.0, 45.0),
    ]);
    let d = build(&ws, &[rect(40.0, 30.0, 60.0, 50.0), l]);
    check_vertices_convex(&d).unwrap();
    let reflex = LinkEnd::Vertex {
        obstacle: 1,
        vertex: 2,
    };
    assert!(
        d.free_links().iter().all(|l| !l.ends.contains(&reflex)),
        "{:#?}",
        d.free_links()
    );
    let corner = pt(40.0, 30.0);
    let at_corner = d
        .free_links()
        .iter()
        .filter(|l| (l.segment.a - corner).norm() < 1e-12 || (l.segment.b - corner).norm() < 1e-12)
        .count();
    assert_eq!(at_corner, 2);
}
