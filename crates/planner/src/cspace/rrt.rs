//! Bidirectional RRT-Connect in joint space (Kuffner and LaValle, 2000), as
//! OMPL's `RRTConnect` runs it, with certified edges.
//!
//! Angles live on the circle: the distance of two configurations is the sum
//! of their joints' shorter-way differences (OMPL's compound SO(2) metric),
//! and a step moves every joint the shorter way round. One tree grows from the
//! start (and from any certified chain of configurations the caller already
//! reached), the other from goal configurations sampled by inverse
//! kinematics, added as new roots as the search goes on. Every edge is a
//! [certified motion](crate::certify), so a path found is certified whole.

use std::time::Instant;

use rand::{Rng, RngExt};

use super::ik::random_configuration;
use super::metric::{distance, step};
use super::nearest::NearestIndex;
use scene::Robot;
use scene::wrap;
use validity::CollisionChecker;
use validity::{MotionCertificate, certify_motion};

const RANGE_FACTOR: f64 = 0.1;

/// Parameters of RRT-Connect.
#[derive(Clone, Debug, PartialEq)]
pub struct RrtConfig {
    /// The largest step, as a fraction of the space's extent `n · π` (OMPL's
    /// default range is 0.2 of the extent).
    pub range_factor: f64,
    /// Iterations (one extension of each tree) before giving up. `None`,
    /// the default, leaves it to the query's stop, as OMPL's planners do:
    /// with a deadline the search runs until it finds a path or the
    /// deadline passes (no cap); without one it stops after
    /// [`RrtConfig::ITERATIONS_WITHOUT_DEADLINE`], so that it always ends.
    /// `Some(n)` caps it at `n` iterations either way (see
    /// [`RrtConfig::iteration_cap`]).
    pub max_iterations: Option<usize>,
    /// Goal configurations to sample at most.
    pub max_goals: usize,
    /// Goal samples to try while the goal tree is still empty, before the
    /// search gives up (no free IK solution at the goal turns up).
    pub max_empty_goal_attempts: usize,
    /// Random shortcut attempts on a path found.
    pub shortcut_attempts: usize,
}

impl Default for RrtConfig {
    fn default() -> Self {
        RrtConfig {
            range_factor: RANGE_FACTOR,
            max_iterations: None,
            max_goals: 12,
            max_empty_goal_attempts: 64,
            shortcut_attempts: 64,
        }
    }
}

impl RrtConfig {
    /// The iteration cap of a search with no deadline and no explicit
    /// count: 20,000 iterations, 0.1 to 0.6 s on the paper's scenes and the
    /// 30-link corridor.
    pub const ITERATIONS_WITHOUT_DEADLINE: usize = 20_000;

    /// The iterations a search with `deadline` may make: `max_iterations`
    /// when given; else unbounded with a deadline (it decides) and
    /// [`Self::ITERATIONS_WITHOUT_DEADLINE`] without one.
    pub fn iteration_cap(&self, deadline: Option<Instant>) -> usize {
        match (self.max_iterations, deadline) {
            (Some(n), _) => n,
            (None, Some(_)) => usize::MAX,
            (None, None) => Self::ITERATIONS_WITHOUT_DEADLINE,
        }
    }

    /// Whether a search with `deadline` has no iteration cap: it ends only
    /// when it finds a path, runs out of goal roots, or the deadline passes.
    pub fn runs_to_deadline(&self, deadline: Option<Instant>) -> bool {
        self.iteration_cap(deadline) == usize::MAX
    }
}

/// What a search produced.
#[derive(Clone, Debug, PartialEq)]
pub struct RrtOutcome {
    /// The path, start first, every edge certified; `None` if not found.
    pub path: Option<Vec<Vec<f64>>>,
    /// The certificate of each edge of the path, in order (empty without one).
    pub certificates: Vec<MotionCertificate>,
    /// Iterations made.
    pub iterations: usize,
    /// Tree nodes in all.
    pub nodes: usize,
    /// Goal configurations sampled.
    pub goals: usize,
    /// Further start configurations sampled.
    pub starts: usize,
    /// Whether the deadline stopped it.
    pub timed_out: bool,
    /// The configurations of both trees when no path was found, for what
    /// they show of the query (hgpp rules its proof of infeasibility out
    /// with them); `None` when a path was.
    pub failed_trees: Option<FailedTrees>,
}

