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
use std::time::Instant;

use geometry::Point;
use homotopy::{HomotopyContext, HomotopySignature, PathWord};
use maklink::{Decomposition, QueryGraph, VisibilityGraph};

use scene::Scene;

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
    /// The memory cap of the search: at most this many search states (the
    /// best-first search's (node, word) states; the depth-first search's
    /// classes). With its word, its best-length entry and its heap entry a
    /// state takes about 500 bytes on a cluttered scene: the default of
    /// 200,000 kept `hgpp graph` on a 16-obstacle grid (27,000 classes
    /// within the cutoff) at 112 MB peak resident memory. The outcome says
    /// when it was hit.
    pub max_states: usize,
}

impl Default for GppConfig {
    fn default() -> Self {
        GppConfig {
            cutoff_factor: 2.5,
            search: Search::BestFirst,
            max_expansions: 2_000_000,
            max_states: 200_000,
        }
    }
}

/// Why a class search stopped before it had every class within the cutoff.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SearchStop {
    /// [`GppConfig::max_expansions`] ran out.
    Expansions,
    /// [`GppConfig::max_states`] was reached.
    Memory,
    /// The caller's deadline passed.
    Deadline,
    /// The caller's number of classes was found.
    Enough,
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
    /// Whether the search stopped early, by a budget, the memory cap, the
    /// deadline or the number of classes asked for (the result may then be
    /// incomplete).
    pub truncated: bool,
    /// What stopped it early, if anything.
    pub stopped_by: Option<SearchStop>,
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
    /// The time limit ran out while the global planner was being built.
    #[error("the time limit ran out while building the global planner (decomposition and graph)")]
    TimeLimit,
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
        Self::new_within(scene, None)
    }

    /// [`new`](Self::new), giving up with [`GppError::TimeLimit`] once
    /// `deadline` has passed.
    pub fn new_within(scene: &Scene, deadline: Option<Instant>) -> Result<Self, GppError> {
        let obstacles = scene.obstacles().polygons();
        let late = |e: maklink::MaklinkError| match e {
            maklink::MaklinkError::TimeLimit => GppError::TimeLimit,
            e => GppError::Decomposition(e),
        };
        let decomposition =
            Decomposition::build_within(&scene.workspace(), obstacles, deadline).map_err(late)?;
        let graph = VisibilityGraph::new_within(&decomposition, deadline).map_err(late)?;
        let homotopy =
            HomotopyContext::new(&scene.workspace(), obstacles).map_err(GppError::Homotopy)?;
        if deadline.is_some_and(|d| Instant::now() > d) {
            return Err(GppError::TimeLimit);
        }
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
        self.first_classes(start, goal, arm_length, config, None, None)
    }

    /// At most `max_classes` classes (`None`: all within the cutoff), found
    /// before `deadline`: the best-first search stops as soon as it has them
    /// (the depth-first search must enumerate every simple path before it
    /// can sort, so it only stops at the deadline or its budgets).
    pub fn first_classes(
        &self,
        start: Point,
        goal: Point,
        arm_length: f64,
        config: &GppConfig,
        max_classes: Option<usize>,
        deadline: Option<Instant>,
    ) -> Result<ClassSearch, GppError> {
        match config.search {
            Search::DepthFirst => {
                let graph = self.query_graph(start, goal)?;
                let cutoff = config.cutoff_factor * arm_length;
                let mut found = depth_first(&graph, &self.homotopy, cutoff, config, deadline);
                if let Some(k) = max_classes.filter(|&k| k < found.classes.len()) {
                    found.classes.truncate(k);
                }
                Ok(found)
            }
            Search::BestFirst => {
                let mut stream = self.class_stream(start, goal, arm_length, config, deadline)?;
                let mut classes = Vec::new();
                while max_classes.is_none_or(|k| classes.len() < k) {
                    match stream.next() {
                        Some(c) => classes.push(c),
                        None => break,
                    }
                }
                let mut search = stream.finish(classes);
                if search.stopped_by.is_none()
                    && max_classes.is_some_and(|k| search.classes.len() >= k)
                {
                    // Stopped because it had enough, unless nothing is left.
                    search.stopped_by = Some(SearchStop::Enough);
                    search.truncated = true;
                }
                Ok(search)
            }
        }
    }

    /// The classes from `start` to `goal` one at a time, shortest first, as
    /// the best-first search finds them: the caller takes the next only
    /// when it needs it, so a query that succeeds on the shortest class
    /// never pays for the others. The search holds to `config`'s budgets
    /// and to `deadline`.
    pub fn class_stream(
        &self,
        start: Point,
        goal: Point,
        arm_length: f64,
        config: &GppConfig,
        deadline: Option<Instant>,
    ) -> Result<ClassStream<'_>, GppError> {
        let graph = self.query_graph(start, goal)?;
        Ok(ClassStream::new(
            graph,
            &self.homotopy,
            config.cutoff_factor * arm_length,
            config,
            deadline,
        ))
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
    config: &GppConfig,
    deadline: Option<Instant>,
) -> ClassSearch {
    struct Dfs<'a> {
        graph: &'a QueryGraph,
        homotopy: &'a HomotopyContext,
        nodes: &'a [Point],
        goal: usize,
        cutoff: f64,
        budget: u64,
        max_states: usize,
        deadline: Option<Instant>,
        expansions: u64,
        paths: u64,
        stopped_by: Option<SearchStop>,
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
                let full = self.best.len() >= self.max_states;
                match self.best.get_mut(sig) {
                    Some(entry) if entry.0 <= length => {}
                    Some(entry) => *entry = (length, self.stack.clone()),
                    None if full => {
                        self.stopped_by = Some(SearchStop::Memory);
                    }
                    None => {
                        self.best.insert(sig.clone(), (length, self.stack.clone()));
                    }
                }
                return;
            }
            if self.stopped_by.is_some() {
                return;
            }
            if self.expansions >= self.budget {
                self.stopped_by = Some(SearchStop::Expansions);
                return;
            }
            if self.expansions.is_multiple_of(1024)
                && self.deadline.is_some_and(|d| Instant::now() > d)
            {
                self.stopped_by = Some(SearchStop::Deadline);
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
        budget: config.max_expansions,
        max_states: config.max_states,
        deadline,
        expansions: 0,
        paths: 0,
        stopped_by: None,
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
        truncated: dfs.stopped_by.is_some(),
        stopped_by: dfs.stopped_by,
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

/// The best-first class search, run lazily: [`GlobalPlanner::class_stream`].
///
/// Goal states come off the heap in order of length (the heuristic, the
/// straight line to the goal, is consistent and 0 at the goal), so each
/// class pulled is the next shortest. Equal lengths come off in the order
/// their states were made, which is deterministic.
pub struct ClassStream<'h> {
    graph: QueryGraph,
    homotopy: &'h HomotopyContext,
    cutoff: f64,
    max_expansions: u64,
    max_states: usize,
    deadline: Option<Instant>,
    states: Vec<State>,
    /// The best length with which each (node, word) has been queued.
    best: HashMap<(usize, HomotopySignature), f64>,
    heap: BinaryHeap<Queued>,
    expansions: u64,
    paths: u64,
    stopped_by: Option<SearchStop>,
}

