//! Scenes and independent invariant checks shared by the integration tests
//! and the benchmark.
//!
//! The checks recompute what they verify from the scene and the public
//! output (segments, cells, graph edges) with plain geometry, without the
//! library's internal bookkeeping of free sectors.

#![allow(dead_code)]

use std::f64::consts::PI;

use geometry::tolerance::EPS;
use geometry::{Point, Polygon, Segment, SegmentIntersection, Workspace, pt};
use maklink::{Decomposition, QueryGraph, VisibilityGraph};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Proptest settings: a fixed seed, no regression files, `cases` cases.
pub fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(0x4d41_4b4c),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------------------
// Random scenes on a grid of cells: one obstacle (or none) per cell, so that
// obstacles never overlap. Coordinates sit on a coarse lattice, so that
// obstacles in one row share y coordinates and obstacles in one column share
// x coordinates.

/// Width and height of a grid cell.
pub const CELL: f64 = 24.0;

/// What one grid cell holds, in lattice units of 2 inside the cell.
#[derive(Clone, Debug)]
pub enum CellSpec {
    Empty,
    /// A rectangle `[x0, x1] × [y0, y1]` in lattice units (0..=12).
    Rect(u8, u8, u8, u8),
    /// The convex hull of points at the given (angle in 15° steps, radius)
    /// around the cell's centre, rounded to whole units.
    Convex(Vec<(u8, u8)>),
    /// A triangle on three lattice points (0..=12 each coordinate).
    Triangle([(u8, u8); 3]),
}

fn ordered_pair(lo: u8, hi: u8) -> impl Strategy<Value = (u8, u8)> {
    (lo..=hi, lo..=hi).prop_map(move |(a, b)| match a.cmp(&b) {
        std::cmp::Ordering::Less => (a, b),
        std::cmp::Ordering::Greater => (b, a),
        std::cmp::Ordering::Equal if a < hi => (a, a + 1),
        std::cmp::Ordering::Equal => (a - 1, a),
    })
}

/// Cells whose obstacles keep a margin of one lattice unit to the cell's
/// border: obstacles never touch each other or the walls.
pub fn separated_cell() -> impl Strategy<Value = CellSpec> {
    prop_oneof![
        1 => Just(CellSpec::Empty),
        3 => (ordered_pair(1, 11), ordered_pair(1, 11))
            .prop_map(|((x0, x1), (y0, y1))| CellSpec::Rect(x0, y0, x1, y1)),
        2 => prop::collection::vec((0u8..24, 4u8..=9), 3..=7).prop_map(CellSpec::Convex),
    ]
}

/// A lattice coordinate of a touching scene, often on the cell's border (or
/// its middle, for triangle vertices) so that neighbours touch.
fn border_biased() -> impl Strategy<Value = u8> {
    prop_oneof![2 => Just(0u8), 2 => Just(12u8), 1 => Just(6u8), 3 => 0u8..=12]
}

/// Cells whose obstacles often reach the cell's border: obstacles touch each
/// other (along edges, at corners, vertex on edge) and the walls.
pub fn touching_cell() -> impl Strategy<Value = CellSpec> {
    let coordinate_pair = || {
        (border_biased(), border_biased()).prop_map(|(a, b)| match a.cmp(&b) {
            std::cmp::Ordering::Less => (a, b),
            std::cmp::Ordering::Greater => (b, a),
            std::cmp::Ordering::Equal if a < 12 => (a, a + 1),
            std::cmp::Ordering::Equal => (a - 1, a),
        })
    };
    prop_oneof![
        1 => Just(CellSpec::Empty),
        4 => (coordinate_pair(), coordinate_pair())
            .prop_map(|((x0, x1), (y0, y1))| CellSpec::Rect(x0, y0, x1, y1)),
        2 => [
            (border_biased(), border_biased()),
            (border_biased(), border_biased()),
            (border_biased(), border_biased()),
        ]
        .prop_map(CellSpec::Triangle),
    ]
}

