//! An independent re-check of a whole path, whoever planned it: every
//! configuration in the arm's joint space and free, the first at the start
//! and the last at the goal, and every motion between consecutive
//! configurations, *interpolated linearly* (each joint at a constant rate
//! from one angle to the next, as a controller runs it), both certified
//! and sampled finely. `hgpp verify` and `hgpp render --config` report
//! what it finds.
//!
//! The certificate ([`certify_motion`]) proves the motion each free joint
//! takes the shorter way round; a linear step of a free joint of π or more
//! is another motion, so such a step is certified in pieces short enough
//! that both are the same.

use geometry::Point;
use scene::{Robot, fmt_num};

use crate::certify::{MotionCertificate, certify_motion};
use crate::collision::{Collision, CollisionChecker};

/// The largest angle (radians, either sign) a configuration may have:
/// about 160 turns, far more than an unwrapped path winds, and well within
/// the range where the forward kinematics' sine is exact (see
/// [`scene::sin_cos_fast`]).
pub const MAX_ANGLE: f64 = 1000.0;

/// Where the path must begin and end: the end effector of its first
/// configuration within `tolerance` of `start`, of its last of `goal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathEnds {
    /// The start point.
    pub start: Point,
    /// The goal point.
    pub goal: Point,
    /// The largest distance allowed from either.
    pub tolerance: f64,
}

/// Why one configuration is not a free configuration of the arm.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigurationProblem {
    /// It has the wrong number of angles.
    #[error("it has {found} angles, the arm has {expected} joints")]
    WrongLength {
        /// Angles given.
        found: usize,
        /// The arm's joints.
        expected: usize,
    },
    /// An angle is NaN or infinite.
    #[error("joint {joint}'s angle is not finite")]
    NotFinite {
        /// The joint (from 0).
        joint: usize,
    },
    /// An angle is more than [`MAX_ANGLE`] from zero: forward kinematics
    /// is exact only within a range.
    #[error("joint {joint}'s angle {} is more than {} rad from 0", fmt_num(*angle), fmt_num(MAX_ANGLE))]
    TooLarge {
        /// The joint (from 0).
        joint: usize,
        /// Its angle.
        angle: f64,
    },
    /// A limited joint is beyond its limit.
    #[error("joint {joint} is at {} rad, beyond its limit ±{}", fmt_num(*angle), fmt_num(*limit))]
    BeyondLimit {
        /// The joint (from 0).
        joint: usize,
        /// Its angle.
        angle: f64,
        /// Its limit.
        limit: f64,
    },
    /// The arm collides there.
    #[error("{0}")]
    Collides(Collision),
}

/// The first thing wrong with a path.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PathFailure {
    /// There are no configurations.
    #[error("the path has no configurations")]
    Empty,
    /// A configuration is not a free configuration of the arm.
    #[error("configuration {index}: {problem}")]
    Configuration {
        /// Which (from 0).
        index: usize,
        /// What is wrong.
        problem: ConfigurationProblem,
    },
    /// The first configuration does not put the end effector at the start.
    #[error(
        "the first configuration puts the end effector at ({:.4}, {:.4}), {distance:.4} from the start ({:.4}, {:.4}); the tolerance is {tolerance}",
        tip.x, tip.y, point.x, point.y
    )]
    MissesStart {
        /// Where the end effector is.
        tip: Point,
        /// The start.
        point: Point,
        /// How far apart.
        distance: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// The last configuration does not put the end effector at the goal.
    #[error(
        "the last configuration puts the end effector at ({:.4}, {:.4}), {distance:.4} from the goal ({:.4}, {:.4}); the tolerance is {tolerance}",
        tip.x, tip.y, point.x, point.y
    )]
    MissesGoal {
        /// Where the end effector is.
        tip: Point,
        /// The goal.
        point: Point,
        /// How far apart.
        distance: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// A sample of a motion collides.
    #[error("motion {motion} (configuration {motion} to {}) collides at t = {t:.4}: {collision}", motion + 1)]
    MotionCollides {
        /// Which motion (from 0: configuration `motion` to `motion + 1`).
        motion: usize,
        /// Where along it, in [0, 1].
        t: f64,
        /// What collides.
        collision: Collision,
    },
    /// A motion that no sample finds colliding, but whose certificate
    /// does not hold (it grazes an obstacle, or the proof ran out of steps).
    #[error(
        "motion {motion} (configuration {motion} to {}) is not certified: no sample collides, but the proof stops {min_clearance:.2e} from a collision after {steps} steps",
        motion + 1
    )]
    MotionNotCertified {
        /// Which motion.
        motion: usize,
        /// The smallest clearance bound the proof met.
        min_clearance: f64,
        /// Its advancement steps.
        steps: usize,
    },
}

/// What checking a path found.
#[derive(Clone, Debug, PartialEq)]
pub struct PathCheck {
    /// The first failure, or `None` when every check passed.
    pub failure: Option<PathFailure>,
    /// The certificate of each motion checked, in order (up to the failing
    /// one, which is included when it was certified at all).
    pub certificates: Vec<MotionCertificate>,
    /// Configurations sampled along the motions.
    pub samples: usize,
}

impl PathCheck {
    /// Whether every check passed.
    pub fn passed(&self) -> bool {
        self.failure.is_none()
    }
}

