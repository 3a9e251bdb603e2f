//! The IK fitness: the batched path the GA calls agrees with the scalar one.
//! (That no colliding arm ever counts as having reached a goal is pinned by
//! the unit tests of `lmp::ik`, which reach the crate-private GA solver.)

use ga::{Population, Problem};
use geometry::pt;
use planner::{CollisionChecker, CollisionOptions, IkProblem, PAPER_V_MAX, Robot, Scene};
use proptest::prelude::*;
use rand::SeedableRng;

/// The narrow-passage scene (from its file) with an arm of `links` equal
/// links of the same total length.
fn narrow_passage_with(links: usize) -> Scene {
    let paper = fixtures::narrow_passage();
    let robot = Robot::new(
        paper.base,
        vec![paper.links.iter().sum::<f64>() / links as f64; links],
    )
    .unwrap();
    Scene::new(
        format!("narrow-passage-{links}"),
        paper.workspace,
        paper.obstacles,
        robot,
        None,
    )
    .unwrap()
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
        let problem = IkProblem::new(scene.robot(), checker, pt(gx, gy), PAPER_V_MAX);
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
