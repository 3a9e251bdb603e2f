//! Global planner benchmarks: building the decomposition, graph and cuts, and
//! enumerating the classes of the default query, on both paper scenes.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use planner::{GlobalPlanner, GppConfig, Scene, Search};

fn scene(name: &str) -> Scene {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    Scene::load(root.join(format!("scenes/{name}.ron"))).unwrap()
}

fn bench(c: &mut Criterion) {
    for name in ["narrow-passage", "large-obstacle"] {
        let s = scene(name);
        let q = s.query().unwrap();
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

/// Enumeration on a random scene of 25 disjoint rectangles (a 5 × 5 jittered
/// grid), from one corner to the opposite one.
fn bench_cluttered(c: &mut Criterion) {
    use geometry::{Polygon, Workspace, pt};
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut obstacles = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            let x0 = 4.0 + i as f64 * 12.0 + rng.random_range(0.0..3.0);
            let y0 = 4.0 + j as f64 * 12.0 + rng.random_range(0.0..3.0);
            let (w, h) = (rng.random_range(2.0..6.0), rng.random_range(2.0..6.0));
            obstacles.push(Polygon::rectangle(x0, y0, x0 + w, y0 + h).unwrap());
        }
    }
    let s = Scene::new(
        "random-25",
        Workspace::new(64.0, 64.0),
        obstacles,
        planner::Robot {
            base: pt(1.0, 1.0),
            links: vec![8.0; 6],
        },
        None,
    )
    .unwrap();
    let gpp = GlobalPlanner::new(&s).unwrap();
    let (start, goal) = (pt(2.0, 2.0), pt(62.0, 62.0));
    let found = gpp.classes(start, goal, &GppConfig::default()).unwrap();
    eprintln!(
        "random-25: {} classes, {} expansions, truncated {}",
        found.classes.len(),
        found.expansions,
        found.truncated
    );
    c.bench_function("gpp/build/random-25", |b| {
        b.iter(|| GlobalPlanner::new(black_box(&s)).unwrap())
    });
    c.bench_function("gpp/classes/best-first/random-25", |b| {
        b.iter(|| {
            gpp.classes(black_box(start), black_box(goal), &GppConfig::default())
                .unwrap()
        })
    });
}

criterion_group!(benches, bench, bench_cluttered);
criterion_main!(benches);
