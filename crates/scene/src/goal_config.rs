//! The check of a scene's goal configuration (`query.goal_config`): the
//! start configuration's rules, and a goal point given beside it must be
//! where it puts the end effector.

use geometry::Point;

use crate::angles::wrap;
use crate::format::{fmt_num, fmt_point};
use crate::robot::Robot;

/// How far a goal point given beside a goal configuration may be from its
/// end effector: rounding only, as for a start point beside a start
/// configuration (the two name one goal, and the planner ends at the
/// configuration).
const AGREEMENT: f64 = 1e-6;

/// Checks a goal configuration against the robot (`links` as given; the
/// robot itself when valid) and the goal point given beside it. With
/// everything else valid (`ok`), gives the configuration and its end
/// effector, the query's goal.
pub(crate) fn check(
    angles: Vec<f64>,
    given: Option<Point>,
    links: usize,
    robot: Option<&Robot>,
    ok: bool,
    report: &mut impl FnMut(&str, String),
) -> Option<(Vec<f64>, Point)> {
    if angles.len() != links || angles.iter().any(|a| !a.is_finite()) {
        report(
            "query.goal_config",
            format!(
                "the goal configuration needs {links} finite angles (one per link), found {}",
                angles.len()
            ),
        );
        return None;
    }
    let robot = robot?;
    if let Some(k) = (0..angles.len()).find(|&k| wrap(angles[k]).abs() > robot.joint_limit(k)) {
        report(
            "query.goal_config",
            format!(
                "the goal configuration turns joint {k} to {}, beyond its limit ±{}",
                fmt_num(angles[k]),
                fmt_num(robot.joint_limit(k))
            ),
        );
        return None;
    }
    if !ok {
        return None;
    }
    let tip = robot.end_effector(&angles);
    match given {
        Some(p) if (p - tip).norm() > AGREEMENT => {
            report(
                "query.goal",
                format!(
                    "the query goal {} is not where the goal configuration puts the end effector, {}",
                    fmt_point(p),
                    fmt_point(tip)
                ),
            );
            None
        }
        _ => Some((angles, tip)),
    }
}
