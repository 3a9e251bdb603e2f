//! What to plan and when to stop: a [`Problem`] (an arm, where it starts,
//! the goal), a [`Stop`] condition, and why a problem is refused
//! ([`QueryError`]).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use geometry::Point;
use scene::{PointProblem, Query, Robot, fmt_num};
use validity::Collision;

use crate::gpp::GppError;

/// Where the arm starts.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// An end-effector point: the planner solves the inverse kinematics.
    Point(Point),
    /// A joint configuration (relative angles, radians).
    Configuration(Vec<f64>),
}

/// A motion-planning problem: an arm (its base may differ from the
/// scene's), where it starts, and the end-effector goal, or the joint
/// configuration the arm must end in.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The arm.
    pub robot: Robot,
    /// Where it starts.
    pub start: Start,
    /// Where the end effector must end (with a goal configuration, its end
    /// effector: the planners take it from the configuration).
    pub goal: Point,
    /// The joint configuration (relative angles, radians) the arm must end
    /// in, if any: the certified planners end exactly there; the paper's
    /// refuses it.
    pub goal_configuration: Option<Vec<f64>>,
}

impl Problem {
    /// From the end-effector point `query.start` to `query.goal`.
    pub fn from_query(robot: Robot, query: Query) -> Self {
        Problem {
            robot,
            start: Start::Point(query.start),
            goal: query.goal,
            goal_configuration: None,
        }
    }

    /// From the joint configuration `start` to the end-effector point `goal`.
    pub fn from_configuration(robot: Robot, start: Vec<f64>, goal: Point) -> Self {
        Problem {
            robot,
            start: Start::Configuration(start),
            goal,
            goal_configuration: None,
        }
    }

    /// From `start` to the joint configuration `goal_config`; the goal point
    /// is its end effector (NaN while the configuration is malformed: the
    /// planners check it first, and refuse it with its [`QueryError`]).
    pub fn to_configuration(robot: Robot, start: Start, goal_config: Vec<f64>) -> Self {
        let well_formed =
            goal_config.len() == robot.dof() && goal_config.iter().all(|a| a.is_finite());
        let goal = if well_formed {
            robot.end_effector(&goal_config)
        } else {
            Point::new(f64::NAN, f64::NAN)
        };
        Problem {
            robot,
            start,
            goal,
            goal_configuration: Some(goal_config),
        }
    }
}

/// When a planner must stop: a deadline, a cancellation flag, both or
/// neither. A plan that stops reports [`crate::PlanFailure::TimeLimit`]. The
/// deadline is checked throughout (class searches, c-space searches, before
/// each class); the flag where a planner moves from one stage to the next.
/// With a deadline, the certified planners' c-space search runs until it
/// (no iteration cap unless one is configured, see
/// [`crate::RrtConfig::max_iterations`]); without one, it stops after
/// [`crate::RrtConfig::ITERATIONS_WITHOUT_DEADLINE`] iterations.
#[derive(Clone, Debug, Default)]
pub struct Stop {
    deadline: Option<Instant>,
    cancel: Option<Arc<AtomicBool>>,
}

impl Stop {
    /// Never stop early (budgets in iterations still end a search: the
    /// c-space search's is [`crate::RrtConfig::ITERATIONS_WITHOUT_DEADLINE`]).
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
    /// A query point is farther from the base than the arm reaches, by
    /// more than the planner's goal tolerance (within it, the arm
    /// stretched toward the point counts as there).
    #[error(
        "the {what} is out of reach: it is {} from the base, and the arm reaches {} (within {} of it)",
        fmt_num(round3(*distance)),
        fmt_num(*reach),
        fmt_num(*tolerance)
    )]
    OutOfReach {
        /// Which point.
        what: &'static str,
        /// Its distance from the base.
        distance: f64,
        /// The arm's reach.
        reach: f64,
        /// How close the planner must come to the point.
        tolerance: f64,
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
    /// An angle of the start configuration larger than
    /// [`scene::MAX_START_ANGLE`] either way (the scene's rule too).
    #[error(
        "angle {joint} of the start configuration is {}; start angles are at most {} rad either way",
        fmt_num(*angle),
        fmt_num(scene::MAX_START_ANGLE)
    )]
    StartAngleTooLarge {
        /// The joint.
        joint: usize,
        /// Its angle as given.
        angle: f64,
    },
    /// An angle of the start configuration is beyond its joint's limit.
    #[error(
        "the start configuration turns joint {joint} to {}, beyond its limit ±{}",
        fmt_num(*angle),
        fmt_num(*limit)
    )]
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
    /// A goal configuration with another number of angles than joints.
    #[error("the goal configuration has {angles} angles but the robot has {joints} joints")]
    GoalAngles {
        /// Angles given.
        angles: usize,
        /// The robot's joints.
        joints: usize,
    },
    /// An angle of the goal configuration is NaN or infinite.
    #[error("angle {joint} of the goal configuration is not finite")]
    GoalNotFinite {
        /// The joint.
        joint: usize,
    },
    /// An angle of the goal configuration is beyond its joint's limit.
    #[error("the goal configuration turns joint {joint} to {angle}, beyond its limit ±{limit}")]
    GoalBeyondLimit {
        /// The joint.
        joint: usize,
        /// Its angle (wrapped into one turn).
        angle: f64,
        /// Its limit.
        limit: f64,
    },
    /// The goal configuration collides.
    #[error("the goal configuration collides: {0}")]
    GoalCollides(Collision),
    /// The planner takes only an end-effector goal.
    #[error(
        "the {planner} planner plans to an end-effector goal only: give a goal point, or use another planner"
    )]
    GoalConfigurationNotAccepted {
        /// The planner's name.
        planner: &'static str,
    },
}

/// `x` rounded to three decimals, as a distance is shown.
fn round3(x: f64) -> f64 {
    if x.abs() < 1e12 {
        (x * 1e3).round() / 1e3
    } else {
        x
    }
}
