//! MAKLINK: free links that split the free space into convex cells.
//!
//! The algorithm is the paper's §II.A (Habib & Asama's MAKLINK), made exact
//! for degenerate scenes:
//!
//! 1. **Candidates.** Every obstacle vertex is joined to every vertex of
//!    another obstacle and to its perpendicular foot on each of the four
//!    walls. A candidate is kept only if it touches obstacles at its two ends
//!    and nowhere else (so a segment through a third vertex, along an edge, or
//!    across an edge is rejected), is longer than `EPS`, and leaves both ends
//!    into free space.
//! 2. **Selection.** Candidates are taken shortest first (ties broken by node
//!    indices) and selected when, at one of their ends, they split the
//!    vertex's free angle that exceeds 180°, i.e. make the vertex convex or at
//!    least reduce its largest angle. A candidate that crosses or overlaps an
//!    already selected link is skipped; links may share end points. The pass
//!    stops as soon as every vertex is convex.
//! 3. **Fallback.** If some vertex is still not convex (a vertex deep in a
//!    pocket of its own obstacle sees no other obstacle and no perpendicular
//!    foot), a second shortest-first pass offers it links to any node of the
//!    subdivision: vertices of its own obstacle, workspace corners, and the
//!    wall feet chosen so far. A reflex corner of a polygonal region always
//!    has a diagonal to one of the region's vertices, so this pass always
//!    completes the decomposition (up to floating-point trouble, reported by
//!    [`Decomposition::unresolved_vertices`]).
//! 4. **Redundancy.** Links are visited longest first and removed when both
//!    their ends stay convex without them.
//!
//! # Vertex convexity bookkeeping
//!
//! Convexity is tracked per *point* (a node), not per polygon vertex: vertices
//! of several obstacles that coincide share one node. Around a node the
//! directions that lead into an obstacle or out of the workspace form blocked
//! sectors: an obstacle blocks its interior angle at a vertex of its own and
//! a half-plane where the node lies inside one of its edges; a wall blocks the
//! outer half-plane, a corner three quadrants. The rest are the node's *free
//! sectors*, and the free links at the node split them into *free angles*.
//! The node is convex when every free angle is at most 180° + `ANGLE_EPS`: a
//! straight angle leaves the adjacent cells convex (a straight boundary is
//! convex), so a straight polygon vertex (free angle exactly 180°) needs no
//! link, and neither does a rectangle corner whose one link is perpendicular
//! to an edge. At most one free angle of a node can exceed 180°, so "reduces
//! the largest angle" means "lies strictly inside that angle".
//!
//! # Touching obstacles and walls
//!
//! The blocked sectors make touching exact. A vertex on a wall has the wall
//! as a bounding segment; a vertex on another obstacle's edge has that edge;
//! vertices shared by two obstacles have both obstacles' edges. Two
//! rectangles sharing an edge therefore leave a straight free angle at the
//! shared edge's ends and need no link there. Where free space is pinched to
//! a point (two obstacles touching at a corner, an obstacle touching a wall
//! at a vertex) a node has several free sectors, each handled on its own,
//! and the visibility graph refuses to pass through the pinch. For
//! candidates, "another obstacle" means that the two end nodes do not both
//! belong to one and the same single obstacle.
//!
//! # Why the cells are convex
//!
//! Every corner of a cell is a node: an obstacle vertex (convex by the
//! construction), a wall foot or a point on a wall (free space there is a
//! half-plane) or a workspace corner. A convex polygon vertex has more than
//! 180° of free space and so gets at least one link, leading out of its
//! obstacle's convex hull; this keeps the graph connected to the walls, so
//! every face is a simple polygon, and a simple polygon with no corner above
//! 180° is convex.
//!
//! # Cost
//!
//! Candidates are generated cheaply (only those that leave both ends into
//! free space and split a reflex angle at one end), sorted, and the costly
//! tests (against obstacle edges and selected links) run lazily, in sorted
//! order, only on candidates that would still be selected. Since free angles
//! only shrink, this selects exactly what filtering first would.

use std::collections::HashSet;
use std::f64::consts::PI;
use std::ops::ControlFlow;

use geometry::tolerance::{ANGLE_EPS, EPS};
use geometry::workspace::Wall;
use geometry::{Point, Polygon, Segment, SegmentIntersection, Workspace, polygons_overlap};

use crate::angles::{Sector, angle_of, blocked_sectors_near, free_sectors, normalize};
use crate::cells::{Cell, trace_cells};
use crate::error::MaklinkError;
use crate::free_space::FreeSpace;
use crate::index::{EdgeIndex, LinkIndex, NodeIndex};

/// One end of a free link.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LinkEnd {
    /// Vertex `vertex` of obstacle `obstacle` (indices into the input). When
    /// vertices of several obstacles coincide, the one of the lowest obstacle
    /// index is named.
    Vertex {
        /// Index of the obstacle in the input slice.
        obstacle: usize,
        /// Index of the vertex in the obstacle's (counter-clockwise) vertex list.
        vertex: usize,
    },
    /// A point on a wall: a perpendicular foot, or (rarely, from the fallback
    /// pass) a workspace corner, which is named by the wall that starts there
    /// counter-clockwise (bottom-left corner: `Bottom`, bottom-right: `Right`,
    /// top-right: `Top`, top-left: `Left`).
    Wall(Wall),
}

/// A free link: a segment through free space between two obstacle vertices,
/// or between an obstacle vertex and a wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeLink {
    /// The link, from `ends[0]` to `ends[1]`. `segment.a` is always an
    /// obstacle vertex.
    pub segment: Segment,
    /// What the link joins, in the order of `segment.a`, `segment.b`.
    pub ends: [LinkEnd; 2],
}

impl FreeLink {
    /// The middle of the link: a node of the visibility graph.
    pub fn midpoint(&self) -> Point {
        self.segment.midpoint()
    }

    /// The length of the link.
    pub fn length(&self) -> f64 {
        self.segment.length()
    }
}

