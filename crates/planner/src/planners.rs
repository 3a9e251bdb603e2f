//! One interface for every planner (OMPL's `Planner::solve` with its
//! `PlannerSpecs`): a [`Problem`] (crate::Problem), a [`Stop`] condition and
//! a seed in, a [`Plan`] or a [`QueryError`] out; and the entry a planner
//! registers under its name ([`PlannerEntry`], listed in
//! `crate::registry`).

use scene::{Query, Robot};

use crate::context::PlanningContext;
use crate::gpp::GppError;
use crate::lmp::LmpConfig;
use crate::plan::{Plan, Policy};
use crate::problem::{Problem, QueryError, Stop};

/// What a planner can do (OMPL's `PlannerSpecs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlannerSpecs {
    /// Every motion of a solved plan carries a certificate.
    pub certified: bool,
    /// An unsolved plan may carry a proof that no motion exists
    /// ([`crate::PlanFailure::Infeasible`]).
    pub proves_infeasibility: bool,
    /// It accepts [`crate::problem::Start::Configuration`].
    pub accepts_start_configuration: bool,
    /// Whether it plans to a goal configuration
    /// ([`crate::Problem::goal_configuration`]); else it refuses one.
    pub accepts_goal_configuration: bool,
    /// It reads [`PlannerOptions::policy`] (which classes to try).
    pub uses_policy: bool,
    /// It follows the global planner's classes (workspace guidance).
    pub workspace_guided: bool,
}

/// A motion planner of one scene: owns its context and configuration, so it
/// is `'static` and can be shared between threads.
pub trait Planner: Send + Sync + std::fmt::Debug {
    /// Its registry entry: its name, summary and specs.
    fn entry(&self) -> &'static PlannerEntry;
    /// Its registry name (`hgpp`, `paper`, `rrt-connect`).
    fn name(&self) -> &'static str {
        self.entry().name
    }
    /// What it can do.
    fn specs(&self) -> PlannerSpecs {
        self.entry().specs
    }
    /// The context it plans in (the scene, its global planner).
    fn context(&self) -> &PlanningContext;
    /// Plans `problem` until it is solved, found infeasible, out of budget,
    /// or `stop` says so. The same seed gives the same plan (a deadline may
    /// cut a search short; what it finds before is the same).
    fn plan(&self, problem: &Problem, stop: &Stop, seed: u64) -> Result<Plan, QueryError>;

    /// [`plan`](Self::plan) from the end-effector point `query.start` of
    /// `robot` to `query.goal`, without a deadline.
    fn plan_query(&self, robot: &Robot, query: &Query, seed: u64) -> Result<Plan, QueryError> {
        let problem = Problem::from_query(robot.clone(), *query);
        self.plan(&problem, &Stop::never(), seed)
    }
}

/// The knobs a user sets by name (the command line's flags), which each
/// planner applies to its own configuration where it has them; `None`
/// keeps the planner's default.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlannerOptions {
    /// Which classes to try (the paper's planner).
    pub policy: Option<Policy>,
    /// The local planner (the paper's LMP; the GA inverse kinematics the
    /// certified planners fall back on).
    pub lmp: Option<LmpConfig>,
    /// The collision model's options (applied after `lmp`).
    pub collision: Option<validity::CollisionOptions>,
    /// Attempts per class (the paper's planner).
    pub class_attempts: Option<usize>,
    /// At most this many classes.
    pub max_classes: Option<usize>,
    /// The c-space search's iteration cap (the certified planners): given,
    /// it caps the search with or without a deadline; `None` leaves the
    /// search to the query's deadline, or to
    /// [`crate::RrtConfig::ITERATIONS_WITHOUT_DEADLINE`] when there is none
    /// (see [`crate::RrtConfig::max_iterations`]).
    pub rrt_iterations: Option<usize>,
    /// Try the proof of infeasibility before the fallback (hgpp).
    pub prove_before_fallback: Option<bool>,
    /// The end effector must end within this distance of the goal point
    /// (the certified planners): their IK tolerances (CCD's and the GA's)
    /// are capped at it; tighter defaults are kept.
    pub goal_tolerance: Option<f64>,
}

impl PlannerOptions {
    /// The options `hgpp plan` gives a planner on `scene` by default: every
    /// class, the paper's LMP for the scene (its default mutation rates and
    /// operator), one attempt per class, the rest the planner's own. The
    /// same seed then gives the command line's plan (the Python package's
    /// `plan`, the trial protocol and its reachability test use them).
    pub fn paper_defaults(scene: &scene::Scene) -> Self {
        PlannerOptions {
            policy: Some(Policy::AllClasses),
            lmp: Some(LmpConfig::default_for(scene)),
            class_attempts: Some(1),
            ..PlannerOptions::default()
        }
    }
}

/// A registered planner: its name, a line on what it is, its specs and how
/// to make it for an arm on a context with options.
#[derive(Clone, Copy, Debug)]
pub struct PlannerEntry {
    /// Its name.
    pub name: &'static str,
    /// One line on what it is.
    pub summary: &'static str,
    /// What it can do.
    pub specs: PlannerSpecs,
    /// The planner for arms like `robot` (joint count, length) on `ctx`,
    /// configured by default and then by `options`.
    pub make:
        fn(ctx: &PlanningContext, robot: &Robot, options: &PlannerOptions) -> Box<dyn Planner>,
}

impl PlannerEntry {
    /// The planner for `scene`'s own arm, with default options, on a new
    /// context of `scene` (its global planner built now).
    pub fn for_scene(&self, scene: &scene::Scene) -> Result<Box<dyn Planner>, GppError> {
        let ctx = PlanningContext::new(scene.clone())?;
        Ok((self.make)(&ctx, scene.robot(), &PlannerOptions::default()))
    }
}