/// The nodes of an unsolved search's trees, `dof` numbers a node: every
/// start-side node is joined by certified motions to a start configuration,
/// every goal-side one to a goal configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct FailedTrees {
    /// Joints per configuration.
    pub dof: usize,
    /// The start side's nodes, one after another.
    pub start_side: Vec<f64>,
    /// The goal side's nodes, one after another.
    pub goal_side: Vec<f64>,
}

impl FailedTrees {
    /// The first two joint angles of each node of the start side, then of
    /// the goal side (empty for an arm of one joint).
    pub fn first_two_joints(
        &self,
    ) -> (
        impl Iterator<Item = (f64, f64)> + '_,
        impl Iterator<Item = (f64, f64)> + '_,
    ) {
        fn pairs(dof: usize, nodes: &[f64]) -> impl Iterator<Item = (f64, f64)> + '_ {
            nodes
                .chunks_exact(dof.max(1))
                .filter(|q| q.len() >= 2)
                .map(|q| (q[0], q[1]))
        }
        (
            pairs(self.dof, &self.start_side),
            pairs(self.dof, &self.goal_side),
        )
    }
}

/// One tree: configurations and their parents (`usize::MAX` for roots),
/// with a copy of each configuration wrapped into `[-π, π)` for the
/// nearest-neighbour scan, and the certificate of each node's edge to its
/// parent, taken in the direction a path travels it.
struct Tree {
    dof: usize,
    q: Vec<f64>,
    wrapped: Vec<f64>,
    /// The nearest-neighbour index over `wrapped`.
    index: NearestIndex,
    parent: Vec<usize>,
    edge: Vec<MotionCertificate>,
}

/// The placeholder certificate of a root, which has no edge.
const ROOT: MotionCertificate = MotionCertificate {
    certified: true,
    min_clearance: f64::INFINITY,
    steps: 0,
};

impl Tree {
    fn new(robot: &Robot) -> Self {
        // Limited joints are measured the direct way, not round the circle.
        let limited: Vec<bool> = (0..robot.dof())
            .map(|k| robot.joint_limit(k).is_finite())
            .collect();
        Tree {
            dof: robot.dof(),
            index: NearestIndex::new(limited),
            q: Vec::new(),
            wrapped: Vec::new(),
            parent: Vec::new(),
            edge: Vec::new(),
        }
    }
    fn len(&self) -> usize {
        self.parent.len()
    }
    fn node(&self, i: usize) -> &[f64] {
        &self.q[i * self.dof..(i + 1) * self.dof]
    }
    fn push(&mut self, q: &[f64], parent: usize, edge: MotionCertificate) -> usize {
        self.q.extend_from_slice(q);
        self.wrapped.extend(q.iter().map(|&x| wrap(x)));
        self.index.grew(&self.wrapped);
        self.parent.push(parent);
        self.edge.push(edge);
        self.len() - 1
    }
    /// The node nearest `q` in the circle metric (the first of equals),
    /// from the tree's nearest-neighbour index.
    fn nearest(&self, q: &[f64]) -> usize {
        let target: Vec<f64> = q.iter().map(|&x| wrap(x)).collect();
        self.index.nearest(&self.wrapped, &target).unwrap_or(0)
    }
    /// The configurations from node `i` up to its root, and the
    /// certificates of the edges between them, in that order.
    fn branch(&self, mut i: usize) -> (Vec<Vec<f64>>, Vec<MotionCertificate>) {
        let mut configurations = vec![self.node(i).to_vec()];
        let mut edges = Vec::new();
        while self.parent[i] != usize::MAX {
            edges.push(self.edge[i]);
            i = self.parent[i];
            configurations.push(self.node(i).to_vec());
        }
        (configurations, edges)
    }
}

