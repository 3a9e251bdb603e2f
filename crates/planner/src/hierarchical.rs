//! The hierarchical planner: GPP → LMP, with fallback to the next homotopy
//! class (paper §II, §III.A).
//!
//! For a query, the inverse kinematics is first solved at the start point
//! (the paper's reachability check). The global planner's classes are then
//! tried in order of length until the local planner follows one to the goal.
//! [`Policy::ShortestOnly`] is the planner of the paper's reference [1], which
//! tries only the shortest class; [`Policy::AllClasses`] is the paper's.
//!
//! Everything is deterministic from the seed: the start IK draws from stream
//! 0 of a ChaCha8 generator seeded with it, the attempt on class `k` from
//! stream `k + 1`. Both policies therefore make identical attempts on the
//! classes they share, and `AllClasses` solves every query `ShortestOnly` does.
//! The one exception is [`PlannerConfig::time_limit`], which reads the wall
//! clock; it is off by default.

use std::time::{Duration, Instant};

use ga::{Population, Problem};
use geometry::Point;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::collision::CollisionChecker;
use crate::gpp::{GlobalPlanner, GppConfig, GppError};
use crate::lmp::{self, IkProblem, LmpConfig, LmpFailure};
use crate::scene::{Query, Robot, Scene};

/// Which homotopy classes to try.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Policy {
    /// Only the shortest class (the planner of the paper's reference [1]).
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

/// All parameters of a planning run.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerConfig {
    /// Which classes to try.
    pub policy: Policy,
    /// The global planner's parameters.
    pub gpp: GppConfig,
    /// The local planner's parameters.
    pub lmp: LmpConfig,
    /// Independent GA runs (fresh random populations) allowed for the
    /// inverse kinematics at the start before the start counts as
    /// unreachable. The paper runs the GA once to decide reachability; a
    /// planner that gives up on a reachable start because one run was
    /// unlucky only measures noise, so the default allows 3.
    pub start_attempts: usize,
    /// Attempts per class: after the first (from the start configuration),
    /// each further attempt solves the start IK afresh, giving another arm
    /// shape, and follows the class from there. The paper makes one attempt
    /// per class (the default, 1).
    pub class_attempts: usize,
    /// Standard deviation (radians) of the Gaussian mutation for the inverse
    /// kinematics at the start, which begins from a random population: a
    /// global search, where wider steps than the tracking steps of
    /// [`LmpConfig::ga`] pay (0.4 leaves a quarter of the unreachable starts
    /// of 0.05 on narrow-passage; see docs/reproduction.md). Only used when
    /// the LMP's mutation is Gaussian.
    pub start_sigma: f64,
    /// Try at most this many classes (`None`: all within the cutoff). A
    /// cluttered scene can have a thousand classes within 2.5 arm lengths.
    pub max_classes: Option<usize>,
    /// Stop trying further classes once a query has run this long. Checked
    /// before each class attempt, so one attempt (tens of milliseconds) may
    /// overrun it.
    pub time_limit: Option<Duration>,
}

impl PlannerConfig {
    /// The LMP configuration of the start IK: the LMP's, with the mutation
    /// step widened to [`start_sigma`](Self::start_sigma).
    pub fn start_ik_config(&self) -> LmpConfig {
        let mut c = self.lmp.clone();
        if let ga::MutationOperator::Gaussian { .. } = c.ga.mutation.operator {
            c.ga.mutation = lmp::MutationKind::Gaussian {
                sigma: self.start_sigma,
            }
            .mutation(c.ga.mutation.rates.clone());
        }
        c
    }
}

impl PlannerConfig {
    /// The paper's parameters for `scene` with `policy`.
    pub fn paper(scene: &Scene, policy: Policy) -> Self {
        PlannerConfig {
            policy,
            gpp: GppConfig::default(),
            lmp: LmpConfig::default_for(scene),
            start_attempts: 3,
            class_attempts: 1,
            start_sigma: 0.4,
            max_classes: None,
            time_limit: None,
        }
    }
}

