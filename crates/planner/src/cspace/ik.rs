//! Fast inverse kinematics by cyclic coordinate descent (CCD), with random
//! restarts until a collision-free solution turns up.
//!
//! CCD turns one joint at a time, from the tip to the base, so that the
//! end effector points at the target from that joint: each turn is the exact
//! minimiser of the distance over that joint. For redundant planar arms it
//! converges in a few sweeps, costs O(n²) trigonometry per sweep and, started
//! from a given configuration, moves the joints little: the same property the
//! paper gets from reusing the GA's population.

use geometry::Point;
use rand::{Rng, RngExt};

use crate::collision::CollisionChecker;
use crate::kinematics::wrap;
use crate::scene::Robot;

/// Parameters of the CCD solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CcdConfig {
    /// Stop when the end effector is this close to the target.
    pub tolerance: f64,
    /// Sweeps (tip to base) per solve.
    pub max_sweeps: usize,
    /// Random restarts before giving up on a collision-free solution.
    pub restarts: usize,
}

impl Default for CcdConfig {
    fn default() -> Self {
        CcdConfig {
            tolerance: 1e-4,
            max_sweeps: 60,
            restarts: 400,
        }
    }
}

/// Runs CCD on `q` toward `target`; returns the final end-effector distance.
///
/// A turn of joint j moves only the joints beyond it, so one forward
/// kinematics per sweep gives every pivot, and the tip is carried along by
/// each turn: O(n) per sweep.
pub fn ccd(robot: &Robot, target: Point, q: &mut [f64], config: &CcdConfig) -> f64 {
    let n = robot.dof();
    let mut points = Vec::with_capacity(n + 1);
    let mut distance = (robot.end_effector(q) - target).norm();
    for _ in 0..config.max_sweeps {
        if distance < config.tolerance {
            break;
        }
        robot.joint_points_into(q, &mut points);
        let mut tip = points[n];
        for j in (0..n).rev() {
            let pivot = points[j];
            let (u, v) = (tip - pivot, target - pivot);
            let turn = (u.x * v.y - u.y * v.x).atan2(u.dot(&v));
            if turn.is_finite() && turn != 0.0 {
                q[j] = wrap(q[j] + turn);
                let (s, c) = turn.sin_cos();
                tip = pivot + geometry::Vector2::new(c * u.x - s * u.y, s * u.x + c * u.y);
            }
        }
        let before = distance;
        // The exact tip, from the wrapped angles (no drift from the updates).
        distance = (robot.end_effector(q) - target).norm();
        if distance > before * (1.0 - 1e-9) && distance > config.tolerance {
            // Stalled (the target is out of reach from here).
            break;
        }
    }
    distance
}

/// A collision-free configuration with the end effector within
/// `config.tolerance` of `target`: CCD first from `near` (if given, so the
/// solution stays close to it), then from random configurations drawn from
/// `rng`, up to `config.restarts` times.
pub fn free_ik<R: Rng + ?Sized>(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    target: Point,
    near: Option<&[f64]>,
    config: &CcdConfig,
    rng: &mut R,
) -> Option<Vec<f64>> {
    let n = robot.dof();
    let mut q = vec![0.0; n];
    let mut points = Vec::with_capacity(n + 1);
    for attempt in 0..=config.restarts {
        match (attempt, near) {
            (0, Some(start)) => q.copy_from_slice(start),
            (0, None) => continue,
            _ => q.iter_mut().for_each(|x| *x = random_angle(rng)),
        }
        if ccd(robot, target, &mut q, config) < config.tolerance {
            robot.joint_points_into(&q, &mut points);
            if !checker.collides(&points) {
                return Some(q);
            }
        }
    }
    None
}

/// A uniformly random angle in `[-π, π)`.
pub fn random_angle<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::CollisionOptions;
    use crate::scene::Scene;
    use rand::SeedableRng;

    #[test]
    fn ccd_reaches_points_inside_the_reach_of_a_redundant_arm() {
        let s = Scene::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/narrow-passage.ron"
        ))
        .unwrap();
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let q = s.query().unwrap();
        for target in [q.start, q.goal] {
            let sol = free_ik(s.robot(), &c, target, None, &CcdConfig::default(), &mut rng)
                .expect("a solution");
            let tip = s.robot().end_effector(&sol);
            assert!((tip - target).norm() < 1e-4);
            assert!(!c.collides(&s.robot().joint_points(&sol)));
        }
    }

    #[test]
    fn wrap_keeps_angles_in_one_turn() {
        for x in [-10.0, -3.2, 0.0, 3.1, 3.2, 7.0] {
            let w = wrap(x);
            assert!((-std::f64::consts::PI..std::f64::consts::PI).contains(&w));
            assert!(
                ((x - w) / std::f64::consts::TAU).fract().abs() < 1e-9
                    || ((x - w) / std::f64::consts::TAU).fract().abs() > 1.0 - 1e-9
            );
        }
    }
}
