//! The arm: a planar serial manipulator with revolute joints, valid by
//! construction.

use geometry::Point;

use crate::format::fmt_num;
use crate::limits::{MAX_COORDINATE, MAX_LINKS};

/// A planar serial manipulator with revolute joints.
///
/// Valid by construction: [`Robot::new`] and [`RobotBuilder::build`] check
/// every parameter (at least one link and at most [`MAX_LINKS`], lengths
/// positive and finite, one width per link if any, one positive limit per
/// joint if any), and the fields are private, so a planner never has to
/// check a `Robot` again. The base is not checked here: whether it is free
/// depends on the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub(crate) base: Point,
    pub(crate) links: Vec<f64>,
    pub(crate) thickness: Vec<f64>,
    pub(crate) joint_limits: Vec<f64>,
    pub(crate) self_collision: bool,
    /// Speed limits of the joints (rad/s): empty (the default), one for
    /// every joint, or one per joint. Only trajectories read them.
    pub(crate) max_joint_velocity: Vec<f64>,
    /// Acceleration limits of the joints (rad/s²), given as the speeds are.
    pub(crate) max_joint_acceleration: Vec<f64>,
}

/// A joint's speed limit when the scene gives none, in rad/s.
pub const DEFAULT_MAX_JOINT_VELOCITY: f64 = 1.0;
/// A joint's acceleration limit when the scene gives none, in rad/s².
pub const DEFAULT_MAX_JOINT_ACCELERATION: f64 = 2.0;

/// The optional parameters of a [`Robot`] before it is checked:
/// `Robot::builder(base, links).thickness(..).joint_limits(..).build()`.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotBuilder {
    robot: Robot,
}

impl RobotBuilder {
    /// Link widths, one per link: link k is a capsule of radius
    /// `thickness[k] / 2` around its segment (empty: every link thin).
    pub fn thickness(mut self, thickness: Vec<f64>) -> Self {
        self.robot.thickness = thickness;
        self
    }

    /// Joint limits, one per joint, in radians: joint k turns within
    /// `[-limit, limit]` of its zero and moves the direct way. A limit of π
    /// or more, or `f64::INFINITY`, is a free joint (empty: every joint free).
    pub fn joint_limits(mut self, limits: Vec<f64>) -> Self {
        self.robot.joint_limits = limits;
        self
    }

    /// Whether non-adjacent links must not touch each other.
    pub fn self_collision(mut self, on: bool) -> Self {
        self.robot.self_collision = on;
        self
    }

    /// Joint speed limits in rad/s for trajectories: one value for every
    /// joint, or one per joint (empty: [`DEFAULT_MAX_JOINT_VELOCITY`]).
    pub fn max_joint_velocity(mut self, limits: Vec<f64>) -> Self {
        self.robot.max_joint_velocity = limits;
        self
    }

    /// Joint acceleration limits in rad/s², as [`Self::max_joint_velocity`]
    /// (empty: [`DEFAULT_MAX_JOINT_ACCELERATION`]).
    pub fn max_joint_acceleration(mut self, limits: Vec<f64>) -> Self {
        self.robot.max_joint_acceleration = limits;
        self
    }

    /// The robot, or every problem of its parameters.
    pub fn build(self) -> Result<Robot, RobotError> {
        let problems = self.robot.problems();
        if problems.is_empty() {
            Ok(self.robot)
        } else {
            Err(RobotError { problems })
        }
    }
}

