//! Tests that need the crate's private constructor: the homotopy relation
//! must not depend on where the cuts are placed.

use fixtures::rect;
use geometry::{Point, Polygon, Segment, Workspace, pt};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::HomotopyContext;

fn scenes() -> Vec<(Workspace, Vec<Polygon>)> {
    vec![
        (
            Workspace::new(20.0, 12.0),
            vec![
                rect(3.0, 2.0, 7.0, 3.5),
                rect(3.5, 6.0, 6.5, 8.0),
                Polygon::new(vec![
                    pt(9.0, 2.0),
                    pt(13.0, 2.0),
                    pt(13.0, 7.0),
                    pt(12.0, 7.0),
                    pt(12.0, 3.0),
                    pt(10.0, 3.0),
                    pt(10.0, 7.0),
                    pt(9.0, 7.0),
                ])
                .unwrap(),
                rect(15.5, 9.0, 16.5, 12.0),
                rect(8.5, 9.0, 10.0, 10.0),
                rect(10.0, 9.5, 11.5, 10.5),
                rect(1.0, 0.0, 2.0, 3.0),
            ],
        ),
        (
            Workspace::new(12.0, 10.0),
            vec![
                rect(2.0, 2.0, 10.0, 3.0),
                rect(3.0, 4.0, 9.0, 5.0),
                rect(4.0, 6.0, 8.0, 7.0),
                rect(5.0, 7.0, 7.0, 8.0),
            ],
        ),
    ]
}

fn point_free(ws: &Workspace, obstacles: &[Polygon], p: Point) -> bool {
    ws.contains(p) && obstacles.iter().all(|o| !o.contains_strictly(p))
}

fn segment_free(obstacles: &[Polygon], a: Point, b: Point) -> bool {
    let s = Segment::new(a, b);
    obstacles.iter().all(|o| !o.segment_enters_interior(&s))
}

fn random_free_point(rng: &mut ChaCha8Rng, ws: &Workspace, obstacles: &[Polygon]) -> Point {
    loop {
        let p = pt(
            rng.random_range(0.0..ws.width),
            rng.random_range(0.0..ws.height),
        );
        if point_free(ws, obstacles, p) {
            return p;
        }
    }
}

/// Random free polylines from `from` to `to`, built by rejection.
fn random_free_paths(
    rng: &mut ChaCha8Rng,
    ws: &Workspace,
    obstacles: &[Polygon],
    from: Point,
    to: Point,
    count: usize,
) -> Vec<Vec<Point>> {
    let mut out = Vec::new();
    while out.len() < count {
        let mut p = vec![from];
        for _ in 0..rng.random_range(1..5) {
            let q = random_free_point(rng, ws, obstacles);
            if segment_free(obstacles, *p.last().unwrap(), q) {
                p.push(q);
            }
        }
        if segment_free(obstacles, *p.last().unwrap(), to) {
            p.push(to);
            out.push(p);
        }
    }
    out
}

/// Other valid cut positions: every obstacle whose x-span meets the
/// workspace gets a cut (superfluous ones for wall obstacles too), at a
/// random x inside its span that keeps away from vertex x values and from
/// the cuts chosen before.
fn random_cut_xs(rng: &mut ChaCha8Rng, obstacles: &[Polygon]) -> Vec<Option<f64>> {
    let vertex_xs: Vec<f64> = obstacles
        .iter()
        .flat_map(|o| o.vertices().iter().map(|v| v.x))
        .collect();
    let mut chosen: Vec<f64> = Vec::new();
    obstacles
        .iter()
        .map(|o| {
            let (lo, hi) = (o.aabb().min.x, o.aabb().max.x);
            for _ in 0..1000 {
                let x = rng.random_range(lo..hi);
                let clear = vertex_xs
                    .iter()
                    .chain(&chosen)
                    .all(|&v| (v - x).abs() > 1e-3);
                if clear {
                    chosen.push(x);
                    return Some(x);
                }
            }
            None
        })
        .collect()
}

#[test]
fn homotopy_relation_does_not_depend_on_cut_placement() {
    let mut equal_pairs = 0;
    let mut unequal_pairs = 0;
    for (k, (ws, obstacles)) in scenes().into_iter().enumerate() {
        let standard = HomotopyContext::new(&ws, &obstacles).unwrap();
        for seed in 0..6u64 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed * 10 + k as u64);
            let xs = random_cut_xs(&mut rng, &obstacles);
            let other = HomotopyContext::with_cut_xs(&ws, &obstacles, &xs);
            let from = random_free_point(&mut rng, &ws, &obstacles);
            // Half the runs compare loops, half paths between two points.
            let to = if seed % 2 == 0 {
                from
            } else {
                random_free_point(&mut rng, &ws, &obstacles)
            };
            let paths = random_free_paths(&mut rng, &ws, &obstacles, from, to, 40);
            let s1: Vec<_> = paths.iter().map(|p| standard.signature(p)).collect();
            let s2: Vec<_> = paths.iter().map(|p| other.signature(p)).collect();
            for i in 0..paths.len() {
                for j in i + 1..paths.len() {
                    let same = s1[i] == s1[j];
                    assert_eq!(
                        same,
                        s2[i] == s2[j],
                        "scene {k} seed {seed}: {:?} vs {:?}: {} / {} under the standard cuts, {} / {} under {xs:?}",
                        paths[i],
                        paths[j],
                        s1[i],
                        s1[j],
                        s2[i],
                        s2[j]
                    );
                    if same {
                        equal_pairs += 1;
                    } else {
                        unequal_pairs += 1;
                    }
                }
            }
        }
    }
    // Both outcomes must occur for the comparison to mean anything.
    assert!(equal_pairs > 100, "{equal_pairs} equal pairs");
    assert!(unequal_pairs > 100, "{unequal_pairs} unequal pairs");
}

#[test]
fn standard_cut_placement_is_deterministic() {
    for (ws, obstacles) in scenes() {
        let a = HomotopyContext::new(&ws, &obstacles).unwrap();
        let b = HomotopyContext::new(&ws, &obstacles).unwrap();
        assert_eq!(a.pieces(), b.pieces());
        assert!(!a.pieces().is_empty());
    }
}
