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

use scene::Robot;
use scene::wrap;
use validity::CollisionChecker;

use crate::problem::Stop;

/// Attempts between two looks at the clock: a look costs tens of
/// nanoseconds, an attempt up to a hundred microseconds.
const STOP_CHECK_EVERY: usize = 8;

/// Parameters of the CCD solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CcdConfig {
    /// Stop when the end effector is this close to the target (a length:
    /// [`CcdConfig::for_arm`] sets it to 2·10⁻⁶ of the arm's reach).
    pub tolerance: f64,
    /// Sweeps (tip to base) per solve.
    pub max_sweeps: usize,
    /// Random restarts before giving up on a collision-free solution.
    pub restarts: usize,
}

impl CcdConfig {
    /// The defaults for an arm reaching `reach`: the tolerance 2·10⁻⁶ of
    /// the reach (about 10⁻⁴ on the paper's 48-unit arm).
    pub fn for_arm(reach: f64) -> Self {
        CcdConfig {
            tolerance: 2e-6 * reach,
            ..CcdConfig::default()
        }
    }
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
                // A limited joint turns as far as its limit allows.
                let limit = robot.joint_limit(j);
                let turn = if limit.is_finite() {
                    let to = (q[j] + turn).clamp(-limit, limit);
                    let turn = to - q[j];
                    q[j] = to;
                    turn
                } else {
                    q[j] = wrap(q[j] + turn);
                    turn
                };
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
    stop: &Stop,
    rng: &mut R,
) -> Option<Vec<f64>> {
    let n = robot.dof();
    let mut q = vec![0.0; n];
    let mut points = Vec::with_capacity(n + 1);
    for attempt in 0..=config.restarts {
        // A restart with thick links costs a millisecond: watch the clock.
        if attempt % STOP_CHECK_EVERY == 0 && stop.expired() {
            return None;
        }
        match (attempt, near) {
            (0, Some(start)) => q.copy_from_slice(start),
            (0, None) => continue,
            _ => random_configuration(robot, &mut q, rng),
        }
        if ccd(robot, target, &mut q, config) < config.tolerance {
            robot.joint_points_into(&q, &mut points);
            if robot.within_limits(&q) && !checker.collides(&points) {
                return Some(q);
            }
        }
    }
    None
}

