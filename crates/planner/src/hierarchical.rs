//! The hierarchical planner: GPP → LMP, with fallback to the next homotopy
//! class (paper §II, §III.A).
//!
//! For a query, the inverse kinematics is first solved at the start point
//! (the paper's reachability check). The global planner's classes are then
//! tried in order of length until the local planner follows one to the goal.
//! [`Policy::ShortestOnly`] is the planner of the paper's reference [1], which
//! tries only the shortest class; [`Policy::AllClasses`] is the paper's.
//!
//! Everything is deterministic from the seed, through [`streams`]: the start
//! IK draws from one stream, each attempt on each class from its own. Both
//! policies therefore make identical attempts on the classes they share,
//! `AllClasses` solves every query `ShortestOnly` does, and
//! [`Plan::shortest_only`] reads one plan off the other. The one exception is
//! [`PlannerConfig::time_limit`], which reads the wall clock; it is off by
//! default.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use ga::{Population, Problem};
use geometry::Point;
use rand::Rng;

use crate::certify::certify_motion;
use crate::collision::CollisionChecker;
use crate::cspace::ik::CcdConfig;
use crate::cspace::rrt::RrtConfig;
use crate::gpp::{ClassSearch, GlobalPlanner, GppConfig, GppError, PathClass, SearchStop};
use crate::lmp::{self, IkProblem, LmpConfig, LmpFailure, LmpRun};
use crate::plan::{ClassAttempt, ClassRun, Motion, Plan, PlanFailure, Stage};
use scene::{Query, Robot, Scene};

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

/// Which planner runs a query.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PlannerKind {
    /// hgpp's default: certified motions, GPP-guided, with repair and a
    /// c-space fallback.
    Hgpp,
    /// The paper's pipeline, faithfully: GA LMP, the swept-region criterion,
    /// no repair, no fallback (with [`Policy`]).
    Paper,
    /// The RRT-Connect baseline in joint space, with certified edges.
    RrtConnect,
}

impl PlannerKind {
    /// A short name: `hgpp`, `paper`, `rrt-connect`.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Hgpp => "hgpp",
            PlannerKind::Paper => "paper",
            PlannerKind::RrtConnect => "rrt-connect",
        }
    }
}

/// All parameters of a planning run.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerConfig {
    /// Which planner.
    pub kind: PlannerKind,
    /// Which classes to try (the paper's planner).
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
    /// The c-space search (the RRT-Connect planner, hgpp's repair and fallback).
    pub rrt: RrtConfig,
    /// The CCD inverse kinematics (hgpp's and RRT-Connect's).
    pub ccd: CcdConfig,
    /// How many times hgpp halves a motion it cannot certify before it
    /// searches c-space between the two configurations.
    pub repair_depth: usize,
    /// Whether hgpp tries its proof of infeasibility before its fallback
    /// instead of after it fails. A proof costs about 5 ms on a paper scene:
    /// before, every fallback pays it (the robustness median on
    /// narrow-passage went from 0.72 to 2.2 ms); after, only the failures
    /// do. Worth it where failures dominate, as in an assembly search, whose
    /// failing queries cost a fallback's whole budget (off by default).
    pub prove_before_fallback: bool,
}

impl PlannerConfig {
    /// How close to a point the planner's end effector must come to count
    /// as there: the loosest tolerance it accepts. Its IK takes a GA
    /// solution within the LMP's goal tolerance, far looser than CCD's, so
    /// a proof of infeasibility must allow that much (at CCD's it would rule
    /// out configurations the planner itself uses).
    pub fn reach_tolerance(&self) -> f64 {
        self.ccd.tolerance.max(self.lmp.goal_tolerance)
    }

    /// The paper's parameters for `scene` with `policy`.
    pub fn paper(scene: &Scene, policy: Policy) -> Self {
        Self::paper_for(scene, scene.robot(), policy)
    }