/// Why a query was refused before planning (bad input, not a planning failure).
#[derive(Clone, Debug, PartialEq)]
pub enum QueryError {
    /// A point (`what`: "base", "start", "goal") is not in free space.
    NotFree {
        /// Which point.
        what: &'static str,
        /// Why.
        reason: String,
    },
    /// A query point is farther from the base than the arm reaches.
    OutOfReach {
        /// Which point.
        what: &'static str,
        /// Its distance from the base.
        distance: f64,
        /// The arm's reach.
        reach: f64,
    },
    /// The robot does not fit the planner's configuration.
    Robot(String),
    /// The global planner could not be built or queried.
    Gpp(GppError),
}

impl std::fmt::Display for QueryError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            QueryError::NotFree { reason, .. } => write!(f, "{reason}"),
            QueryError::OutOfReach {
                what,
                distance,
                reach,
            } => write!(
                f,
                "the {what} is out of reach: it is {distance:.3} from the base, and the arm reaches {reach}"
            ),
            QueryError::Robot(m) => write!(f, "{m}"),
            QueryError::Gpp(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for QueryError {}

/// Why a plan failed.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanFailure {
    /// The GA could not solve the inverse kinematics at the start point.
    UnreachableStart {
        /// The best end-effector distance reached.
        distance: f64,
    },
    /// The graph holds no path from start to goal within the cutoff.
    NoPath,
    /// Every class tried failed; each attempt records why.
    AllClassesFailed,
    /// The time limit ran out before a class succeeded.
    TimeLimit,
}

impl PlanFailure {
    /// A short machine-friendly name.
    pub fn kind(&self) -> &'static str {
        match self {
            PlanFailure::UnreachableStart { .. } => "unreachable-start",
            PlanFailure::NoPath => "no-path",
            PlanFailure::AllClassesFailed => "classes-failed",
            PlanFailure::TimeLimit => "time-limit",
        }
    }
}

impl std::fmt::Display for PlanFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PlanFailure::UnreachableStart { distance } => write!(
                f,
                "unreachable start: the inverse kinematics got no closer than {distance:.3}"
            ),
            PlanFailure::NoPath => write!(
                f,
                "no path: the graph joins start and goal by no path within the cutoff"
            ),
            PlanFailure::AllClassesFailed => write!(f, "every class tried failed"),
            PlanFailure::TimeLimit => write!(f, "the time limit ran out before a class succeeded"),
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
    /// [`PlannerConfig::class_attempts`]).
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

/// The outcome of one query.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Whether the end effector was brought to the goal.
    pub solved: bool,
    /// Why not, when not solved.
    pub failure: Option<PlanFailure>,
    /// The base used.
    pub base: Point,
    /// The query.
    pub query: Query,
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
    /// Wall time of the whole query.
    pub time: Duration,
}

impl Plan {
    /// Records a class attempt and adds its work to the plan's totals.
    fn push_attempt(&mut self, attempt: ClassAttempt) {
        self.evaluations += attempt.evaluations;
        self.attempt_generations += attempt.generations;
        self.attempts.push(attempt);
    }

    /// How many distinct classes were tried.
    pub fn classes_tried(&self) -> usize {
        let mut seen: Vec<usize> = self.attempts.iter().map(|a| a.class_index).collect();
        seen.dedup();
        seen.len()
    }

    /// Generations in all: the start IK and every class attempt.
    pub fn total_generations(&self) -> usize {
        self.start_generations + self.attempt_generations
    }
}

/// A planner for one scene: the global planner is built once and serves
/// every query (bases may differ per query; the obstacles may not).
#[derive(Clone, Debug)]
pub struct Planner<'a> {
    scene: &'a Scene,
    gpp: GlobalPlanner,
    config: PlannerConfig,
}