/// One thing wrong with a robot's parameters.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RobotProblem {
    /// No link at all.
    #[error("the robot needs at least one link, the list is empty")]
    NoLinks,
    /// More than [`MAX_LINKS`] links.
    #[error("the robot has {links} links; hgpp plans arms of at most {MAX_LINKS}")]
    TooManyLinks {
        /// How many were given.
        links: usize,
    },
    /// A link length that is not positive and finite.
    #[error("link {link}: the length must be positive and finite, found {}", fmt_num(*length))]
    BadLength {
        /// The link (from 0 at the base).
        link: usize,
        /// Its length.
        length: f64,
    },
    /// A link longer than twice the largest workspace.
    #[error("link {link}: the length {} is over twice the largest workspace ({MAX_COORDINATE})", fmt_num(*length))]
    LengthTooLarge {
        /// The link.
        link: usize,
        /// Its length.
        length: f64,
    },
    /// A list of widths or limits with neither zero nor one value per link.
    #[error("the robot has {links} links but {values} values in {field}: give one per link")]
    WrongCount {
        /// `thickness` or `joint_limits`.
        field: &'static str,
        /// The number of links.
        links: usize,
        /// The number of values given.
        values: usize,
    },
    /// A width that is negative or not finite.
    #[error("link {link}: the width must be finite and not negative, found {}", fmt_num(*width))]
    BadWidth {
        /// The link.
        link: usize,
        /// Its width.
        width: f64,
    },
    /// A width over twice the largest workspace.
    #[error("link {link}: the width {} is over twice the largest workspace ({MAX_COORDINATE})", fmt_num(*width))]
    WidthTooLarge {
        /// The link.
        link: usize,
        /// Its width.
        width: f64,
    },
    /// A joint limit that is not a positive angle.
    #[error("joint {joint}: the limit must be a positive angle in radians, found {}", fmt_num(*limit))]
    BadLimit {
        /// The joint (from 0 at the base).
        joint: usize,
        /// Its limit.
        limit: f64,
    },
    /// A speed or acceleration limit that is not positive and finite.
    #[error("{}: {field} must be positive and finite, found {}", joint.map_or("every joint".to_string(), |j| format!("joint {j}")), fmt_num(*value))]
    BadRate {
        /// `max_joint_velocity` or `max_joint_acceleration`.
        field: &'static str,
        /// The joint, when the list gives one per joint.
        joint: Option<usize>,
        /// The value given.
        value: f64,
    },
    /// A list of speed or acceleration limits with neither one value nor
    /// one per joint.
    #[error(
        "the robot has {joints} joints but {values} values in {field}: give one number, or one per joint"
    )]
    WrongRateCount {
        /// `max_joint_velocity` or `max_joint_acceleration`.
        field: &'static str,
        /// The number of joints.
        joints: usize,
        /// The number of values given.
        values: usize,
    },
}

impl RobotProblem {
    /// The scene-file field the problem is about, e.g. `robot.links[2]`.
    pub fn field(&self) -> String {
        match self {
            RobotProblem::NoLinks | RobotProblem::TooManyLinks { .. } => "robot.links".into(),
            RobotProblem::BadLength { link, .. } | RobotProblem::LengthTooLarge { link, .. } => {
                format!("robot.links[{link}]")
            }
            RobotProblem::WrongCount { field, .. } => format!("robot.{field}"),
            RobotProblem::BadWidth { link, .. } | RobotProblem::WidthTooLarge { link, .. } => {
                format!("robot.thickness[{link}]")
            }
            RobotProblem::BadLimit { joint, .. } => format!("robot.joint_limits[{joint}]"),
            RobotProblem::BadRate {
                field,
                joint: Some(j),
                ..
            } => format!("robot.{field}[{j}]"),
            RobotProblem::BadRate { field, .. } | RobotProblem::WrongRateCount { field, .. } => {
                format!("robot.{field}")
            }
        }
    }
}

/// A robot that could not be built: every problem of its parameters.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}", self.problems.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))]
pub struct RobotError {
    /// The problems, never empty.
    pub problems: Vec<RobotProblem>,
}

impl Robot {
    /// An arm of thin links and free joints on `base`, without
    /// self-collision: the paper's model. See [`Robot::builder`] for widths,
    /// limits and self-collision.
    pub fn new(base: Point, links: Vec<f64>) -> Result<Robot, RobotError> {
        Robot::builder(base, links).build()
    }

    /// An arm on `base` with `links`, to be given its optional parameters
    /// and checked by [`RobotBuilder::build`].
    pub fn builder(base: Point, links: Vec<f64>) -> RobotBuilder {
        RobotBuilder {
            robot: Robot {
                base,
                links,
                thickness: Vec::new(),
                joint_limits: Vec::new(),
                self_collision: false,
                max_joint_velocity: Vec::new(),
                max_joint_acceleration: Vec::new(),
            },
        }
    }

    /// The fixed base (the scene's is in free space; a planner checks any other).
    #[inline]
    pub fn base(&self) -> Point {
        self.base
    }

    /// Link lengths from the base outwards, each positive and finite.
    #[inline]
    pub fn links(&self) -> &[f64] {
        &self.links
    }

