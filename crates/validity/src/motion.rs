//! Joint-space motions between configurations: the straight interpolation,
//! each free joint the shorter way round and each limited one the direct
//! way ([`Robot::joint_step`]), and its sampled collision check.

use crate::collision::CollisionChecker;
use scene::Robot;
use scene::angle_difference;

/// Whether the straight joint-space motion from `a` to `b` (each joint as
/// [`Robot::joint_step`] moves it) stays within the joint limits and is collision-free when checked at steps of at most
/// `step` radians of the largest joint change (both ends included).
pub fn motion_is_free(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    a: &[f64],
    b: &[f64],
    step: f64,
) -> bool {
    if !(robot.within_limits(a) && robot.within_limits(b)) {
        return false;
    }
    let deltas = robot.joint_steps(a, b);
    let largest = deltas.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
    let steps = ((largest / step.max(1e-6)).ceil() as usize).max(1);
    let mut angles = vec![0.0; a.len()];
    let mut pts = Vec::with_capacity(a.len() + 1);
    (0..=steps).all(|i| {
        let t = i as f64 / steps as f64;
        for ((x, &start), &d) in angles.iter_mut().zip(a).zip(&deltas) {
            *x = start + t * d;
        }
        robot.joint_points_into(&angles, &mut pts);
        !checker.collides(&pts)
    })
}

/// The mean absolute change of each joint between consecutive configurations
/// (the paper's "joint variation", Fig. 11). Empty for fewer than two.
pub fn mean_joint_variation(configurations: &[Vec<f64>]) -> Vec<f64> {
    let Some(first) = configurations.first() else {
        return Vec::new();
    };
    let steps = configurations.len().saturating_sub(1);
    if steps == 0 {
        return Vec::new();
    }
    let mut sum = vec![0.0; first.len()];
    for w in configurations.windows(2) {
        for (j, s) in sum.iter_mut().enumerate() {
            *s += angle_difference(w[0][j], w[1][j]).abs();
        }
    }
    sum.iter().map(|s| s / steps as f64).collect()
}

/// Whether joint-space linear interpolation between consecutive
/// configurations, each joint along its shorter way round, is collision-free
/// when checked at steps of at most `step` radians of the largest joint change.
pub fn continuous_valid(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    configurations: &[Vec<f64>],
    step: f64,
) -> bool {
    configurations
        .windows(2)
        .all(|w| motion_is_free(robot, checker, &w[0], &w[1], step))
}
