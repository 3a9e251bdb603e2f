//! The visibility graph on the free links' midpoints (the paper's Fig. 1b),
//! and its extension by a start and a goal point.

use rayon::prelude::*;

use geometry::{Point, Segment};

use crate::decomposition::Decomposition;
use crate::error::{QueryEndpoint, QueryPointError};
use crate::free_space::FreeSpace;

/// The most edges a visibility graph may hold: its memory cap. An edge
/// takes some 56 bytes in the graph, as many again in a query graph, and
/// about 340 bytes in `hgpp graph --json`'s output as it is built, so the
/// cap keeps a command under about 1 GB. A scene of one 10⁴-vertex star
/// has 10⁴ links whose midpoints see 1.5·10⁷ others (5 GB printed); the
/// bundled scenes' graphs have hundreds of edges.
pub const MAX_GRAPH_EDGES: usize = 2_000_000;

/// A neighbour in an adjacency list.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neighbor {
    /// The neighbouring node's index.
    pub node: usize,
    /// The Euclidean length of the edge.
    pub length: f64,
}

/// An undirected edge, `a < b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraphEdge {
    /// The smaller end index.
    pub a: usize,
    /// The larger end index.
    pub b: usize,
    /// The Euclidean length of the edge.
    pub length: f64,
}

/// Nodes, adjacency lists and edge list, shared by both graph kinds.
#[derive(Clone, Debug, Default)]
struct Adjacency {
    nodes: Vec<Point>,
    lists: Vec<Vec<Neighbor>>,
    edges: Vec<GraphEdge>,
}

impl Adjacency {
    fn add_node(&mut self, p: Point) -> usize {
        self.nodes.push(p);
        self.lists.push(Vec::new());
        self.nodes.len() - 1
    }

    /// Adds the edge `a`–`b` (`a < b`); callers add edges in increasing
    /// `(a, b)` order per node so that the lists stay sorted.
    fn add_edge(&mut self, a: usize, b: usize) {
        let length = (self.nodes[b] - self.nodes[a]).norm();
        self.lists[a].push(Neighbor { node: b, length });
        self.lists[b].push(Neighbor { node: a, length });
        self.edges.push(GraphEdge { a, b, length });
    }

    fn neighbors(&self, node: usize) -> &[Neighbor] {
        self.lists.get(node).map_or(&[], Vec::as_slice)
    }
}

/// The paper's visibility graph: one node per free link, at its midpoint
/// (node `i` belongs to link `i` of
/// [`Decomposition::free_links`](crate::Decomposition::free_links)), and an
/// edge between two midpoints whenever the segment joining them is free (see
/// [`Decomposition::segment_is_free`](crate::Decomposition::segment_is_free)),
/// weighted by its length.
///
/// Adjacency lists are sorted by neighbour index and the edge list by
/// `(a, b)`, so the graph is fully deterministic.
#[derive(Clone, Debug)]
pub struct VisibilityGraph {
    free_space: FreeSpace,
    graph: Adjacency,
}

impl VisibilityGraph {
    /// Builds the graph of `decomposition`'s links.
    pub fn new(decomposition: &Decomposition) -> Self {
        Self::new_within(decomposition, None).expect("no deadline, no time limit")
    }

    /// [`new`](Self::new), giving up with [`MaklinkError::TimeLimit`] once
    /// `deadline` has passed (checked before each node's row and every 64
    /// pairs within it), and with [`MaklinkError::GraphTooLarge`] once the
    /// graph holds more than [`MAX_GRAPH_EDGES`] edges (which happens, or
    /// not, whatever the threads).
    ///
    /// [`MaklinkError::TimeLimit`]: crate::MaklinkError::TimeLimit
    /// [`MaklinkError::GraphTooLarge`]: crate::MaklinkError::GraphTooLarge
    pub fn new_within(
        decomposition: &Decomposition,
        deadline: Option<std::time::Instant>,
    ) -> Result<Self, crate::error::MaklinkError> {
        Self::new_capped(decomposition, deadline, MAX_GRAPH_EDGES)
    }

    /// [`new_within`](Self::new_within) with at most `cap` edges.
    fn new_capped(
        decomposition: &Decomposition,
        deadline: Option<std::time::Instant>,
        cap: usize,
    ) -> Result<Self, crate::error::MaklinkError> {
        let late = std::sync::atomic::AtomicBool::new(false);
        // Edges in the rows finished so far; past the cap, every row stops.
        let joined = std::sync::atomic::AtomicUsize::new(0);
        let free_space = decomposition.free_space().clone();
        let mut graph = Adjacency::default();
        for link in decomposition.free_links() {
            graph.add_node(link.midpoint());
        }
        // Every pair is tested (the paper's graph joins all midpoints that
        // see each other), each node's row on its own rayon task; the rows
        // are joined in order, so the graph is the same on any thread count.
        let n = graph.nodes.len();
        let nodes = &graph.nodes;
        let rows: Vec<Vec<usize>> = (0..n)
            .into_par_iter()
            .map(|a| {
                use std::sync::atomic::Ordering::Relaxed;
                if late.load(Relaxed) || deadline.is_some_and(|d| std::time::Instant::now() > d) {
                    late.store(true, Relaxed);
                    return Vec::new();
                }
                if joined.load(Relaxed) > cap {
                    return Vec::new();
                }
                let mut row = Vec::new();
                for b in (a + 1)..n {
                    // A row of a large scene walks thousands of segments:
                    // the deadline is looked at within it too.
                    if b % 64 == 0
                        && (late.load(Relaxed)
                            || deadline.is_some_and(|d| std::time::Instant::now() > d))
                    {
                        late.store(true, Relaxed);
                        return Vec::new();
                    }
                    if free_space.segment_is_free(&Segment::new(nodes[a], nodes[b])) {
                        row.push(b);
                    }
                }
                joined.fetch_add(row.len(), Relaxed);
                row
            })
            .collect();
        if late.into_inner() {
            return Err(crate::error::MaklinkError::TimeLimit);
        }
        // Every row adds its edges once it is done, so the sum is the
        // graph's edge count; a row skipped because of the cap means the
        // sum had passed it.
        if joined.into_inner() > cap {
            return Err(crate::error::MaklinkError::GraphTooLarge { cap });
        }
        for (a, row) in rows.into_iter().enumerate() {
            for b in row {
                graph.add_edge(a, b);
            }
        }
        Ok(VisibilityGraph { free_space, graph })
    }

