//! The hot loop: the IK fitness (forward kinematics + collision) on the
//! narrow-passage scene, evaluated one genome at a time and as a batch of a
//! population of 100. Throughput is reported in evaluations per second.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ga::Problem;
use planner::{
    CollisionChecker, CollisionOptions, IkProblem, PAPER_V_MAX, Paper, Planner, Policy, Scene, Stop,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn scene(name: &str) -> Scene {
    Scene::load(fixtures::scene_file(name)).unwrap()
}

fn bench(c: &mut Criterion) {
    let s = scene("narrow-passage");
    let q = s.query().unwrap();
    let checker = CollisionChecker::new(&s, CollisionOptions::default());
    let problem = IkProblem::new(s.robot(), checker, q.goal, PAPER_V_MAX);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    // A realistic population: converged on the start point, so most members
    // are collision-free arms reaching into the scene (random genomes mostly
    // hit a wall with the first link and exit early).
    let planner = Paper::for_scene(&s, Policy::AllClasses).unwrap();
    let start = planner.solve_start(s.robot(), q.start, 1, &mut rng);
    let genomes = start.genomes().to_vec();
    let mut out = vec![0.0; 100];
    let mut group = c.benchmark_group("fitness");
    group.throughput(Throughput::Elements(100));
    group.bench_function("narrow-passage/batch-100", |b| {
        b.iter(|| problem.fitness_batch(black_box(&genomes), &mut out))
    });
    group.bench_function("narrow-passage/one-by-one-100", |b| {
        b.iter(|| {
            for (g, o) in genomes.chunks_exact(6).zip(out.iter_mut()) {
                *o = problem.fitness(black_box(g));
            }
        })
    });
    group.finish();

    let mut group = c.benchmark_group("plan");
    group.sample_size(10);
    for name in ["narrow-passage", "large-obstacle"] {
        let s = scene(name);
        let q = s.query().unwrap();
        let planner = Paper::for_scene(&s, Policy::AllClasses).unwrap();
        let problem = planner::Problem::from_query(s.robot().clone(), q);
        group.bench_function(format!("{name}/default-query"), |b| {
            b.iter(|| {
                planner
                    .plan(black_box(&problem), &Stop::never(), 1)
                    .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
