//! The outcome of a query: [`Plan`], the classes it tried, why it failed.

use std::time::Duration;

use geometry::Point;

use crate::lmp::LmpFailure;
use scene::Query;
use validity::MotionCertificate;

/// Which homotopy classes to try.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Policy {
    /// Only the shortest class (the planner of the paper's reference \[1\]).
    ShortestOnly,
    /// Every class in order of length until one succeeds (the paper's).
    AllClasses,
}

impl Policy {
    /// A short name: `shortest` or `all`.
    pub fn name(self) -> &'static str {
        match self {
            Policy::ShortestOnly => "shortest",
            Policy::AllClasses => "all",
        }
    }
}

/// Which stage of a planner produced a motion, or solved a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// The local motion planner following a GPP path.
    Lmp,
    /// The backbone follower (long arms): the whole arm laid along the
    /// taut string from its base, moving along a GPP path.
    Backbone,
    /// A repair of a motion the LMP could not certify (subdivision or a
    /// local c-space search).
    Repair,
    /// A short c-space search past an intermediate goal where tracking was
    /// blocked, to another posture of the arm there, after which the class
    /// is followed on.
    Bridge,
    /// The c-space fallback search after every class failed.
    Fallback,
    /// The RRT-Connect baseline.
    RrtConnect,
}

impl Stage {
    /// A short name: `lmp`, `backbone`, `repair`, `bridge`, `fallback`,
    /// `rrt-connect`.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Lmp => "lmp",
            Stage::Backbone => "backbone",
            Stage::Repair => "repair",
            Stage::Bridge => "bridge",
            Stage::Fallback => "fallback",
            Stage::RrtConnect => "rrt-connect",
        }
    }
}

/// One motion of a plan: between two consecutive configurations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Its certificate.
    pub certificate: MotionCertificate,
    /// The stage that made it.
    pub stage: Stage,
}

/// Why a plan failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanFailure {
    /// The GA could not solve the inverse kinematics at the start point.
    #[error("unreachable start: the inverse kinematics got no closer than {distance:.3}")]
    UnreachableStart {
        /// The best end-effector distance reached.
        distance: f64,
    },
    /// The graph holds no path from start to goal within the cutoff.
    #[error("no path: the graph joins start and goal by no path within the cutoff")]
    NoPath,
    /// Every class tried failed; each attempt records why.
    #[error("every class tried failed")]
    AllClassesFailed,
    /// The time limit ran out before a class succeeded.
    #[error("the time limit ran out before a class succeeded")]
    TimeLimit,
    /// The c-space search (RRT-Connect, or hgpp's fallback after its
    /// classes failed) found no path within its iteration budget.
    #[error("the c-space search found no path within its budget")]
    SearchFailed,
    /// No collision-free motion exists: the first two joints' free cells
    /// that could hold the start and those that could hold the goal are not
    /// connected ([`crate::prove_infeasible`]).
    #[error(
        "no collision-free motion exists: on a {grid}×{grid} grid of the first two joints, no connected set of free cells holds both a start and a goal configuration ({components} sets)"
    )]
    Infeasible {
        /// Cells per joint of the proof.
        grid: usize,
        /// Connected sets of free cells.
        components: usize,
    },
    /// No collision-free motion exists: the start or the goal is farther
    /// round the obstacles from the base than the arm reaches
    /// ([`validity::geodesic_from_base`]), found before any inverse
    /// kinematics.
    #[error(
        "no collision-free motion exists: the {point} is at least {distance:.3} from the base round the obstacles, beyond the arm's reach {reach}"
    )]
    BeyondReach {
        /// `"start"` or `"goal"`.
        point: &'static str,
        /// The lower bound on its distance round the obstacles.
        distance: f64,
        /// The arm's reach.
        reach: f64,
    },
}

impl PlanFailure {
    /// A short machine-friendly name.
    pub fn kind(&self) -> &'static str {
        match self {
            PlanFailure::UnreachableStart { .. } => "unreachable-start",
            PlanFailure::NoPath => "no-path",
            PlanFailure::AllClassesFailed => "classes-failed",
            PlanFailure::TimeLimit => "time-limit",
            PlanFailure::SearchFailed => "search-failed",
            PlanFailure::Infeasible { .. } => "infeasible",
            PlanFailure::BeyondReach { .. } => "beyond-reach",
        }
    }
}

/// One homotopy class the local planner tried.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassAttempt {
    /// Index of the class in the GPP's order (0 = shortest).
    pub class_index: usize,
    /// Which attempt on this class (0 = from the plan's start configuration;
    /// later ones from other start configurations, see
    /// `PlannerConfig::class_attempts`).
    pub attempt: usize,
    /// Length of its path.
    pub length: f64,
    /// Its homotopy signature, as text.
    pub signature: String,
    /// Intermediate goals on the path.
    pub goals: usize,
    /// Goals reached within the tolerance.
    pub goals_reached: usize,
    /// `None` if the class succeeded.
    pub failure: Option<LmpFailure>,
    /// Configurations this attempt produced (the start's included).
    pub configurations: usize,
    /// Generations this attempt used (its own start IK included).
    pub generations: usize,
    /// Fitness evaluations this attempt used (its own start IK included).
    pub evaluations: u64,
    /// Time since the query began, when this attempt ended.
    pub finished_after: Duration,
}

