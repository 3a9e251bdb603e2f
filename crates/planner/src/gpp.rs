//! The global path planner (paper §II.A, Fig. 1): end-effector paths in the
//! workspace, the shortest of each homotopy class, shortest first.
//!
//! MAKLINK free links split the free space into convex cells, and their
//! midpoints form the visibility graph (`maklink` crate). A query adds the
//! start and the goal. The paths of the graph are then grouped by homotopy
//! class with exact reduced crossing words (`homotopy` crate), keeping the
//! shortest path of each class whose length is within a cutoff (the paper's
//! 2.5 × arm length).
//!
//! Two searches are offered:
//!
//! * [`Search::DepthFirst`] is the paper's: a depth-first traversal over the
//!   *simple* paths from start to goal, pruned when the length so far plus
//!   the straight line to the goal exceeds the cutoff. Its cost grows with
//!   the number of simple paths, which explodes on cluttered scenes, so it
//!   has an expansion budget and reports when it ran out.
//! * [`Search::BestFirst`] (the default) searches the graph's universal cover:
//!   its states are (node, reduced word of the path so far), expanded in
//!   order of length plus straight line to the goal (A*). The first time the
//!   goal is reached with a word, the path is the shortest walk of that class,
//!   so classes come out exactly, shortest first, each found once. The number
//!   of states is the number of (node, class) pairs within the cutoff, which
//!   stays small where simple paths do not. Every class the depth-first
//!   search finds is found with at most the same length (a simple path is a
//!   walk); tests check it.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap, hash_map::Entry};

use geometry::Point;
use homotopy::{HomotopyContext, HomotopySignature, PathWord};
use maklink::{Decomposition, QueryGraph, VisibilityGraph};

use crate::scene::Scene;

/// How to enumerate the graph's paths.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Search {
    /// The paper's depth-first traversal over simple paths.
    DepthFirst,
    /// Exact shortest walk per homotopy class, in the graph's universal cover.
    #[default]
    BestFirst,
}

/// Parameters of the global planner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GppConfig {
    /// Paths longer than this many arm lengths are not considered (paper: 2.5).
    pub cutoff_factor: f64,
    /// How paths are enumerated.
    pub search: Search,
    /// Give up after expanding this many search nodes (a safety net; the
    /// outcome says when it was hit).
    pub max_expansions: u64,
}

impl Default for GppConfig {
    fn default() -> Self {
        GppConfig {
            cutoff_factor: 2.5,
            search: Search::BestFirst,
            max_expansions: 2_000_000,
        }
    }
}

/// The shortest path found in one homotopy class.
#[derive(Clone, Debug, PartialEq)]
pub struct PathClass {
    /// The end-effector path: the start, graph nodes, the goal.
    pub path: Vec<Point>,
    /// Its Euclidean length.
    pub length: f64,
    /// Its homotopy class.
    pub signature: HomotopySignature,
}

/// What a search found.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassSearch {
    /// One path per homotopy class, shortest first.
    pub classes: Vec<PathClass>,
    /// Search nodes expanded (partial paths extended).
    pub expansions: u64,
    /// Complete start-to-goal paths examined.
    pub paths_explored: u64,
    /// Whether the expansion budget ran out (the result may be incomplete).
    pub truncated: bool,
    /// The length cutoff used.
    pub cutoff: f64,
}