    /// The paper's parameters for `robot` (its joint count and length) in
    /// `scene`'s workspace, with `policy`.
    pub fn paper_for(scene: &Scene, robot: &Robot, policy: Policy) -> Self {
        PlannerConfig {
            kind: PlannerKind::Paper,
            policy,
            gpp: GppConfig::default(),
            lmp: LmpConfig::default_for_robot(scene, robot),
            start_attempts: 3,
            class_attempts: 1,
            start_sigma: 0.4,
            max_classes: None,
            time_limit: None,
            rrt: RrtConfig::default(),
            ccd: CcdConfig::for_arm(robot.reach()),
            repair_depth: 3,
            prove_before_fallback: false,
        }
    }

    /// The parameters of `kind` for `robot` in `scene`'s workspace: as
    /// [`for_kind`](Self::for_kind), sized for another arm than the scene's.
    pub fn for_robot(scene: &Scene, robot: &Robot, kind: PlannerKind) -> Self {
        PlannerConfig {
            kind,
            ..PlannerConfig::paper_for(scene, robot, Policy::AllClasses)
        }
    }

    /// The parameters of `kind` for `scene`: the paper's for
    /// [`PlannerKind::Paper`] (all classes), and for the others the paper's
    /// GPP and scene scale with their own search settings.
    pub fn for_kind(scene: &Scene, kind: PlannerKind) -> Self {
        PlannerConfig {
            kind,
            ..PlannerConfig::paper(scene, Policy::AllClasses)
        }
    }

    /// The LMP configuration of the start IK: the LMP's, with the mutation
    /// step widened to [`start_sigma`](Self::start_sigma).
    fn start_ik_config(&self) -> LmpConfig {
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

/// Why a query was refused before planning (bad input, not a planning failure).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum QueryError {
    /// A point (`what`: "base", "start", "goal") is not in free space.
    #[error("the {what} {problem}")]
    NotFree {
        /// Which point.
        what: &'static str,
        /// Why.
        problem: scene::PointProblem,
    },
    /// A query point is farther from the base than the arm reaches.
    #[error(
        "the {what} is out of reach: it is {distance:.3} from the base, and the arm reaches {reach}"
    )]
    OutOfReach {
        /// Which point.
        what: &'static str,
        /// Its distance from the base.
        distance: f64,
        /// The arm's reach.
        reach: f64,
    },
    /// The robot does not fit the planner's configuration.
    #[error("{0}")]
    Robot(String),
    /// The global planner could not answer the query.
    #[error("the global planner cannot answer the query")]
    Gpp(#[source] GppError),
}

/// The inverse kinematics at a start point, solved as the planner solves it:
/// up to a number of GA runs, each from a fresh random population, with the
/// start-IK settings ([`PlannerConfig::start_sigma`]).
#[derive(Clone, Debug)]
pub struct StartIk {
    /// The best configuration of the last run.
    pub angles: Vec<f64>,
    /// Its end-effector distance to the point.
    pub distance: f64,
    /// Whether it is collision-free and within the goal tolerance.
    pub reached: bool,
    /// GA runs made (at most the number allowed; fewer when one reached).
    pub runs: usize,
    /// Generations of all runs.
    pub generations: usize,
    /// Fitness evaluations of all runs.
    pub evaluations: u64,
    /// The last run's final population: the initial population of the
    /// first intermediate goal (the paper's population reuse).
    population: Population,
}

impl StartIk {
    /// The final population's genomes, one after the other (`dof` genes each).
    pub fn genomes(&self) -> &[f64] {
        self.population.as_flat()
    }
}

/// A query made ready for the local planner: checked, its start solved, its
/// classes found. [`Planner::plan`] goes on from here; experiments on the
/// local planner follow the same class from the same start under several
/// [`LmpConfig`]s with [`Planner::follow_class`].
#[derive(Clone, Debug)]
pub struct PreparedQuery {
    robot: Robot,
    query: Query,
    seed: u64,
    /// The start's inverse kinematics.
    pub start: StartIk,
    /// The classes, shortest first; `None` when the start was not reached
    /// (the global planner is not consulted then).
    pub classes: Option<ClassSearch>,
}