impl std::fmt::Debug for ClassStream<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClassStream")
            .field("cutoff", &self.cutoff)
            .field("states", &self.states.len())
            .field("expansions", &self.expansions)
            .field("stopped_by", &self.stopped_by)
            .finish()
    }
}

impl<'h> ClassStream<'h> {
    fn new(
        graph: QueryGraph,
        homotopy: &'h HomotopyContext,
        cutoff: f64,
        config: &GppConfig,
        deadline: Option<Instant>,
    ) -> Self {
        let start = graph.start();
        let mut stream = ClassStream {
            graph,
            homotopy,
            cutoff,
            max_expansions: config.max_expansions,
            max_states: config.max_states.max(1),
            deadline,
            states: vec![State {
                node: start,
                parent: None,
                length: 0.0,
                word: HomotopySignature::trivial(),
            }],
            best: HashMap::new(),
            heap: BinaryHeap::new(),
            expansions: 0,
            paths: 0,
            stopped_by: None,
        };
        stream
            .best
            .insert((start, HomotopySignature::trivial()), 0.0);
        let h = stream.h(start);
        if h <= cutoff {
            stream.heap.push(Queued {
                priority: h,
                state: 0,
            });
        }
        stream
    }

    /// The straight-line distance from node `i` to the goal.
    fn h(&self, i: usize) -> f64 {
        let nodes = self.graph.nodes();
        (nodes[i] - nodes[self.graph.goal()]).norm()
    }