/// Why the global planner could not run. The cause is kept as a value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GppError {
    /// The decomposition failed (malformed obstacles).
    #[error("MAKLINK decomposition failed")]
    Decomposition(#[source] maklink::MaklinkError),
    /// The homotopy cuts could not be built.
    #[error("homotopy cuts failed")]
    Homotopy(#[source] homotopy::HomotopyError),
    /// A query point cannot be joined to the visibility graph.
    #[error("invalid query")]
    Query(#[source] maklink::QueryPointError),
}

/// The global planner of one scene: its decomposition, visibility graph and
/// homotopy cuts, built once and queried many times.
#[derive(Clone, Debug)]
pub struct GlobalPlanner {
    decomposition: Decomposition,
    graph: VisibilityGraph,
    homotopy: HomotopyContext,
    arm_length: f64,
}

impl GlobalPlanner {
    /// Builds the decomposition, the graph and the cuts for `scene`.
    pub fn new(scene: &Scene) -> Result<Self, GppError> {
        let obstacles = scene.obstacles().polygons();
        let decomposition =
            Decomposition::build(&scene.workspace(), obstacles).map_err(GppError::Decomposition)?;
        let graph = VisibilityGraph::new(&decomposition);
        let homotopy =
            HomotopyContext::new(&scene.workspace(), obstacles).map_err(GppError::Homotopy)?;
        Ok(GlobalPlanner {
            decomposition,
            graph,
            homotopy,
            arm_length: scene.robot().reach(),
        })
    }

    /// The MAKLINK decomposition.
    pub fn decomposition(&self) -> &Decomposition {
        &self.decomposition
    }

    /// The midpoint visibility graph.
    pub fn graph(&self) -> &VisibilityGraph {
        &self.graph
    }

    /// The homotopy cuts.
    pub fn homotopy(&self) -> &HomotopyContext {
        &self.homotopy
    }

    /// The graph extended by a query.
    pub fn query_graph(&self, start: Point, goal: Point) -> Result<QueryGraph, GppError> {
        self.graph.with_query(start, goal).map_err(GppError::Query)
    }

    /// The shortest path of each homotopy class from `start` to `goal`.
    pub fn classes(
        &self,
        start: Point,
        goal: Point,
        config: &GppConfig,
    ) -> Result<ClassSearch, GppError> {
        self.classes_for_arm(start, goal, self.arm_length, config)
    }

    /// Like [`classes`](Self::classes), with the cutoff taken from an arm of
    /// total length `arm_length` instead of the scene's robot.
    pub fn classes_for_arm(
        &self,
        start: Point,
        goal: Point,
        arm_length: f64,
        config: &GppConfig,
    ) -> Result<ClassSearch, GppError> {
        let graph = self.query_graph(start, goal)?;
        let cutoff = config.cutoff_factor * arm_length;
        Ok(match config.search {
            Search::DepthFirst => {
                depth_first(&graph, &self.homotopy, cutoff, config.max_expansions)
            }
            Search::BestFirst => best_first(&graph, &self.homotopy, cutoff, config.max_expansions),
        })
    }
}

/// Sorts classes by length (ties by the path's node coordinates, so the
/// order is total and deterministic).
fn sort_classes(classes: &mut [PathClass]) {
    classes.sort_by(|a, b| {
        a.length.total_cmp(&b.length).then_with(|| {
            let key = |c: &PathClass| c.path.iter().flat_map(|p| [p.x, p.y]).collect::<Vec<_>>();
            key(a)
                .iter()
                .zip(key(b).iter())
                .map(|(x, y)| x.total_cmp(y))
                .find(|o| *o != Ordering::Equal)
                .unwrap_or(Ordering::Equal)
        })
    });
}

fn depth_first(
    graph: &QueryGraph,
    homotopy: &HomotopyContext,
    cutoff: f64,
    budget: u64,
) -> ClassSearch {
    struct Dfs<'a> {
        graph: &'a QueryGraph,
        homotopy: &'a HomotopyContext,
        nodes: &'a [Point],
        goal: usize,
        cutoff: f64,
        budget: u64,
        expansions: u64,
        paths: u64,
        truncated: bool,
        visited: Vec<bool>,
        stack: Vec<usize>,
        word: PathWord,
        best: HashMap<HomotopySignature, (f64, Vec<usize>)>,
    }
    impl Dfs<'_> {
        fn visit(&mut self, node: usize, length: f64) {
            if node == self.goal {
                self.paths += 1;
                let sig = self.word.signature();
                match self.best.get_mut(sig) {
                    Some(entry) if entry.0 <= length => {}
                    Some(entry) => *entry = (length, self.stack.clone()),
                    None => {
                        self.best.insert(sig.clone(), (length, self.stack.clone()));
                    }
                }
                return;
            }
            if self.expansions >= self.budget {
                self.truncated = true;
                return;
            }
            self.expansions += 1;
            let goal_point = self.nodes[self.goal];
            for nb in self.graph.neighbors(node) {
                let next = nb.node;
                if self.visited[next] {
                    continue;
                }
                let len = length + nb.length;
                if len + (self.nodes[next] - goal_point).norm() > self.cutoff {
                    continue;
                }
                self.visited[next] = true;
                self.stack.push(next);
                self.homotopy
                    .push_segment(&mut self.word, self.nodes[node], self.nodes[next]);
                self.visit(next, len);
                self.word.pop_segment();
                self.stack.pop();
                self.visited[next] = false;
            }
        }
    }
    let n = graph.node_count();
    let mut dfs = Dfs {
        graph,
        homotopy,
        nodes: graph.nodes(),
        goal: graph.goal(),
        cutoff,
        budget,
        expansions: 0,
        paths: 0,
        truncated: false,
        visited: vec![false; n],
        stack: vec![graph.start()],
        word: PathWord::new(),
        best: HashMap::new(),
    };
    dfs.visited[graph.start()] = true;
    let start_point = graph.nodes()[graph.start()];
    if (start_point - graph.nodes()[graph.goal()]).norm() <= cutoff {
        dfs.visit(graph.start(), 0.0);
    }
    let nodes = graph.nodes();
    let mut classes: Vec<PathClass> = dfs
        .best
        .into_iter()
        .map(|(signature, (length, stack))| PathClass {
            path: stack.iter().map(|&i| nodes[i]).collect(),
            length,
            signature,
        })
        .collect();
    sort_classes(&mut classes);
    ClassSearch {
        classes,
        expansions: dfs.expansions,
        paths_explored: dfs.paths,
        truncated: dfs.truncated,
        cutoff,
    }
}

