//! Cost of classifying the planner's candidate paths: 30-segment polylines on
//! a scene of 27 obstacles (a 5 × 5 grid of squares plus two long bars that
//! split other obstacles' cuts).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use geometry::{Point, Polygon, Workspace, pt};
use homotopy::{HomotopyContext, HomotopySignature, PathWord};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn scene() -> (Workspace, Vec<Polygon>) {
    let ws = Workspace::new(100.0, 100.0);
    let mut obstacles = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            let (x, y) = (8.0 + 18.0 * i as f64, 8.0 + 18.0 * j as f64);
            obstacles.push(Polygon::rectangle(x, y, x + 8.0, y + 8.0).unwrap());
        }
    }
    obstacles.push(Polygon::rectangle(5.0, 3.0, 95.0, 5.0).unwrap());
    obstacles.push(Polygon::rectangle(20.0, 20.0, 80.0, 22.0).unwrap());
    (ws, obstacles)
}

/// Random walks of 30 segments, each step up to 15 units: every segment
/// crosses about one cut line on average.
fn paths(count: usize) -> Vec<Vec<Point>> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    (0..count)
        .map(|_| {
            let mut p = pt(rng.random_range(0.0..100.0), rng.random_range(0.0..100.0));
            let mut path = vec![p];
            for _ in 0..30 {
                p = pt(
                    (p.x + rng.random_range(-15.0..15.0)).clamp(0.0, 100.0),
                    (p.y + rng.random_range(-15.0..15.0)).clamp(0.0, 100.0),
                );
                path.push(p);
            }
            path
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let (ws, obstacles) = scene();
    let ctx = HomotopyContext::new(&ws, &obstacles).unwrap();
    let paths = paths(1000);

    c.bench_function("context_new_27_obstacles", |b| {
        b.iter(|| HomotopyContext::new(black_box(&ws), black_box(&obstacles)).unwrap())
    });
    c.bench_function("signature_1000_paths_30_segments", |b| {
        b.iter(|| {
            for p in &paths {
                black_box(ctx.signature(black_box(p)));
            }
        })
    });
    c.bench_function("signature_into_1000_paths_30_segments", |b| {
        let mut buf = HomotopySignature::trivial();
        b.iter(|| {
            for p in &paths {
                ctx.signature_into(black_box(p), &mut buf);
                black_box(&buf);
            }
        })
    });
    c.bench_function("path_word_push_pop_1000_paths_30_segments", |b| {
        // Depth-first style: push every segment, then pop back to the root.
        let mut word = PathWord::new();
        b.iter(|| {
            for p in &paths {
                for w in p.windows(2) {
                    ctx.push_segment(&mut word, w[0], w[1]);
                }
                black_box(word.signature());
                while word.pop_segment() {}
            }
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