/// What is wrong with `angles` as a configuration of `robot`, if anything.
pub fn configuration_problem(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    angles: &[f64],
) -> Option<ConfigurationProblem> {
    if angles.len() != robot.dof() {
        return Some(ConfigurationProblem::WrongLength {
            found: angles.len(),
            expected: robot.dof(),
        });
    }
    if let Some(joint) = angles.iter().position(|a| !a.is_finite()) {
        return Some(ConfigurationProblem::NotFinite { joint });
    }
    if let Some(joint) = angles.iter().position(|a| a.abs() > MAX_ANGLE) {
        return Some(ConfigurationProblem::TooLarge {
            joint,
            angle: angles[joint],
        });
    }
    if let Some(joint) = (0..angles.len()).find(|&k| angles[k].abs() > robot.joint_limit(k)) {
        return Some(ConfigurationProblem::BeyondLimit {
            joint,
            angle: angles[joint],
            limit: robot.joint_limit(joint),
        });
    }
    checker
        .explain(&robot.joint_points(angles))
        .map(ConfigurationProblem::Collides)
}

/// Checks `path` (configurations interpolated linearly) for `robot`: each
/// configuration, the ends when `ends` is given, then each motion, sampled
/// so that no joint moves more than `step` radians between samples and
/// certified. Stops at the first failure.
pub fn check_path(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    path: &[Vec<f64>],
    ends: Option<PathEnds>,
    step: f64,
) -> PathCheck {
    let mut check = PathCheck {
        failure: None,
        certificates: Vec::new(),
        samples: 0,
    };
    check.failure = first_failure(robot, checker, path, ends, step, &mut check);
    check
}

fn first_failure(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    path: &[Vec<f64>],
    ends: Option<PathEnds>,
    step: f64,
    check: &mut PathCheck,
) -> Option<PathFailure> {
    let (Some(first), Some(last)) = (path.first(), path.last()) else {
        return Some(PathFailure::Empty);
    };
    for (index, q) in path.iter().enumerate() {
        if let Some(problem) = configuration_problem(robot, checker, q) {
            return Some(PathFailure::Configuration { index, problem });
        }
    }
    if let Some(ends) = ends {
        let (tip, distance) = tip_distance(robot, first, ends.start);
        if distance > ends.tolerance {
            return Some(PathFailure::MissesStart {
                tip,
                point: ends.start,
                distance,
                tolerance: ends.tolerance,
            });
        }
        let (tip, distance) = tip_distance(robot, last, ends.goal);
        if distance > ends.tolerance {
            return Some(PathFailure::MissesGoal {
                tip,
                point: ends.goal,
                distance,
                tolerance: ends.tolerance,
            });
        }
    }
    for (motion, w) in path.windows(2).enumerate() {
        if let Some((t, collision)) =
            first_sampled_collision(robot, checker, &w[0], &w[1], step, check)
        {
            return Some(PathFailure::MotionCollides {
                motion,
                t,
                collision,
            });
        }
        let certificate = certify_linear(robot, checker, &w[0], &w[1]);
        check.certificates.push(certificate);
        if !certificate.certified {
            return Some(PathFailure::MotionNotCertified {
                motion,
                min_clearance: certificate.min_clearance,
                steps: certificate.steps,
            });
        }
    }
    None
}

/// The end effector of `q` and its distance to `p`.
fn tip_distance(robot: &Robot, q: &[f64], p: Point) -> (Point, f64) {
    let tip = robot.end_effector(q);
    (tip, (tip - p).norm())
}

/// The first sample of the linear motion from `a` to `b` that collides
/// (its t and what collides), sampled so that no joint moves more than
/// `step` between samples, both ends included.
fn first_sampled_collision(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    a: &[f64],
    b: &[f64],
    step: f64,
    check: &mut PathCheck,
) -> Option<(f64, Collision)> {
    let largest = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((y - x).abs()));
    let steps = ((largest / step.max(1e-9)).ceil() as usize).max(1);
    let mut q = vec![0.0; a.len()];
    let mut points = Vec::with_capacity(a.len() + 1);
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        for ((x, &from), &to) in q.iter_mut().zip(a).zip(b) {
            *x = from + t * (to - from);
        }
        robot.joint_points_into(&q, &mut points);
        check.samples += 1;
        if let Some(collision) = checker.explain(&points) {
            return Some((t, collision));
        }
    }
    None
}

/// The longest linear step of a free joint certified in one piece: below
/// π, so the shorter way round that [`certify_motion`] proves is the linear one.
const MAX_PIECE: f64 = 3.0;

/// The certificate of the linear motion from `a` to `b`: [`certify_motion`]
/// of pieces in which no free joint moves [`MAX_PIECE`] or more (limited
/// joints move the direct way in both), their steps added up.
pub fn certify_linear(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    a: &[f64],
    b: &[f64],
) -> MotionCertificate {
    let largest_free = (0..a.len().min(b.len()))
        .filter(|&k| robot.joint_limit(k).is_infinite())
        .fold(0.0f64, |m, k| m.max((b[k] - a[k]).abs()));
    let pieces = ((largest_free / MAX_PIECE).ceil() as usize).max(1);
    let at = |i: usize| -> Vec<f64> {
        let t = i as f64 / pieces as f64;
        a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect()
    };
    let mut total = MotionCertificate {
        certified: true,
        min_clearance: f64::INFINITY,
        steps: 0,
    };
    for i in 0..pieces {
        let (from, to) = if i + 1 == pieces {
            (at(i), b.to_vec())
        } else {
            (at(i), at(i + 1))
        };
        let c = certify_motion(robot, checker, &from, &to);
        total.steps += c.steps;
        total.min_clearance = total.min_clearance.min(c.min_clearance);
        if !c.certified {
            total.certified = false;
            return total;
        }
    }
    total
}
