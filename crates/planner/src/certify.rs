//! Certified joint-space motions: a proof, not a sampled check, that the
//! straight interpolation between two configurations (each joint the shorter
//! way round) is collision-free for every t in [0, 1].
//!
//! The proof is conservative advancement. At the current t it takes, for
//! every link k, a lower bound `c_k` on its clearance (to the walls, to the
//! obstacles, and with self-collision on to every non-adjacent link), and an
//! upper bound on how fast any point of link k can move with t:
//! `M_k = Σ_{i ≤ k} |Δθ_i| · R_ik`, where `R_ik = l_i + … + l_k` bounds the
//! distance from joint i to any point of link k in every configuration. No
//! point of link k can then travel `c_k` before `t + c_k / M_k`, so the
//! motion is free up to `t + min_k c_k / M_k` (for a pair of links, the sum of
//! their speeds against their distance). It advances by that step until it
//! passes t = 1; if the step falls below [`MIN_STEP`] (the motion grazes an
//! obstacle) or more than [`MAX_STEPS`] are needed, the motion is not
//! certified.
//!
//! Clearances are taken in the collision checker's own terms: a joint within
//! `r + EPS` of a wall collides, a link within `r + EPS` of an obstacle
//! collides (r the link radius; the thin-link tests are fuzzy by a few EPS),
//! so the margins subtract `r + 4 EPS`. Non-finite angles are refused, and
//! the start is wrapped into one turn first.

use geometry::tolerance::EPS;
use geometry::{Point, Segment};

use crate::collision::CollisionChecker;
use crate::kinematics::wrap;
use crate::scene::Robot;

/// Steps of t below this mean the motion grazes an obstacle: not certified.
pub const MIN_STEP: f64 = 1e-5;
/// At most this many advancement steps per motion, per six joints (a long
/// chain's speed bound grows with its length, so its steps shrink: a
/// 30-link arm gets five times the budget of the paper's six-link one).
pub const MAX_STEPS: usize = 5_000;

/// The step budget of a motion of an arm of `dof` joints.
fn max_steps(dof: usize) -> usize {
    MAX_STEPS * dof.div_ceil(6).max(1)
}

/// The certificate of one joint-space motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionCertificate {
    /// Whether the whole motion is proven collision-free.
    pub certified: bool,
    /// The smallest clearance bound at the configurations where the
    /// advancement stopped (0 when one collides). Between them the arm may
    /// come closer, but by construction never to an obstacle.
    pub min_clearance: f64,
    /// Advancement steps taken.
    pub steps: usize,
}