/// What a node of the subdivision is.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum NodeKind {
    /// One or more coinciding obstacle vertices, as (obstacle, vertex), in
    /// increasing obstacle order.
    Vertices(Vec<(usize, usize)>),
    /// The workspace corner where the given wall starts (counter-clockwise).
    Corner(Wall),
    /// A perpendicular foot on the given wall, created by a link.
    Foot(Wall),
}

/// A point of the subdivision with its free sectors and the links ending there.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub point: Point,
    pub kind: NodeKind,
    /// The free sectors around the point, counter-clockwise.
    pub free: Vec<Sector>,
    /// The links ending here, as (link id, direction of the link leaving here).
    pub links: Vec<(usize, f64)>,
    /// The free angle above 180° (+ `ANGLE_EPS`), if any; `None` when convex.
    reflex: Option<Sector>,
}

impl Node {
    fn new(point: Point, kind: NodeKind, free: Vec<Sector>) -> Self {
        let mut node = Node {
            point,
            kind,
            free,
            links: Vec::new(),
            reflex: None,
        };
        node.reflex = node
            .largest_angle(None)
            .filter(|s| s.width > PI + ANGLE_EPS);
        node
    }

    fn is_vertex(&self) -> bool {
        matches!(self.kind, NodeKind::Vertices(_))
    }

    fn is_convex(&self) -> bool {
        self.reflex.is_none()
    }

    /// Whether direction `angle` leaves the node into free space (strictly
    /// inside a free sector, not along its boundary).
    fn leaves_freely(&self, angle: f64) -> bool {
        self.free
            .iter()
            .any(|s| s.contains_strictly(angle, ANGLE_EPS))
    }

    /// Whether a link leaving in direction `angle` would split the node's
    /// reflex free angle.
    fn splits_reflex(&self, angle: f64) -> bool {
        self.reflex
            .is_some_and(|s| s.contains_strictly(angle, ANGLE_EPS))
    }

    /// The largest free angle, ignoring link `skip`.
    fn largest_angle(&self, skip: Option<usize>) -> Option<Sector> {
        let mut best: Option<Sector> = None;
        let mut offsets: Vec<f64> = Vec::new();
        for sector in &self.free {
            let full = sector.width >= std::f64::consts::TAU;
            offsets.clear();
            offsets.extend(
                self.links
                    .iter()
                    .filter(|(id, _)| Some(*id) != skip)
                    .map(|&(_, a)| sector.offset(a))
                    .filter(|&o| full || (o > 0.0 && o < sector.width)),
            );
            offsets.sort_by(f64::total_cmp);
            let mut start = 0.0;
            let mut first = true;
            if full && !offsets.is_empty() {
                // A full circle has no natural start: begin at the first link.
                start = offsets[0];
                first = false;
                offsets.push(offsets[0] + sector.width);
            }
            for &o in offsets.iter().skip(usize::from(!first)) {
                consider(&mut best, sector, start, o);
                start = o;
            }
            if !full || offsets.is_empty() {
                consider(&mut best, sector, start, sector.width);
            }
        }
        return best;

        fn consider(best: &mut Option<Sector>, sector: &Sector, from: f64, to: f64) {
            let piece = Sector {
                start: normalize(sector.start + from),
                width: to - from,
            };
            if best.is_none_or(|b| piece.width > b.width) {
                *best = Some(piece);
            }
        }
    }

    /// Whether the node would be convex without link `skip`.
    fn convex_without(&self, skip: usize) -> bool {
        self.largest_angle(Some(skip))
            .is_none_or(|s| s.width <= PI + ANGLE_EPS)
    }

    fn add_link(&mut self, id: usize, angle: f64) {
        self.links.push((id, angle));
        self.reflex = self
            .largest_angle(None)
            .filter(|s| s.width > PI + ANGLE_EPS);
    }

    fn remove_link(&mut self, id: usize) {
        self.links.retain(|&(l, _)| l != id);
        self.reflex = self
            .largest_angle(None)
            .filter(|s| s.width > PI + ANGLE_EPS);
    }

    fn link_end(&self) -> LinkEnd {
        match &self.kind {
            NodeKind::Vertices(vs) => LinkEnd::Vertex {
                obstacle: vs[0].0,
                vertex: vs[0].1,
            },
            NodeKind::Corner(w) | NodeKind::Foot(w) => LinkEnd::Wall(*w),
        }
    }
}

/// The far end of a candidate link.
#[derive(Clone, Copy, Debug)]
enum Target {
    /// An existing node.
    Node(usize),
    /// A perpendicular foot on a wall, not yet a node.
    Foot(Point, Wall),
}

#[derive(Clone, Copy, Debug)]
struct Candidate {
    length: f64,
    from: usize,
    to: Target,
}

impl Candidate {
    /// The deterministic order: shortest first, then by the end nodes' indices
    /// (feet after nodes, by wall).
    fn order_key(&self) -> (f64, usize, usize, usize) {
        let (rank, index) = match self.to {
            Target::Node(id) => (0, id),
            Target::Foot(_, wall) => (1, wall_index(wall)),
        };
        (self.length, self.from, rank, index)
    }
}

/// Whether a link from `nodes[from]` to `nodes[to]` could ever be
/// selected: it leaves both ends into free space and splits a reflex angle
/// at one of them.
fn worth_trying_on(nodes: &[Node], from: usize, to: usize) -> bool {
    let (a, b) = (&nodes[from], &nodes[to]);
    let forward = angle_of(b.point - a.point);
    let backward = angle_of(a.point - b.point);
    a.leaves_freely(forward)
        && b.leaves_freely(backward)
        && (a.splits_reflex(forward) || b.splits_reflex(backward))
}

/// Points bucketed in square cells of side `cell`: the points within `cell`
/// of a point are in its cell and the eight around it. Each point has a
/// group (its obstacle), and a bucket lists its points by group, so that a
/// query can pass over one group at the cost of a binary search.
struct PointGrid {
    cell: f64,
    buckets: std::collections::HashMap<(i64, i64), Bucket>,
}

/// A grid cell's points, as (group, index), sorted.
type Bucket = Vec<(Option<usize>, usize)>;

