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

mod best_first;
mod depth_first;

use std::time::Instant;

use geometry::Point;
use homotopy::{HomotopyContext, HomotopySignature};
use maklink::{Decomposition, QueryGraph, VisibilityGraph};

use scene::Scene;

pub use best_first::ClassStream;
use depth_first::depth_first;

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
    /// The visibility graph would exceed its memory cap
    /// ([`maklink::MAX_GRAPH_EDGES`] edges).
    #[error("the visibility graph could not be built")]
    Graph(#[source] maklink::MaklinkError),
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
            e @ maklink::MaklinkError::GraphTooLarge { .. } => GppError::Graph(e),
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

/// Why a class search must stop before one more expansion: its budget of
/// `budget` expansions is spent, or (looked at every `every` expansions,
/// the clock being dearer than an expansion) `deadline` has passed.
fn budget_stop(
    expansions: u64,
    budget: u64,
    every: u64,
    deadline: Option<std::time::Instant>,
) -> Option<SearchStop> {
    if expansions >= budget {
        Some(SearchStop::Expansions)
    } else if expansions.is_multiple_of(every)
        && deadline.is_some_and(|d| std::time::Instant::now() > d)
    {
        Some(SearchStop::Deadline)
    } else {
        None
    }
}