    /// What stopped the search early, if anything so far.
    pub fn stopped_by(&self) -> Option<SearchStop> {
        self.stopped_by
    }

    /// Search nodes expanded so far.
    pub fn expansions(&self) -> u64 {
        self.expansions
    }

    /// The outcome of the search, with the classes the caller pulled.
    pub fn finish(self, classes: Vec<PathClass>) -> ClassSearch {
        ClassSearch {
            classes,
            expansions: self.expansions,
            paths_explored: self.paths,
            truncated: self.stopped_by.is_some(),
            stopped_by: self.stopped_by,
            cutoff: self.cutoff,
        }
    }

    /// Expands `state`'s neighbours onto the heap.
    fn expand(&mut self, state: usize) {
        let (node, length) = (self.states[state].node, self.states[state].length);
        let nodes = self.graph.nodes();
        for nb in self.graph.neighbors(node) {
            let len = length + nb.length;
            let h = (nodes[nb.node] - nodes[self.graph.goal()]).norm();
            if len + h > self.cutoff {
                continue;
            }
            // Never step straight back along the same edge: that only
            // cancels the last step and gives a longer walk of a known class.
            if self.states[state]
                .parent
                .is_some_and(|p| self.states[p].node == nb.node)
            {
                continue;
            }
            if self.states.len() >= self.max_states {
                self.stopped_by = Some(SearchStop::Memory);
                return;
            }
            let mut word = self.states[state].word.clone();
            self.homotopy.extend(&mut word, nodes[node], nodes[nb.node]);
            match self.best.entry((nb.node, word.clone())) {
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
            self.states.push(State {
                node: nb.node,
                parent: Some(state),
                length: len,
                word,
            });
            self.heap.push(Queued {
                priority: len + h,
                state: self.states.len() - 1,
            });
        }
    }
}

impl Iterator for ClassStream<'_> {
    type Item = PathClass;

    /// The next shortest class, or `None` when the search is exhausted or
    /// stopped (see [`ClassStream::stopped_by`]).
    fn next(&mut self) -> Option<PathClass> {
        let goal = self.graph.goal();
        while self.stopped_by.is_none() {
            let Queued { state, .. } = self.heap.pop()?;
            let (node, length) = (self.states[state].node, self.states[state].length);
            // Skip stale entries: a shorter way to this state was queued later.
            if self
                .best
                .get(&(node, self.states[state].word.clone()))
                .is_some_and(|&b| b < length)
            {
                continue;
            }
            if self.expansions >= self.max_expansions {
                self.stopped_by = Some(SearchStop::Expansions);
                break;
            }
            if self.expansions.is_multiple_of(256)
                && self.deadline.is_some_and(|d| Instant::now() > d)
            {
                self.stopped_by = Some(SearchStop::Deadline);
                break;
            }
            self.expansions += 1;
            // A walk may pass the goal and come back around an obstacle: that
            // is another class, so the goal state is expanded too.
            self.expand(state);
            if node == goal {
                self.paths += 1;
                let nodes = self.graph.nodes();
                let mut path = Vec::new();
                let mut s = Some(state);
                while let Some(k) = s {
                    path.push(nodes[self.states[k].node]);
                    s = self.states[k].parent;
                }
                path.reverse();
                return Some(PathClass {
                    path,
                    length,
                    signature: self.states[state].word.clone(),
                });
            }
        }
        None
    }
}
