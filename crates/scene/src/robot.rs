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
}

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
}