    /// The midpoints, indexed like the free links.
    pub fn nodes(&self) -> &[Point] {
        &self.graph.nodes
    }

    /// The number of nodes.
    pub fn node_count(&self) -> usize {
        self.graph.nodes.len()
    }

    /// The neighbours of `node`, by increasing index; empty for an index out
    /// of range.
    pub fn neighbors(&self, node: usize) -> &[Neighbor] {
        self.graph.neighbors(node)
    }

    /// All edges, sorted by `(a, b)`.
    pub fn edges(&self) -> &[GraphEdge] {
        &self.graph.edges
    }

    /// Whether the straight move from `a` to `b` is free (the graph's edge
    /// rule).
    pub fn sees(&self, a: Point, b: Point) -> bool {
        self.free_space.segment_is_free(&Segment::new(a, b))
    }

    /// The graph with `start` and `goal` added as nodes
    /// [`node_count()`](Self::node_count) and `node_count() + 1`. Each is
    /// joined to every midpoint it sees, and the two are joined if they see
    /// each other.
    ///
    /// Fails when either point is not in the closed free space (outside the
    /// workspace, strictly inside an obstacle, or not finite).
    pub fn with_query(&self, start: Point, goal: Point) -> Result<QueryGraph, QueryPointError> {
        for (endpoint, point) in [(QueryEndpoint::Start, start), (QueryEndpoint::Goal, goal)] {
            if !self.free_space.contains(point) {
                return Err(QueryPointError::NotInFreeSpace { endpoint, point });
            }
        }
        let mut graph = self.graph.clone();
        let n = graph.nodes.len();
        let s = graph.add_node(start);
        let g = graph.add_node(goal);
        for (end, point) in [(s, start), (g, goal)] {
            for i in 0..n {
                if self.sees(graph.nodes[i], point) {
                    graph.add_edge(i, end);
                }
            }
        }
        if self.sees(start, goal) {
            graph.add_edge(s, g);
        }
        graph.edges.sort_by_key(|e| (e.a, e.b));
        Ok(QueryGraph {
            graph,
            start: s,
            goal: g,
        })
    }
}

/// A [`VisibilityGraph`] extended by a start and a goal node.
#[derive(Clone, Debug)]
pub struct QueryGraph {
    graph: Adjacency,
    start: usize,
    goal: usize,
}

impl QueryGraph {
    /// The nodes: the midpoints, then the start, then the goal.
    pub fn nodes(&self) -> &[Point] {
        &self.graph.nodes
    }

    /// The number of nodes (midpoints + 2).
    pub fn node_count(&self) -> usize {
        self.graph.nodes.len()
    }

    /// The start node's index (the number of midpoints).
    pub fn start(&self) -> usize {
        self.start
    }

    /// The goal node's index (the number of midpoints + 1).
    pub fn goal(&self) -> usize {
        self.goal
    }

    /// The neighbours of `node`, by increasing index; empty for an index out
    /// of range.
    pub fn neighbors(&self, node: usize) -> &[Neighbor] {
        self.graph.neighbors(node)
    }

    /// All edges, sorted by `(a, b)`.
    pub fn edges(&self) -> &[GraphEdge] {
        &self.graph.edges
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 20's memory caps: a graph of more edges than its cap is an
    /// error, whatever the threads; one of at most its cap is the graph.
    /// (The cap itself, `MAX_GRAPH_EDGES`, is hit by a 10⁴-vertex star in
    /// about 3 s of a release build: too slow for a test.)
    #[test]
    fn a_graph_over_its_edge_cap_is_refused_and_one_within_it_is_built() {
        let s = fixtures::narrow_passage();
        let d = Decomposition::build(&s.workspace, &s.obstacles).unwrap();
        let full = VisibilityGraph::new(&d);
        let edges = full.edges().len();
        assert!(edges > 10, "{edges}");
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                assert_eq!(
                    VisibilityGraph::new_capped(&d, None, edges - 1).unwrap_err(),
                    crate::error::MaklinkError::GraphTooLarge { cap: edges - 1 }
                );
                let capped = VisibilityGraph::new_capped(&d, None, edges).unwrap();
                assert_eq!(capped.edges(), full.edges());
            });
        }
    }
}