/// The scene of a `cols × rows` grid of cells.
pub fn grid_scene(cols: usize, rows: usize, specs: &[CellSpec]) -> (Workspace, Vec<Polygon>) {
    let ws = Workspace::new(cols as f64 * CELL, rows as f64 * CELL);
    let mut obstacles = Vec::new();
    for (k, spec) in specs.iter().enumerate().take(cols * rows) {
        let (ox, oy) = ((k % cols) as f64 * CELL, (k / cols) as f64 * CELL);
        let lattice = |i: u8| f64::from(i) * 2.0;
        let polygon = match spec {
            CellSpec::Empty => None,
            &CellSpec::Rect(x0, y0, x1, y1) => Polygon::rectangle(
                ox + lattice(x0),
                oy + lattice(y0),
                ox + lattice(x1),
                oy + lattice(y1),
            )
            .ok(),
            CellSpec::Convex(points) => {
                let pts: Vec<(i64, i64)> = points
                    .iter()
                    .map(|&(a, r)| {
                        let angle = f64::from(a) * PI / 12.0;
                        let r = f64::from(r);
                        (
                            (12.0 + r * angle.cos()).round() as i64,
                            (12.0 + r * angle.sin()).round() as i64,
                        )
                    })
                    .collect();
                let hull = convex_hull(pts);
                if hull.len() >= 3 {
                    Polygon::new(
                        hull.iter()
                            .map(|&(x, y)| pt(ox + x as f64, oy + y as f64))
                            .collect(),
                    )
                    .ok()
                } else {
                    None
                }
            }
            CellSpec::Triangle(ps) => {
                let [a, b, c] = ps.map(|(x, y)| (i64::from(x) * 2, i64::from(y) * 2));
                let cross = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
                if cross != 0 {
                    Polygon::new(
                        [a, b, c]
                            .iter()
                            .map(|&(x, y)| pt(ox + x as f64, oy + y as f64))
                            .collect(),
                    )
                    .ok()
                } else {
                    None
                }
            }
        };
        obstacles.extend(polygon);
    }
    (ws, obstacles)
}

/// The scene scaled by `k` about the origin: shared coordinates stay shared
/// in exact arithmetic but become inexact floats.
pub fn scaled(scene: (Workspace, Vec<Polygon>), k: f64) -> (Workspace, Vec<Polygon>) {
    let (ws, obstacles) = scene;
    (
        Workspace::new(ws.width * k, ws.height * k),
        obstacles
            .iter()
            .map(|p| {
                Polygon::new(p.vertices().iter().map(|v| pt(v.x * k, v.y * k)).collect())
                    .expect("scaling keeps a polygon valid")
            })
            .collect(),
    )
}

