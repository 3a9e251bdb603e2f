//! Reproducibility, and reuse of a population against a new objective (the
//! paper's non-random initial population).

mod common;

use common::{ArmReach, Counting, Sphere};
use ga::{GaConfig, Population, Problem, linear_rates};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn run(seed: u64) -> (Population, ga::RunStats) {
    let problem = ArmReach::new(6, (2.5, -1.5));
    let mut config = GaConfig::paper(linear_rates(0.4, 0.9, 6));
    config.target_fitness = Some(1e-3);
    config.max_generations = 150;
    config.record_history = true;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut population = Population::random(problem.domains(), 100, &mut rng).unwrap();
    let stats = population.evolve(&problem, &config, &mut rng).unwrap();
    (population, stats)
}

#[test]
fn the_same_seed_gives_the_same_population_and_stats_bit_for_bit() {
    let (first, first_stats) = run(2024);
    let (second, second_stats) = run(2024);
    assert_eq!(first_stats, second_stats);
    let bits = |p: &Population| p.as_flat().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&first), bits(&second));
    let fitness_bits = |p: &Population| {
        p.fitness()
            .unwrap()
            .iter()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(fitness_bits(&first), fitness_bits(&second));
}

#[test]
fn different_seeds_give_different_populations() {
    let (first, first_stats) = run(1);
    let (second, second_stats) = run(2);
    assert_ne!(first.as_flat(), second.as_flat());
    assert_ne!(
        first_stats.best_per_generation,
        second_stats.best_per_generation
    );
}

#[test]
fn a_reused_population_is_re_evaluated_against_the_new_objective_before_it_changes() {
    let first = Sphere::centred(vec![1.0, -2.0, 0.5]);
    let second = Counting::new(Sphere::centred(vec![1.3, -1.8, 0.2]));
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut population = Population::random(first.domains(), 60, &mut rng).unwrap();
    let mut config = GaConfig::paper(vec![0.3; 3]);
    config.target_fitness = Some(1e-4);
    population.evolve(&first, &config, &mut rng).unwrap();
    let reused: Vec<Vec<f64>> = population.genomes().map(<[f64]>::to_vec).collect();

    // No generation: only the re-evaluation. The genomes stay as they were and
    // the best is the reused member that is best under the new objective.
    config.max_generations = 0;
    config.target_fitness = None;
    config.record_history = true;
    let stats = population.evolve(&second, &config, &mut rng).unwrap();
    assert_eq!(stats.generations, 0);
    assert_eq!(second.evaluated.get(), 60);
    assert_eq!(stats.evaluations, 60);
    let now: Vec<Vec<f64>> = population.genomes().map(<[f64]>::to_vec).collect();
    assert_eq!(now, reused);
    let expected_best = reused
        .iter()
        .map(|g| second.inner.fitness(g))
        .fold(f64::INFINITY, f64::min);
    let (best_genome, best_fitness) = population.best().unwrap();
    assert_eq!(best_fitness, expected_best);
    assert!(reused.iter().any(|g| g == best_genome));
    assert_eq!(stats.best_per_generation, Some(vec![expected_best]));
    for (genome, &fitness) in reused.iter().zip(population.fitness().unwrap()) {
        assert_eq!(fitness, second.inner.fitness(genome));
    }
}

#[test]
fn the_first_generation_against_a_new_objective_starts_from_the_reused_members() {
    let first = Sphere::centred(vec![1.0, -2.0, 0.5]);
    let second = Sphere::centred(vec![1.3, -1.8, 0.2]);
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut population = Population::random(first.domains(), 100, &mut rng).unwrap();
    let mut config = GaConfig::paper(vec![0.3; 3]);
    config.target_fitness = Some(1e-4);
    population.evolve(&first, &config, &mut rng).unwrap();
    let reused: Vec<Vec<f64>> = population.genomes().map(<[f64]>::to_vec).collect();

    // One generation of the paper's scheme keeps the fittest half under the
    // NEW objective unchanged; every other member is an offspring of them.
    config.max_generations = 1;
    config.target_fitness = None;
    population.evolve(&second, &config, &mut rng).unwrap();
    let fittest_half = |problem: &Sphere| {
        let mut sorted = reused.clone();
        sorted.sort_by(|a, b| problem.fitness(a).total_cmp(&problem.fitness(b)));
        sorted.truncate(50);
        sorted
    };
    let survivors = fittest_half(&second);
    // The two objectives rank the old population differently, so keeping the
    // right half shows that the population was re-evaluated.
    let mut old_half = fittest_half(&first);
    old_half.retain(|g| !survivors.contains(g));
    assert!(!old_half.is_empty());

    let now: Vec<Vec<f64>> = population.genomes().map(<[f64]>::to_vec).collect();
    for survivor in &survivors {
        assert!(now.contains(survivor), "survivor {survivor:?} lost");
    }
    let best_reused = second.fitness(&survivors[0]);
    assert!(population.best().unwrap().1 <= best_reused);

    // An offspring gene is a survivor's gene of the same index unless it was
    // redrawn (rate 0.3): about 70% of the 150 offspring genes are inherited.
    let offspring: Vec<&Vec<f64>> = now.iter().filter(|g| !survivors.contains(g)).collect();
    assert!(offspring.len() <= 50);
    let genes = offspring.len() * 3;
    let inherited = offspring
        .iter()
        .flat_map(|g| g.iter().enumerate())
        .filter(|&(i, x)| survivors.iter().any(|s| s[i] == *x))
        .count();
    assert!(
        2 * inherited >= genes,
        "only {inherited} of {genes} offspring genes inherited"
    );
}

#[test]
fn a_reused_population_reaches_a_nearby_goal_much_faster_than_a_random_one() {
    // The paper's LMP: consecutive intermediate goals are close, so the
    // population solved for one goal is a head start for the next.
    let config = GaConfig::paper(linear_rates(0.4, 0.9, 6));
    let (mut reused_generations, mut random_generations) = (0, 0);
    for seed in 0..8 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let old_goal = ArmReach::new(6, (3.0, 2.0));
        let new_goal = ArmReach::new(6, (3.1, 2.05));
        let mut population = Population::random(old_goal.domains(), 100, &mut rng).unwrap();
        assert!(
            population
                .evolve(&old_goal, &config, &mut rng)
                .unwrap()
                .reached_target
        );
        let stats = population.evolve(&new_goal, &config, &mut rng).unwrap();
        assert!(stats.reached_target);
        reused_generations += stats.generations;

        let mut fresh = Population::random(new_goal.domains(), 100, &mut rng).unwrap();
        random_generations += fresh
            .evolve(&new_goal, &config, &mut rng)
            .unwrap()
            .generations;
    }
    assert!(
        2 * reused_generations < random_generations,
        "reused {reused_generations} vs random {random_generations} generations"
    );
}