impl PointGrid {
    /// The grid of `points`, in no group.
    fn new(points: &[Point], cell: f64) -> Self {
        Self::grouped(points, &vec![None; points.len()], cell)
    }

    /// The grid of `points`, point `k` in group `groups[k]` (if any).
    fn grouped(points: &[Point], groups: &[Option<usize>], cell: f64) -> Self {
        let mut buckets: std::collections::HashMap<(i64, i64), Bucket> =
            std::collections::HashMap::new();
        for (k, &p) in points.iter().enumerate() {
            buckets
                .entry(Self::key(p, cell))
                .or_default()
                .push((groups[k], k));
        }
        for bucket in buckets.values_mut() {
            bucket.sort_unstable();
        }
        PointGrid { cell, buckets }
    }

    /// The points in `p`'s cell and the eight around it, except those of
    /// group `skip` (in no particular order).
    fn near_outside(&self, p: Point, skip: Option<usize>, out: &mut Vec<usize>) {
        out.clear();
        let (i, j) = Self::key(p, self.cell);
        for di in -1..=1 {
            for dj in -1..=1 {
                let Some(bucket) = self.buckets.get(&(i + di, j + dj)) else {
                    continue;
                };
                let (from, to) = match skip {
                    Some(_) => (
                        bucket.partition_point(|&(g, _)| g < skip),
                        bucket.partition_point(|&(g, _)| g <= skip),
                    ),
                    None => (0, 0),
                };
                out.extend(bucket[..from].iter().chain(&bucket[to..]).map(|&(_, k)| k));
            }
        }
    }

    fn key(p: Point, cell: f64) -> (i64, i64) {
        ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64)
    }

    /// The points in `p`'s cell and the eight around it (a superset of
    /// those within `cell` of `p`), by increasing index.
    fn near(&self, p: Point) -> impl Iterator<Item = usize> + use<> {
        let (i, j) = Self::key(p, self.cell);
        let mut out: Vec<usize> = (-1..=1)
            .flat_map(|di| (-1..=1).map(move |dj| (i + di, j + dj)))
            .filter_map(|k| self.buckets.get(&k))
            .flatten()
            .map(|&(_, k)| k)
            .collect();
        out.sort_unstable();
        out.into_iter()
    }
}

/// The obstacle of the vertices `vs` of a node, when they are all of one.
fn single_obstacle(vs: &[(usize, usize)]) -> Option<usize> {
    let first = vs.first()?.0;
    vs.iter().all(|&(o, _)| o == first).then_some(first)
}

fn wall_index(wall: Wall) -> usize {
    match wall {
        Wall::Bottom => 0,
        Wall::Right => 1,
        Wall::Top => 2,
        Wall::Left => 3,
    }
}

#[derive(Clone, Copy, Debug)]
struct LinkRecord {
    nodes: [usize; 2],
    segment: Segment,
    removed: bool,
}

/// The MAKLINK decomposition of a scene: free links, the convex cells they
/// cut the free space into, and the data to build the visibility graph.
#[derive(Clone, Debug)]
pub struct Decomposition {
    free_space: FreeSpace,
    nodes: Vec<Node>,
    links: Vec<FreeLink>,
    link_nodes: Vec<[usize; 2]>,
    unresolved: Vec<(usize, usize)>,
}

impl Decomposition {
    /// Runs MAKLINK on `obstacles` in `workspace`.
    ///
    /// Obstacles must lie in the workspace and their interiors must be
    /// pairwise disjoint; they may touch each other and the walls.
    pub fn build(workspace: &Workspace, obstacles: &[Polygon]) -> Result<Self, MaklinkError> {
        Self::build_within(workspace, obstacles, None)
    }

    /// [`build`](Self::build), giving up with [`MaklinkError::TimeLimit`]
    /// once `deadline` has passed (checked after the nodes are set up,
    /// every 64 vertices of a ring's listing, between rings and every 256
    /// candidates of a selection).
    pub fn build_within(
        workspace: &Workspace,
        obstacles: &[Polygon],
        deadline: Option<std::time::Instant>,
    ) -> Result<Self, MaklinkError> {
        validate(workspace, obstacles, deadline)?;
        let mut builder = Builder::new(workspace, obstacles, deadline)?;
        builder.paper_pass();
        if builder.non_convex > 0 && !builder.out_of_time() {
            builder.fallback_pass();
        }
        if builder.timed_out {
            return Err(MaklinkError::TimeLimit);
        }
        builder.remove_redundant();
        Ok(builder.finish())
    }

    /// The workspace.
    pub fn workspace(&self) -> &Workspace {
        &self.free_space.workspace
    }

    /// The obstacles, as given.
    pub fn obstacles(&self) -> &[Polygon] {
        &self.free_space.obstacles
    }

    /// The free links, in the order they were selected (shortest first within
    /// each pass). Their indices are the visibility graph's node indices.
    pub fn free_links(&self) -> &[FreeLink] {
        &self.links
    }

    /// Obstacle vertices, as (obstacle, vertex), that are not convex at the
    /// end. Empty unless floating-point trouble defeated the fallback pass;
    /// when empty, every cell is convex.
    pub fn unresolved_vertices(&self) -> &[(usize, usize)] {
        &self.unresolved
    }

    /// The cells that obstacle edges, free links and walls cut the free space
    /// into, found by tracing the faces of that planar straight-line graph.
    /// Each cell is a convex polygon (with possibly straight vertices).
    pub fn cells(&self) -> Vec<Cell> {
        let active: Vec<bool> = self
            .nodes
            .iter()
            .map(|n| !matches!(n.kind, NodeKind::Foot(_)) || !n.links.is_empty())
            .collect();
        let points: Vec<Point> = self.nodes.iter().map(|n| n.point).collect();
        trace_cells(
            &self.free_space.workspace,
            &self.free_space.obstacles,
            &points,
            &active,
            &self.link_nodes,
        )
    }

