//! Spatial indexes that keep the decomposition near-linear in the number of
//! vertices, even when they all belong to one polygon: the obstacle edges
//! near a point or along a segment, and the node at a point.
//!
//! Each index answers exactly what a scan of every edge or node would (a
//! superset of candidates, then the same exact test), so the decomposition
//! does not depend on them; they only bound its cost.

use std::collections::HashMap;
use std::ops::ControlFlow;

use geometry::tolerance::EPS;
use geometry::{Aabb, AabbGrid, Point, Polygon, Segment, Workspace};

/// The workspace as a box.
pub(crate) fn workspace_box(ws: &Workspace) -> Aabb {
    Aabb {
        min: Point::new(0.0, 0.0),
        max: Point::new(ws.width, ws.height),
    }
}

/// Every obstacle edge, as (obstacle, edge), on a grid of their boxes
/// grown by `EPS`.
#[derive(Clone, Debug)]
pub(crate) struct EdgeIndex {
    edges: Vec<(u32, u32)>,
    boxes: Vec<Aabb>,
    grid: AabbGrid,
}

impl EdgeIndex {
    pub fn new(workspace: &Workspace, obstacles: &[Polygon]) -> Self {
        Self::with_density(workspace, obstacles, 2.0)
    }

    /// [`new`](Self::new) with about `per_cell` edges per grid cell.
    pub fn with_density(workspace: &Workspace, obstacles: &[Polygon], per_cell: f64) -> Self {
        let mut edges = Vec::new();
        let mut boxes = Vec::new();
        for (k, poly) in obstacles.iter().enumerate() {
            for (i, e) in poly.edges().enumerate() {
                edges.push((k as u32, i as u32));
                boxes.push(e.aabb().inflated(EPS));
            }
        }
        let grid = AabbGrid::new(workspace_box(workspace), &boxes, per_cell);
        EdgeIndex { edges, boxes, grid }
    }

    /// The edges whose boxes (grown by `EPS`) hold `p`, as (obstacle,
    /// edge), sorted: every edge within `EPS` of `p` is among them.
    pub fn near_point(&self, p: Point) -> Vec<(usize, usize)> {
        let mut near: Vec<(usize, usize)> = Vec::new();
        let _ = self.grid.visit_box(&Aabb { min: p, max: p }, |k| {
            if self.boxes[k].contains(p) {
                let (o, e) = self.edges[k];
                near.push((o as usize, e as usize));
            }
            ControlFlow::<()>::Continue(())
        });
        near.sort_unstable();
        near.dedup();
        near
    }

    /// Calls `visit(obstacle, edge)` with every edge whose box (grown by
    /// `EPS`) meets `b` (an edge may be visited more than once); stops when
    /// `visit` breaks.
    pub fn visit_box<B>(
        &self,
        b: &Aabb,
        mut visit: impl FnMut(usize, usize) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        self.grid.visit_box(b, |k| {
            if !self.boxes[k].intersects(b) {
                return ControlFlow::Continue(());
            }
            let (o, e) = self.edges[k];
            visit(o as usize, e as usize)
        })
    }

    /// Calls `visit(obstacle, edge)` with every edge that may come within
    /// `EPS` of `s` (an edge may be visited more than once), nearest cells
    /// to `s.a` first; stops when `visit` breaks.
    pub fn walk_segment<B>(
        &self,
        s: &Segment,
        mut visit: impl FnMut(usize, usize) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        let bb = s.aabb().inflated(EPS);
        self.grid.walk_segment(s, |k| {
            if !self.boxes[k].intersects(&bb) {
                return ControlFlow::Continue(());
            }
            let (o, e) = self.edges[k];
            visit(o as usize, e as usize)
        })
    }
}

/// Points bucketed in cells a little wider than `EPS`: the first point
/// (lowest index) within `EPS` of a point, in constant time.
#[derive(Clone, Debug, Default)]
pub(crate) struct NodeIndex {
    points: Vec<Point>,
    buckets: HashMap<(i64, i64), Vec<usize>>,
}

/// The cell side: wide enough that the points within `EPS` of a point are
/// in its cell and the eight around it.
const NODE_CELL: f64 = 64.0 * EPS;

impl NodeIndex {
    fn key(p: Point) -> (i64, i64) {
        (
            (p.x / NODE_CELL).floor() as i64,
            (p.y / NODE_CELL).floor() as i64,
        )
    }

    /// Adds `p` as the next index.
    pub fn push(&mut self, p: Point) {
        self.buckets
            .entry(Self::key(p))
            .or_default()
            .push(self.points.len());
        self.points.push(p);
    }

    /// The lowest index whose point is within `EPS` of `p`.
    pub fn first_within(&self, p: Point) -> Option<usize> {
        let (x, y) = Self::key(p);
        (-1..=1)
            .flat_map(|dx| (-1..=1).map(move |dy| (x.saturating_add(dx), y.saturating_add(dy))))
            .filter_map(|c| self.buckets.get(&c))
            .flatten()
            .copied()
            .filter(|&k| (self.points[k] - p).norm() <= EPS)
            .min()
    }
}

/// A link's box (grown by `EPS`) with the link's id.
type LinkBox = rstar::primitives::GeomWithData<rstar::primitives::Rectangle<[f64; 2]>, usize>;

/// The selected links by their boxes, in an R*-tree: links are short in a
/// dense part of the scene and long in an open one, which no single grid
/// cell suits.
#[derive(Clone, Debug, Default)]
pub(crate) struct LinkIndex {
    tree: rstar::RTree<LinkBox>,
}

/// `s`'s box grown by `EPS`, as the tree's rectangle corners.
fn grown_corners(s: &Segment) -> ([f64; 2], [f64; 2]) {
    let b = s.aabb().inflated(EPS);
    ([b.min.x, b.min.y], [b.max.x, b.max.y])
}

impl LinkIndex {
    /// Adds link `id`, along `s`.
    pub fn insert(&mut self, s: &Segment, id: usize) {
        let (min, max) = grown_corners(s);
        self.tree.insert(LinkBox::new(
            rstar::primitives::Rectangle::from_corners(min, max),
            id,
        ));
    }

    /// Calls `visit` with every link whose box meets `s`'s (both grown by
    /// `EPS`): every link within `EPS` of `s` is among them. Stops when
    /// `visit` breaks.
    pub fn visit_near<B>(
        &self,
        s: &Segment,
        mut visit: impl FnMut(usize) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        let (min, max) = grown_corners(s);
        self.tree
            .locate_in_envelope_intersecting_int(rstar::AABB::from_corners(min, max), |link| {
                visit(link.data)
            })
    }
}