/// A collision-free configuration reaching `target` exactly, drawn spread
/// over the arm's self-motion manifold: every joint but the last two turned
/// at random among the angles from which the rest of the arm can still reach
/// the target (an arc, in closed form), then the last two links closed
/// analytically (two-link inverse kinematics, either elbow). The proximal
/// links are laid one by one, a joint redrawn while its link collides. Where
/// no arc exists (or it lies beyond a joint's limit) the angle is uniform,
/// and if the wrist then falls out of the two links' annulus around the
/// target, a few CCD sweeps of the proximal joints pull it to a random point
/// of the annulus. Each attempt costs one forward kinematics and one
/// collision check (about a microsecond for six links), against CCD's tens
/// of sweeps, and its solutions are spread over every arm shape, not curled
/// at the target the way CCD's are, so in clutter far more of them are free.
pub fn sampled_ik<R: Rng + ?Sized>(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    target: Point,
    attempts: usize,
    tolerance: f64,
    stop: &Stop,
    rng: &mut R,
) -> Option<Vec<f64>> {
    let n = robot.dof();
    if n < 2 {
        return None;
    }
    let (a, b) = (robot.links()[n - 2], robot.links()[n - 1]);
    let (inner, outer) = ((a - b).abs(), a + b);
    let proximal = proximal_arm(robot);
    // The aim lies at least 5% of the annulus's width inside it, so the
    // wrist need only come within 4% of the width: a few sweeps.
    let pull = CcdConfig {
        tolerance: 0.04 * (outer - inner),
        max_sweeps: 8,
        restarts: 0,
    };
    // Per proximal link, the distances from the target at which its far end
    // leaves the rest of the arm able to reach it (the reach of links k+1..,
    // from the longest less the others up to their sum), 5% of the width
    // inside.
    let aims: Vec<(f64, f64)> = (0..n - 2)
        .map(|k| {
            let rest = &robot.links()[k + 1..];
            let sum: f64 = rest.iter().sum();
            let longest = rest.iter().copied().fold(0.0, f64::max);
            let inner = (2.0 * longest - sum).max(0.0);
            (inner + 0.05 * (sum - inner), inner + 0.95 * (sum - inner))
        })
        .collect();
    let mut q = vec![0.0; n];
    let mut points = Vec::with_capacity(n + 1);
    'attempt: for attempt in 0..attempts {
        // Thick links make an attempt cost up to a hundred microseconds, so
        // 3000 of them overran short limits: the clock every few attempts
        // (stopping only cuts the loop short, so without a deadline nothing
        // changes).
        if attempt % STOP_CHECK_EVERY == 0 && stop.expired() {
            return None;
        }
        // The proximal links one by one, each joint redrawn a few times
        // while its link collides: near a wall or an obstacle most random
        // angles fail, and one bad joint should not waste the others.
        let (mut p, mut heading) = (robot.base(), 0.0_f64);
        let mut wrist_in_annulus = false;
        for (k, (angle, &length)) in q[..n - 2].iter_mut().zip(robot.links()).enumerate() {
            // Each link is turned so that the rest of the arm can still
            // reach the target from its end (in closed form, where the CCD
            // pull below costs tens of trigonometric calls); the last
            // proximal one so that the wrist lands in the two links'
            // annulus. Where no turn does, or the one drawn passes the
            // joint's limit, a uniform one (and the pull).
            let (aim_inner, aim_outer) = aims[k];
            let arc = annulus_arc(p, length, target, aim_inner, aim_outer);
            let mut placed = false;
            for _ in 0..LINK_REDRAWS {
                let drawn = arc.map(|(towards, lo, hi)| {
                    let offset = rng.random_range(lo..=hi);
                    let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                    wrap(towards + side * offset - heading)
                });
                let aimed = drawn.is_some_and(|a| a.abs() <= robot.joint_limit(k));
                *angle = match drawn {
                    Some(a) if aimed => a,
                    _ => robot.random_joint_angle(k, rng),
                };
                let (s, c) = (heading + *angle).sin_cos();
                let next = p + geometry::Vector2::new(c, s) * length;
                if !checker.link_collides(k, p, next) {
                    (p, heading, placed) = (next, heading + *angle, true);
                    wrist_in_annulus = aimed;
                    break;
                }
            }
            if !placed {
                continue 'attempt;
            }
        }
        let d = (target - p).norm();
        if n > 2 && !wrist_in_annulus && !(d > inner && d < outer) {
            // A random point of the annulus, then the proximal joints to it.
            let r = inner + (outer - inner) * rng.random_range(0.05..0.95);
            let phi = random_angle(rng);
            let aim = target + geometry::Vector2::new(r * phi.cos(), r * phi.sin());
            ccd(&proximal, aim, &mut q[..n - 2], &pull);
        }
        if !close_tail(robot, &proximal, &mut q, target, rng.random_bool(0.5)) {
            continue;
        }
        robot.joint_points_into(&q, &mut points);
        if (points[n] - target).norm() < tolerance && !checker.collides(&points) {
            return Some(q);
        }
    }
    None
}