    /// Whether the straight move along `s` stays in free space: in the
    /// workspace, never strictly inside an obstacle, and not squeezing through
    /// a point where two obstacles (or an obstacle and a wall) touch. This is
    /// the rule for the visibility graph's edges.
    pub fn segment_is_free(&self, s: &Segment) -> bool {
        self.free_space.segment_is_free(s)
    }

    /// Whether `p` is in the closed free space.
    pub fn contains_free_point(&self, p: Point) -> bool {
        self.free_space.contains(p)
    }

    pub(crate) fn free_space(&self) -> &FreeSpace {
        &self.free_space
    }
}

/// Rejects scenes the algorithm's assumptions do not cover (giving up once
/// `deadline` has passed).
fn validate(
    workspace: &Workspace,
    obstacles: &[Polygon],
    deadline: Option<std::time::Instant>,
) -> Result<(), MaklinkError> {
    let (w, h) = (workspace.width, workspace.height);
    if !(w.is_finite() && h.is_finite() && w > 4.0 * EPS && h > 4.0 * EPS) {
        return Err(MaklinkError::InvalidWorkspace {
            width: w,
            height: h,
        });
    }
    for (k, poly) in obstacles.iter().enumerate() {
        if !poly.vertices().iter().all(|&v| workspace.contains(v)) {
            return Err(MaklinkError::ObstacleOutsideWorkspace { obstacle: k });
        }
    }
    for i in 0..obstacles.len() {
        if past(deadline) {
            return Err(MaklinkError::TimeLimit);
        }
        for j in (i + 1)..obstacles.len() {
            if polygons_overlap(&obstacles[i], &obstacles[j]) {
                return Err(MaklinkError::ObstaclesOverlap {
                    first: i,
                    second: j,
                });
            }
        }
    }
    Ok(())
}

/// Whether `deadline` has passed.
fn past(deadline: Option<std::time::Instant>) -> bool {
    deadline.is_some_and(|d| std::time::Instant::now() > d)
}

/// Edges per cell of the free space's own edge grid, finer than the
/// builder's: the visibility graph walks every pair of midpoints through it,
/// and where edges crowd (a star's spikes) fewer per cell pay. On a star of
/// 10⁴ vertices the graph took 23 s at 0.5, 33 s at 2.
const FREE_SPACE_EDGES_PER_CELL: f64 = 0.5;

struct Builder<'a> {
    workspace: &'a Workspace,
    obstacles: &'a [Polygon],
    /// The obstacles' edges, for point and segment queries.
    edges: EdgeIndex,
    /// Vertex nodes first (`0..vertex_nodes`), then corners, then feet.
    nodes: Vec<Node>,
    /// The nodes' points, for finding the node at a point.
    node_index: NodeIndex,
    vertex_nodes: usize,
    links: Vec<LinkRecord>,
    /// The selected links, for crossing tests.
    link_index: LinkIndex,
    /// Number of vertex nodes that are not convex.
    non_convex: usize,
    /// Give up after this.
    deadline: Option<std::time::Instant>,
    /// Whether the deadline stopped the selection.
    timed_out: bool,
}

impl<'a> Builder<'a> {
    /// The nodes of `obstacles` in `workspace` and their free sectors; a
    /// time-limit error once `deadline` has passed.
    fn new(
        workspace: &'a Workspace,
        obstacles: &'a [Polygon],
        deadline: Option<std::time::Instant>,
    ) -> Result<Self, MaklinkError> {
        let mut nodes: Vec<Node> = Vec::new();
        // Each vertex joins the first list whose point is within EPS of it.
        // The lists' points are bucketed in cells wider than EPS, so the
        // candidates are in the vertex's cell and the eight around it.
        let mut vertex_lists: Vec<(Point, Vec<(usize, usize)>)> = Vec::new();
        let mut node_index = NodeIndex::default();
        for (k, poly) in obstacles.iter().enumerate() {
            for (i, &v) in poly.vertices().iter().enumerate() {
                match node_index.first_within(v) {
                    Some(l) => vertex_lists[l].1.push((k, i)),
                    None => {
                        node_index.push(v);
                        vertex_lists.push((v, vec![(k, i)]));
                    }
                }
            }
        }
        let edges = EdgeIndex::new(workspace, obstacles);
        // Only the edges near the point can block it.
        let free_at = |p: Point| {
            free_sectors(&blocked_sectors_near(
                p,
                workspace,
                obstacles,
                &edges.near_point(p),
            ))
        };
        for (k, (p, list)) in vertex_lists.into_iter().enumerate() {
            if k % 64 == 63 && past(deadline) {
                return Err(MaklinkError::TimeLimit);
            }
            nodes.push(Node::new(p, NodeKind::Vertices(list), free_at(p)));
        }
        let vertex_nodes = nodes.len();
        for (corner, (wall, _)) in workspace.corners().into_iter().zip(workspace.walls()) {
            if node_index.first_within(corner).is_none() {
                node_index.push(corner);
                nodes.push(Node::new(corner, NodeKind::Corner(wall), free_at(corner)));
            }
        }

        let non_convex = nodes[..vertex_nodes]
            .iter()
            .filter(|n| !n.is_convex())
            .count();
        let mut builder = Builder {
            workspace,
            obstacles,
            edges,
            nodes,
            node_index,
            vertex_nodes,
            links: Vec::new(),
            link_index: LinkIndex::default(),
            non_convex,
            deadline,
            timed_out: false,
        };
        if builder.out_of_time() {
            return Err(MaklinkError::TimeLimit);
        }
        Ok(builder)
    }

    /// Whether the deadline has passed (and so the build stops).
    fn out_of_time(&mut self) -> bool {
        if !self.timed_out && self.deadline.is_some_and(|d| std::time::Instant::now() > d) {
            self.timed_out = true;
        }
        self.timed_out
    }

    fn obstacles_at(&self, node: usize) -> &[(usize, usize)] {
        match &self.nodes[node].kind {
            NodeKind::Vertices(vs) => vs,
            _ => &[],
        }
    }

    /// The first node within `EPS` of `p`.
    fn find_node(&self, p: Point) -> Option<usize> {
        self.node_index.first_within(p)
    }