/// A search state: reaching `node` with the word of the path so far.
struct State {
    node: usize,
    parent: Option<usize>,
    length: f64,
    word: HomotopySignature,
}

/// Max-heap entry ordered by smallest `priority` first, ties by state index.
struct Queued {
    priority: f64,
    state: usize,
}

impl PartialEq for Queued {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Queued {}
impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .priority
            .total_cmp(&self.priority)
            .then_with(|| other.state.cmp(&self.state))
    }
}

fn best_first(
    graph: &QueryGraph,
    homotopy: &HomotopyContext,
    cutoff: f64,
    budget: u64,
) -> ClassSearch {
    let nodes = graph.nodes();
    let (start, goal) = (graph.start(), graph.goal());
    let goal_point = nodes[goal];
    let h = |i: usize| (nodes[i] - goal_point).norm();
    let mut states = vec![State {
        node: start,
        parent: None,
        length: 0.0,
        word: HomotopySignature::trivial(),
    }];
    // The best length with which each (node, word) has been queued.
    let mut best: HashMap<(usize, HomotopySignature), f64> = HashMap::new();
    best.insert((start, HomotopySignature::trivial()), 0.0);
    let mut heap = BinaryHeap::new();
    if h(start) <= cutoff {
        heap.push(Queued {
            priority: h(start),
            state: 0,
        });
    }
    let mut classes = Vec::new();
    let (mut expansions, mut paths, mut truncated) = (0u64, 0u64, false);
    while let Some(Queued { state, .. }) = heap.pop() {
        let (node, length) = (states[state].node, states[state].length);
        // Skip stale entries: a shorter way to this state was queued later.
        if best
            .get(&(node, states[state].word.clone()))
            .is_some_and(|&b| b < length)
        {
            continue;
        }
        if node == goal {
            paths += 1;
            let mut path = Vec::new();
            let mut s = Some(state);
            while let Some(k) = s {
                path.push(nodes[states[k].node]);
                s = states[k].parent;
            }
            path.reverse();
            classes.push(PathClass {
                path,
                length,
                signature: states[state].word.clone(),
            });
            // A walk may pass the goal and come back around an obstacle: that
            // is another class, so the goal state is expanded too.
        }
        if expansions >= budget {
            truncated = true;
            break;
        }
        expansions += 1;
        for nb in graph.neighbors(node) {
            let len = length + nb.length;
            if len + h(nb.node) > cutoff {
                continue;
            }
            // Never step straight back along the same edge: that only
            // cancels the last step and gives a longer walk of a known class.
            if states[state]
                .parent
                .is_some_and(|p| states[p].node == nb.node)
            {
                continue;
            }
            let mut word = states[state].word.clone();
            homotopy.extend(&mut word, nodes[node], nodes[nb.node]);
            match best.entry((nb.node, word.clone())) {
                Entry::Occupied(mut e) => {
                    if *e.get() <= len {
                        continue;
                    }
                    e.insert(len);
                }
                Entry::Vacant(e) => {
                    e.insert(len);
                }
            }
            states.push(State {
                node: nb.node,
                parent: Some(state),
                length: len,
                word,
            });
            heap.push(Queued {
                priority: len + h(nb.node),
                state: states.len() - 1,
            });
        }
    }
    // Popped in order of length + 0 at the goal, i.e. by length already;
    // sorting again makes ties deterministic.
    sort_classes(&mut classes);
    ClassSearch {
        classes,
        expansions,
        paths_explored: paths,
        truncated,
        cutoff,
    }
}