/// A planner for one scene: the global planner is built once and serves
/// every query (bases may differ per query; the obstacles may not).
#[derive(Clone, Debug)]
pub struct Planner<'a> {
    pub(crate) scene: &'a Scene,
    /// Shared by the planners [`Planner::with_config`] makes.
    pub(crate) gpp: Arc<GlobalPlanner>,
    pub(crate) config: PlannerConfig,
    /// With [`Planner::share_classes`]: each query's first classes, searched
    /// once for the longest arm and shared by every arm (and thread).
    pub(crate) class_cache: Option<Arc<ClassCache>>,
}

/// The first classes of given (start, goal) pairs, searched once, before
/// any plan, with the cutoff of the longest arm that will ask: an arm takes
/// those within its own cutoff, which are the first ones its own search
/// would find (the search is shortest first). A pair whose search failed
/// or stopped at a cap before it had enough classes is not kept: arms
/// search it on their own, as they do any pair not given. Read-only once
/// made, so no plan depends on which thread asked first.
#[derive(Debug)]
pub(crate) struct ClassCache {
    arm_length: f64,
    gpp: GppConfig,
    classes: HashMap<[u64; 4], Vec<PathClass>>,
}

/// How many classes the cache keeps per (start, goal): as many as hgpp's
/// planner asks of one stream.
const CACHED_CLASSES: usize = 4;

fn pair_key(start: Point, goal: Point) -> [u64; 4] {
    [start.x, start.y, goal.x, goal.y].map(f64::to_bits)
}

impl<'a> Planner<'a> {
    /// Builds the global planner for `scene`.
    pub fn new(scene: &'a Scene, config: PlannerConfig) -> Result<Self, GppError> {
        Self::new_within(scene, config, None)
    }

    /// [`new`](Self::new), giving up with [`GppError::TimeLimit`] once
    /// `deadline` has passed: for a command whose time limit covers building
    /// the global planner too.
    pub fn new_within(
        scene: &'a Scene,
        config: PlannerConfig,
        deadline: Option<Instant>,
    ) -> Result<Self, GppError> {
        Ok(Planner {
            scene,
            gpp: Arc::new(GlobalPlanner::new_within(scene, deadline)?),
            config,
            class_cache: None,
        })
    }