/// How a query ended: one value, so that being solved, the stage that
/// solved it, its certificate and the reason for a failure never disagree.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The end effector was brought to the goal.
    Solved {
        /// The stage that solved it.
        stage: Stage,
        /// Whether every motion carries a certificate (always, for the
        /// certified planners; the paper's plans often do not).
        certified: bool,
    },
    /// Not solved, and why: a failure of the search, or
    /// [`PlanFailure::Infeasible`] with the summary of a proof that no
    /// motion exists.
    Unsolved(PlanFailure),
}

/// The outcome of one query.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Solved (by which stage, whether certified) or not (why not).
    pub outcome: Outcome,
    /// The base used.
    pub base: Point,
    /// The query.
    pub query: Query,
    /// The joint configuration the plan was to end in (wrapped into one turn
    /// per joint), when the goal was one; the query's goal is its end
    /// effector.
    pub goal_configuration: Option<Vec<f64>>,
    /// Joint angles (radians, relative) from the start to the goal; for a
    /// failed plan, those of the last attempt as far as it got.
    pub configurations: Vec<Vec<f64>>,
    /// The end-effector position of each configuration.
    pub end_effector: Vec<Point>,
    /// The GPP path the successful attempt followed.
    pub path: Vec<Point>,
    /// The index of the class that succeeded.
    pub class_index: Option<usize>,
    /// How many classes the GPP found.
    pub classes_found: usize,
    /// The classes tried, in order.
    pub attempts: Vec<ClassAttempt>,
    /// Generations spent on the start IK.
    pub start_generations: usize,
    /// Fitness evaluations spent on the start IK.
    pub start_evaluations: u64,
    /// Generations per intermediate goal of the last attempt.
    pub generations_per_goal: Vec<usize>,
    /// Generations of every class attempt (their starts included), in all.
    pub attempt_generations: usize,
    /// Fitness evaluations in all (start IK and every attempt).
    pub evaluations: u64,
    /// Mean absolute joint change per goal, per joint, of the configurations.
    pub joint_variation: Vec<f64>,
    /// Whether straight-line interpolation in joint space between consecutive
    /// configurations is collision-free at the configured step.
    pub continuous_valid: bool,
    /// GPP search nodes expanded.
    pub gpp_expansions: u64,
    /// Wall time of the query's planning, from the start IK to the finished
    /// plan (not the sampled re-check behind `continuous_valid`, a figure
    /// for the report).
    pub time: Duration,
    /// One entry per pair of consecutive configurations: its certificate
    /// and the stage that made it.
    pub motions: Vec<Motion>,
    /// What [`Plan::shortest_only`] needs beyond the public fields.
    pub(crate) shortest: ShortestMemo,
}

/// Bookkeeping for [`Plan::shortest_only`]: the last run on the shortest
/// class, kept when that class failed and another was tried (one copy of
/// its configurations), and whether every attempt on it was made (none cut
/// off by the time limit). Not part of a plan's value: equal for all plans.
#[derive(Clone, Debug, Default)]
pub(crate) struct ShortestMemo {
    pub(crate) run: Option<Box<ClassRun>>,
    pub(crate) done: bool,
}

impl PartialEq for ShortestMemo {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// What one run of the local planner on a class left: the fields a plan
/// takes from its last run.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ClassRun {
    pub(crate) configurations: Vec<Vec<f64>>,
    pub(crate) end_effector: Vec<Point>,
    pub(crate) generations_per_goal: Vec<usize>,
    pub(crate) path: Vec<Point>,
}

impl Plan {
    /// The plan of a query whose time limit ran out before planning could
    /// start (while the global planner was built): unsolved, failure
    /// [`PlanFailure::TimeLimit`], nothing tried.
    pub fn out_of_time(base: Point, query: Query, time: Duration) -> Plan {
        Plan {
            outcome: Outcome::Unsolved(PlanFailure::TimeLimit),
            time,
            ..Plan::new(base, query)
        }
    }

    /// An empty plan of `query` from `base`, unsolved until a planner says
    /// otherwise (its failure, a placeholder, is replaced before it returns).
    pub(crate) fn new(base: Point, query: Query) -> Plan {
        Plan {
            outcome: Outcome::Unsolved(PlanFailure::AllClassesFailed),
            base,
            query,
            goal_configuration: None,
            configurations: Vec::new(),
            end_effector: Vec::new(),
            path: Vec::new(),
            class_index: None,
            classes_found: 0,
            attempts: Vec::new(),
            start_generations: 0,
            start_evaluations: 0,
            generations_per_goal: Vec::new(),
            attempt_generations: 0,
            evaluations: 0,
            joint_variation: Vec::new(),
            continuous_valid: false,
            gpp_expansions: 0,
            time: Duration::ZERO,
            motions: Vec::new(),
            shortest: ShortestMemo::default(),
        }
    }