/// Certifies the straight joint-space motion from `a` to `b`, each joint
/// as [`Robot::joint_step`] moves it: the shorter way round for a free joint,
/// the direct way for a limited one. A configuration beyond a limit is refused.
pub fn certify_motion(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    a: &[f64],
    b: &[f64],
) -> MotionCertificate {
    let n = robot.dof();
    let refused = MotionCertificate {
        certified: false,
        min_clearance: 0.0,
        steps: 0,
    };
    if a.len() != n || b.len() != n || a.iter().chain(b).any(|x| !x.is_finite()) {
        return refused;
    }
    // Outside the joint space is no motion of the arm; within it, the
    // direct interpolation of limited joints stays within their limits.
    if !(robot.within_limits(a) && robot.within_limits(b)) {
        return refused;
    }
    // One turn: huge angles would make the interpolated arm inexact
    // (limited joints are within one turn already).
    let a: Vec<f64> = a.iter().map(|&x| wrap(x)).collect();
    let a = a.as_slice();
    let deltas = robot.joint_steps(a, b);
    // Speed bound of each link: Σ_{i ≤ k} |Δθ_i| · (l_i + … + l_k).
    let speed: Vec<f64> = (0..n)
        .map(|k| {
            (0..=k)
                .map(|i| deltas[i].abs() * robot.links[i..=k].iter().sum::<f64>())
                .sum()
        })
        .collect();
    let mut angles = a.to_vec();
    let mut points: Vec<Point> = Vec::with_capacity(n + 1);
    // A colliding end, or a colliding configuration halfway, is the common
    // way to fail: look for one at a few points before advancing (a
    // collision found is a proof of failure; advancing toward it would
    // take ever smaller steps).
    let collides_at = |t: f64, angles: &mut Vec<f64>, points: &mut Vec<Point>| {
        for ((x, &start), &d) in angles.iter_mut().zip(a).zip(&deltas) {
            *x = start + t * d;
        }
        robot.joint_points_into(angles, points);
        checker.collides(points)
    };
    let collision = |steps| MotionCertificate { steps, ..refused };
    for t in [1.0, 0.5, 0.25, 0.75] {
        if collides_at(t, &mut angles, &mut points) {
            return collision(0);
        }
    }
    // The start must be free (the probes did not look at it); from a free
    // configuration no link can enter an obstacle without first closing its
    // clearance, which the bounds below forbid.
    if collides_at(0.0, &mut angles, &mut points) {
        return collision(0);
    }
    let options = checker.options();
    // The checker's thin-link tests are fuzzy by a few EPS (inflated boxes,
    // near-collinear touching), so each link's margin is its radius and 4 EPS.
    let margins: Vec<f64> = (0..n).map(|k| checker.link_radius(k) + 4.0 * EPS).collect();
    let ws = checker.workspace();
    // One bound per link (against walls and obstacles) and, with
    // self-collision, one per pair of non-adjacent links; each is proven
    // free up to its own `until`. A step goes to the earliest `until` and
    // renews only the bounds that end there: a link far from everything
    // keeps its long certificate while one near an obstacle takes small
    // steps, so a motion costs about one clearance per step, not one per
    // link.
    let pairs: Vec<(usize, usize)> = if options.self_collision {
        (0..n)
            .flat_map(|j| (j + 2..n).map(move |k| (j, k)))
            .collect()
    } else {
        Vec::new()
    };
    let mut until = vec![0.0_f64; n + pairs.len()];
    let mut min_clearance = f64::INFINITY;
    let mut t = 0.0_f64;
    let budget = max_steps(n);
    for steps in 1..=budget {
        if steps > 1 {
            for ((x, &start), &d) in angles.iter_mut().zip(a).zip(&deltas) {
                *x = start + t * d;
            }
            robot.joint_points_into(&angles, &mut points);
        }
        let remaining = 1.0 - t;
        for (b, end) in until.iter_mut().enumerate() {
            if *end > t {
                continue;
            }
            let (c, speed) = if b < n {
                let k = b;
                let link = Segment::new(points[k], points[k + 1]);
                let margin = margins[k];
                // Walls: the workspace is convex, so a link whose end
                // points are inside (by its radius) is inside; both move no
                // faster than the link. (The base of link 0 is fixed, and
                // a thin link's checker tests only its far joint, so the
                // near one counts only for capsules.)
                let wall_of = |p: Point| p.x.min(p.y).min(ws.width - p.x).min(ws.height - p.y);
                let tip = points[k + 1];
                let wall = if margin > 4.0 * EPS {
                    wall_of(tip).min(wall_of(points[k]))
                } else {
                    wall_of(tip)
                };
                // Obstacles farther than this link can travel in the rest
                // of the motion need no exact distance.
                let reach = speed[k] * remaining + margin;
                let obstacle = checker.obstacles().segment_clearance(&link, reach + 1.0);
                (wall.min(obstacle) - margin, speed[k])
            } else {
                let (j, k) = pairs[b - n];
                let d = geometry::segment_distance(
                    &Segment::new(points[j], points[j + 1]),
                    &Segment::new(points[k], points[k + 1]),
                ) - checker.link_radius(j)
                    - checker.link_radius(k)
                    - EPS;
                (d, speed[j] + speed[k])
            };
            min_clearance = min_clearance.min(c);
            let step = if speed > 0.0 {
                c / speed
            } else {
                f64::INFINITY
            };
            if step.is_nan() || step < MIN_STEP || c <= 0.0 {
                // The motion grazes an obstacle here (or the bound is lost).
                return MotionCertificate {
                    certified: false,
                    min_clearance,
                    steps,
                };
            }
            *end = t + step;
        }
        let next = until.iter().fold(f64::INFINITY, |m, &u| m.min(u));
        if next > 1.0 {
            // No bound ends before t = 1 (strictly): free throughout.
            return MotionCertificate {
                certified: true,
                min_clearance,
                steps,
            };
        }
        t = next;
    }
    MotionCertificate {
        certified: false,
        min_clearance,
        steps: budget,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::CollisionOptions;
    use crate::scene::Scene;
    use geometry::{Polygon, Workspace, pt};

    fn checker_scene(obstacles: Vec<Polygon>, links: Vec<f64>) -> Scene {
        Scene::new(
            "certify",
            Workspace::new(40.0, 40.0),
            obstacles,
            Robot::new(pt(20.0, 20.0), links),
            None,
        )
        .unwrap()
    }

    #[test]
    fn a_motion_in_empty_space_is_certified_in_few_steps() {
        let s = checker_scene(vec![], vec![5.0, 5.0, 5.0]);
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let cert = certify_motion(s.robot(), &c, &[0.0, 0.0, 0.0], &[1.0, -0.5, 0.5]);
        assert!(cert.certified, "{cert:?}");
        assert!(cert.steps < 10, "{cert:?}");
        assert!(cert.min_clearance > 1.0, "{cert:?}");
    }

    #[test]
    fn a_motion_between_identical_configurations_is_certified_at_once() {
        let s = checker_scene(vec![], vec![5.0, 5.0]);
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let cert = certify_motion(s.robot(), &c, &[0.3, 0.2], &[0.3, 0.2]);
        assert_eq!((cert.certified, cert.steps), (true, 1));
    }

    /// A speck of 0.05 that only the last 0.05 of the arm passes, between
    /// two free configurations 10° apart: the arm covers it for 0.29°, so a
    /// check every 1° (or 0.5°) misses it; the certificate does not.
    #[test]
    fn regression_a_speck_between_one_degree_samples_is_caught_by_the_certificate() {
        // At radius 9.98 and 0.25° from the base at (20, 20).
        let (r, phi) = (9.98_f64, 0.25_f64.to_radians());
        let (cx, cy) = (20.0 + r * phi.cos(), 20.0 + r * phi.sin());
        let speck = Polygon::rectangle(cx - 0.025, cy - 0.025, cx + 0.025, cy + 0.025).unwrap();
        let s = checker_scene(vec![speck], vec![10.0]);
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let (a, b) = ([0.0], [10.0_f64.to_radians()]);
        let sampled = |step_deg: f64| {
            crate::lmp::motion_is_free(s.robot(), &c, &a, &b, step_deg.to_radians())
        };
        assert!(
            sampled(1.0) && sampled(0.5),
            "the samples should miss the speck"
        );
        assert!(!sampled(0.05), "a fine check sees it");
        let cert = certify_motion(s.robot(), &c, &a, &b);
        assert!(!cert.certified, "{cert:?}");
    }

    /// A sliver obstacle that the arm sweeps across between two
    /// configurations, both free: the certificate refuses the motion.
    #[test]
    fn a_motion_through_an_obstacle_between_free_ends_is_not_certified() {
        // Link of length 10 from (20, 20); the sliver stands at x in [27, 27.01]
        // above y = 21, which the tip crosses when rotating from -30° to 60°.
        let sliver = Polygon::rectangle(27.0, 21.0, 27.01, 40.0 - 1.0).unwrap();
        let s = checker_scene(vec![sliver], vec![10.0]);
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let (a, b) = ([(-30.0f64).to_radians()], [60.0f64.to_radians()]);
        assert!(!c.collides(&s.robot().joint_points(&a)));
        assert!(!c.collides(&s.robot().joint_points(&b)));
        let cert = certify_motion(s.robot(), &c, &a, &b);
        assert!(!cert.certified, "{cert:?}");
    }

    #[test]
    fn regression_non_finite_angles_are_never_certified() {
        let s = checker_scene(vec![], vec![5.0, 5.0]);
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        for (a, b) in [
            ([f64::NAN, 0.0], [0.0, 0.0]),
            ([0.0, 0.0], [0.0, f64::NAN]),
            ([0.0, 0.0], [f64::INFINITY, 0.0]),
        ] {
            assert!(!certify_motion(s.robot(), &c, &a, &b).certified);
        }
    }

    /// A thin link whose tip passes within a few EPS of an obstacle corner,
    /// where the checker's thin-link tests (inflated boxes) already report a
    /// collision: a certified motion never has a sampled configuration the
    /// checker calls colliding.
    #[test]
    fn regression_certified_motions_agree_with_the_checker_at_eps_scale() {
        let eps = geometry::tolerance::EPS;
        let corner = pt(10.0, 10.0);
        let square = Polygon::rectangle(10.0, 10.0, 12.0, 12.0).unwrap();
        let diagonal = std::f64::consts::FRAC_PI_4;
        let base = corner - geometry::Vector2::new(1.0, 1.0) * ((10.0 + 1.28 * eps) / 2f64.sqrt());
        let s = Scene::new(
            "corner",
            Workspace::new(40.0, 40.0),
            vec![square],
            Robot::new(base, vec![10.0]),
            None,
        )
        .unwrap();
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        for k in 0..200 {
            let (da, db) = (k as f64 * 1.3e-11 - 1.1e-9, 1.0e-9 - k as f64 * 0.7e-11);
            let (a, b) = ([diagonal + da], [diagonal + db]);
            if certify_motion(s.robot(), &c, &a, &b).certified {
                for i in 0..=100 {
                    let q = [a[0] + (b[0] - a[0]) * i as f64 / 100.0];
                    assert!(
                        !c.collides(&s.robot().joint_points(&q)),
                        "motion {k}, sample {i}"
                    );
                }
            }
        }
    }
}