    /// A planner of the same scene with another configuration (another
    /// arm, say), sharing this one's global planner and class cache: no
    /// decomposition or graph is built again.
    pub fn with_config(&self, config: PlannerConfig) -> Planner<'a> {
        Planner {
            scene: self.scene,
            gpp: Arc::clone(&self.gpp),
            config,
            class_cache: self.class_cache.clone(),
        }
    }

    /// Shares the class searches of `pairs` (start, goal) among every arm
    /// this planner (and those [`with_config`](Self::with_config) makes from
    /// it) plans for: each runs now, once, with the cutoff of an arm of
    /// length `longest_arm` (and this planner's GPP configuration), and each
    /// arm takes the classes within its own cutoff; they are the classes
    /// its own search would find first, so plans are the same as without.
    /// For evaluating many arms on the same queries (the assembly search):
    /// give each query's (start, goal), and (base, start) and (base, goal),
    /// which the long-arm inverse kinematics asks for. Arms longer than
    /// `longest_arm`, other pairs and other GPP configurations search on
    /// their own.
    pub fn share_classes(&mut self, longest_arm: f64, pairs: &[(Point, Point)]) {
        let mut classes = HashMap::new();
        for &(start, goal) in pairs {
            let Ok(mut stream) =
                self.gpp
                    .class_stream(start, goal, longest_arm, &self.config.gpp, None)
            else {
                continue;
            };
            let found: Vec<PathClass> = stream.by_ref().take(CACHED_CLASSES).collect();
            // Cut short by a cap: a shorter arm's own search might find more.
            let complete = found.len() == CACHED_CLASSES || stream.stopped_by().is_none();
            if complete {
                classes.insert(pair_key(start, goal), found);
            }
        }
        self.class_cache = Some(Arc::new(ClassCache {
            arm_length: longest_arm,
            gpp: self.config.gpp,
            classes,
        }));
    }

    /// The first classes from `start` to `goal` for an arm of length
    /// `arm_length`, from the shared cache when it holds them for this arm
    /// and configuration, else `None` (search on your own).
    pub(crate) fn cached_classes(
        &self,
        start: Point,
        goal: Point,
        arm_length: f64,
    ) -> Option<Vec<PathClass>> {
        let cache = self.class_cache.as_ref()?;
        if arm_length > cache.arm_length || cache.gpp != self.config.gpp {
            return None;
        }
        let all = cache.classes.get(&pair_key(start, goal))?;
        let cutoff = self.config.gpp.cutoff_factor * arm_length;
        Some(all.iter().filter(|c| c.length <= cutoff).cloned().collect())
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
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }

    /// Checks a query for `robot` before planning.
    pub fn check_query(&self, robot: &Robot, query: &Query) -> Result<(), QueryError> {
        let scene = self.scene;
        let ck = |p: Point, what: &'static str| {
            scene
                .check_free_point(p)
                .map_err(|problem| QueryError::NotFree { what, problem })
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
        ck(robot.base(), "base")?;
        for (p, what) in [(query.start, "start"), (query.goal, "goal")] {
            ck(p, what)?;
            let distance = (p - robot.base()).norm();
            // A relative slack of 1e-9 for rounding: the tip of a straight
            // arm lies at the reach, computed two ways.
            if distance > robot.reach() * (1.0 + 1e-9) {
                return Err(QueryError::OutOfReach {
                    what,
                    distance,
                    reach: robot.reach(),
                });
            }
        }
        Ok(())
    }

    /// The one entry point for the inverse kinematics at a start point:
    /// up to `runs` GA runs with the start-IK settings, each from a fresh
    /// random population drawn from `rng`, stopping at the first that
    /// reaches `point`. One run is the paper's reachability test.
    ///
    /// `robot` must suit the planner (see [`check_query`](Self::check_query));
    /// its base is not checked here.
    pub fn solve_start<R: Rng + ?Sized>(
        &self,
        robot: &Robot,
        point: Point,
        runs: usize,
        rng: &mut R,
    ) -> StartIk {
        let config = self.config.start_ik_config();
        let checker = CollisionChecker::for_robot(self.scene, robot, config.collision);
        let problem = IkProblem::new(robot, checker, point, config.v_max)
            .with_collision_floor(config.goal_tolerance);
        let (mut generations, mut evaluations) = (0, 0);
        let mut made = 0;
        loop {
            let mut population = random_population(&problem, &config, rng);
            let solution = lmp::solve_ik(&problem, &mut population, &config, rng);
            generations += solution.generations;
            evaluations += solution.evaluations;
            made += 1;
            if solution.reached || made >= runs.max(1) {
                return StartIk {
                    angles: solution.angles,
                    distance: solution.distance,
                    reached: solution.reached,
                    runs: made,
                    generations,
                    evaluations,
                    population,
                };
            }
        }
    }

    /// Checks `query`, solves its start (from the plan's start stream, up to
    /// [`PlannerConfig::start_attempts`] runs) and, if the start is reached,
    /// finds its classes.
    pub fn prepare(
        &self,
        robot: &Robot,
        query: &Query,
        seed: u64,
    ) -> Result<PreparedQuery, QueryError> {
        self.prepare_within(robot, query, seed, None)
    }

    /// [`prepare`](Self::prepare), the class search held to `deadline` and
    /// to [`PlannerConfig::max_classes`] from its first step.
    fn prepare_within(
        &self,
        robot: &Robot,
        query: &Query,
        seed: u64,
        deadline: Option<Instant>,
    ) -> Result<PreparedQuery, QueryError> {
        self.check_query(robot, query)?;
        let start = self.solve_start(
            robot,
            query.start,
            self.config.start_attempts,
            &mut streams::start(seed),
        );
        let classes = if start.reached {
            Some(
                self.gpp
                    .first_classes(
                        query.start,
                        query.goal,
                        robot.reach(),
                        &self.config.gpp,
                        self.config.max_classes,
                        deadline,
                    )
                    .map_err(QueryError::Gpp)?,
            )
        } else {
            None
        };
        Ok(PreparedQuery {
            robot: robot.clone(),
            query: *query,
            seed,
            start,
            classes,
        })
    }

    /// Follows class `class` of a prepared query from its start, with the
    /// local planner configured by `lmp` and the random stream the plan's
    /// first attempt on that class uses. `None` if there is no such class.
    pub fn follow_class(
        &self,
        prepared: &PreparedQuery,
        class: usize,
        lmp: &LmpConfig,
    ) -> Option<LmpRun> {
        let path = &prepared.classes.as_ref()?.classes.get(class)?.path;
        Some(lmp::follow_path(
            self.scene,
            &prepared.robot,
            path,
            &prepared.start.angles,
            prepared.start.population.clone(),
            lmp,
            &mut streams::class_attempt(prepared.seed, class, 0),
        ))
    }

    /// Plans `query` for `robot` (use `scene.robot()` or one on another base)
    /// with the configured policy.
    pub fn plan(&self, robot: &Robot, query: &Query, seed: u64) -> Result<Plan, QueryError> {
        match self.config.kind {
            PlannerKind::Paper => self.plan_paper(robot, query, seed),
            PlannerKind::Hgpp | PlannerKind::RrtConnect => {
                self.check_query(robot, query)?;
                self.plan_certified(robot, query, None, seed)
            }
        }
    }

    /// Plans from a known start configuration `start` (the robot's joint
    /// angles) to `goal`.
    pub fn plan_from(
        &self,
        robot: &Robot,
        start: &[f64],
        goal: Point,
        seed: u64,
    ) -> Result<Plan, QueryError> {
        let (query, start) = self.check_start_configuration(robot, start, goal)?;
        let start = start.as_slice();
        match self.config.kind {
            PlannerKind::Paper => Err(QueryError::Robot(
                "the paper's planner solves the start's inverse kinematics itself: give a start point, or use another planner".into(),
            )),
            PlannerKind::Hgpp | PlannerKind::RrtConnect => {
                self.plan_certified(robot, &query, Some(start), seed)
            }
        }
    }

    /// The paper's pipeline.
    fn plan_paper(&self, robot: &Robot, query: &Query, seed: u64) -> Result<Plan, QueryError> {
        let t0 = Instant::now();
        let deadline = self.config.time_limit.map(|limit| t0 + limit);
        let prepared = self.prepare_within(robot, query, seed, deadline)?;
        let mut plan = Plan::new(robot.base(), *query);
        let start = &prepared.start;
        plan.start_generations = start.generations;
        plan.start_evaluations = start.evaluations;
        plan.evaluations = start.evaluations;
        let Some(search) = &prepared.classes else {
            plan.failure = Some(PlanFailure::UnreachableStart {
                distance: start.distance,
            });
            plan.time = t0.elapsed();
            return Ok(plan);
        };
        plan.gpp_expansions = search.expansions;
        plan.classes_found = search.classes.len();
        if search.classes.is_empty() {
            plan.failure = Some(match search.stopped_by {
                Some(SearchStop::Deadline) => PlanFailure::TimeLimit,
                _ => PlanFailure::NoPath,
            });
            plan.configurations = vec![start.angles.clone()];
            plan.end_effector = vec![robot.end_effector(&start.angles)];
            plan.time = t0.elapsed();
            return Ok(plan);
        }
        self.try_classes(&prepared, &search.classes, &mut plan, t0);
        self.finish(robot, &mut plan, t0);
        Ok(plan)
    }

    /// Tries the classes the policy allows, in order, each up to
    /// [`PlannerConfig::class_attempts`] times, until one is followed to the
    /// goal or the time runs out.
    fn try_classes(
        &self,
        prepared: &PreparedQuery,
        classes: &[PathClass],
        plan: &mut Plan,
        t0: Instant,
    ) {
        let cfg = &self.config;
        let tries = match cfg.policy {
            Policy::ShortestOnly => 1,
            Policy::AllClasses => classes.len(),
        }
        .min(cfg.max_classes.unwrap_or(usize::MAX).max(1));
        for (k, class) in classes.iter().enumerate().take(tries) {
            for attempt in 0..cfg.class_attempts.max(1) {
                if cfg.time_limit.is_some_and(|limit| t0.elapsed() > limit) {
                    plan.failure = Some(PlanFailure::TimeLimit);
                    return;
                }
                let (record, run) = self.attempt_class(prepared, k, class, attempt, t0);
                plan.push_attempt(record);
                let Some(run) = run else { continue };
                if k == 0 && run.failure.is_some() && tries > 1 {
                    plan.shortest.run = Some(Box::new(ClassRun::from_run(&run, class)));
                }
                let solved = run.failure.is_none();
                plan.adopt(ClassRun::from_run(&run, class));
                if solved {
                    plan.solved = true;
                    plan.class_index = Some(k);
                    return;
                }
            }
            if k == 0 {
                plan.shortest.done = true;
            }
        }
        plan.failure = Some(PlanFailure::AllClassesFailed);
    }

    /// One attempt on class `k`: attempt 0 follows the class from the
    /// prepared start configuration; later attempts from a fresh IK solution,
    /// i.e. another arm shape at the start. The run is `None` when no such
    /// solution was found.
    fn attempt_class(
        &self,
        prepared: &PreparedQuery,
        k: usize,
        class: &PathClass,
        attempt: usize,
        t0: Instant,
    ) -> (ClassAttempt, Option<LmpRun>) {
        let cfg = &self.config;
        let mut rng = streams::class_attempt(prepared.seed, k, attempt);
        let mut record = ClassAttempt {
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
        let fresh;
        let (angles, initial) = if attempt == 0 {
            (&prepared.start.angles, prepared.start.population.clone())
        } else {
            fresh = self.solve_start(&prepared.robot, prepared.query.start, 1, &mut rng);
            record.generations += fresh.generations;
            record.evaluations += fresh.evaluations;
            if !fresh.reached {
                record.failure = Some(LmpFailure::NoStartConfiguration);
                record.finished_after = t0.elapsed();
                return (record, None);
            }
            (&fresh.angles, fresh.population.clone())
        };
        let run = lmp::follow_path(
            self.scene,
            &prepared.robot,
            &class.path,
            angles,
            initial,
            &cfg.lmp,
            &mut rng,
        );
        record.goals = run.goals.len();
        record.goals_reached = run.goals_reached;
        record.failure = run.failure.clone();
        record.configurations = run.configurations.len();
        record.generations += run.generations_per_goal.iter().sum::<usize>();
        record.evaluations += run.evaluations;
        record.finished_after = t0.elapsed();
        (record, Some(run))
    }

    /// The figures of the finished plan: joint variation, the joint-space
    /// continuity check, the wall time.
    fn finish(&self, robot: &Robot, plan: &mut Plan, t0: Instant) {
        let checker = CollisionChecker::for_robot(self.scene, robot, self.config.lmp.collision);
        if plan.solved {
            plan.stage = Some(Stage::Lmp);
            plan.motions = certify_all(robot, &checker, &plan.configurations, Stage::Lmp);
            plan.certified = plan.motions.iter().all(|m| m.certificate.certified);
        }
        // The planning time, without the sampled re-check below: that is a
        // figure for the report (an oracle independent of the planner), which
        // a benchmark harness would not time either.
        plan.time = t0.elapsed();
        plan.measure_motions(robot, &checker, self.config.lmp.continuous_step);
    }
}