/// Andrew's monotone chain on integer points, without collinear points.
pub fn convex_hull(mut pts: Vec<(i64, i64)>) -> Vec<(i64, i64)> {
    pts.sort();
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (i64, i64), a: (i64, i64), b: (i64, i64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(i64, i64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(i64, i64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// A seeded random scene of `cols × rows` cells (the benchmark's scene),
/// every cell holding a rectangle or a convex polygon, none touching.
pub fn seeded_grid_scene(seed: u64, cols: usize, rows: usize) -> (Workspace, Vec<Polygon>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let specs: Vec<CellSpec> = (0..cols * rows)
        .map(|_| {
            if rng.random_bool(0.6) {
                let (a, b) = (rng.random_range(1u8..=11), rng.random_range(1u8..=11));
                let (c, d) = (rng.random_range(1u8..=11), rng.random_range(1u8..=11));
                let (x0, x1) = (a.min(b), a.max(b).max(a.min(b) + 1));
                let (y0, y1) = (c.min(d), c.max(d).max(c.min(d) + 1));
                CellSpec::Rect(x0, y0, x1.min(12), y1.min(12))
            } else {
                let n = rng.random_range(3..=7);
                CellSpec::Convex(
                    (0..n)
                        .map(|_| (rng.random_range(0u8..24), rng.random_range(4u8..=9)))
                        .collect(),
                )
            }
        })
        .collect();
    grid_scene(cols, rows, &specs)
}

// ---------------------------------------------------------------------------
// Independent checks.

fn near(a: Point, b: Point) -> bool {
    (a - b).norm() <= 1e-7
}

/// Every link is longer than `EPS`, stays in the workspace, meets obstacle
/// boundaries only at its end points (so it crosses no edge, runs along no
/// edge and passes through no third vertex), enters no obstacle, and crosses
/// or overlaps no other link (links may share end points).
pub fn check_links(d: &Decomposition) -> Result<(), String> {
    let ws = d.workspace();
    let links = d.free_links();
    for (i, l) in links.iter().enumerate() {
        let s = l.segment;
        if s.length() <= EPS {
            return Err(format!("link {i} has zero length"));
        }
        if !ws.contains_segment(&s) {
            return Err(format!("link {i} leaves the workspace"));
        }
        for (k, p) in d.obstacles().iter().enumerate() {
            if p.segment_enters_interior(&s) {
                return Err(format!("link {i} {s:?} enters obstacle {k}"));
            }
            for (j, v) in p.vertices().iter().enumerate() {
                if !near(*v, s.a)
                    && !near(*v, s.b)
                    && geometry::point_segment_distance(*v, &s) <= EPS
                {
                    return Err(format!(
                        "link {i} {s:?} passes through vertex {j} of obstacle {k}"
                    ));
                }
            }
            for e in p.edges() {
                match s.intersect(&e) {
                    SegmentIntersection::None => {}
                    SegmentIntersection::Touch(x) if near(x, s.a) || near(x, s.b) => {}
                    other => {
                        return Err(format!(
                            "link {i} {s:?} meets an edge of obstacle {k}: {other:?}"
                        ));
                    }
                }
            }
        }
        for (j, m) in links.iter().enumerate().skip(i + 1) {
            let t = m.segment;
            match s.intersect(&t) {
                SegmentIntersection::None => {}
                SegmentIntersection::Touch(x)
                    if (near(x, s.a) || near(x, s.b)) && (near(x, t.a) || near(x, t.b)) => {}
                other => return Err(format!("links {i} and {j} meet: {other:?}")),
            }
        }
    }
    Ok(())
}

/// Every cell is a counter-clockwise convex polygon of positive area, and the
/// cells' areas sum to the free area.
pub fn check_cells(d: &Decomposition) -> Result<(), String> {
    let cells = d.cells();
    let mut total = 0.0;
    for (c, cell) in cells.iter().enumerate() {
        let vs = &cell.vertices;
        let n = vs.len();
        if n < 3 {
            return Err(format!("cell {c} has {n} vertices"));
        }
        let area: f64 = (0..n)
            .map(|i| {
                let (a, b) = (vs[i], vs[(i + 1) % n]);
                a.x * b.y - b.x * a.y
            })
            .sum::<f64>()
            * 0.5;
        if area <= 1e-9 {
            return Err(format!("cell {c} has area {area}: {vs:?}"));
        }
        for i in 0..n {
            let (a, b, q) = (vs[i], vs[(i + 1) % n], vs[(i + 2) % n]);
            let turn = (b - a).perp(&(q - b));
            let scale = (b - a).norm() * (q - b).norm();
            if turn < -1e-9 * scale.max(1.0) {
                return Err(format!("cell {c} turns clockwise at {b:?}: {vs:?}"));
            }
        }
        total += area;
    }
    let ws = d.workspace();
    let free = ws.width * ws.height - d.obstacles().iter().map(Polygon::area).sum::<f64>();
    if (total - free).abs() > 1e-7 * free.max(1.0) {
        return Err(format!("cells cover {total}, free area is {free}"));
    }
    Ok(())
}

/// For obstacles that touch nothing (no other obstacle, no wall): at every
/// vertex, the free angles between angularly adjacent segments (its two
/// edges and the links ending there) are at most 180°.
pub fn check_vertices_convex(d: &Decomposition) -> Result<(), String> {
    for (k, p) in d.obstacles().iter().enumerate() {
        let n = p.len();
        for i in 0..n {
            let v = p.vertex(i);
            let dir = |q: Point| {
                let a = (q.y - v.y).atan2(q.x - v.x);
                if a < 0.0 { a + 2.0 * PI } else { a }
            };
            // Free space runs counter-clockwise from the incoming edge
            // (towards the previous vertex) to the outgoing edge.
            let from = dir(p.vertex(i + n - 1));
            let to = dir(p.vertex(i + 1));
            let span = (to - from).rem_euclid(2.0 * PI);
            let mut offsets: Vec<f64> = d
                .free_links()
                .iter()
                .filter_map(|l| {
                    let s = l.segment;
                    if near(s.a, v) {
                        Some(dir(s.b))
                    } else if near(s.b, v) {
                        Some(dir(s.a))
                    } else {
                        None
                    }
                })
                .map(|a| (a - from).rem_euclid(2.0 * PI))
                .collect();
            offsets.push(0.0);
            offsets.push(span);
            offsets.sort_by(f64::total_cmp);
            for w in offsets.windows(2) {
                if w[1] - w[0] > PI + 1e-9 {
                    return Err(format!(
                        "vertex {i} of obstacle {k} at {v:?} has a free angle of {}°",
                        (w[1] - w[0]).to_degrees()
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Graph nodes are the links' midpoints, adjacency lists mirror the edge
/// list, and no edge enters an obstacle or leaves the workspace.
pub fn check_graph(d: &Decomposition, g: &VisibilityGraph) -> Result<(), String> {
    let links = d.free_links();
    if g.node_count() != links.len() {
        return Err(format!(
            "{} nodes for {} links",
            g.node_count(),
            links.len()
        ));
    }
    for (i, l) in links.iter().enumerate() {
        if !near(g.nodes()[i], l.segment.midpoint()) {
            return Err(format!("node {i} is not the midpoint of link {i}"));
        }
    }
    check_edges_free(d, g.nodes(), g.edges().iter().map(|e| (e.a, e.b, e.length)))?;
    let degree_sum: usize = (0..g.node_count()).map(|i| g.neighbors(i).len()).sum();
    if degree_sum != 2 * g.edges().len() {
        return Err("adjacency lists do not mirror the edge list".into());
    }
    for e in g.edges() {
        if !g.neighbors(e.a).iter().any(|n| n.node == e.b)
            || !g.neighbors(e.b).iter().any(|n| n.node == e.a)
        {
            return Err(format!("edge {}-{} missing from adjacency", e.a, e.b));
        }
    }
    Ok(())
}

pub fn check_edges_free(
    d: &Decomposition,
    nodes: &[Point],
    edges: impl Iterator<Item = (usize, usize, f64)>,
) -> Result<(), String> {
    for (a, b, length) in edges {
        if a >= b {
            return Err(format!("edge {a}-{b} not ordered"));
        }
        let s = Segment::new(nodes[a], nodes[b]);
        if (s.length() - length).abs() > 1e-9 {
            return Err(format!("edge {a}-{b} has the wrong length"));
        }
        if !d.workspace().contains_segment(&s) {
            return Err(format!("edge {a}-{b} leaves the workspace"));
        }
        for (k, p) in d.obstacles().iter().enumerate() {
            if p.segment_enters_interior(&s) {
                return Err(format!("edge {a}-{b} {s:?} enters obstacle {k}"));
            }
        }
    }
    Ok(())
}

/// Nodes reachable from `from` by breadth-first search.
pub fn reachable<'a>(
    n: usize,
    from: usize,
    neighbors: impl Fn(usize) -> Vec<usize> + 'a,
) -> Vec<bool> {
    let mut seen = vec![false; n];
    if from >= n {
        return seen;
    }
    let mut queue = std::collections::VecDeque::from([from]);
    seen[from] = true;
    while let Some(u) = queue.pop_front() {
        for v in neighbors(u) {
            if !seen[v] {
                seen[v] = true;
                queue.push_back(v);
            }
        }
    }
    seen
}

pub fn graph_is_connected(g: &VisibilityGraph) -> bool {
    let n = g.node_count();
    n == 0
        || reachable(n, 0, |u| g.neighbors(u).iter().map(|x| x.node).collect())
            .iter()
            .all(|&r| r)
}

pub fn query_connects(q: &QueryGraph) -> bool {
    reachable(q.node_count(), q.start(), |u| {
        q.neighbors(u).iter().map(|x| x.node).collect()
    })[q.goal()]
}

/// Runs every check that holds for any valid scene.
pub fn check_all(d: &Decomposition) -> Result<(), String> {
    if !d.unresolved_vertices().is_empty() {
        return Err(format!("unresolved vertices {:?}", d.unresolved_vertices()));
    }
    check_links(d)?;
    check_cells(d)?;
    check_graph(d, &VisibilityGraph::new(d))
}

/// Points of a regular grid that lie strictly inside the free space.
pub fn free_sample_points(d: &Decomposition, step: f64) -> Vec<Point> {
    let ws = d.workspace();
    let mut out = Vec::new();
    let mut y = step * 0.5 + 0.123;
    while y < ws.height {
        let mut x = step * 0.5 + 0.317;
        while x < ws.width {
            let p = pt(x, y);
            if d.obstacles().iter().all(|o| !o.contains(p)) {
                out.push(p);
            }
            x += step;
        }
        y += step;
    }
    out
}
