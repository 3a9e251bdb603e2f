//! The default class search ([`Search::BestFirst`](super::Search)): A* over
//! the graph's universal cover, whose states are (node, reduced word of the
//! path so far). The first time the goal is reached with a word, the path
//! is the shortest walk of that class, so classes come out exactly,
//! shortest first, each found once; [`ClassStream`] hands them out one at a
//! time.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap, hash_map::Entry};
use std::time::Instant;

use geometry::Point;
use homotopy::{HomotopyContext, HomotopySignature};
use maklink::QueryGraph;

use super::{ClassSearch, GppConfig, PathClass, SearchStop};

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

/// The best-first class search, run lazily: [`super::GlobalPlanner::class_stream`].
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
    /// A search of `graph` for the classes within `cutoff`, held to
    /// `config`'s budgets and to `deadline`; its first state is the start.
    pub(super) fn new(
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

    /// Whether a shorter way to `state`'s (node, word) was queued after it
    /// (its heap entry is then skipped).
    fn is_stale(&self, state: usize) -> bool {
        let State { node, length, .. } = self.states[state];
        self.best
            .get(&(node, self.states[state].word.clone()))
            .is_some_and(|&b| b < length)
    }

    /// Whether one more state may be expanded: the search stops when the
    /// budget is spent or (looked at every 256 expansions) the deadline
    /// has passed.
    fn may_expand(&mut self) -> bool {
        match super::budget_stop(self.expansions, self.max_expansions, 256, self.deadline) {
            Some(stop) => {
                self.stopped_by = Some(stop);
                false
            }
            None => true,
        }
    }

    /// The end-effector path of `state`: the start, the nodes of its walk,
    /// its node.
    fn path_to(&self, state: usize) -> Vec<Point> {
        let nodes = self.graph.nodes();
        let mut path = Vec::new();
        let mut s = Some(state);
        while let Some(k) = s {
            path.push(nodes[self.states[k].node]);
            s = self.states[k].parent;
        }
        path.reverse();
        path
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
            if self.is_stale(state) {
                continue;
            }
            if !self.may_expand() {
                break;
            }
            self.expansions += 1;
            // A walk may pass the goal and come back around an obstacle: that
            // is another class, so the goal state is expanded too.
            self.expand(state);
            if node == goal {
                self.paths += 1;
                return Some(PathClass {
                    path: self.path_to(state),
                    length,
                    signature: self.states[state].word.clone(),
                });
            }
        }
        None
    }
}
