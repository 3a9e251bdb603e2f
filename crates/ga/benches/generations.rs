//! Generations per second for a population of 100 on a 6-gene problem.
//!
//! Each iteration runs 100 generations (plus the run's initial re-evaluation
//! of the 100 members), so criterion's element throughput is generations per
//! second. Under the paper's scheme a generation evaluates 50 offspring.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ga::{
    Crossover, Domain, GaConfig, Mutation, Population, Problem, Replacement, Selection, Sigma,
    linear_rates,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const GENERATIONS: usize = 100;

/// The end-effector distance of a 6-joint planar arm of unit links from a
/// goal: the paper's `D_s` without obstacles.
struct ArmReach {
    domains: [Domain; 6],
    goal: (f64, f64),
}

impl Problem for ArmReach {
    fn domains(&self) -> &[Domain] {
        &self.domains
    }

    fn fitness(&self, genome: &[f64]) -> f64 {
        let (mut x, mut y, mut heading) = (0.0, 0.0, 0.0);
        for angle in genome {
            heading += angle;
            let (sin, cos) = heading.sin_cos();
            x += cos;
            y += sin;
        }
        (x - self.goal.0).hypot(y - self.goal.1)
    }
}

/// A fitness that costs almost nothing, to expose the engine's own overhead.
struct SumOfGenes([Domain; 6]);

impl Problem for SumOfGenes {
    fn domains(&self) -> &[Domain] {
        &self.0
    }

    fn fitness(&self, genome: &[f64]) -> f64 {
        genome.iter().sum()
    }
}

fn bench_run<P: Problem>(c: &mut Criterion, name: &str, problem: &P, config: &GaConfig) {
    let mut group = c.benchmark_group("generations");
    group.throughput(Throughput::Elements(GENERATIONS as u64));
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut population = Population::random(problem.domains(), 100, &mut rng).unwrap();
    group.bench_function(name, |b| {
        b.iter(|| {
            let stats = population
                .evolve(black_box(problem), config, &mut rng)
                .unwrap();
            black_box(stats.best_fitness)
        })
    });
    group.finish();
}

fn generations(c: &mut Criterion) {
    let arm = ArmReach {
        domains: [Domain::ANGLE; 6],
        goal: (3.0, 2.0),
    };
    let paper = GaConfig {
        max_generations: GENERATIONS,
        target_fitness: None,
        ..GaConfig::paper(linear_rates(0.4, 0.9, 6))
    };
    bench_run(c, "paper/arm6", &arm, &paper);
    bench_run(c, "paper/sum6", &SumOfGenes([Domain::ANGLE; 6]), &paper);

    let gaussian = GaConfig {
        selection: Selection::Tournament { size: 3 },
        crossover: Crossover::Uniform,
        mutation: Mutation::gaussian(linear_rates(0.4, 0.9, 6), Sigma::WidthFraction(0.02)),
        replacement: Replacement::Generational { elites: 2 },
        ..paper.clone()
    };
    bench_run(c, "gaussian_generational/arm6", &arm, &gaussian);
}

criterion_group!(benches, generations);
criterion_main!(benches);