/// A configuration laid along a free workspace `path` from the base to its
/// end (the target): joint k sits on the path where the links so far have
/// carried the arm, offset to alternate sides so that the arm's extra length
/// (its reach minus the path's length) is taken up by a gentle zigzag;
/// `left_first` picks the side of the first offset. [`finish_laid`] then
/// closes the last gap to the target. For long arms whose goal
/// configurations are a thin set along a passage (a 30-link arm bent round
/// a corridor's corner), which random sampling does not find. The layout is
/// cheap (no iteration, no collision check), so a caller choosing among
/// several paths can rank the layouts first and finish only the one it
/// wants. `None` if the path is longer than the arm.
pub fn laid_along(robot: &Robot, path: &[Point], left_first: bool) -> Option<Vec<f64>> {
    let n = robot.dof();
    let cum = super::path::cumulative_lengths(path);
    let total = *cum.last()?;
    let reach = robot.reach();
    if path.len() < 2 || total.is_nan() || total <= 0.0 || total > reach {
        return None;
    }
    // Progress along the path per unit of link: cos α of the zigzag.
    let cos_a = total / reach;
    let half_width = |l: f64| 0.5 * l * (1.0 - cos_a * cos_a).max(0.0).sqrt();
    let tangent = |s: f64| {
        let (a, b) = (
            super::path::point_at(path, &cum, (s - 1e-6 * reach).max(0.0)),
            super::path::point_at(path, &cum, (s + 1e-6 * reach).min(total)),
        );
        let d = b - a;
        let len = d.norm();
        if len > 0.0 {
            d / len
        } else {
            geometry::Vector2::new(1.0, 0.0)
        }
    };
    let mut points = Vec::with_capacity(n + 1);
    points.push(robot.base());
    let mut s = 0.0;
    for (k, &l) in robot.links().iter().enumerate() {
        s = (s + l * cos_a).min(total);
        let t = tangent(s);
        let normal = geometry::Vector2::new(-t.y, t.x);
        let side = if (k % 2 == 0) == left_first {
            1.0
        } else {
            -1.0
        };
        // The last joint (the tip) lies on the path itself.
        let offset = if k + 1 == n {
            0.0
        } else {
            side * half_width(l)
        };
        points.push(super::path::point_at(path, &cum, s) + normal * offset);
    }
    // Angles from the joint points (relative, as the arm measures them).
    let mut q = Vec::with_capacity(n);
    let mut heading = 0.0;
    for w in points.windows(2) {
        let d = w[1] - w[0];
        let absolute = d.y.atan2(d.x);
        q.push(wrap(absolute - heading));
        heading = absolute;
    }
    // Limited joints bent too far are clamped; CCD then works from there.
    robot.clamp_to_limits(&mut q);
    Some(q)
}

/// A layout of [`laid_along`] closed onto `target` by CCD; `None` unless it
/// gets there within the tolerance, within the joint limits and free.
pub fn finish_laid(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    mut q: Vec<f64>,
    target: Point,
    ccd_config: &CcdConfig,
) -> Option<Vec<f64>> {
    let n = robot.dof();
    let refine = CcdConfig {
        restarts: 0,
        ..*ccd_config
    };
    if ccd(robot, target, &mut q, &refine) >= ccd_config.tolerance {
        return None;
    }
    let mut pts = Vec::with_capacity(n + 1);
    robot.joint_points_into(&q, &mut pts);
    (robot.within_limits(&q) && !checker.collides(&pts)).then_some(q)
}

/// The headings of a link of `length` from `p` that put its far end in the
/// annulus `inner..=outer` around `target`: `(towards, lo, hi)`, the heading
/// of `target` from `p` and the range of offsets from it, either side.
/// `None` when no heading does (or `p` sits on the target).
///
/// By the law of cosines the end lies at distance r from the target when
/// cos(offset) = (length² + D² − r²) / (2 · length · D), D = |target − p|,
/// and r falls as the offset shrinks, so the annulus is the offsets between
/// the angles for r = inner and r = outer.
fn annulus_arc(
    p: Point,
    length: f64,
    target: Point,
    inner: f64,
    outer: f64,
) -> Option<(f64, f64, f64)> {
    let v = target - p;
    let d = v.norm();
    if d.is_nan() || d <= 1e-12 * (length + outer) {
        return None;
    }
    let cos_at = |r: f64| (length * length + d * d - r * r) / (2.0 * length * d);
    let (near, far) = (cos_at(inner), cos_at(outer));
    if far > 1.0 || near < -1.0 {
        return None;
    }
    let (lo, hi) = (near.min(1.0).acos(), far.max(-1.0).acos());
    (lo <= hi).then(|| (v.y.atan2(v.x), lo, hi))
}