enum Step {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

/// The search of one query.
struct Search<'s, 'c> {
    robot: &'s Robot,
    checker: &'s CollisionChecker<'c>,
    range: f64,
}

impl Search<'_, '_> {
    /// Extends `tree` from its node nearest `target` by at most one range.
    /// (Shorter retries of a blocked step were measured: on 200 trials they
    /// solved 1 to 2 more at 2.5 times the time, so a blocked step is simply
    /// trapped, as in OMPL.)
    fn extend(&self, tree: &mut Tree, target: &[f64], toward_root: bool) -> Step {
        let near = tree.nearest(target);
        let from = tree.node(near).to_vec();
        let d = distance(self.robot, &from, target);
        let (q, reached) = if d <= self.range {
            (target.to_vec(), true)
        } else {
            let s = self.range / d;
            let q = from
                .iter()
                .zip(target)
                .enumerate()
                .map(|(k, (&x, &y))| wrap(x + s * step(self.robot, k, x, y)))
                .collect();
            (q, false)
        };
        // Certify the edge in the direction a path will travel it: away
        // from the root in the start tree, toward it in the goal tree.
        let certificate = if toward_root {
            certify_motion(self.robot, self.checker, &q, &from)
        } else {
            certify_motion(self.robot, self.checker, &from, &q)
        };
        if !certificate.certified {
            return Step::Trapped;
        }
        let i = tree.push(&q, near, certificate);
        if reached {
            Step::Reached(i)
        } else {
            Step::Advanced(i)
        }
    }

    /// Extends `tree` toward `target` until it gets there or is trapped.
    fn connect(&self, tree: &mut Tree, target: &[f64], toward_root: bool) -> Step {
        loop {
            match self.extend(tree, target, toward_root) {
                Step::Advanced(_) => continue,
                other => return other,
            }
        }
    }
}

/// Draws a configuration (an IK solution) from the random stream, or none.
pub type Sampler<'s, R> = SamplerIn<'s, 's, R>;

/// A sampler borrowed for `'a` whose closure borrows for `'s`: the two
/// lifetimes apart, so that a search may borrow a longer-lived sampler
/// beside short-lived data.
pub type SamplerIn<'a, 's, R> = &'a mut (dyn FnMut(&mut R) -> Option<Vec<f64>> + 's);

/// One RRT-Connect query: the arm, where it starts, what it is to reach,
/// and the limits of the search.
pub struct RrtProblem<'a, 's, R: ?Sized> {
    /// The arm.
    pub robot: &'a Robot,
    /// Its collision model, which every edge is certified against.
    pub checker: &'a CollisionChecker<'a>,
    /// A certified chain of configurations, the first being the start; the
    /// start tree grows from all of them.
    pub starts: &'a [Vec<f64>],
    /// The certificates of the chain's motions, in order.
    pub start_certificates: &'a [MotionCertificate],
    /// When the start is a point rather than a configuration: samples
    /// further start configurations, added as roots of the start tree the
    /// way goal configurations are, so that a start configuration boxed in
    /// by the obstacles does not doom the search.
    pub other_starts: Option<SamplerIn<'a, 's, R>>,
    /// Samples goal configurations, the roots of the goal tree.
    pub goal_sampler: SamplerIn<'a, 's, R>,
    /// The search's parameters; it stops after
    /// `config.iteration_cap(deadline)` iterations.
    pub config: &'a RrtConfig,
    /// It stops when this has passed.
    pub deadline: Option<Instant>,
}

/// RRT-Connect from `problem.starts` to configurations that
/// `problem.goal_sampler` samples, until the `problem.deadline`, within
/// the iteration cap `problem.config.iteration_cap(deadline)` (see
/// [`RrtConfig::max_iterations`]). Each iteration may add
/// a start root and a goal root, draws a sample, extends one tree toward it
/// and connects the other to what it reached; the trees swap roles every
/// iteration.
pub fn rrt_connect<R: Rng + ?Sized>(problem: RrtProblem<'_, '_, R>, rng: &mut R) -> RrtOutcome {
    let deadline = problem.deadline;
    let cap = problem.config.iteration_cap(deadline);
    let mut run = Run::new(problem);
    for it in 0..cap {
        run.outcome.iterations = it + 1;
        if deadline.is_some_and(|d| it % 32 == 0 && Instant::now() > d) {
            run.outcome.timed_out = true;
            break;
        }
        run.add_start_root(it, rng);
        match run.add_goal_root(it, rng) {
            GoalRoots::Ready => {}
            GoalRoots::NotYet => continue,
            GoalRoots::NoneFound => break,
        }
        run.draw_sample(rng);
        if run.extend_and_connect(rng) {
            break;
        }
        run.a_is_start = !run.a_is_start;
    }
    run.finish()
}

