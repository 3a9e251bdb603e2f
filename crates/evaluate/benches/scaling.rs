//! The scaling benchmark under criterion: building the global planner and
//! finding the first class on random scenes of 10 to 300 obstacles (1,000
//! runs in `cargo xtask scaling`, with peak memory and whole plans).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use evaluate::scaling::scaling_scene;
use planner::{GlobalPlanner, GppConfig};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for n in [10, 30, 100, 300] {
        let scene = scaling_scene(n, 1).unwrap();
        let q = scene.query().unwrap();
        group.bench_function(format!("build/{n}"), |b| {
            b.iter(|| GlobalPlanner::new(black_box(&scene)).unwrap())
        });
        let gpp = GlobalPlanner::new(&scene).unwrap();
        group.bench_function(format!("first-class/{n}"), |b| {
            b.iter(|| {
                gpp.first_classes(
                    black_box(q.start),
                    black_box(q.goal),
                    scene.robot().reach(),
                    &GppConfig::default(),
                    Some(1),
                    None,
                )
                .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