/// Draws of one joint of [`sampled_ik`] before the attempt is given up.
const LINK_REDRAWS: usize = 8;

/// The closure of the last two links: sets `q[n−2]` and `q[n−1]` so that the
/// end effector reaches `target` from the wrist that `q[..n−2]` places,
/// with the elbow bent the way `elbow_up` says. `false` if the wrist is out
/// of the two links' reach, or the two joints would pass their limits.
fn close_tail(
    robot: &Robot,
    proximal: &Robot,
    q: &mut [f64],
    target: Point,
    elbow_up: bool,
) -> bool {
    let n = q.len();
    let (a, b) = (robot.links()[n - 2], robot.links()[n - 1]);
    // A two-link arm's wrist is its base (its proximal part has no link).
    let wrist = if n > 2 {
        proximal.end_effector(&q[..n - 2])
    } else {
        robot.base()
    };
    let v = target - wrist;
    let d = v.norm();
    if !(d >= (a - b).abs() && d <= a + b) {
        return false;
    }
    let heading: f64 = q[..n - 2].iter().sum();
    let cos_elbow = ((d * d - a * a - b * b) / (2.0 * a * b)).clamp(-1.0, 1.0);
    let elbow = if elbow_up {
        cos_elbow.acos()
    } else {
        -cos_elbow.acos()
    };
    let shoulder = v.y.atan2(v.x) - (b * elbow.sin()).atan2(a + b * elbow.cos());
    q[n - 2] = wrap(shoulder - heading);
    q[n - 1] = wrap(elbow);
    q[n - 2].abs() <= robot.joint_limit(n - 2) && q[n - 1].abs() <= robot.joint_limit(n - 1)
}

/// The arm's first `n − 2` links (with their widths and limits): the part
/// that [`close_tail`] leaves as it is (for a two-link arm, a one-link arm
/// that is never used: its wrist is the base).
fn proximal_arm(robot: &Robot) -> Robot {
    robot.first_links(robot.dof() - 2)
}

/// Fills `q` with a uniformly random configuration of the arm's joint space.
pub fn random_configuration<R: Rng + ?Sized>(robot: &Robot, q: &mut [f64], rng: &mut R) {
    for (k, x) in q.iter_mut().enumerate() {
        *x = robot.random_joint_angle(k, rng);
    }
}

/// A collision-free configuration reaching `target` close to `previous`
/// in joint space: the proximal joints of `previous` perturbed by up to
/// ±σ, for σ growing from a small value, and the last two links closed
/// exactly (the elbow as in `previous` first); of the free solutions at the
/// first σ that yields any, the nearest to `previous`. Where CCD from
/// `previous` curls the arm into an obstacle, this finds the small motion
/// around it that tracking a path needs.
pub fn near_ik<R: Rng + ?Sized>(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    target: Point,
    previous: &[f64],
    tolerance: f64,
    rng: &mut R,
) -> Option<Vec<f64>> {
    let n = robot.dof();
    if n < 3 {
        return None;
    }
    let proximal = proximal_arm(robot);
    let elbow_up = wrap(previous[n - 1]) >= 0.0;
    let mut q = previous.to_vec();
    let mut points = Vec::with_capacity(n + 1);
    let mut best: Option<(f64, Vec<f64>)> = None;
    for sigma in NEAR_IK_SIGMAS {
        for m in 0..NEAR_IK_SAMPLES {
            for (x, &p) in q[..n - 2].iter_mut().zip(&previous[..n - 2]) {
                *x = p + rng.random_range(-sigma..=sigma);
            }
            robot.clamp_to_limits(&mut q[..n - 2]);
            let elbow = if m % 4 == 3 { !elbow_up } else { elbow_up };
            if !close_tail(robot, &proximal, &mut q, target, elbow) {
                continue;
            }
            robot.joint_points_into(&q, &mut points);
            if (points[n] - target).norm() < tolerance && !checker.collides(&points) {
                let d = super::metric::distance(robot, previous, &q);
                if best.as_ref().is_none_or(|(bd, _)| d < *bd) {
                    best = Some((d, q.clone()));
                }
            }
        }
        if best.is_some() {
            break;
        }
    }
    best.map(|(_, q)| q)
}

