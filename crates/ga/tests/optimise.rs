//! The engine minimises standard functions to a tolerance within a budget.
//! Every check recomputes the objective from the returned genome.

mod common;

use common::{ArmReach, Heading, Rastrigin, Sphere, end_effector};
use ga::{
    Crossover, Domain, GaConfig, Mutation, Population, Problem, Replacement, RouletteWeights,
    Selection, Sigma, linear_rates,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Runs `config` from a random population of 100 and returns the best genome
/// and the run's statistics.
fn solve<P: Problem>(problem: &P, config: &GaConfig, seed: u64) -> (Vec<f64>, ga::RunStats) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut population = Population::random(problem.domains(), 100, &mut rng).unwrap();
    let stats = population.evolve(problem, config, &mut rng).unwrap();
    let (genome, fitness) = population.best().unwrap();
    assert_eq!(fitness, stats.best_fitness);
    (genome.to_vec(), stats)
}

fn sphere_value(genome: &[f64]) -> f64 {
    genome.iter().map(|x| x * x).sum()
}

#[test]
fn paper_config_minimises_the_4d_sphere_below_1e_3_within_600_generations() {
    let problem = Sphere::new(4);
    let mut config = GaConfig::paper(vec![0.3; 4]);
    config.target_fitness = Some(1e-3);
    for seed in 0..5 {
        let (genome, stats) = solve(&problem, &config, seed);
        assert!(stats.reached_target, "seed {seed}: {stats:?}");
        assert!(stats.generations <= 600);
        assert!(sphere_value(&genome) < 1e-3, "seed {seed}: {genome:?}");
    }
}

#[test]
fn gaussian_generational_tournament_minimises_the_4d_sphere_below_1e_3() {
    let problem = Sphere::new(4);
    let config = GaConfig {
        selection: Selection::Tournament { size: 3 },
        crossover: Crossover::Uniform,
        mutation: Mutation::gaussian(vec![0.3; 4], Sigma::WidthFraction(0.01)),
        replacement: Replacement::Generational { elites: 2 },
        target_fitness: Some(1e-3),
        ..GaConfig::paper(vec![0.3; 4])
    };
    for seed in 0..5 {
        let (genome, stats) = solve(&problem, &config, seed);
        assert!(stats.reached_target, "seed {seed}: {stats:?}");
        assert!(sphere_value(&genome) < 1e-3, "seed {seed}: {genome:?}");
    }
}

#[test]
fn paper_config_finds_the_global_basin_of_rastrigin_in_2_to_4_dimensions() {
    // Every local minimum other than the origin has a value near 1 or more, so
    // a best below these tolerances lies in the global basin.
    for (dimension, tolerance) in [(2, 0.01), (3, 0.05), (4, 0.05)] {
        let problem = Rastrigin::new(dimension);
        let mut config = GaConfig::paper(vec![0.3; dimension]);
        config.target_fitness = Some(tolerance);
        for seed in 0..4 {
            let (genome, _) = solve(&problem, &config, seed);
            let value = problem.fitness(&genome);
            assert!(value < tolerance, "{dimension}-D, seed {seed}: {value}");
            assert!(
                genome.iter().all(|x| x.abs() < 0.05),
                "{dimension}-D, seed {seed}: {genome:?}"
            );
        }
    }
}

#[test]
fn gaussian_steps_wrap_across_the_seam_of_a_circular_domain() {
    // The optimum sits on the seam 0 ≡ 2π; a Gaussian step from just below 2π
    // must land just above 0 (and vice versa) for the search to close in.
    let problem = Heading {
        domains: vec![Domain::ANGLE; 2],
        aim: 0.0,
    };
    let config = GaConfig {
        mutation: Mutation::gaussian(vec![0.5; 2], Sigma::WidthFraction(0.02)),
        target_fitness: Some(1e-8),
        ..GaConfig::paper(vec![0.5; 2])
    };
    for seed in 0..4 {
        let (genome, stats) = solve(&problem, &config, seed);
        assert!(stats.reached_target, "seed {seed}: {stats:?}");
        for &angle in &genome {
            assert!((0.0..std::f64::consts::TAU).contains(&angle));
            let to_seam = angle.min(std::f64::consts::TAU - angle);
            assert!(to_seam < 1e-3, "seed {seed}: {genome:?}");
        }
    }
}

#[test]
fn paper_config_solves_6_joint_arm_inverse_kinematics_to_the_paper_tolerance() {
    let problem = ArmReach::new(6, (3.0, 2.0));
    let config = GaConfig::paper(linear_rates(0.4, 0.9, 6));
    for seed in 0..5 {
        let (genome, stats) = solve(&problem, &config, seed);
        assert!(stats.reached_target, "seed {seed}: {stats:?}");
        let (x, y) = end_effector(&genome);
        assert!((x - 3.0).hypot(y - 2.0) < 0.1, "seed {seed}: ({x}, {y})");
    }
}

#[test]
fn every_operator_combination_makes_progress_on_the_sphere() {
    let problem = Sphere::new(3);
    let selections = [
        Selection::Truncation,
        Selection::Tournament { size: 2 },
        Selection::Roulette(RouletteWeights::LinearRank),
        Selection::Roulette(RouletteWeights::InverseExcess),
    ];
    let crossovers = [
        Crossover::SingleGene,
        Crossover::OnePoint,
        Crossover::TwoPoint,
        Crossover::Uniform,
        Crossover::None,
    ];
    let replacements = [
        Replacement::PoolSurvives,
        Replacement::Generational { elites: 1 },
        Replacement::Generational { elites: 0 },
    ];
    let mutations = [
        Mutation::uniform_reset(vec![0.2; 3]),
        Mutation::gaussian(vec![0.3; 3], Sigma::PerGene(vec![0.05, 0.1, 0.2])),
    ];
    // A random population of 100 on [-5, 5]^3 has a best near 2; 200
    // generations of any sensible combination must get far below that. Without
    // an elite the best member can be lost again (a uniform reset is a big
    // jump), so there only the best ever seen is held to the tolerance.
    for selection in selections {
        for crossover in crossovers {
            for replacement in replacements {
                for mutation in &mutations {
                    let config = GaConfig {
                        selection,
                        crossover,
                        replacement,
                        mutation: mutation.clone(),
                        max_generations: 200,
                        target_fitness: None,
                        record_history: true,
                        ..GaConfig::paper(vec![0.0; 3])
                    };
                    let (genome, stats) = solve(&problem, &config, 11);
                    let label = format!(
                        "{selection:?} {crossover:?} {replacement:?} {:?}",
                        mutation.operator
                    );
                    assert_eq!(stats.generations, 200, "{label}");
                    let history = stats.best_per_generation.unwrap();
                    assert_eq!(history.len(), 201, "{label}");
                    let best_ever = history.iter().copied().fold(f64::INFINITY, f64::min);
                    assert!(best_ever < 0.05, "{label}: best ever {best_ever}");
                    let elitist = matches!(replacement, Replacement::Generational { elites: 1 })
                        || (replacement == Replacement::PoolSurvives
                            && selection == Selection::Truncation);
                    if elitist {
                        let value = sphere_value(&genome);
                        assert!(value < 0.01, "{label}: final {value}");
                        assert!(
                            history.windows(2).all(|w| w[1] <= w[0]),
                            "{label}: an elitist run lost its best"
                        );
                    }
                }
            }
        }
    }
}