/// Whether the goal tree has a root to grow from this iteration.
enum GoalRoots {
    /// It has one.
    Ready,
    /// It has none yet: skip this iteration.
    NotYet,
    /// It has none, and no collision-free IK solution at the goal turns up.
    NoneFound,
}

/// One search under way: the two trees, the samplers that add their roots,
/// and what it has done so far.
struct Run<'a, 's, R: ?Sized> {
    search: Search<'a, 'a>,
    other_starts: Option<SamplerIn<'a, 's, R>>,
    goal_sampler: SamplerIn<'a, 's, R>,
    config: &'a RrtConfig,
    start_tree: Tree,
    goal_tree: Tree,
    outcome: RrtOutcome,
    /// The current sample.
    sample: Vec<f64>,
    /// `a` is the tree extended toward the random sample, `b` the other;
    /// they swap every iteration. This says which is which.
    a_is_start: bool,
    /// Goal roots sampled so far, found or not.
    goal_attempts: usize,
    /// Start roots sampled so far, found or not.
    start_attempts: usize,
}

impl<'a, 's, R: Rng + ?Sized> Run<'a, 's, R> {
    /// The start tree from the start chain, and an empty goal tree.
    fn new(problem: RrtProblem<'a, 's, R>) -> Self {
        let RrtProblem {
            robot,
            checker,
            starts,
            start_certificates,
            other_starts,
            goal_sampler,
            config,
            deadline: _,
        } = problem;
        let n = robot.dof();
        let mut start_tree = Tree::new(robot);
        for (k, q) in starts.iter().enumerate() {
            match k.checked_sub(1) {
                None => start_tree.push(q, usize::MAX, ROOT),
                Some(parent) => start_tree.push(q, parent, start_certificates[parent]),
            };
        }
        Run {
            search: Search {
                robot,
                checker,
                range: config.range_factor * n as f64 * std::f64::consts::PI,
            },
            other_starts,
            goal_sampler,
            config,
            start_tree,
            goal_tree: Tree::new(robot),
            outcome: RrtOutcome {
                path: None,
                certificates: Vec::new(),
                iterations: 0,
                nodes: 0,
                goals: 0,
                starts: 0,
                timed_out: false,
                failed_trees: None,
            },
            sample: vec![0.0; n],
            a_is_start: true,
            goal_attempts: 0,
            start_attempts: 0,
        }
    }

    /// Another start root now and then, on the goal roots' schedule, when
    /// there is a start sampler.
    fn add_start_root(&mut self, it: usize, rng: &mut R) {
        let Some(sample_start) = self.other_starts.as_mut() else {
            return;
        };
        // Less often with every attempt, found or not, as for the goal
        // roots: counting only the roots found, a start point where the
        // quick IK finds no free posture was retried every 16 iterations,
        // and those retries took a third of a failing narrow-passage query.
        let every = 16 << self.start_attempts.min(6);
        if self.outcome.starts < self.config.max_goals && it % every == every / 2 {
            self.start_attempts += 1;
            if let Some(q) = sample_start(rng) {
                self.start_tree.push(&q, usize::MAX, ROOT);
                self.outcome.starts += 1;
            }
        }
    }

    /// A new goal root now and then (always while there is none), less
    /// often with every attempt, found or not: sampling one can cost
    /// milliseconds, and where the quick IK finds nothing (a long arm's
    /// goal in a corridor) retrying at a fixed rate took most of the time.
    fn add_goal_root(&mut self, it: usize, rng: &mut R) -> GoalRoots {
        let every = 16 << self.goal_attempts.min(6);
        if self.outcome.goals < self.config.max_goals.max(1)
            && (self.goal_tree.len() == 0 || it.is_multiple_of(every))
        {
            self.goal_attempts += 1;
            if let Some(q) = (self.goal_sampler)(rng) {
                self.goal_tree.push(&q, usize::MAX, ROOT);
                self.outcome.goals += 1;
            } else if self.goal_tree.len() == 0 {
                if self.goal_attempts >= self.config.max_empty_goal_attempts {
                    return GoalRoots::NoneFound;
                }
                return GoalRoots::NotYet;
            }
        }
        GoalRoots::Ready
    }

