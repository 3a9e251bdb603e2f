//! The paper's class search ([`Search::DepthFirst`](super::Search)): a
//! depth-first traversal over the simple paths from start to goal, pruned
//! when the length so far plus the straight line to the goal exceeds the
//! cutoff, keeping the shortest path of each homotopy class. It must
//! enumerate every simple path before it can sort, so it stops only at its
//! budgets or the deadline.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::time::Instant;

use geometry::Point;
use homotopy::{HomotopyContext, HomotopySignature, PathWord};
use maklink::QueryGraph;

use super::{ClassSearch, GppConfig, PathClass, SearchStop};

/// The depth-first search of `graph` for the shortest simple path of each
/// class within `cutoff`, held to `config`'s budgets and to `deadline`.
pub(super) fn depth_first(
    graph: &QueryGraph,
    homotopy: &HomotopyContext,
    cutoff: f64,
    config: &GppConfig,
    deadline: Option<Instant>,
) -> ClassSearch {
    let mut dfs = Dfs::new(graph, homotopy, cutoff, config, deadline);
    let start_point = graph.nodes()[graph.start()];
    if (start_point - graph.nodes()[graph.goal()]).norm() <= cutoff {
        dfs.visit(graph.start(), 0.0);
    }
    dfs.finish()
}

/// The state of one depth-first search: the path being walked (its nodes,
/// which of them it visits, its word) and the best path of each class.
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

impl<'a> Dfs<'a> {
    /// A search from the graph's start, which is on the path already.
    fn new(
        graph: &'a QueryGraph,
        homotopy: &'a HomotopyContext,
        cutoff: f64,
        config: &GppConfig,
        deadline: Option<Instant>,
    ) -> Self {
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
        dfs
    }

    /// Walks on from `node`, reached with the path so far of `length`.
    fn visit(&mut self, node: usize, length: f64) {
        if node == self.goal {
            self.record_path(length);
            return;
        }
        if !self.may_expand() {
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

    /// The path on the stack reached the goal with `length`: keeps it if it
    /// is the shortest of its class so far (a new class only below the
    /// memory cap).
    fn record_path(&mut self, length: f64) {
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
    }

    /// Whether one more node may be expanded: not once the search has
    /// stopped, and it stops when the budget is spent or (looked at every
    /// 1,024 expansions) the deadline has passed.
    fn may_expand(&mut self) -> bool {
        if self.stopped_by.is_some() {
            return false;
        }
        match super::budget_stop(self.expansions, self.budget, 1024, self.deadline) {
            Some(stop) => {
                self.stopped_by = Some(stop);
                false
            }
            None => true,
        }
    }

    /// The outcome: the best path of each class, shortest first.
    fn finish(self) -> ClassSearch {
        let nodes = self.nodes;
        let mut classes: Vec<PathClass> = self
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
            expansions: self.expansions,
            paths_explored: self.paths,
            truncated: self.stopped_by.is_some(),
            stopped_by: self.stopped_by,
            cutoff: self.cutoff,
        }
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