    /// Whether a link from node `from` to node `to` could ever be selected:
    /// it leaves both ends into free space and splits a reflex angle at one
    /// of them. Free angles only shrink as links are added, so a candidate
    /// failing this now fails it forever.
    #[cfg(test)]
    fn worth_trying(&self, from: usize, to: usize) -> bool {
        worth_trying_on(&self.nodes, from, to)
    }

    /// The paper's first pass, ring by ring of candidate length: the
    /// candidates of length in (r/2, r] are listed, sorted and selected, then
    /// r doubles, until every vertex is convex or no candidate is left.
    /// Candidates are judged on the nodes as they were before any selection,
    /// exactly as if all were listed at once, so the links are the same as
    /// one sorted pass over all O(V²) pairs would give; but a cluttered
    /// scene, whose links are short, stops after the first rings, in time
    /// and memory about linear in the vertices.
    ///
    /// A pair is listed from its end that is not convex (the lower one if
    /// both are not), and the grid passes over the vertices of that end's
    /// own obstacle, which it may not link to: a ring costs about the
    /// non-convex vertices times their neighbours on other obstacles, not
    /// the square of a single large polygon's vertices.
    fn paper_pass(&mut self) {
        let initial = self.nodes.clone();
        let points: Vec<Point> = initial[..self.vertex_nodes]
            .iter()
            .map(|n| n.point)
            .collect();
        // A vertex may not link to the vertices of its own obstacle; one of
        // several coinciding obstacles' vertices may link to any.
        let groups: Vec<Option<usize>> = (0..self.vertex_nodes)
            .map(|p| single_obstacle(self.obstacles_at(p)))
            .collect();
        let pending: Vec<usize> = (0..self.vertex_nodes)
            .filter(|&p| !initial[p].is_convex())
            .collect();
        let (w, h) = (self.workspace.width, self.workspace.height);
        let longest = (w * w + h * h).sqrt() + 1.0;
        // About a few vertices per cell of the first ring's radius.
        let mut hi = (w * h / points.len().max(1) as f64).sqrt() * 2.0;
        if !(hi.is_finite() && hi > 0.0) {
            hi = longest;
        }
        let mut lo = -1.0;
        let mut foot_keys: HashSet<(usize, usize)> = HashSet::new();
        let mut near = Vec::new();
        loop {
            let grid = PointGrid::grouped(&points, &groups, hi);
            let mut ring = Vec::new();
            for (k, &p) in pending.iter().enumerate() {
                // A ring of a large scene lists for tens of milliseconds.
                if k % 64 == 63 && self.out_of_time() {
                    return;
                }
                grid.near_outside(points[p], groups[p], &mut near);
                // A pair of two non-convex ends is listed from the lower.
                near.retain(|&q| q != p && (initial[q].is_convex() || q > p));
                self.candidates_from(&initial, p, &near, (lo, hi), &mut foot_keys, &mut ring);
            }
            self.select(ring);
            if self.non_convex == 0 || hi >= longest || self.out_of_time() {
                break;
            }
            (lo, hi) = (hi, (2.0 * hi).min(longest));
        }
    }

    /// The paper's candidates from the non-convex vertex node `p` with
    /// lengths in `(range.0, range.1]`: to the vertex nodes `qs` of another
    /// obstacle (each pair named by its lower node first), and to its
    /// perpendicular feet on the walls. Judged on `initial`, the nodes
    /// before any selection.
    fn candidates_from(
        &self,
        initial: &[Node],
        p: usize,
        qs: &[usize],
        (lo, hi): (f64, f64),
        foot_keys: &mut HashSet<(usize, usize)>,
        out: &mut Vec<Candidate>,
    ) {
        let in_range = |len: f64| len > lo && len <= hi;
        let p_point = initial[p].point;
        // Whether the vertex pair (a, b), a < b, is a listed candidate.
        let listed = |a: usize, b: usize| {
            b < self.vertex_nodes && {
                let (ps, qs) = (self.obstacles_at(a), self.obstacles_at(b));
                ps.iter().any(|&(x, _)| qs.iter().any(|&(y, _)| x != y))
                    && worth_trying_on(initial, a, b)
            }
        };
        for &q in qs {
            let (a, b) = (p.min(q), p.max(q));
            let length = (initial[b].point - initial[a].point).norm();
            if in_range(length) && listed(a, b) {
                out.push(Candidate {
                    length,
                    from: a,
                    to: Target::Node(b),
                });
            }
        }
        if initial[p].is_convex() {
            return;
        }
        for (wall, _) in self.workspace.walls() {
            let foot = self.workspace.perpendicular_foot(p_point, wall);
            let length = (foot - p_point).norm();
            if length <= EPS || !in_range(length) {
                continue;
            }
            // The first node there, if it was one before any selection.
            match self.find_node(foot).filter(|&q| q < initial.len()) {
                // The foot is an existing node: the candidate is a
                // node-to-node one (possibly already listed as a pair).
                Some(q) if q != p => {
                    let key = (p.min(q), p.max(q));
                    if !listed(key.0, key.1)
                        && !foot_keys.contains(&key)
                        && worth_trying_on(initial, p, q)
                    {
                        foot_keys.insert(key);
                        out.push(Candidate {
                            length,
                            from: p,
                            to: Target::Node(q),
                        });
                    }
                }
                Some(_) => {}
                None => {
                    let angle = angle_of(foot - p_point);
                    let node = &initial[p];
                    if node.leaves_freely(angle) && node.splits_reflex(angle) {
                        out.push(Candidate {
                            length,
                            from: p,
                            to: Target::Foot(foot, wall),
                        });
                    }
                }
            }
        }
    }

