//! Global planner benchmarks: building the decomposition, graph and cuts, and
//! enumerating the classes of the default query, on both paper scenes.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use planner::{GlobalPlanner, GppConfig, Scene, Search};

fn scene(name: &str) -> Scene {
    Scene::load(fixtures::scene_file(name)).unwrap()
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
    let (workspace, obstacles) = fixtures::jittered_grid(25, 3);
    let robot = planner::Robot::new(planner::Point::new(1.0, 1.0), vec![8.0; 6]).unwrap();
    let s = Scene::new("random-25", workspace, obstacles, robot, None).unwrap();
    let gpp = GlobalPlanner::new(&s).unwrap();
    let (start, goal) = (
        planner::Point::new(2.0, 2.0),
        planner::Point::new(62.0, 62.0),
    );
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
