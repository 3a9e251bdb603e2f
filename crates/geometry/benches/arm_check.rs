//! Cost of checking one configuration of a 6-link arm against the paper's
//! narrow-passage scene (Fig. 4): the planner's innermost operation.
//!
//! Scene (`scenes/narrow-passage.ron`, through `fixtures`): workspace 67 × 53,
//! five rectangles, base (24, 2), six links of length 8. Joint angles are
//! relative: link k points along θ1 + … + θk.
//!
//! * `chain/*` – the chain check alone on precomputed joint points, as
//!   `chain_hits_from_free_base` and as one `segment_hits` per link (and, for
//!   comparison, one `capsule_hits` per link for a thick arm);
//! * `fk_and_chain/*` – forward kinematics (`sin_cos`) plus the chain check,
//!   for a collision-free configuration reaching into the passage and for one
//!   whose last link enters an obstacle (so every link is examined).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fixtures::PaperScene;
use geometry::{ObstacleSet, Point, Segment, pt};

/// The scene's arm, as constants for the hot loop; [`verify`] checks them
/// against the scene file.
const BASE: (f64, f64) = (24.0, 2.0);
const LINK: f64 = 8.0;

/// Reaches into the passage between the two long rectangles, tip near
/// (49.0, 26.0), about 1.9 from the nearest obstacle.
const FREE: [f64; 6] = [1.46, 0.3, -0.42, -1.16, -0.2, -0.09];
/// The same, with the last link turned down into the rectangle below the
/// passage; links 1–5 are free.
const COLLIDING: [f64; 6] = [1.46, 0.3, -0.42, -1.16, -0.2, -0.6];

/// Joint points, base first, by forward kinematics with relative angles.
#[inline]
fn joints(angles: &[f64; 6]) -> [Point; 7] {
    let mut points = [pt(BASE.0, BASE.1); 7];
    let mut heading = 0.0;
    for k in 0..6 {
        heading += angles[k];
        let (s, c) = heading.sin_cos();
        points[k + 1] = pt(points[k].x + LINK * c, points[k].y + LINK * s);
    }
    points
}

fn links(points: &[Point]) -> impl Iterator<Item = Segment> + '_ {
    points.windows(2).map(|w| Segment::new(w[0], w[1]))
}

/// Checks the configurations the benchmarks rely on, so that a change of
/// scene or library cannot silently turn the "free" case into a colliding one.
fn verify(scene: &PaperScene, set: &ObstacleSet) {
    let base = pt(BASE.0, BASE.1);
    assert_eq!(scene.base, base, "the base differs from the scene file's");
    assert_eq!(
        scene.links, [LINK; 6],
        "the links differ from the scene file's"
    );
    assert!(!set.contains(base), "the base must be free");
    let free = joints(&FREE);
    assert!(
        links(&free).all(|s| scene.workspace.contains_segment(&s)),
        "free arm leaves the workspace"
    );
    assert!(
        links(&free).all(|s| !set.segment_hits(&s)),
        "free arm collides"
    );
    assert!(!set.chain_hits_from_free_base(&free));
    let colliding = joints(&COLLIDING);
    assert!(links(&colliding).all(|s| scene.workspace.contains_segment(&s)));
    let hits: Vec<bool> = links(&colliding).map(|s| set.segment_hits(&s)).collect();
    assert_eq!(
        hits,
        [false, false, false, false, false, true],
        "only the last link collides"
    );
    assert!(set.chain_hits_from_free_base(&colliding));
}

fn bench_arm_check(c: &mut Criterion) {
    let scene = fixtures::narrow_passage();
    let set = ObstacleSet::new(scene.obstacles.clone());
    verify(&scene, &set);
    let free = joints(&FREE);
    let colliding = joints(&COLLIDING);

    let mut chain = c.benchmark_group("chain");
    for (name, points) in [("free", &free), ("colliding", &colliding)] {
        chain.bench_function(format!("chain_hits_from_free_base/{name}"), |b| {
            b.iter(|| set.chain_hits_from_free_base(black_box(&points[..])))
        });
        chain.bench_function(format!("segment_hits_per_link/{name}"), |b| {
            b.iter(|| links(black_box(&points[..])).any(|s| set.segment_hits(&s)))
        });
    }
    chain.bench_function("capsule_hits_per_link/free/r=0.5", |b| {
        b.iter(|| links(black_box(&free[..])).any(|s| set.capsule_hits(&s, 0.5)))
    });
    chain.finish();

    let mut full = c.benchmark_group("fk_and_chain");
    for (name, angles) in [("free", &FREE), ("colliding", &COLLIDING)] {
        full.bench_function(name, |b| {
            b.iter(|| set.chain_hits_from_free_base(&joints(black_box(angles))))
        });
    }
    full.finish();
}

criterion_group!(benches, bench_arm_check);
criterion_main!(benches);