impl<'a> Planner<'a> {
    /// Builds the global planner for `scene`.
    pub fn new(scene: &'a Scene, config: PlannerConfig) -> Result<Self, GppError> {
        Ok(Planner {
            scene,
            gpp: GlobalPlanner::new(scene)?,
            config,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PlannerConfig {
        &self.config
    }

    /// Changes the configuration (the global planner is kept).
    pub fn set_config(&mut self, config: PlannerConfig) {
        self.config = config;
    }

    /// The global planner.
    pub fn global(&self) -> &GlobalPlanner {
        &self.gpp
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        self.scene
    }

    /// Checks a query for `robot` before planning.
    pub fn check_query(&self, robot: &Robot, query: &Query) -> Result<(), QueryError> {
        let scene = self.scene;
        let ck = |p: Point, what: &'static str| {
            scene
                .check_free_point(p, &format!("the {what}"))
                .map_err(|reason| QueryError::NotFree { what, reason })
        };
        // The GA's configuration (mutation rates per joint) is sized for the
        // planner's arm; other link lengths are fine, another joint count not.
        if robot.dof() != self.config.lmp.ga.mutation.rates.len() {
            return Err(QueryError::Robot(format!(
                "the robot has {} joints but the planner is configured for {}",
                robot.dof(),
                self.config.lmp.ga.mutation.rates.len()
            )));
        }
        if let Some(k) = robot
            .links
            .iter()
            .position(|l| !(l.is_finite() && *l > 0.0))
        {
            return Err(QueryError::Robot(format!(
                "link {k} has length {}, not positive and finite",
                robot.links[k]
            )));
        }
        ck(robot.base, "base")?;
        for (p, what) in [(query.start, "start"), (query.goal, "goal")] {
            ck(p, what)?;
            let distance = (p - robot.base).norm();
            if distance > robot.reach() {
                return Err(QueryError::OutOfReach {
                    what,
                    distance,
                    reach: robot.reach(),
                });
            }
        }
        Ok(())
    }

    /// Plans `query` for `robot` (use `scene.robot` or one on another base).
    pub fn plan(&self, robot: &Robot, query: &Query, seed: u64) -> Result<Plan, QueryError> {
        self.plan_with_policy(robot, query, seed, self.config.policy)
    }

    /// Like [`plan`](Self::plan) with another policy than the configured one.
    pub fn plan_with_policy(
        &self,
        robot: &Robot,
        query: &Query,
        seed: u64,
        policy: Policy,
    ) -> Result<Plan, QueryError> {
        let t0 = Instant::now();
        self.check_query(robot, query)?;
        let cfg = &self.config;
        let scene = self.scene;
        let checker = CollisionChecker::new(scene, cfg.lmp.collision);
        let mut plan = Plan {
            solved: false,
            failure: None,
            base: robot.base,
            query: *query,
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
        };

        // The start: the paper's reachability check.
        let mut rng = stream(seed, 0);
        let problem = IkProblem::new(robot, checker, query.start, cfg.lmp.v_max)
            .with_collision_floor(cfg.lmp.goal_tolerance);
        let start_config = cfg.start_ik_config();
        let mut attempt = 0;
        let (start, population) = loop {
            let mut population =
                Population::random(problem.domains(), cfg.lmp.population, &mut rng)
                    .expect("a robot has at least one joint and the population is at least 2");
            let start = lmp::solve_ik(&problem, &mut population, &start_config, &mut rng);
            plan.start_generations += start.generations;
            plan.evaluations += start.evaluations;
            plan.start_evaluations += start.evaluations;
            attempt += 1;
            if start.reached || attempt >= cfg.start_attempts.max(1) {
                break (start, population);
            }
        };
        if !start.reached {
            plan.failure = Some(PlanFailure::UnreachableStart {
                distance: start.distance,
            });
            plan.time = t0.elapsed();
            return Ok(plan);
        }

        let search = self
            .gpp
            .classes_for_arm(query.start, query.goal, robot.reach(), &cfg.gpp)
            .map_err(QueryError::Gpp)?;
        plan.gpp_expansions = search.expansions;
        plan.classes_found = search.classes.len();
        if search.classes.is_empty() {
            plan.failure = Some(PlanFailure::NoPath);
            plan.configurations = vec![start.angles.clone()];
            plan.end_effector = vec![robot.end_effector(&start.angles)];
            plan.time = t0.elapsed();
            return Ok(plan);
        }
        let tries = match policy {
            Policy::ShortestOnly => 1,
            Policy::AllClasses => search.classes.len(),
        }
        .min(cfg.max_classes.unwrap_or(usize::MAX).max(1));
        let mut out_of_time = false;
        'classes: for (k, class) in search.classes.iter().take(tries).enumerate() {
            for attempt in 0..cfg.class_attempts.max(1) {
                if cfg.time_limit.is_some_and(|limit| t0.elapsed() > limit) {
                    out_of_time = true;
                    break 'classes;
                }
                // Attempt 0 follows from the start configuration found above;
                // later attempts from a fresh IK solution, i.e. another arm
                // shape at the start (streams k + 1 + attempt · 2^32).
                let mut rng = stream(seed, (k as u64 + 1) | ((attempt as u64) << 32));
                // What every record of this attempt shares.
                let blank = ClassAttempt {
                    class_index: k,
                    attempt,
                    length: class.length,
                    signature: class.signature.to_string(),
                    goals: 0,
                    goals_reached: 0,
                    failure: None,
                    configurations: 0,
                    generations: 0,
                    evaluations: 0,
                    finished_after: Duration::ZERO,
                };
                let (mut evaluations, mut generations) = (0u64, 0usize);
                let (angles, initial) = if attempt == 0 {
                    (start.angles.clone(), population.clone())
                } else {
                    let mut fresh =
                        Population::random(problem.domains(), cfg.lmp.population, &mut rng)
                            .expect("valid population");
                    let other = lmp::solve_ik(&problem, &mut fresh, &start_config, &mut rng);
                    evaluations += other.evaluations;
                    generations += other.generations;
                    if !other.reached {
                        plan.push_attempt(ClassAttempt {
                            failure: Some(LmpFailure::NoStartConfiguration),
                            generations,
                            evaluations,
                            finished_after: t0.elapsed(),
                            ..blank
                        });
                        continue;
                    }
                    (other.angles, fresh)
                };
                let run = lmp::follow_path(
                    scene,
                    robot,
                    &class.path,
                    &angles,
                    initial,
                    &cfg.lmp,
                    &mut rng,
                );
                plan.push_attempt(ClassAttempt {
                    goals: run.goals.len(),
                    goals_reached: run.goals_reached,
                    failure: run.failure.clone(),
                    configurations: run.configurations.len(),
                    generations: generations + run.generations_per_goal.iter().sum::<usize>(),
                    evaluations: evaluations + run.evaluations,
                    finished_after: t0.elapsed(),
                    ..blank
                });
                plan.configurations = run.configurations;
                plan.end_effector = run.end_effector;
                plan.generations_per_goal = run.generations_per_goal;
                plan.path = class.path.clone();
                if run.failure.is_none() {
                    plan.solved = true;
                    plan.class_index = Some(k);
                    break 'classes;
                }
            }
        }
        if !plan.solved {
            plan.failure = Some(if out_of_time {
                PlanFailure::TimeLimit
            } else {
                PlanFailure::AllClassesFailed
            });
        }
        plan.joint_variation = lmp::mean_joint_variation(&plan.configurations);
        plan.continuous_valid = plan.solved
            && continuous_valid(
                robot,
                &checker,
                &plan.configurations,
                cfg.lmp.continuous_step,
            );
        plan.time = t0.elapsed();
        Ok(plan)
    }
}

/// The ChaCha8 stream `stream` of `seed`: independent draws per purpose.
pub fn stream(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

/// Whether joint-space linear interpolation between consecutive
/// configurations, each joint along its shorter way round, is collision-free
/// when checked at steps of at most `step` radians of the largest joint change.
pub fn continuous_valid(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    configurations: &[Vec<f64>],
    step: f64,
) -> bool {
    configurations
        .windows(2)
        .all(|w| lmp::motion_is_free(robot, checker, &w[0], &w[1], step))
}
