//! The cells of the decomposition, by face tracing.
//!
//! Obstacle edges, walls and free links form a planar straight-line graph.
//! Its nodes are the obstacle vertices, the workspace corners and the wall
//! feet of the links; edges and walls are split wherever a node lies on them
//! (an obstacle vertex touching another obstacle's edge or a wall), and pieces
//! shared by two boundaries (two obstacles touching along an edge, an edge
//! along a wall) are merged. Each piece remembers on which side it has
//! obstacle or the outside of the workspace; a traced face is a free cell
//! when no piece of its boundary has the face on a blocked side.

use std::collections::HashMap;

use geometry::predicates::point_on_segment;
use geometry::tolerance::EPS;
use geometry::{Point, Polygon, Segment, Workspace};

use crate::angles::angle_of;

/// A cell of the free space: a convex polygon bounded by obstacle edges,
/// walls and free links.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// The boundary, counter-clockwise, first point not repeated. Straight
    /// vertices occur where a link meets an edge or a wall at a point inside
    /// it, or where two links continue each other.
    pub vertices: Vec<Point>,
    /// Indices (into [`Decomposition::free_links`](crate::Decomposition::free_links))
    /// of the links on the boundary, in boundary order.
    pub links: Vec<usize>,
}

impl Cell {
    /// The enclosed area (positive for a counter-clockwise boundary).
    pub fn area(&self) -> f64 {
        let n = self.vertices.len();
        (0..n)
            .map(|i| {
                let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
                a.x * b.y - b.x * a.y
            })
            .sum::<f64>()
            * 0.5
    }
}

/// A piece of the graph between two nodes, with what lies on each side when
/// walking from `u` to `v`.
#[derive(Clone, Copy, Debug)]
struct Piece {
    u: usize,
    v: usize,
    left_blocked: bool,
    right_blocked: bool,
    link: Option<usize>,
}

/// Traces the free cells. `points[i]` is node `i`, used only when
/// `active[i]`; `link_nodes[l]` are the nodes that link `l` joins.
pub(crate) fn trace_cells(
    workspace: &Workspace,
    obstacles: &[Polygon],
    points: &[Point],
    active: &[bool],
    link_nodes: &[[usize; 2]],
) -> Vec<Cell> {
    let mut pieces: Vec<Piece> = Vec::new();
    let mut index: HashMap<(usize, usize), usize> = HashMap::new();
    let mut add = |u: usize, v: usize, left: bool, right: bool, link: Option<usize>| {
        if u == v {
            return;
        }
        let key = (u.min(v), u.max(v));
        match index.get(&key) {
            Some(&i) => {
                let p = &mut pieces[i];
                let (l, r) = if p.u == u {
                    (left, right)
                } else {
                    (right, left)
                };
                p.left_blocked |= l;
                p.right_blocked |= r;
                p.link = p.link.or(link);
            }
            None => {
                index.insert(key, pieces.len());
                pieces.push(Piece {
                    u,
                    v,
                    left_blocked: left,
                    right_blocked: right,
                    link,
                });
            }
        }
    };
    let chain = |s: &Segment| -> Vec<usize> {
        let bb = s.aabb().inflated(EPS);
        let mut on: Vec<(f64, usize)> = (0..points.len())
            .filter(|&i| active[i] && bb.contains(points[i]) && point_on_segment(points[i], s))
            .map(|i| (s.closest_parameter(points[i]), i))
            .collect();
        on.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        on.into_iter().map(|(_, i)| i).collect()
    };
    for poly in obstacles {
        for e in poly.edges() {
            // Counter-clockwise edges have the obstacle on their left.
            for w in chain(&e).windows(2) {
                add(w[0], w[1], true, false, None);
            }
        }
    }
    for (_, wall) in workspace.walls() {
        // Walls run counter-clockwise: the outside is on their right.
        for w in chain(&wall).windows(2) {
            add(w[0], w[1], false, true, None);
        }
    }
    for (id, &[a, b]) in link_nodes.iter().enumerate() {
        add(a, b, false, false, Some(id));
    }

    // Half-edge 2i runs u → v along piece i, 2i + 1 runs back.
    let origin = |h: usize| {
        if h.is_multiple_of(2) {
            pieces[h / 2].u
        } else {
            pieces[h / 2].v
        }
    };
    let dest = |h: usize| origin(h ^ 1);
    let mut outgoing: Vec<Vec<(f64, usize)>> = vec![Vec::new(); points.len()];
    for h in 0..2 * pieces.len() {
        let a = angle_of(points[dest(h)] - points[origin(h)]);
        outgoing[origin(h)].push((a, h));
    }
    let mut position = vec![0; 2 * pieces.len()];
    for list in &mut outgoing {
        list.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (k, &(_, h)) in list.iter().enumerate() {
            position[h] = k;
        }
    }
    // With the face on the left, the next half-edge leaves the far node
    // immediately clockwise from the way back.
    let next = |h: usize| {
        let back = h ^ 1;
        let list = &outgoing[origin(back)];
        list[(position[back] + list.len() - 1) % list.len()].1
    };
    let left_blocked = |h: usize| {
        let p = &pieces[h / 2];
        if h.is_multiple_of(2) {
            p.left_blocked
        } else {
            p.right_blocked
        }
    };

    let mut visited = vec![false; 2 * pieces.len()];
    let mut cells = Vec::new();
    for first in 0..2 * pieces.len() {
        if visited[first] {
            continue;
        }
        let mut face = Vec::new();
        let mut h = first;
        while !visited[h] && face.len() <= 2 * pieces.len() {
            visited[h] = true;
            face.push(h);
            h = next(h);
        }
        if face.iter().any(|&h| left_blocked(h)) {
            continue;
        }
        cells.push(Cell {
            vertices: face.iter().map(|&h| points[origin(h)]).collect(),
            links: face.iter().filter_map(|&h| pieces[h / 2].link).collect(),
        });
    }
    cells
}