    /// Each link's width (empty: every link thin).
    pub fn thickness(&self) -> &[f64] {
        &self.thickness
    }

    /// Each joint's limit as given (empty: every joint free); read a joint's
    /// effective limit with [`Robot::joint_limit`].
    pub fn joint_limits(&self) -> &[f64] {
        &self.joint_limits
    }

    /// Whether non-adjacent links must not touch each other.
    #[inline]
    pub fn self_collision(&self) -> bool {
        self.self_collision
    }

    /// The arm's first `m` links (at least one, at most all), with their
    /// widths and limits, on the same base: a sub-chain is a valid arm.
    pub fn first_links(&self, m: usize) -> Robot {
        let m = m.clamp(1, self.links.len());
        Robot {
            base: self.base,
            links: self.links[..m].to_vec(),
            thickness: self.thickness.iter().take(m).copied().collect(),
            joint_limits: self.joint_limits.iter().take(m).copied().collect(),
            self_collision: self.self_collision,
            max_joint_velocity: take_rates(&self.max_joint_velocity, m),
            max_joint_acceleration: take_rates(&self.max_joint_acceleration, m),
        }
    }

    /// The total arm length: the radius of the reachable disc.
    pub fn reach(&self) -> f64 {
        self.links.iter().sum()
    }

    /// The same arm on another base.
    pub fn on_base(&self, base: Point) -> Robot {
        Robot {
            base,
            ..self.clone()
        }
    }

    /// Half the width of link `k` (0 for a thin link).
    #[inline]
    pub fn link_radius(&self, k: usize) -> f64 {
        self.thickness.get(k).map_or(0.0, |w| 0.5 * w)
    }

    /// The limit of joint `k` (`f64::INFINITY` for a free joint; a limit
    /// of π or more, which allows every angle, is a free joint too, however
    /// the field was filled).
    #[inline]
    pub fn joint_limit(&self, k: usize) -> f64 {
        match self.joint_limits.get(k) {
            Some(&l) if l < std::f64::consts::PI => l,
            _ => f64::INFINITY,
        }
    }

    /// The speed limit of joint `k` in rad/s, positive and finite.
    pub fn max_velocity(&self, k: usize) -> f64 {
        rate(&self.max_joint_velocity, k, DEFAULT_MAX_JOINT_VELOCITY)
    }

    /// The acceleration limit of joint `k` in rad/s², positive and finite.
    pub fn max_acceleration(&self, k: usize) -> f64 {
        rate(
            &self.max_joint_acceleration,
            k,
            DEFAULT_MAX_JOINT_ACCELERATION,
        )
    }

    /// Whether any joint has a limit.
    pub fn has_joint_limits(&self) -> bool {
        (0..self.joint_limits.len()).any(|k| self.joint_limit(k).is_finite())
    }

    /// Whether any link has a width.
    pub fn has_thickness(&self) -> bool {
        self.thickness.iter().any(|&w| w > 0.0)
    }

    /// What is wrong with the arm's own parameters (not its base).
    fn problems(&self) -> Vec<RobotProblem> {
        let mut out = Vec::new();
        let n = self.links.len();
        if n == 0 {
            out.push(RobotProblem::NoLinks);
        }
        if n > MAX_LINKS {
            out.push(RobotProblem::TooManyLinks { links: n });
        }
        for (link, &length) in self.links.iter().enumerate().take(MAX_LINKS) {
            if !(length.is_finite() && length > 0.0) {
                out.push(RobotProblem::BadLength { link, length });
            } else if length > 2.0 * MAX_COORDINATE {
                out.push(RobotProblem::LengthTooLarge { link, length });
            }
        }
        for (field, values) in [
            ("thickness", self.thickness.len()),
            ("joint_limits", self.joint_limits.len()),
        ] {
            if values != 0 && values != n {
                out.push(RobotProblem::WrongCount {
                    field,
                    links: n,
                    values,
                });
            }
        }
        for (field, values) in [
            ("max_joint_velocity", &self.max_joint_velocity),
            ("max_joint_acceleration", &self.max_joint_acceleration),
        ] {
            if values.len() > 1 && values.len() != n {
                out.push(RobotProblem::WrongRateCount {
                    field,
                    joints: n,
                    values: values.len(),
                });
            }
            for (joint, &value) in values.iter().enumerate().take(MAX_LINKS) {
                if !(value.is_finite() && value > 0.0) {
                    out.push(RobotProblem::BadRate {
                        field,
                        joint: (values.len() > 1).then_some(joint),
                        value,
                    });
                }
            }
        }
        for (link, &width) in self.thickness.iter().enumerate().take(MAX_LINKS) {
            if !(width.is_finite() && width >= 0.0) {
                out.push(RobotProblem::BadWidth { link, width });
            } else if width > 2.0 * MAX_COORDINATE {
                out.push(RobotProblem::WidthTooLarge { link, width });
            }
        }
        for (joint, &limit) in self.joint_limits.iter().enumerate().take(MAX_LINKS) {
            if limit.is_nan() || limit <= 0.0 {
                out.push(RobotProblem::BadLimit { joint, limit });
            }
        }
        out
    }
}

