//! The IK fitness: the batched path the GA calls agrees with the scalar one,
//! and no colliding arm ever counts as having reached a goal.

use ga::{Population, Problem};
use geometry::{ObstacleSet, Point, Polygon, Workspace, pt};
use planner::collision::{CollisionChecker, CollisionOptions};
use planner::lmp::{IkProblem, LmpConfig, PAPER_GOAL_TOLERANCE, PAPER_V_MAX, solve_ik};
use planner::{Robot, Scene};
use proptest::prelude::*;
use rand::SeedableRng;

fn narrow_passage_with(links: usize) -> Scene {
    let rect = |x0, y0, x1, y1| Polygon::rectangle(x0, y0, x1, y1).unwrap();
    Scene {
        name: format!("narrow-passage-{links}"),
        workspace: Workspace::new(67.0, 53.0),
        obstacles: ObstacleSet::new(vec![
            rect(14.0, 12.0, 19.0, 41.0),
            rect(30.0, 29.0, 60.0, 37.0),
            rect(30.0, 17.0, 60.0, 24.0),
            rect(36.0, 43.0, 52.0, 49.0),
            rect(40.0, 4.0, 56.0, 10.0),
        ]),
        robot: Robot {
            base: pt(24.0, 2.0),
            links: vec![48.0 / links as f64; links],
        },
        query: None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Bit-for-bit agreement for any genomes, population sizes that fill
    /// blocks of 16 partly, and 1 to 7 joints.
    #[test]
    fn batch_fitness_equals_scalar_fitness(
        joints in 1usize..8,
        count in 1usize..40,
        seed in any::<u64>(),
        gx in 1.0f64..66.0,
        gy in 1.0f64..52.0,
    ) {
        let scene = narrow_passage_with(joints);
        let checker = CollisionChecker::new(&scene, CollisionOptions::default());
        let problem = IkProblem::new(&scene.robot, checker, pt(gx, gy), PAPER_V_MAX);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let population = Population::random(problem.domains(), count.max(2), &mut rng).unwrap();
        let genomes = population.as_flat();
        let mut batch = vec![0.0; population.len()];
        problem.fitness_batch(genomes, &mut batch);
        for (g, b) in genomes.chunks_exact(joints).zip(&batch) {
            prop_assert_eq!(problem.fitness(g).to_bits(), b.to_bits());
        }
    }
}

/// Pins the GA stall: a goal that only a colliding arm reaches exactly must
/// end the run within its budget, unreached, instead of stopping on (or
/// restarting forever from) the colliding arm.
#[test]
fn regression_a_goal_reached_only_through_an_obstacle_is_not_reported_reached() {
    // A wall the arm cannot pass, and a goal right behind it.
    let scene = Scene {
        name: "wall".into(),
        workspace: Workspace::new(40.0, 40.0),
        obstacles: ObstacleSet::new(vec![Polygon::rectangle(10.0, 0.0, 12.0, 39.0).unwrap()]),
        robot: Robot {
            base: pt(5.0, 5.0),
            links: vec![4.0, 4.0],
        },
        query: None,
    };
    let goal: Point = pt(12.5, 5.0);
    let checker = CollisionChecker::new(&scene, CollisionOptions::default());
    let problem = IkProblem::new(&scene.robot, checker, goal, PAPER_V_MAX)
        .with_collision_floor(PAPER_GOAL_TOLERANCE);
    let mut config = LmpConfig::default_for(&scene);
    config.ga.max_generations = 200;
    config.ga.mutation.rates = vec![0.5, 0.8];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut population = Population::random(problem.domains(), 100, &mut rng).unwrap();
    let sol = solve_ik(&problem, &mut population, &config, &mut rng);
    assert!(!sol.reached);
    assert!(sol.generations <= 200);
    // Independently: the returned arm, if it is close, must be in collision.
    let tip = scene.robot.end_effector(&sol.angles);
    if (tip - goal).norm() < PAPER_GOAL_TOLERANCE {
        assert!(!sol.free);
    }
}
