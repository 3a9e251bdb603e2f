//! hgpp's classes in parallel on long arms: one plan of OMPL's worlds
//! (`cargo xtask long-arms`'s runs, seed 0) on a rayon pool of 1 and of 2
//! threads. On the constricted world the shortest class fails and the
//! second succeeds, so an idle thread follows the second while the first
//! fails; on the corridor the shortest succeeds, and the second thread
//! should cost nothing. The plans are the same on both pools (checked here
//! before timing; the long-arms runner's test checks whole runs).

use criterion::{Criterion, criterion_group, criterion_main};
use evaluate::long_arms::{World, plan_world};
use planner::{PlannerOptions, planner_entry};

fn bench(c: &mut Criterion) {
    let entry = planner_entry("hgpp").unwrap();
    let options = PlannerOptions::default();
    let mut group = c.benchmark_group("parallel-classes");
    group.sample_size(10);
    for (world, links) in [
        (World::Constricted, 100),
        (World::Constricted, 200),
        (World::Corridor, 100),
    ] {
        let pools: Vec<_> = [1, 2]
            .map(|t| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .build()
                    .unwrap()
            })
            .into();
        let plans: Vec<_> = pools
            .iter()
            .map(|pool| {
                pool.install(|| {
                    plan_world(world, links, entry, &options, None, 0)
                        .unwrap()
                        .2
                })
                .unwrap()
            })
            .collect();
        assert!(plans[0].certified(), "{world:?}-{links}");
        assert_eq!(plans[0].configurations, plans[1].configurations);
        for (pool, threads) in pools.iter().zip([1, 2]) {
            group.bench_function(format!("{world:?}-{links}/{threads}-threads"), |b| {
                b.iter(|| pool.install(|| plan_world(world, links, entry, &options, None, 0)))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
