//! The stages every planner is built from, on one context: the settings
//! they read, the GA inverse kinematics at a start point, a query made
//! ready for the local planner, and the layout of a plan's random streams.
//!
//! Each planner ([`crate::Paper`], [`crate::Hgpp`], [`crate::RrtConnect`])
//! has its own public configuration and fills these crate-private
//! [`Settings`] from it: the stages are shared (hgpp's and RRT-Connect's
//! goal sampling fall back on the paper's GA), the configurations are not.

use std::time::Instant;

use ga::{Population, Problem};
use geometry::Point;
use rand::Rng;
use scene::{Query, Robot, Scene};
use validity::{CollisionChecker, certify_motion};

use crate::context::PlanningContext;
use crate::cspace::ik::CcdConfig;
use crate::cspace::rrt::RrtConfig;
use crate::gpp::{ClassSearch, GlobalPlanner, GppConfig, PathClass};
use crate::lmp::{self, IkProblem, LmpConfig, LmpRun};
use crate::plan::Policy;
use crate::plan::{ClassRun, Motion, Stage};
use crate::problem::{QueryError, Stop};

/// The parameters the stages read, filled by each planner from its own
/// configuration (parameters a planner does not use keep the paper's values).
#[derive(Clone, Debug)]
pub(crate) struct Settings {
    /// Which classes to try (the paper's planner).
    pub(crate) policy: Policy,
    /// The global planner's parameters.
    pub(crate) gpp: GppConfig,
    /// The local planner's parameters.
    pub(crate) lmp: LmpConfig,
    /// Independent GA runs (fresh random populations) allowed for the
    /// inverse kinematics at the start before the start counts as
    /// unreachable. The paper runs the GA once to decide reachability; a
    /// planner that gives up on a reachable start because one run was
    /// unlucky only measures noise, so the default allows 3.
    pub(crate) start_attempts: usize,
    /// Attempts per class: after the first (from the start configuration),
    /// each further attempt solves the start IK afresh, giving another arm
    /// shape, and follows the class from there. The paper makes one attempt
    /// per class (the default, 1).
    pub(crate) class_attempts: usize,
    /// Standard deviation (radians) of the Gaussian mutation for the inverse
    /// kinematics at the start, which begins from a random population: a
    /// global search, where wider steps than the tracking steps of
    /// [`LmpConfig::ga`] pay (0.4 leaves a quarter of the unreachable starts
    /// of 0.05 on narrow-passage; see docs/reproduction.md). Only used when
    /// the LMP's mutation is Gaussian.
    pub(crate) start_sigma: f64,
    /// Try at most this many classes (`None`: all within the cutoff). A
    /// cluttered scene can have a thousand classes within 2.5 arm lengths.
    pub(crate) max_classes: Option<usize>,
    /// The c-space search (the RRT-Connect planner, hgpp's repair and
    /// fallback): bounded by the query's deadline unless it gives an
    /// iteration count (`RrtConfig::max_iterations`).
    pub(crate) rrt: RrtConfig,
    /// The CCD inverse kinematics (hgpp's and RRT-Connect's).
    pub(crate) ccd: CcdConfig,
    /// How many times hgpp halves a motion it cannot certify before it
    /// searches c-space between the two configurations.
    pub(crate) repair_depth: usize,
    /// Whether hgpp tries its proof of infeasibility before its fallback
    /// instead of after it fails (the quick proof on a coarse grid comes
    /// first either way). A proof costs about 2 ms on a paper scene (5 ms
    /// when this was measured): before, every fallback pays it (the
    /// robustness median on narrow-passage went from 0.72 to 2.2 ms);
    /// after, only the failures do. Worth it where failures dominate, as in an assembly search, whose
    /// failing queries cost a fallback's whole budget (off by default; a
    /// fallback bounded only by the deadline is always preceded by it).
    pub(crate) prove_before_fallback: bool,
}

impl Settings {
    /// The settings of the paper's pipeline for `robot` in `scene`'s
    /// workspace, with `policy`, and no deadline.
    pub(crate) fn paper_for(scene: &Scene, robot: &Robot, policy: Policy) -> Self {
        Settings {
            policy,
            gpp: GppConfig::default(),
            lmp: LmpConfig::default_for_robot(scene, robot),
            start_attempts: 3,
            class_attempts: 1,
            start_sigma: 0.4,
            max_classes: None,
            rrt: RrtConfig::default(),
            ccd: CcdConfig::for_arm(robot.reach()),
            repair_depth: 3,
            prove_before_fallback: false,
        }
    }

    /// How close to a point the planner's end effector must come to count
    /// as there: the loosest tolerance it accepts. Its IK takes a GA
    /// solution within the LMP's goal tolerance, far looser than CCD's, so
    /// a proof of infeasibility must allow that much (at CCD's it would rule
    /// out configurations the planner itself uses).
    pub(crate) fn reach_tolerance(&self) -> f64 {
        reach_tolerance(&self.ccd, &self.lmp)
    }

