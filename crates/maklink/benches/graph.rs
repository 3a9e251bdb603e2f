//! Decomposition and visibility-graph construction on the paper's two scenes
//! and on a seeded random scene of 25 obstacles.
//!
//! Run: `cargo bench -p hgpp-maklink --bench graph -- --warm-up-time 1 --measurement-time 2`

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use geometry::{Polygon, Workspace};
use maklink::{Decomposition, VisibilityGraph};

fn build_all(ws: &Workspace, obstacles: &[Polygon]) -> usize {
    let d = Decomposition::build(ws, obstacles).expect("valid scene");
    VisibilityGraph::new(&d).edges().len()
}

fn workspace_and_obstacles(scene: fixtures::PaperScene) -> (Workspace, Vec<Polygon>) {
    (scene.workspace, scene.obstacles)
}

fn scenes() -> Vec<(&'static str, (Workspace, Vec<Polygon>))> {
    vec![
        (
            "narrow_passage",
            workspace_and_obstacles(fixtures::narrow_passage()),
        ),
        (
            "large_obstacle",
            workspace_and_obstacles(fixtures::large_obstacle()),
        ),
        ("random_25", common::seeded_grid_scene(7, 5, 5)),
    ]
}

fn bench_graph(c: &mut Criterion) {
    let mut group = c.benchmark_group("decomposition_and_graph");
    for (name, (ws, obstacles)) in scenes() {
        group.bench_function(name, |b| {
            b.iter(|| build_all(black_box(&ws), black_box(&obstacles)))
        });
    }
    group.finish();

    let (ws, obstacles) = common::seeded_grid_scene(7, 5, 5);
    assert_eq!(obstacles.len(), 25);
    let mut group = c.benchmark_group("random_25_parts");
    group.bench_function("decomposition", |b| {
        b.iter(|| Decomposition::build(black_box(&ws), black_box(&obstacles)).expect("valid scene"))
    });
    let d = Decomposition::build(&ws, &obstacles).expect("valid scene");
    group.bench_function("visibility_graph", |b| {
        b.iter(|| VisibilityGraph::new(black_box(&d)))
    });
    group.bench_function("query", |b| {
        let g = VisibilityGraph::new(&d);
        b.iter(|| {
            g.with_query(
                black_box(geometry::pt(1.0, 1.0)),
                black_box(geometry::pt(119.0, 119.0)),
            )
            .expect("free points")
        })
    });
    group.bench_function("cells", |b| b.iter(|| black_box(&d).cells()));
    group.finish();
}

criterion_group!(benches, bench_graph);
criterion_main!(benches);
