//! The joint-space metric of the c-space tools: each joint's motion the
//! way [`Robot::joint_step`] makes it (the shorter way round for a free
//! joint, the direct way for a limited one), summed over the joints.

use scene::Robot;
use scene::angle_difference;

/// The joint-space metric of `robot`: the sum of the joints' motions, each
/// the way [`Robot::joint_step`] moves it (the shorter way round for a free
/// joint: OMPL's compound SO(2) metric).
pub(crate) fn distance(robot: &Robot, a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(k, (&x, &y))| step(robot, k, x, y).abs())
        .sum()
}

/// [`Robot::joint_step`], with the circle's case by [`circle_difference`].
#[inline]
pub(crate) fn step(robot: &Robot, k: usize, a: f64, b: f64) -> f64 {
    if robot.joint_limit(k).is_finite() {
        b - a
    } else {
        circle_difference(a, b)
    }
}

/// [`angle_difference`] without a division for the common case: angles
/// within a few turns of each other (tree nodes are wrapped into one turn).
#[inline]
fn circle_difference(a: f64, b: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let d = b - a;
    if d > PI && d <= 3.0 * PI {
        d - TAU
    } else if d <= -PI && d > -3.0 * PI {
        d + TAU
    } else if d.abs() <= PI {
        d
    } else {
        angle_difference(a, b)
    }
}
