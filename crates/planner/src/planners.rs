//! One interface for every planner (OMPL's `Planner::solve` with its
//! `PlannerSpecs`): a [`Problem`], a [`Stop`] condition and a seed in, a
//! [`Plan`] or a [`QueryError`] out; and the [`registry`] of planners by
//! name, which the command line, the xtask and the evaluation runners read.
//!
//! Adding a planner is one file (its type, its configuration, its
//! `Planner` impl) and one line in [`REGISTRY`].

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use geometry::Point;
use scene::{PointProblem, Query, Robot};
use validity::Collision;

use crate::context::PlanningContext;
use crate::gpp::GppError;
use crate::lmp::LmpConfig;
use crate::paper::Policy;
use crate::plan::Plan;

/// Where the arm starts.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// An end-effector point: the planner solves the inverse kinematics.
    Point(Point),
    /// A joint configuration (relative angles, radians).
    Configuration(Vec<f64>),
}

/// A motion-planning problem: an arm (its base may differ from the
/// scene's), where it starts, and the end-effector goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The arm.
    pub robot: Robot,
    /// Where it starts.
    pub start: Start,
    /// Where the end effector must end.
    pub goal: Point,
}

impl Problem {
    /// From the end-effector point `query.start` to `query.goal`.
    pub fn from_query(robot: Robot, query: Query) -> Self {
        Problem {
            robot,
            start: Start::Point(query.start),
            goal: query.goal,
        }
    }

    /// From the joint configuration `start` to the end-effector point `goal`.
    pub fn from_configuration(robot: Robot, start: Vec<f64>, goal: Point) -> Self {
        Problem {
            robot,
            start: Start::Configuration(start),
            goal,
        }
    }
}

/// When a planner must stop: a deadline, a cancellation flag, both or
/// neither. A plan that stops reports [`crate::PlanFailure::TimeLimit`]. The
/// deadline is checked throughout (class searches, c-space searches, before
/// each class); the flag where a planner moves from one stage to the next.
#[derive(Clone, Debug, Default)]
pub struct Stop {
    deadline: Option<Instant>,
    cancel: Option<Arc<AtomicBool>>,
}

impl Stop {
    /// Never stop early (budgets in iterations still end a search).
    pub fn never() -> Self {
        Stop::default()
    }

    /// Stop at `deadline`.
    pub fn at(deadline: Instant) -> Self {
        Stop {
            deadline: Some(deadline),
            cancel: None,
        }
    }

    /// Stop `limit` from now.
    pub fn after(limit: Duration) -> Self {
        Stop::at(Instant::now() + limit)
    }

    /// Stop at `deadline` when there is one.
    pub fn at_optional(deadline: Option<Instant>) -> Self {
        Stop {
            deadline,
            cancel: None,
        }
    }

    /// Also stop once `flag` is set (by another thread).
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// The deadline, if any.
    pub fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    /// Whether the cancellation flag is set.
    pub fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// Whether the planner must stop now: past the deadline, or cancelled.
    pub fn expired(&self) -> bool {
        self.cancelled() || self.deadline.is_some_and(|d| Instant::now() > d)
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
        problem: PointProblem,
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
    /// The robot has another joint count than the planner was configured for.
    #[error("the robot has {robot} joints but the planner is configured for {configured}")]
    PlannerJoints {
        /// The robot's joints.
        robot: usize,
        /// The configuration's.
        configured: usize,
    },
    /// A start configuration with another number of angles than joints.
    #[error("the start configuration has {angles} angles but the robot has {joints} joints")]
    StartAngles {
        /// Angles given.
        angles: usize,
        /// The robot's joints.
        joints: usize,
    },
    /// An angle of the start configuration is NaN or infinite.
    #[error("angle {joint} of the start configuration is not finite")]
    StartNotFinite {
        /// The joint.
        joint: usize,
    },
    /// An angle of the start configuration is beyond its joint's limit.
    #[error("the start configuration turns joint {joint} to {angle}, beyond its limit ±{limit}")]
    StartBeyondLimit {
        /// The joint.
        joint: usize,
        /// Its angle (wrapped into one turn).
        angle: f64,
        /// Its limit.
        limit: f64,
    },
    /// The start configuration collides.
    #[error("the start configuration collides: {0}")]
    StartCollides(Collision),
    /// The planner takes only a start point (it solves the start's inverse
    /// kinematics itself).
    #[error(
        "the {planner} planner solves the start's inverse kinematics itself: give a start point, or use another planner"
    )]
    StartConfigurationNotAccepted {
        /// The planner's name.
        planner: &'static str,
    },
    /// The global planner could not answer the query.
    #[error("the global planner cannot answer the query")]
    Gpp(#[source] GppError),
}

/// What a planner can do (OMPL's `PlannerSpecs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlannerSpecs {
    /// Every motion of a solved plan carries a certificate.
    pub certified: bool,
    /// An unsolved plan may carry a proof that no motion exists
    /// ([`crate::PlanFailure::Infeasible`]).
    pub proves_infeasibility: bool,
    /// It accepts [`Start::Configuration`].
    pub accepts_start_configuration: bool,
    /// It reads [`PlannerOptions::policy`] (which classes to try).
    pub uses_policy: bool,
    /// It follows the global planner's classes (workspace guidance).
    pub workspace_guided: bool,
}

/// A motion planner of one scene: owns its context and configuration, so it
/// is `'static` and can be shared between threads.
pub trait Planner: Send + Sync + std::fmt::Debug {
    /// Its registry name (`hgpp`, `paper`, `rrt-connect`).
    fn name(&self) -> &'static str;
    /// What it can do.
    fn specs(&self) -> PlannerSpecs;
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
    /// The c-space search's iteration cap (the certified planners).
    pub rrt_iterations: Option<usize>,
    /// Try the proof of infeasibility before the fallback (hgpp).
    pub prove_before_fallback: Option<bool>,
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

/// Every planner, the default first.
pub const REGISTRY: &[PlannerEntry] = &[
    crate::hgpp::ENTRY,
    crate::paper::ENTRY,
    crate::rrt_connect::ENTRY,
];

/// Every planner, the default first.
pub fn registry() -> &'static [PlannerEntry] {
    REGISTRY
}

/// The planner called `name`.
pub fn planner_entry(name: &str) -> Option<&'static PlannerEntry> {
    REGISTRY.iter().find(|e| e.name == name)
}

/// A planner name that is not in the registry.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("no planner is called `{name}`; the planners are {}", REGISTRY.iter().map(|e| e.name).collect::<Vec<_>>().join(", "))]
pub struct UnknownPlanner {
    /// The name given.
    pub name: String,
}

/// The registry entry named `name`, or an error that lists the names: the
/// one planner argument of the command line and the xtask.
pub fn parse_planner_name(name: &str) -> Result<&'static PlannerEntry, UnknownPlanner> {
    planner_entry(name).ok_or_else(|| UnknownPlanner {
        name: name.to_string(),
    })
}