/// The rates of the first `m` joints: a single value holds for all.
fn take_rates(rates: &[f64], m: usize) -> Vec<f64> {
    if rates.len() == 1 {
        rates.to_vec()
    } else {
        rates.iter().take(m).copied().collect()
    }
}

/// Joint `k`'s rate from a list of none (`default`), one or one per joint.
fn rate(rates: &[f64], k: usize, default: f64) -> f64 {
    match rates {
        [] => default,
        [one] => *one,
        many => many[k],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_robot_is_checked_when_built() {
        let base = Point::new(1.0, 1.0);
        assert!(Robot::new(base, vec![1.0, 2.0]).is_ok());
        let e = Robot::new(base, vec![]).unwrap_err();
        assert_eq!(e.problems, vec![RobotProblem::NoLinks]);
        let e = Robot::builder(base, vec![1.0, f64::NAN])
            .thickness(vec![0.1])
            .joint_limits(vec![1.0, -1.0])
            .build()
            .unwrap_err();
        assert_eq!(e.problems.len(), 3, "{e}");
        assert_eq!(e.problems[0].field(), "robot.links[1]");
        assert_eq!(e.problems[1].field(), "robot.thickness");
        assert_eq!(e.problems[2].field(), "robot.joint_limits[1]");
        assert!(
            e.to_string()
                .contains("link 1: the length must be positive")
        );
    }

    #[test]
    fn limits_of_pi_or_more_are_free_joints() {
        let r = Robot::builder(Point::new(0.0, 0.0), vec![1.0, 1.0])
            .joint_limits(vec![4.0, 1.0])
            .build()
            .unwrap();
        assert!(r.joint_limit(0).is_infinite());
        assert_eq!(r.joint_limit(1), 1.0);
        assert!(r.has_joint_limits());
    }

    #[test]
    fn speed_and_acceleration_limits_take_one_value_or_one_per_joint() {
        let base = Point::new(0.0, 0.0);
        let r = Robot::builder(base, vec![1.0, 1.0, 1.0])
            .max_joint_velocity(vec![0.5])
            .max_joint_acceleration(vec![1.0, 2.0, 3.0])
            .build()
            .unwrap();
        assert_eq!([r.max_velocity(0), r.max_velocity(2)], [0.5, 0.5]);
        assert_eq!(r.max_acceleration(1), 2.0);
        let plain = Robot::new(base, vec![1.0]).unwrap();
        assert_eq!(plain.max_velocity(0), DEFAULT_MAX_JOINT_VELOCITY);
        assert_eq!(plain.max_acceleration(0), DEFAULT_MAX_JOINT_ACCELERATION);
        let e = Robot::builder(base, vec![1.0, 1.0, 1.0])
            .max_joint_velocity(vec![0.0])
            .max_joint_acceleration(vec![1.0, f64::INFINITY])
            .build()
            .unwrap_err();
        let fields: Vec<String> = e.problems.iter().map(RobotProblem::field).collect();
        assert_eq!(
            fields,
            [
                "robot.max_joint_velocity",
                "robot.max_joint_acceleration",
                "robot.max_joint_acceleration[1]"
            ],
            "{e}"
        );
        assert!(
            e.to_string()
                .contains("every joint: max_joint_velocity must be positive and finite, found 0"),
            "{e}"
        );
    }
}
