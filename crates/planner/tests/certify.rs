//! Certified motions: whatever the certificate accepts, a sampled check at
//! 0.05° (the independent oracle) finds free; and it accepts most free
//! motions, so the property is not vacuous.

use planner::{CollisionChecker, CollisionOptions, Robot, Scene, certify_motion};
use proptest::prelude::*;

fn scene() -> Scene {
    Scene::load(fixtures::scene_file("narrow-passage")).unwrap()
}

/// The narrow passage with a long arm of `links` short links (the paper
/// arm's reach), whose random configurations fold up.
fn long_arm_scene(links: usize) -> Scene {
    let s = scene();
    let robot = s.robot();
    let arm = Robot::new(robot.base(), vec![robot.reach() / links as f64; links]).unwrap();
    Scene::new(
        "long-arm",
        s.workspace(),
        s.obstacles().polygons().to_vec(),
        arm,
        None,
    )
    .unwrap()
}

/// The oracle: the straight motion (shorter way round) sampled every
/// `step_deg` degrees of the largest joint change, ends included.
fn sampled_free(
    robot: &Robot,
    c: &CollisionChecker<'_>,
    a: &[f64],
    b: &[f64],
    step_deg: f64,
) -> bool {
    fixtures::joint_motion_samples(a, b, step_deg)
        .iter()
        .all(|q| !c.collides(&robot.joint_points(q)))
}

fn options(kind: u8) -> CollisionOptions {
    CollisionOptions {
        link_radius: if kind & 1 == 1 { 0.3 } else { 0.0 },
        self_collision: kind & 2 == 2,
    }
}

/// A free configuration near the arm's folded-up shapes (with `folded`, a
/// random zigzag), and a free one within `spread` radians per joint of it,
/// from the stream of `seed`.
fn free_pair(
    c: &CollisionChecker<'_>,
    robot: &Robot,
    seed: u64,
    spread: f64,
    folded: bool,
) -> (Vec<f64>, Vec<f64>) {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let free = |q: &[f64]| !c.collides(&robot.joint_points(q));
    loop {
        let a: Vec<f64> = if folded {
            // A zigzag, each joint turning back by 1.5 to 2.9 radians
            // (alternately), which does not cross itself.
            (0..robot.dof())
                .map(|k| match k {
                    0 => rng.random_range(-3.2..3.2),
                    _ => rng.random_range(1.5..2.9) * if k % 2 == 0 { 1.0 } else { -1.0 },
                })
                .collect()
        } else {
            (0..robot.dof())
                .map(|_| rng.random_range(-3.2..3.2))
                .collect()
        };
        if !free(&a) {
            continue;
        }
        for _ in 0..50 {
            let b: Vec<f64> = a
                .iter()
                .map(|x| x + rng.random_range(-spread..spread))
                .collect();
            if free(&b) {
                return (a, b);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn a_certified_motion_is_free_under_a_fine_sampled_check(
        seed in any::<u64>(),
        spread in 0.05f64..1.5,
        kind in 0u8..4,
    ) {
        let s = scene();
        let c = CollisionChecker::new(&s, options(kind));
        let robot = s.robot();
        let (a, b) = free_pair(&c, robot, seed, spread, false);
        let cert = certify_motion(robot, &c, &a, &b);
        if cert.certified {
            prop_assert!(sampled_free(robot, &c, &a, &b, 0.05), "{cert:?}");
            prop_assert!(cert.min_clearance > 0.0);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 100, ..ProptestConfig::default() })]

    /// Long folded chains (where the certificate's heading and velocity
    /// bounds are much tighter than the straight arm's): the same oracle.
    #[test]
    fn a_certified_motion_of_a_long_folded_arm_is_free_under_a_fine_sampled_check(
        seed in any::<u64>(),
        spread in 0.02f64..0.6,
        kind in 0u8..4,
        links in prop::sample::select(vec![12usize, 20, 30]),
    ) {
        let s = long_arm_scene(links);
        let c = CollisionChecker::new(&s, options(kind));
        let robot = s.robot();
        let (a, b) = free_pair(&c, robot, seed, spread, true);
        let cert = certify_motion(robot, &c, &a, &b);
        if cert.certified {
            prop_assert!(sampled_free(robot, &c, &a, &b, 0.05), "{cert:?}");
            prop_assert!(cert.min_clearance > 0.0);
        }
    }
}

#[test]
fn most_free_short_motions_are_certified() {
    use rand::{RngExt, SeedableRng};
    let s = scene();
    let c = CollisionChecker::new(&s, CollisionOptions::default());
    let robot = s.robot();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let (mut free, mut certified) = (0, 0);
    while free < 200 {
        let a: Vec<f64> = (0..6).map(|_| rng.random_range(-3.2..3.2)).collect();
        let b: Vec<f64> = a.iter().map(|x| x + rng.random_range(-0.3..0.3)).collect();
        let ends_free =
            !c.collides(&robot.joint_points(&a)) && !c.collides(&robot.joint_points(&b));
        if !ends_free || !sampled_free(robot, &c, &a, &b, 0.05) {
            continue;
        }
        free += 1;
        certified += usize::from(certify_motion(robot, &c, &a, &b).certified);
    }
    // Conservative, but not uselessly so.
    assert!(
        certified >= 180,
        "{certified} of {free} free motions certified"
    );
}