/// The certificates of the motions between consecutive `configurations`,
/// all credited to `stage`.
pub(crate) fn certify_all(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    configurations: &[Vec<f64>],
    stage: Stage,
) -> Vec<Motion> {
    configurations
        .windows(2)
        .map(|w| Motion {
            certificate: certify_motion(robot, checker, &w[0], &w[1]),
            stage,
        })
        .collect()
}

impl ClassRun {
    fn from_run(run: &LmpRun, class: &PathClass) -> ClassRun {
        ClassRun {
            configurations: run.configurations.clone(),
            end_effector: run.end_effector.clone(),
            generations_per_goal: run.generations_per_goal.clone(),
            path: class.path.clone(),
        }
    }
}

fn random_population<R: Rng + ?Sized>(
    problem: &IkProblem<'_>,
    config: &LmpConfig,
    rng: &mut R,
) -> Population {
    Population::random(problem.domains(), config.population, rng)
        .expect("a robot has at least one joint and the population is at least 2")
}

/// The layout of a plan's random streams: private to the planner, so that no
/// caller depends on it. Every stream is a ChaCha8 stream of the plan's seed.
pub(crate) mod streams {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn stream(seed: u64, stream: u64) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        rng
    }

    /// The start IK: stream 0.
    pub(super) fn start(seed: u64) -> ChaCha8Rng {
        stream(seed, 0)
    }

    /// Attempt `attempt` on class `k`: stream `k + 1 + attempt · 2^32`.
    pub(super) fn class_attempt(seed: u64, k: usize, attempt: usize) -> ChaCha8Rng {
        stream(seed, (k as u64 + 1) | ((attempt as u64) << 32))
    }

    /// The certified planners (hgpp, RRT-Connect): one stream, apart from
    /// every stream the paper's pipeline uses.
    pub(crate) fn certified(seed: u64) -> ChaCha8Rng {
        stream(seed, u64::MAX)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        Scene::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/narrow-passage.ron"
        ))
        .unwrap()
    }

    #[test]
    fn shared_classes_are_the_first_classes_each_arm_would_find_itself() {
        let s = scene();
        let q = s.query().unwrap();
        let mut shared = Planner::new(&s, PlannerConfig::for_kind(&s, PlannerKind::Hgpp)).unwrap();
        shared.share_classes(60.0, &[(q.start, q.goal)]);
        for reach in [30.0, 40.0, 48.0, 60.0] {
            let cached = shared.cached_classes(q.start, q.goal, reach).unwrap();
            let own: Vec<PathClass> = shared
                .gpp
                .class_stream(q.start, q.goal, reach, &shared.config.gpp, None)
                .unwrap()
                .take(cached.len())
                .collect();
            assert_eq!(cached, own, "reach {reach}");
            assert!(cached.iter().all(|c| c.length <= 2.5 * reach));
        }
        // A longer arm than the cache serves, and a pair not given, search
        // on their own.
        assert!(shared.cached_classes(q.start, q.goal, 61.0).is_none());
        assert!(shared.cached_classes(q.goal, q.start, 48.0).is_none());
        // Planners made from it share the cache and the global planner.
        let other = shared.with_config(shared.config.clone());
        assert!(Arc::ptr_eq(&other.gpp, &shared.gpp));
        assert!(Arc::ptr_eq(
            other.class_cache.as_ref().unwrap(),
            shared.class_cache.as_ref().unwrap()
        ));
    }

    #[test]
    fn a_plan_with_shared_classes_is_the_plan_without() {
        let s = scene();
        let q = s.query().unwrap();
        let alone = Planner::new(&s, PlannerConfig::for_kind(&s, PlannerKind::Hgpp)).unwrap();
        let base = s.robot().base();
        let mut shared = alone.with_config(alone.config.clone());
        // Shared for an arm longer than the one planned.
        shared.share_classes(
            1.4 * s.robot().reach(),
            &[(q.start, q.goal), (base, q.start), (base, q.goal)],
        );
        for seed in [1, 2, 3] {
            let a = alone.plan(s.robot(), &q, seed).unwrap();
            let b = shared.plan(s.robot(), &q, seed).unwrap();
            assert_eq!(a.configurations, b.configurations, "seed {seed}");
            assert_eq!(a.solved, b.solved);
        }
    }
}