    /// The paper's candidates: vertex to vertex of another obstacle, and
    /// vertex to its perpendicular foot on each wall, all O(V²) at once: the
    /// reference that tests hold the ring-wise [`Self::paper_pass`] to.
    #[cfg(test)]
    fn paper_candidates(&self) -> Vec<Candidate> {
        let mut out = Vec::new();
        let mut seen: HashSet<(usize, usize)> = HashSet::new();
        for p in 0..self.vertex_nodes {
            let p_point = self.nodes[p].point;
            for q in (p + 1)..self.vertex_nodes {
                let (ps, qs) = (self.obstacles_at(p), self.obstacles_at(q));
                let other_obstacle = ps.iter().any(|&(a, _)| qs.iter().any(|&(b, _)| a != b));
                if other_obstacle && self.worth_trying(p, q) {
                    seen.insert((p, q));
                    out.push(Candidate {
                        length: (self.nodes[q].point - p_point).norm(),
                        from: p,
                        to: Target::Node(q),
                    });
                }
            }
            if self.nodes[p].is_convex() {
                continue;
            }
            for (wall, _) in self.workspace.walls() {
                let foot = self.workspace.perpendicular_foot(p_point, wall);
                let length = (foot - p_point).norm();
                if length <= EPS {
                    continue;
                }
                match self.find_node(foot) {
                    // The foot is an existing node: the candidate is a
                    // node-to-node one (possibly already listed above).
                    Some(q) if q != p => {
                        let key = (p.min(q), p.max(q));
                        if !seen.contains(&key) && self.worth_trying(p, q) {
                            seen.insert(key);
                            out.push(Candidate {
                                length,
                                from: p,
                                to: Target::Node(q),
                            });
                        }
                    }
                    Some(_) => {}
                    None => {
                        let angle = angle_of(foot - p_point);
                        let node = &self.nodes[p];
                        if node.leaves_freely(angle) && node.splits_reflex(angle) {
                            out.push(Candidate {
                                length,
                                from: p,
                                to: Target::Foot(foot, wall),
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// The node pairs of the links selected so far, each as (lower, higher).
    fn linked_pairs(&self) -> HashSet<(usize, usize)> {
        self.links
            .iter()
            .map(|l| (l.nodes[0].min(l.nodes[1]), l.nodes[0].max(l.nodes[1])))
            .collect()
    }

    /// Candidates of the fallback pass: from every vertex that is still not
    /// convex to every other node, all at once: the reference that tests
    /// hold the ring-wise [`Self::fallback_pass`] to.
    #[cfg(test)]
    fn fallback_candidates(&self) -> Vec<Candidate> {
        let mut out = Vec::new();
        let mut seen = self.linked_pairs();
        for p in 0..self.vertex_nodes {
            if self.nodes[p].is_convex() {
                continue;
            }
            for q in 0..self.nodes.len() {
                let key = (p.min(q), p.max(q));
                if q == p || seen.contains(&key) || !self.worth_trying(p, q) {
                    continue;
                }
                seen.insert(key);
                out.push(Candidate {
                    length: (self.nodes[q].point - self.nodes[p].point).norm(),
                    from: p,
                    to: Target::Node(q),
                });
            }
        }
        out
    }

    /// The fallback pass: links from every vertex that is still not convex
    /// to any other node, shortest first. Listed ring by ring of length like
    /// [`Self::paper_pass`], judged on the nodes as they were before the
    /// pass, so the links are those of one sorted pass over all pairs
    /// ([`Self::fallback_candidates`]); a pocket's links are short, so the
    /// pass stops after the first rings instead of pairing every vertex
    /// with every node.
    fn fallback_pass(&mut self) {
        let initial = self.nodes.clone();
        let points: Vec<Point> = initial.iter().map(|n| n.point).collect();
        let pending: Vec<usize> = (0..self.vertex_nodes)
            .filter(|&p| !initial[p].is_convex())
            .collect();
        let mut seen = self.linked_pairs();
        let (w, h) = (self.workspace.width, self.workspace.height);
        let longest = (w * w + h * h).sqrt() + 1.0;
        // Well below the nodes' spacing were they spread evenly: a pocket's
        // vertices are close together.
        let mut hi = (w * h / points.len().max(1) as f64).sqrt() / 8.0;
        if !(hi.is_finite() && hi > 0.0) {
            hi = longest;
        }
        let mut lo = -1.0;
        loop {
            let grid = PointGrid::new(&points, hi);
            let mut ring = Vec::new();
            for (k, &p) in pending.iter().enumerate() {
                if k % 64 == 63 && self.out_of_time() {
                    return;
                }
                for q in grid.near(points[p]) {
                    let key = (p.min(q), p.max(q));
                    if q == p || seen.contains(&key) {
                        continue;
                    }
                    let length = (points[q] - points[p]).norm();
                    if length <= lo || length > hi || !worth_trying_on(&initial, p, q) {
                        continue;
                    }
                    seen.insert(key);
                    ring.push(Candidate {
                        length,
                        from: p,
                        to: Target::Node(q),
                    });
                }
            }
            self.select(ring);
            if self.non_convex == 0 || hi >= longest || self.out_of_time() {
                break;
            }
            (lo, hi) = (hi, (2.0 * hi).min(longest));
        }
    }

    /// The selection pass over `candidates`, shortest first.
    fn select(&mut self, mut candidates: Vec<Candidate>) {
        candidates.sort_by(|x, y| {
            let (a, b) = (x.order_key(), y.order_key());
            a.0.total_cmp(&b.0)
                .then((a.1, a.2, a.3).cmp(&(b.1, b.2, b.3)))
        });
        for (k, c) in candidates.into_iter().enumerate() {
            if self.non_convex == 0 || (k % 256 == 255 && self.out_of_time()) {
                break;
            }
            let from = self.nodes[c.from].point;
            let to = match c.to {
                Target::Node(q) => self.nodes[q].point,
                Target::Foot(p, _) => p,
            };
            let forward = angle_of(to - from);
            let backward = angle_of(from - to);
            let splits = self.nodes[c.from].splits_reflex(forward)
                || matches!(c.to, Target::Node(q) if self.nodes[q].splits_reflex(backward));
            if !splits {
                continue;
            }
            let segment = Segment::new(from, to);
            // Both ends leave into free space, so a link that meets obstacle
            // boundaries only at its ends stays out of every obstacle (the
            // tests check each selected link against every interior).
            if self.crosses_selected(&segment) || !self.touches_obstacles_only_at_ends(&segment) {
                continue;
            }
            let to_node = match c.to {
                Target::Node(q) => q,
                Target::Foot(p, wall) => match self.find_node(p) {
                    Some(q) if q != c.from => {
                        if !self.nodes[q].leaves_freely(backward) {
                            continue;
                        }
                        q
                    }
                    Some(_) => continue,
                    None => {
                        let free = free_sectors(&blocked_sectors_near(
                            p,
                            self.workspace,
                            self.obstacles,
                            &self.edges.near_point(p),
                        ));
                        let node = Node::new(p, NodeKind::Foot(wall), free);
                        if !node.leaves_freely(backward) {
                            continue;
                        }
                        self.nodes.push(node);
                        self.node_index.push(p);
                        self.nodes.len() - 1
                    }
                },
            };
            self.add_link(c.from, to_node, segment);
        }
    }

    fn add_link(&mut self, from: usize, to: usize, segment: Segment) {
        let id = self.links.len();
        let before = [from, to].map(|n| self.nodes[n].is_vertex() && !self.nodes[n].is_convex());
        self.nodes[from].add_link(id, angle_of(segment.b - segment.a));
        self.nodes[to].add_link(id, angle_of(segment.a - segment.b));
        for (n, was_non_convex) in [from, to].into_iter().zip(before) {
            if was_non_convex && self.nodes[n].is_convex() {
                self.non_convex -= 1;
            }
        }
        self.link_index.insert(&segment, id);
        self.links.push(LinkRecord {
            nodes: [from, to],
            segment,
            removed: false,
        });
    }

    /// Whether `s` crosses or overlaps a selected link, or touches one other
    /// than at a shared end point.
    fn crosses_selected(&self, s: &Segment) -> bool {
        let bb = s.aabb().inflated(EPS);
        let shared_end = |x: Point, l: &Segment| {
            let near = |p: Point| (x - p).norm() <= 2.0 * EPS;
            (near(s.a) || near(s.b)) && (near(l.a) || near(l.b))
        };
        // Only the links near `s` can meet it.
        let crossing = self.link_index.visit_near(s, |id| {
            let l = &self.links[id];
            if l.removed || !bb.intersects(&l.segment.aabb()) {
                return ControlFlow::Continue(());
            }
            let meets = match s.intersect(&l.segment) {
                SegmentIntersection::None => false,
                SegmentIntersection::Touch(x) => !shared_end(x, &l.segment),
                SegmentIntersection::Proper(_) | SegmentIntersection::Overlap(_) => true,
            };
            if meets {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        crossing.is_break()
    }

    /// Whether `s` meets obstacle boundaries only at its two end points. With
    /// both ends leaving into free space this also keeps it out of every
    /// obstacle's interior: its open inside never meets a boundary, so it is
    /// wholly outside every obstacle.
    fn touches_obstacles_only_at_ends(&self, s: &Segment) -> bool {
        let at_end = |x: Point| (x - s.a).norm() <= 2.0 * EPS || (x - s.b).norm() <= 2.0 * EPS;
        // Only the edges near `s` can meet it.
        let hit =
            self.edges
                .walk_segment(s, |k, i| match s.intersect(&self.obstacles[k].edge(i)) {
                    SegmentIntersection::None => ControlFlow::Continue(()),
                    SegmentIntersection::Touch(x) if at_end(x) => ControlFlow::Continue(()),
                    _ => ControlFlow::Break(()),
                });
        hit.is_continue()
    }

    /// Step 3: visit links longest first (ties: selection order) and drop
    /// those whose removal leaves both ends convex. Free angles only grow as
    /// links go, so a link kept once stays needed: one pass is exact.
    fn remove_redundant(&mut self) {
        let mut order: Vec<usize> = (0..self.links.len()).collect();
        order.sort_by(|&a, &b| {
            let (la, lb) = (
                self.links[a].segment.length(),
                self.links[b].segment.length(),
            );
            lb.total_cmp(&la).then(a.cmp(&b))
        });
        for id in order {
            let [a, b] = self.links[id].nodes;
            if self.nodes[a].convex_without(id) && self.nodes[b].convex_without(id) {
                self.links[id].removed = true;
                self.nodes[a].remove_link(id);
                self.nodes[b].remove_link(id);
            }
        }
    }

    fn finish(mut self) -> Decomposition {
        // Renumber the surviving links in selection order.
        let mut new_id = vec![usize::MAX; self.links.len()];
        let mut links = Vec::new();
        let mut link_nodes = Vec::new();
        for (id, l) in self.links.iter().enumerate().filter(|(_, l)| !l.removed) {
            new_id[id] = links.len();
            links.push(FreeLink {
                segment: l.segment,
                ends: l.nodes.map(|n| self.nodes[n].link_end()),
            });
            link_nodes.push(l.nodes);
        }
        for node in &mut self.nodes {
            for (id, _) in &mut node.links {
                *id = new_id[*id];
            }
        }
        let unresolved = self.nodes[..self.vertex_nodes]
            .iter()
            .filter(|n| !n.is_convex())
            .flat_map(|n| match &n.kind {
                NodeKind::Vertices(vs) => vs.clone(),
                _ => Vec::new(),
            })
            .collect();
        let mut free_space = FreeSpace::new(
            *self.workspace,
            self.obstacles.to_vec(),
            EdgeIndex::with_density(self.workspace, self.obstacles, FREE_SPACE_EDGES_PER_CELL),
        );
        for node in &self.nodes[..self.vertex_nodes] {
            if node.free.len() != 1 {
                free_space.add_pinch(node.point, node.free.clone());
            }
        }
        Decomposition {
            free_space,
            nodes: self.nodes,
            links,
            link_nodes,
            unresolved,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The links a first pass selects, as sorted node pairs with their ends.
    fn first_pass_links(
        workspace: &Workspace,
        obstacles: &[Polygon],
        ring_wise: bool,
    ) -> Vec<([usize; 2], Segment)> {
        let mut b = Builder::new(workspace, obstacles, None).unwrap();
        if ring_wise {
            b.paper_pass();
        } else {
            let all = b.paper_candidates();
            b.select(all);
        }
        b.links.iter().map(|l| (l.nodes, l.segment)).collect()
    }

    /// Stars, a comb, and a star beside a box: scenes whose vertices the
    /// paper's pass may leave unresolved.
    fn fallback_scenes() -> Vec<(Workspace, Vec<Polygon>)> {
        let ws = Workspace::new(67.0, 53.0);
        let comb = {
            let mut v = vec![Point::new(10.0, 10.0), Point::new(50.0, 10.0)];
            for k in (0..10).rev() {
                let x = 10.0 + 4.0 * k as f64;
                v.push(Point::new(x + 3.0, 30.0));
                v.push(Point::new(x + 3.0, 14.0));
                v.push(Point::new(x + 1.0, 14.0));
                v.push(Point::new(x + 1.0, 30.0));
            }
            v.truncate(v.len() - 1);
            v.push(Point::new(10.0, 30.0));
            Polygon::new(v).unwrap()
        };
        vec![
            (ws, vec![fixtures::star(40, Point::new(33.5, 26.5), 12.0)]),
            (ws, vec![fixtures::star(301, Point::new(33.5, 26.5), 12.0)]),
            (ws, vec![comb]),
            (
                ws,
                vec![
                    fixtures::star(90, Point::new(20.0, 26.5), 10.0),
                    Polygon::rectangle(40.0, 20.0, 50.0, 30.0).unwrap(),
                ],
            ),
        ]
    }

    /// The links after both passes, as node pairs and segments; the
    /// fallback either ring-wise or one sorted pass over all pairs.
    fn both_passes_links(
        workspace: &Workspace,
        obstacles: &[Polygon],
        ring_wise: bool,
    ) -> (usize, Vec<([usize; 2], Segment)>) {
        let mut b = Builder::new(workspace, obstacles, None).unwrap();
        b.paper_pass();
        let unresolved = b.non_convex;
        if ring_wise {
            b.fallback_pass();
        } else {
            let all = b.fallback_candidates();
            b.select(all);
        }
        assert_eq!(b.non_convex, 0);
        let links = b.links.iter().map(|l| (l.nodes, l.segment)).collect();
        (unresolved, links)
    }

    #[test]
    fn the_ring_wise_fallback_selects_exactly_the_links_of_one_sorted_pass() {
        let mut fallbacks = 0;
        for (k, (ws, obstacles)) in fallback_scenes().iter().enumerate() {
            let (unresolved, rings) = both_passes_links(ws, obstacles, true);
            let (_, once) = both_passes_links(ws, obstacles, false);
            fallbacks += usize::from(unresolved > 0);
            assert_eq!(rings.len(), once.len(), "scene {k}");
            for (a, b) in rings.iter().zip(&once) {
                assert_eq!(a.0, b.0, "scene {k}");
                assert_eq!((a.1.a, a.1.b), (b.1.a, b.1.b), "scene {k}");
            }
        }
        // The large star and the star beside a box leave spikes for it.
        assert!(fallbacks >= 2, "{fallbacks} scenes needed the fallback");
    }

    /// The sectors from the edges near a point are those of a scan of
    /// every obstacle, at every node, at points on edges and walls, and at
    /// random points (touching obstacles included).
    #[test]
    fn blocked_sectors_from_near_edges_are_those_of_a_scan_of_every_obstacle() {
        use crate::angles::blocked_sectors_at;
        let mut scenes = fallback_scenes();
        scenes.push({
            let s = fixtures::narrow_passage();
            (s.workspace, s.obstacles)
        });
        // Touching rectangles, one against a wall.
        scenes.push((
            Workspace::new(40.0, 30.0),
            vec![
                Polygon::rectangle(0.0, 5.0, 10.0, 15.0).unwrap(),
                Polygon::rectangle(10.0, 5.0, 20.0, 10.0).unwrap(),
                Polygon::rectangle(20.0, 10.0, 30.0, 20.0).unwrap(),
            ],
        ));
        scenes.push(fixtures::jittered_grid(60, 3));
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for (k, (ws, obstacles)) in scenes.iter().enumerate() {
            let edges = EdgeIndex::new(ws, obstacles);
            let mut points: Vec<Point> = Vec::new();
            for poly in obstacles {
                for i in 0..poly.len() {
                    points.push(poly.vertex(i));
                    points.push(poly.edge(i).at(rnd()));
                }
            }
            points.extend(ws.corners());
            for _ in 0..200 {
                points.push(Point::new(rnd() * ws.width, rnd() * ws.height));
                points.push(Point::new(rnd() * ws.width, 0.0));
            }
            for p in points {
                assert_eq!(
                    blocked_sectors_near(p, ws, obstacles, &edges.near_point(p)),
                    blocked_sectors_at(p, ws, obstacles),
                    "scene {k}, point {p:?}"
                );
            }
        }
    }

    #[test]
    fn the_ring_wise_first_pass_selects_exactly_the_links_of_one_sorted_pass() {
        let mut scenes = vec![
            {
                let s = fixtures::narrow_passage();
                (s.workspace, s.obstacles)
            },
            {
                let s = fixtures::large_obstacle();
                (s.workspace, s.obstacles)
            },
        ];
        for (n, seed) in [(5, 1), (25, 2), (60, 3), (120, 4)] {
            scenes.push(fixtures::jittered_grid(n, seed));
        }
        for (k, (ws, obstacles)) in scenes.iter().enumerate() {
            let rings = first_pass_links(ws, obstacles, true);
            let once = first_pass_links(ws, obstacles, false);
            assert!(!rings.is_empty(), "scene {k}");
            assert_eq!(rings.len(), once.len(), "scene {k}");
            for (a, b) in rings.iter().zip(&once) {
                assert_eq!(a.0, b.0, "scene {k}");
                assert_eq!(a.1.a, b.1.a, "scene {k}");
                assert_eq!(a.1.b, b.1.b, "scene {k}");
            }
        }
    }
}