    /// The LMP configuration of the start IK: the LMP's, with the mutation
    /// step widened to [`start_sigma`](Self::start_sigma).
    pub(crate) fn start_ik_config(&self) -> LmpConfig {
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

/// The inverse kinematics at a start point, solved as the planner solves it:
/// up to a number of GA runs, each from a fresh random population, with the
/// start-IK settings (`start_sigma` of the planner's config).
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
    pub(crate) population: Population,
}

impl StartIk {
    /// The final population's genomes, one after the other (`dof` genes each).
    pub fn genomes(&self) -> &[f64] {
        self.population.as_flat()
    }
}

/// A query made ready for the local planner: checked, its start solved, its
/// classes found. The paper's planner goes on from here; experiments on the
/// local planner follow the same class from the same start under several
/// [`LmpConfig`]s with [`crate::Paper::follow_class`].
#[derive(Clone, Debug)]
pub struct PreparedQuery {
    pub(crate) robot: Robot,
    pub(crate) query: Query,
    pub(crate) seed: u64,
    /// The start's inverse kinematics.
    pub start: StartIk,
    /// The classes, shortest first; `None` when the start was not reached
    /// (the global planner is not consulted then).
    pub classes: Option<ClassSearch>,
}

impl PreparedQuery {
    /// The arm it was prepared for.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
}

/// The stages on one context with one set of settings: what a planner runs
/// a query with.
#[derive(Clone, Debug)]
pub(crate) struct Engine<'c> {
    pub(crate) ctx: &'c PlanningContext,
    pub(crate) scene: &'c Scene,
    pub(crate) gpp: &'c GlobalPlanner,
    /// The planner's settings, made once when the planner was.
    pub(crate) config: &'c Settings,
    /// When this query must stop: its deadline is checked before each
    /// class attempt and by the searches, the whole condition (with the
    /// cancellation flag) where a planner moves between stages.
    pub(crate) stop: &'c Stop,
}

impl<'c> Engine<'c> {
    /// The stages on `ctx` with `config`, for one query held to `stop`.
    pub(crate) fn new(ctx: &'c PlanningContext, config: &'c Settings, stop: &'c Stop) -> Self {
        Engine {
            ctx,
            scene: ctx.scene(),
            gpp: ctx.global(),
            config,
            stop,
        }
    }

    /// The first classes from `start` to `goal` for an arm of length
    /// `arm_length`, from the context's shared cache when it holds them,
    /// else `None` (search on your own).
    pub(crate) fn cached_classes(
        &self,
        start: Point,
        goal: Point,
        arm_length: f64,
    ) -> Option<Vec<PathClass>> {
        self.ctx
            .cached_classes(&self.config.gpp, start, goal, arm_length)
    }

    /// Checks a query for `robot` before planning: the context's checks
    /// (the reach with the tolerance the planner's IK and proofs allow),
    /// and a joint count the GA's configuration (mutation rates per joint)
    /// is sized for; other link lengths are fine.
    pub(crate) fn check_query(&self, robot: &Robot, query: &Query) -> Result<(), QueryError> {
        let configured = self.config.lmp.ga.mutation.rates.len();
        if robot.dof() != configured {
            return Err(QueryError::PlannerJoints {
                robot: robot.dof(),
                configured,
            });
        }
        self.ctx
            .check_query(robot, query, self.config.reach_tolerance())
    }

    /// The one entry point for the inverse kinematics at a start point:
    /// up to `runs` GA runs with the start-IK settings, each from a fresh
    /// random population drawn from `rng`, stopping at the first that
    /// reaches `point`. One run is the paper's reachability test.
    ///
    /// `robot` must suit the planner (see `check_query`);
    /// its base is not checked here.
    pub(crate) fn solve_start<R: Rng + ?Sized>(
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
            // The query's deadline cuts a run short, and ends the runs.
            let solution =
                lmp::solve_ik_while(&problem, &mut population, &config, rng, &mut || {
                    !self.stop.expired()
                });
            generations += solution.generations;
            evaluations += solution.evaluations;
            made += 1;
            if solution.reached || made >= runs.max(1) || self.stop.expired() {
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
    /// `start_attempts` runs) and, if the start is reached,
    /// finds its classes.
    pub(crate) fn prepare(
        &self,
        robot: &Robot,
        query: &Query,
        seed: u64,
    ) -> Result<PreparedQuery, QueryError> {
        self.prepare_within(robot, query, seed, None)
    }

    /// [`prepare`](Self::prepare), the class search held to `deadline` and
    /// to `max_classes` from its first step.
    pub(crate) fn prepare_within(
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
    pub(crate) fn follow_class(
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
}

/// How close to a point an end effector must come to count as there, for
/// a planner whose IK is CCD's behind the GA's: the looser of the two
/// tolerances (a proof of infeasibility must allow that much).
pub(crate) fn reach_tolerance(ccd: &CcdConfig, lmp: &LmpConfig) -> f64 {
    ccd.tolerance.max(lmp.goal_tolerance)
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
    pub(crate) fn from_run(run: &LmpRun, class: &PathClass) -> ClassRun {
        ClassRun {
            configurations: run.configurations.clone(),
            end_effector: run.end_effector.clone(),
            generations_per_goal: run.generations_per_goal.clone(),
            path: class.path.clone(),
        }
    }
}

pub(crate) fn random_population<R: Rng + ?Sized>(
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
    pub(crate) fn start(seed: u64) -> ChaCha8Rng {
        stream(seed, 0)
    }

    /// Attempt `attempt` on class `k`: stream `k + 1 + attempt · 2^32`.
    pub(crate) fn class_attempt(seed: u64, k: usize, attempt: usize) -> ChaCha8Rng {
        stream(seed, (k as u64 + 1) | ((attempt as u64) << 32))
    }

    /// The certified planners (hgpp, RRT-Connect): one stream, apart from
    /// every stream the paper's pipeline uses.
    pub(crate) fn certified(seed: u64) -> ChaCha8Rng {
        stream(seed, u64::MAX)
    }
}