/// The perturbation scales of [`near_ik`], radians per joint.
const NEAR_IK_SIGMAS: [f64; 5] = [0.05, 0.15, 0.4, 1.0, std::f64::consts::PI];
/// Samples per scale.
const NEAR_IK_SAMPLES: usize = 64;

/// A uniformly random angle in `[-π, π)`.
pub fn random_angle<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use scene::Scene;
    use validity::CollisionOptions;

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
            let sol = free_ik(
                s.robot(),
                &c,
                target,
                None,
                &CcdConfig::default(),
                &Stop::never(),
                &mut rng,
            )
            .expect("a solution");
            let tip = s.robot().end_effector(&sol);
            assert!((tip - target).norm() < 1e-4);
            assert!(!c.collides(&s.robot().joint_points(&sol)));
        }
    }

    /// The two narrow-passage query points, and the scene's checker.
    fn narrow_passage() -> Scene {
        Scene::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/narrow-passage.ron"
        ))
        .unwrap()
    }

    #[test]
    fn sampled_ik_solutions_reach_the_target_exactly_and_are_free() {
        let s = narrow_passage();
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let q = s.query().unwrap();
        let mut shapes = Vec::new();
        for target in [q.start, q.goal] {
            for _ in 0..20 {
                let sol = sampled_ik(s.robot(), &c, target, 3000, 1e-6, &Stop::never(), &mut rng)
                    .expect("free IK");
                let points = s.robot().joint_points(&sol);
                assert!((points[points.len() - 1] - target).norm() < 1e-9);
                // Re-checked link by link against the obstacles' polygons.
                for w in points.windows(2) {
                    let link = geometry::Segment::new(w[0], w[1]);
                    assert!(
                        !s.obstacles()
                            .polygons()
                            .iter()
                            .any(|p| p.intersects_segment(&link))
                    );
                }
                shapes.push(sol);
            }
        }
        // Spread over the self-motion manifold, not one shape twenty times.
        let robot = s.robot();
        let far = shapes[..20]
            .iter()
            .flat_map(|a| {
                shapes[..20]
                    .iter()
                    .map(move |b| crate::cspace::metric::distance(robot, a, b))
            })
            .fold(0.0_f64, f64::max);
        assert!(far > 1.0, "largest joint distance between solutions {far}");
    }

    /// Issue 20 item 7: with thick links an attempt of the sampled IK or a
    /// CCD restart costs up to a millisecond, and 3000 of them ran past
    /// short time limits. A stop that has expired ends both at once (where
    /// they otherwise solve), and a stop that never expires changes nothing.
    #[test]
    fn thick_links_time_limit_the_iks_stop_at_the_deadline() {
        use std::sync::Arc;
        use std::sync::atomic::AtomicBool;
        let s = narrow_passage();
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let target = s.query().unwrap().start;
        let stopped = Stop::never().with_cancel(Arc::new(AtomicBool::new(true)));
        let ccd_config = CcdConfig {
            restarts: 100,
            ..CcdConfig::default()
        };
        let seeded = || rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let sampled =
            |stop: &Stop| sampled_ik(s.robot(), &c, target, 3000, 1e-6, stop, &mut seeded());
        let free = |stop: &Stop| {
            free_ik(
                s.robot(),
                &c,
                target,
                None,
                &ccd_config,
                stop,
                &mut seeded(),
            )
        };
        let (a, b) = (sampled(&Stop::never()), free(&Stop::never()));
        assert!(a.is_some() && b.is_some());
        let far = Stop::after(std::time::Duration::from_secs(3600));
        assert_eq!(sampled(&far), a);
        assert_eq!(free(&far), b);
        assert_eq!(sampled(&stopped), None);
        assert_eq!(free(&stopped), None);
    }

    #[test]
    fn near_ik_moves_the_joints_less_than_a_fresh_solution() {
        let s = narrow_passage();
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let q = s.query().unwrap();
        let from =
            sampled_ik(s.robot(), &c, q.start, 3000, 1e-9, &Stop::never(), &mut rng).unwrap();
        // A target a small step away from the start.
        let target = q.start + (q.goal - q.start).normalize() * 0.5;
        let near = near_ik(s.robot(), &c, target, &from, 1e-9, &mut rng).expect("a near solution");
        assert!((s.robot().end_effector(&near) - target).norm() < 1e-9);
        assert!(!c.collides(&s.robot().joint_points(&near)));
        let moved = crate::cspace::metric::distance(s.robot(), &from, &near);
        assert!(
            moved < 1.0,
            "joints moved {moved} rad in all for a 0.5 step"
        );
    }

    #[test]
    fn laid_along_lays_a_long_arm_round_a_corridor_corner() {
        // OMPL's planar-manipulator corridor for 30 links: a channel along
        // the floor, a slot up between two blocks, the goal up in the slot.
        let n = 30;
        let gap = (1.0 / n as f64) * (1.1 * std::f64::consts::PI + (n as f64).ln() / n as f64);
        let w = 0.625 - gap;
        let s = Scene::new(
            "corridor-30",
            geometry::Workspace::new(1.25, 1.25),
            vec![
                geometry::Polygon::rectangle(0.0, gap, w, 1.25 - gap).unwrap(),
                geometry::Polygon::rectangle(w + gap, gap, 1.25, 1.25 - gap).unwrap(),
            ],
            Robot::new(Point::new(1e-3, gap / 2.0), vec![1.0 / n as f64; n]).unwrap(),
            None,
        )
        .unwrap();
        let options = CollisionOptions {
            link_radius: 0.0,
            self_collision: true,
        };
        let c = CollisionChecker::new(&s, options);
        let goal = Point::new((w + gap) * 0.95, (4.0 * gap).min(0.5));
        // Along the channel's middle, round the corner into the slot's.
        let path = [
            s.robot().base(),
            Point::new(w + gap / 2.0, gap / 2.0),
            Point::new(w + gap / 2.0, gap),
            goal,
        ];
        let ccd_config = CcdConfig::for_arm(s.robot().reach());
        let q = laid_along(s.robot(), &path, true)
            .and_then(|q| finish_laid(s.robot(), &c, q, goal, &ccd_config))
            .expect("a laid-out arm");
        let points = s.robot().joint_points(&q);
        assert!((points[n] - goal).norm() < ccd_config.tolerance);
        // Re-checked: inside the workspace, clear of both blocks, and no two
        // non-adjacent links meet.
        let links: Vec<geometry::Segment> = points
            .windows(2)
            .map(|w| geometry::Segment::new(w[0], w[1]))
            .collect();
        for (k, l) in links.iter().enumerate() {
            assert!(points[k + 1].x > 0.0 && points[k + 1].y > 0.0 && points[k + 1].y < 1.25);
            for o in s.obstacles().polygons() {
                assert!(!o.intersects_segment(l), "link {k} meets a block");
            }
            for m in links.iter().skip(k + 2) {
                assert!(!l.intersects(m), "link {k} meets a later link");
            }
        }
        // Random sampling finds nothing there.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        assert!(
            sampled_ik(
                s.robot(),
                &c,
                goal,
                3000,
                ccd_config.tolerance,
                &Stop::never(),
                &mut rng
            )
            .is_none()
        );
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
