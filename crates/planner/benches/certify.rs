//! Nanoseconds per certified motion: the motions of hgpp's and RRT-Connect's
//! plans of the paper scenes' default queries, certified one after another.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use planner::{CollisionChecker, Problem, Scene, Stop, certify_motion};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("certify");
    for name in ["narrow-passage", "large-obstacle"] {
        let s = Scene::load(fixtures::scene_file(name)).unwrap();
        for kind in ["hgpp", "rrt-connect"] {
            let planner = planner::planner_entry(kind).unwrap().for_scene(&s).unwrap();
            let checker = CollisionChecker::new(&s, planner::CollisionOptions::default());
            let problem = Problem::from_query(s.robot().clone(), s.query().unwrap());
            let plan = planner.plan(&problem, &Stop::never(), 1).unwrap();
            assert!(plan.certified());
            let motions = plan.configurations.len() - 1;
            group.throughput(Throughput::Elements(motions as u64));
            group.bench_function(format!("{name}/{}-plan-{motions}-motions", kind), |b| {
                b.iter(|| {
                    for w in plan.configurations.windows(2) {
                        black_box(certify_motion(s.robot(), &checker, &w[0], &w[1]));
                    }
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
