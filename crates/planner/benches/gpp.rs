//! Global planner benchmarks: building the decomposition, graph and cuts, and
//! enumerating the classes of the default query, on both paper scenes.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use planner::Scene;
use planner::gpp::{GlobalPlanner, GppConfig, Search};

fn scene(name: &str) -> Scene {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    Scene::load(root.join(format!("scenes/{name}.ron"))).unwrap()
}

fn bench(c: &mut Criterion) {
    for name in ["narrow-passage", "large-obstacle"] {
        let s = scene(name);
        let q = s.query.unwrap();
        c.bench_function(&format!("gpp/build/{name}"), |b| {
            b.iter(|| GlobalPlanner::new(black_box(&s)).unwrap())
        });
        let gpp = GlobalPlanner::new(&s).unwrap();
        for (label, search) in [
            ("best-first", Search::BestFirst),
            ("depth-first", Search::DepthFirst),
        ] {
            let config = GppConfig {
                search,
                ..GppConfig::default()
            };
            c.bench_function(&format!("gpp/classes/{label}/{name}"), |b| {
                b.iter(|| {
                    gpp.classes(black_box(q.start), black_box(q.goal), &config)
                        .unwrap()
                })
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
