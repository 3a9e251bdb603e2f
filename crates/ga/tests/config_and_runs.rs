//! Configuration defaults and validation, run accounting and termination.

mod common;

use common::{Counting, Sphere};
use ga::{
    Crossover, Domain, GaConfig, GaError, Mutation, MutationOperator, Population, Problem,
    Replacement, Selection, Sigma, linear_rates,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn assert_close(actual: &[f64], expected: &[f64]) {
    assert_eq!(actual.len(), expected.len(), "{actual:?}");
    for (a, e) in actual.iter().zip(expected) {
        assert!((a - e).abs() < 1e-12, "{actual:?} vs {expected:?}");
    }
}

#[test]
fn linear_rates_reproduce_the_papers_increasing_example() {
    assert_close(
        &linear_rates(0.2, 0.6, 6),
        &[0.2, 0.28, 0.36, 0.44, 0.52, 0.6],
    );
}

#[test]
fn linear_rates_reproduce_the_papers_decreasing_example() {
    assert_close(&linear_rates(0.8, 0.3, 6), &[0.8, 0.7, 0.6, 0.5, 0.4, 0.3]);
}

#[test]
fn linear_rates_keep_the_ends_exact_and_handle_short_lists() {
    let rates = linear_rates(0.4, 0.9, 6);
    assert_eq!((rates[0], rates[5]), (0.4, 0.9));
    assert_eq!(linear_rates(0.4, 0.9, 1), vec![0.4]);
    assert!(linear_rates(0.4, 0.9, 0).is_empty());
}

#[test]
fn paper_config_has_the_papers_parameters() {
    let config = GaConfig::paper(vec![0.5; 6]);
    assert_eq!(config.selection, Selection::Truncation);
    assert_eq!(config.pool_fraction, 0.5);
    assert_eq!(config.pool_size(100), 50);
    assert_eq!(config.crossover, Crossover::SingleGene);
    assert_eq!(config.mutation.operator, MutationOperator::UniformReset);
    assert_eq!(config.mutation.rates, vec![0.5; 6]);
    assert_eq!(config.replacement, Replacement::PoolSurvives);
    assert_eq!(config.max_generations, 600);
    assert_eq!(config.target_fitness, Some(0.1));
    assert!(!config.record_history);
}

#[test]
fn bad_configurations_are_errors_not_panics() {
    let domains = [Domain::ANGLE; 3];
    let ok = GaConfig::paper(vec![0.3; 3]);
    assert_eq!(ok.validate(&domains, 100), Ok(()));
    let cases: Vec<(GaConfig, usize, GaError)> = vec![
        (
            GaConfig::paper(vec![0.3; 2]),
            100,
            GaError::PerGeneLength {
                what: "mutation rates",
                expected: 3,
                found: 2,
            },
        ),
        (
            GaConfig::paper(vec![0.3, 1.5, 0.3]),
            100,
            GaError::InvalidMutationRate { gene: 1, rate: 1.5 },
        ),
        (
            GaConfig {
                pool_fraction: 0.0,
                ..ok.clone()
            },
            100,
            GaError::InvalidPoolFraction(0.0),
        ),
        (
            GaConfig {
                pool_fraction: 1.0,
                ..ok.clone()
            },
            100,
            GaError::NoRoomForOffspring {
                pool: 100,
                size: 100,
            },
        ),
        (
            GaConfig {
                selection: Selection::Tournament { size: 0 },
                ..ok.clone()
            },
            100,
            GaError::InvalidTournamentSize,
        ),
        (
            GaConfig {
                replacement: Replacement::Generational { elites: 10 },
                ..ok.clone()
            },
            10,
            GaError::TooManyElites {
                elites: 10,
                size: 10,
            },
        ),
        (
            GaConfig {
                mutation: Mutation::gaussian(vec![0.3; 3], Sigma::PerGene(vec![0.1, -0.1, 0.1])),
                ..ok.clone()
            },
            100,
            GaError::InvalidSigma {
                gene: 1,
                sigma: -0.1,
            },
        ),
        (
            GaConfig {
                target_fitness: Some(f64::NAN),
                ..ok.clone()
            },
            100,
            GaError::NanTarget,
        ),
        (
            ok.clone(),
            1,
            GaError::PopulationTooSmall { size: 1, min: 2 },
        ),
    ];
    for (config, size, expected) in cases {
        assert_eq!(config.validate(&domains, size), Err(expected));
    }
}

#[test]
fn bad_populations_are_errors_not_panics() {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let interval = Domain::Interval { lo: 0.0, hi: 1.0 };
    assert_eq!(
        Population::random(&[], 10, &mut rng).unwrap_err(),
        GaError::NoGenes
    );
    assert!(matches!(
        Population::random(&[Domain::Interval { lo: 1.0, hi: 0.0 }], 10, &mut rng),
        Err(GaError::InvalidDomain { gene: 0, .. })
    ));
    assert_eq!(
        Population::random(&[interval], 1, &mut rng).unwrap_err(),
        GaError::PopulationTooSmall { size: 1, min: 2 }
    );
    assert_eq!(
        Population::from_genomes(&[interval; 2], vec![0.5; 5]).unwrap_err(),
        GaError::RaggedGenomes {
            len: 5,
            dimension: 2
        }
    );
    assert_eq!(
        Population::from_genomes(&[interval; 2], vec![0.5, 0.5, 0.5, 1.5]).unwrap_err(),
        GaError::GeneOutOfDomain {
            member: 1,
            gene: 1,
            value: 1.5
        }
    );
    // 2π is the excluded end of an angle's turn.
    assert!(matches!(
        Population::from_genomes(&[Domain::ANGLE], vec![0.0, std::f64::consts::TAU]),
        Err(GaError::GeneOutOfDomain { member: 1, .. })
    ));
}

#[test]
fn evolving_against_a_problem_of_other_domains_is_an_error_and_changes_nothing() {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let sphere = Sphere::new(3);
    let mut population = Population::random(sphere.domains(), 20, &mut rng).unwrap();
    let before = population.as_flat().to_vec();
    let config = GaConfig::paper(vec![0.3; 3]);
    assert_eq!(
        population.evolve(&Sphere::new(4), &config, &mut rng),
        Err(GaError::DimensionMismatch {
            expected: 3,
            found: 4
        })
    );
    let mut shifted = Sphere::new(3);
    shifted.domains[2] = Domain::Interval { lo: -5.0, hi: 6.0 };
    assert_eq!(
        population.evolve(&shifted, &config, &mut rng),
        Err(GaError::DomainMismatch { gene: 2 })
    );
    assert_eq!(population.as_flat(), &before[..]);
    assert!(population.best().is_none());
    assert!(population.fitness().is_none());
}

#[test]
fn evaluations_count_the_re_evaluation_and_each_generations_offspring() {
    // 101 members: a pool of 50 survives, 51 offspring per generation (the
    // last pair contributes one child).
    for (size, replacement, per_generation) in [
        (100, Replacement::PoolSurvives, 50),
        (101, Replacement::PoolSurvives, 51),
        (7, Replacement::PoolSurvives, 4),
        (101, Replacement::Generational { elites: 0 }, 101),
        (101, Replacement::Generational { elites: 4 }, 97),
    ] {
        let problem = Counting::new(Sphere::new(3));
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut population = Population::random(problem.domains(), size, &mut rng).unwrap();
        let config = GaConfig {
            replacement,
            max_generations: 25,
            target_fitness: None,
            ..GaConfig::paper(vec![0.3; 3])
        };
        let stats = population.evolve(&problem, &config, &mut rng).unwrap();
        assert_eq!(stats.generations, 25);
        assert_eq!(problem.evaluated.get(), (size + 25 * per_generation) as u64);
        assert_eq!(stats.evaluations, problem.evaluated.get());
        // One batch for the re-evaluation, one per generation.
        assert_eq!(problem.batches.get(), 26);
        assert_eq!(population.len(), size);
        // The reported fitness is the problem's own value for each member.
        for (genome, &fitness) in population.genomes().zip(population.fitness().unwrap()) {
            assert_eq!(fitness, problem.inner.fitness(genome));
        }
    }
}

#[test]
fn a_run_stops_at_the_first_generation_below_the_target() {
    let problem = Sphere::new(3);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut population = Population::random(problem.domains(), 100, &mut rng).unwrap();
    let config = GaConfig {
        target_fitness: Some(0.01),
        record_history: true,
        ..GaConfig::paper(vec![0.3; 3])
    };
    let stats = population.evolve(&problem, &config, &mut rng).unwrap();
    assert!(stats.reached_target);
    let history = stats.best_per_generation.unwrap();
    assert_eq!(history.len(), stats.generations + 1);
    assert!(history[stats.generations] < 0.01);
    assert!(history[..stats.generations].iter().all(|&b| b >= 0.01));
    assert!(problem.fitness(population.best().unwrap().0) < 0.01);

    // Already below the target: the re-evaluation alone ends the run.
    let again = population.evolve(&problem, &config, &mut rng).unwrap();
    assert_eq!(again.generations, 0);
    assert_eq!(again.evaluations, 100);
    assert!(again.reached_target);
}

#[test]
fn without_a_target_a_run_uses_its_whole_budget() {
    let problem = Sphere::new(2);
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut population = Population::random(problem.domains(), 30, &mut rng).unwrap();
    let config = GaConfig {
        target_fitness: None,
        max_generations: 77,
        ..GaConfig::paper(vec![0.3; 2])
    };
    let stats = population.evolve(&problem, &config, &mut rng).unwrap();
    assert_eq!(stats.generations, 77);
    assert!(!stats.reached_target);
    assert!(stats.best_per_generation.is_none());
}

/// Regression guard: a NaN fitness must rank last, never first (under
/// `total_cmp` a negative NaN would sort before every number).
#[test]
fn negative_nan_fitness_does_not_rank_first() {
    #[derive(Debug)]
    struct NanLeft(Vec<Domain>);
    impl Problem for NanLeft {
        fn domains(&self) -> &[Domain] {
            &self.0
        }
        fn fitness(&self, genome: &[f64]) -> f64 {
            if genome[0] < 0.0 {
                -f64::NAN
            } else {
                genome[0]
            }
        }
    }
    let problem = NanLeft(vec![Domain::Interval { lo: -1.0, hi: 1.0 }]);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut population = Population::random(problem.domains(), 40, &mut rng).unwrap();
    let config = GaConfig {
        target_fitness: None,
        max_generations: 50,
        ..GaConfig::paper(vec![0.5])
    };
    let stats = population.evolve(&problem, &config, &mut rng).unwrap();
    let (genome, fitness) = population.best().unwrap();
    assert!(genome[0] >= 0.0 && fitness == genome[0]);
    assert!(!stats.best_fitness.is_nan());
    assert!(population.fitness().unwrap().iter().all(|f| !f.is_nan()));
}

#[test]
fn seeded_members_are_kept_as_given_until_evolved() {
    let domains = [Domain::ANGLE; 2];
    let genomes = vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let population = Population::from_genomes(&domains, genomes.clone()).unwrap();
    assert_eq!(population.len(), 3);
    assert_eq!(population.dimension(), 2);
    assert_eq!(population.as_flat(), &genomes[..]);
    assert_eq!(population.genome(1), Some(&[2.0, 3.0][..]));
    assert_eq!(population.genome(3), None);
    assert!(population.best().is_none());
}

#[test]
fn the_default_batch_evaluates_each_genome_in_order() {
    let problem = Sphere::new(2);
    let genomes = [1.0, 2.0, 0.0, 0.0, -3.0, 1.0];
    let mut out = [f64::NAN; 3];
    problem.fitness_batch(&genomes, &mut out);
    assert_eq!(out, [5.0, 0.0, 10.0]);
}