    /// Records a class attempt and adds its work to the plan's totals.
    pub(crate) fn push_attempt(&mut self, attempt: ClassAttempt) {
        self.evaluations += attempt.evaluations;
        self.attempt_generations += attempt.generations;
        self.attempts.push(attempt);
    }

    /// Whether the end effector was brought to the goal.
    pub fn solved(&self) -> bool {
        matches!(self.outcome, Outcome::Solved { .. })
    }

    /// Whether the plan is solved and every motion certified.
    pub fn certified(&self) -> bool {
        matches!(
            self.outcome,
            Outcome::Solved {
                certified: true,
                ..
            }
        )
    }

    /// The stage that solved it (`None` when not solved).
    pub fn stage(&self) -> Option<Stage> {
        match self.outcome {
            Outcome::Solved { stage, .. } => Some(stage),
            Outcome::Unsolved(_) => None,
        }
    }

    /// Why not, when not solved.
    pub fn failure(&self) -> Option<&PlanFailure> {
        match &self.outcome {
            Outcome::Solved { .. } => None,
            Outcome::Unsolved(f) => Some(f),
        }
    }

    /// Marks the plan unsolved, for `failure`.
    pub(crate) fn fail(&mut self, failure: PlanFailure) {
        self.outcome = Outcome::Unsolved(failure);
    }

    /// Marks the plan solved by `stage`, certified if every motion is.
    pub(crate) fn solve(&mut self, stage: Stage) {
        self.outcome = Outcome::Solved {
            stage,
            certified: self.motions.iter().all(|m| m.certificate.certified),
        };
    }

    /// How many distinct classes were tried.
    pub fn classes_tried(&self) -> usize {
        // (Sorted first: a long arm's classes come again from another start
        // layout, so a class's attempts need not be consecutive.)
        let mut seen: Vec<usize> = self.attempts.iter().map(|a| a.class_index).collect();
        seen.sort_unstable();
        seen.dedup();
        seen.len()
    }

    /// Generations in all: the start IK and every class attempt.
    pub fn total_generations(&self) -> usize {
        self.start_generations + self.attempt_generations
    }

    /// The figures of the finished plan that depend only on its
    /// configurations: the joint variation and the sampled joint-space check
    /// (`continuous_valid`, every `step` radians).
    pub(crate) fn measure_motions(
        &mut self,
        robot: &scene::Robot,
        checker: &validity::CollisionChecker<'_>,
        step: f64,
    ) {
        self.joint_variation = crate::lmp::mean_joint_variation(&self.configurations);
        self.continuous_valid = self.solved()
            && crate::lmp::continuous_valid(robot, checker, &self.configurations, step);
    }

    /// Takes the configurations, trace and path of a run as the plan's own.
    pub(crate) fn adopt(&mut self, run: ClassRun) {
        self.configurations = run.configurations;
        self.end_effector = run.end_effector;
        self.generations_per_goal = run.generations_per_goal;
        self.path = run.path;
    }

    /// The plan `Policy::ShortestOnly` makes of the same query with the
    /// same seed, read off this `Policy::AllClasses` plan without planning
    /// again.
    ///
    /// Both policies draw from the same random streams, so `ShortestOnly`
    /// makes exactly the attempts this plan made on class 0 and stops where
    /// they end. Only the wall time differs: it is the time at which the last
    /// attempt on class 0 ended. On a plan made with `ShortestOnly` this
    /// returns the plan itself.
    pub fn shortest_only(&self) -> Plan {
        let class0 = || self.attempts.iter().filter(|a| a.class_index == 0);
        if self.attempts.iter().all(|a| a.class_index == 0) {
            // Unreachable start, no path, the time limit before or during
            // class 0, class 0 solved, or class 0 the only class tried: the
            // outcome is the same for both policies.
            let mut plan = self.clone();
            plan.shortest.run = None;
            if self.failure() == Some(&PlanFailure::TimeLimit) && self.shortest.done {
                // The limit struck before class 1, which ShortestOnly never
                // reaches: it reports that its one class failed.
                plan.fail(PlanFailure::AllClassesFailed);
            }
            return plan;
        }
        let mut plan = Plan::new(self.base, self.query);
        plan.fail(PlanFailure::AllClassesFailed);
        plan.shortest.done = true;
        plan.classes_found = self.classes_found;
        plan.gpp_expansions = self.gpp_expansions;
        plan.start_generations = self.start_generations;
        plan.start_evaluations = self.start_evaluations;
        plan.evaluations = self.start_evaluations;
        for attempt in class0() {
            plan.push_attempt(attempt.clone());
        }
        if let Some(run) = &self.shortest.run {
            plan.adopt((**run).clone());
        }
        plan.joint_variation = crate::lmp::mean_joint_variation(&plan.configurations);
        plan.time = class0().next_back().map_or(self.time, |a| a.finished_after);
        plan
    }
}