    /// Draws the sample tree `a` is extended toward: a random
    /// configuration. (Samples pulled onto the class's workspace path, 30%
    /// of them, were measured on the paper scenes' 1000 trials: they solved
    /// 0 to 5 more trials and doubled the mean time, their trees growing
    /// many times larger; docs/performance.md.)
    fn draw_sample(&mut self, rng: &mut R) {
        random_configuration(self.search.robot, &mut self.sample, rng);
    }

    /// Extends tree `a` toward the sample and connects tree `b` to what it
    /// reached. When they meet, the path through both (shortcut) is the
    /// outcome's, and this says so.
    fn extend_and_connect(&mut self, rng: &mut R) -> bool {
        let a_is_start = self.a_is_start;
        let (a, b) = if a_is_start {
            (&mut self.start_tree, &mut self.goal_tree)
        } else {
            (&mut self.goal_tree, &mut self.start_tree)
        };
        let i = match self.search.extend(a, &self.sample, !a_is_start) {
            Step::Trapped => return false,
            Step::Advanced(i) | Step::Reached(i) => i,
        };
        let q = a.node(i).to_vec();
        let Step::Reached(j) = self.search.connect(b, &q, a_is_start) else {
            return false;
        };
        let (si, gi) = if a_is_start { (i, j) } else { (j, i) };
        let (mut path, mut edges) = self.joined_path(si, gi);
        shortcut(
            &self.search,
            &mut path,
            &mut edges,
            self.config.shortcut_attempts,
            rng,
        );
        self.outcome.path = Some(path);
        self.outcome.certificates = edges;
        true
    }

    /// Root to `si` in the start tree, then `gi` (the same configuration)
    /// up to its root in the goal tree, with the certificates of the edges.
    fn joined_path(&self, si: usize, gi: usize) -> (Vec<Vec<f64>>, Vec<MotionCertificate>) {
        let (mut path, mut edges) = self.start_tree.branch(si);
        path.reverse();
        edges.reverse();
        let (back, back_edges) = self.goal_tree.branch(gi);
        path.extend(back.into_iter().skip(1));
        edges.extend(back_edges);
        (path, edges)
    }

    /// The outcome, with the number of tree nodes.
    fn finish(mut self) -> RrtOutcome {
        self.outcome.nodes = self.start_tree.len() + self.goal_tree.len();
        if self.outcome.path.is_none() {
            self.outcome.failed_trees = Some(FailedTrees {
                dof: self.start_tree.dof,
                start_side: self.start_tree.q,
                goal_side: self.goal_tree.q,
            });
        }
        self.outcome
    }
}

/// Random shortcuts: replace the stretch between two waypoints by their
/// straight motion when it certifies.
fn shortcut<R: Rng + ?Sized>(
    search: &Search<'_, '_>,
    path: &mut Vec<Vec<f64>>,
    edges: &mut Vec<MotionCertificate>,
    attempts: usize,
    rng: &mut R,
) {
    for _ in 0..attempts {
        if path.len() < 3 {
            return;
        }
        let i = rng.random_range(0..path.len() - 2);
        let j = rng.random_range(i + 2..path.len());
        let certificate = certify_motion(search.robot, search.checker, &path[i], &path[j]);
        if certificate.certified {
            path.drain(i + 1..j);
            edges.splice(i..j, [certificate]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_iteration_cap_is_the_deadline_s_unless_a_count_is_given() {
        let soon = Some(Instant::now());
        let default = RrtConfig::default();
        assert_eq!(default.max_iterations, None);
        assert_eq!(default.iteration_cap(soon), usize::MAX);
        assert_eq!(
            default.iteration_cap(None),
            RrtConfig::ITERATIONS_WITHOUT_DEADLINE
        );
        let given = RrtConfig {
            max_iterations: Some(7),
            ..RrtConfig::default()
        };
        assert_eq!(given.iteration_cap(soon), 7);
        assert_eq!(given.iteration_cap(None), 7);
        assert!(default.runs_to_deadline(soon));
        assert!(!default.runs_to_deadline(None) && !given.runs_to_deadline(soon));
    }
}
