//! Property tests: signatures are invariant under genuine homotopies, agree
//! with independently computed winding numbers, and behave as a groupoid.

mod common;

use common::*;
use fixtures::rect;
use geometry::{Point, Polygon, Workspace, polygons_overlap, pt};
use homotopy::{HomotopyContext, HomotopySignature, PathWord};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random scene of up to eight disjoint rectangles and triangles, some
/// possibly touching a wall.
fn random_scene(rng: &mut ChaCha8Rng) -> Scene {
    let workspace = Workspace::new(20.0, 15.0);
    let mut obstacles: Vec<Polygon> = Vec::new();
    let wanted = rng.random_range(1..=8);
    for _ in 0..200 {
        if obstacles.len() == wanted {
            break;
        }
        let (w, h) = (rng.random_range(0.5..5.0), rng.random_range(0.5..5.0));
        let x = rng.random_range(0.0..workspace.width - w);
        let y = rng.random_range(0.0..workspace.height - h);
        // Snap to a wall now and then, so that wall contacts occur.
        let y = if rng.random_bool(0.1) { 0.0 } else { y };
        let candidate = if rng.random_bool(0.5) {
            rect(x, y, x + w, y + h)
        } else {
            let apex = pt(x + rng.random_range(0.0..w), y + h);
            Polygon::new(vec![pt(x, y), pt(x + w, y), apex]).unwrap()
        };
        if obstacles.iter().all(|o| !polygons_overlap(o, &candidate)) {
            obstacles.push(candidate);
        }
    }
    Scene {
        name: "random",
        workspace,
        obstacles,
    }
}

fn scene_for(index: usize, rng: &mut ChaCha8Rng) -> Scene {
    let mut fixed = scenes();
    if index < fixed.len() {
        fixed.swap_remove(index)
    } else {
        random_scene(rng)
    }
}

#[derive(Debug, Default)]
struct WalkStats {
    /// Steps taken (each a homotopy).
    accepted: usize,
    /// Vertex moves that changed which of the vertex's two segments crosses
    /// which cut piece, or how often.
    crossing_changes: usize,
}

/// Deforms `path` by random steps that are each a homotopy in free space,
/// calling `check` after every accepted step. A vertex moves only when both
/// triangles swept by its two segments are free; a vertex is inserted on a
/// segment (possibly exactly on a cut's x) or removed only when the triangle
/// between old and new path is free.
fn homotopy_walk(
    rng: &mut ChaCha8Rng,
    scene: &Scene,
    ctx: &HomotopyContext,
    path: &mut Vec<Point>,
    steps: usize,
    mut check: impl FnMut(&[Point]),
) -> WalkStats {
    let cut_xs: Vec<f64> = ctx.pieces().iter().map(|p| p.segment().a.x).collect();
    let mut stats = WalkStats::default();
    for _ in 0..steps {
        let kind = rng.random_range(0..10);
        let accepted = if kind < 6 && path.len() > 2 {
            let i = rng.random_range(1..path.len() - 1);
            let scale = [0.01, 0.3, 1.5, 5.0][rng.random_range(0..4)];
            let old = path[i];
            let mut new = pt(
                old.x + rng.random_range(-scale..scale),
                old.y + rng.random_range(-scale..scale),
            );
            if !cut_xs.is_empty() && rng.random_bool(0.3) {
                // Onto a cut's line, or just beside it on either side.
                let c = cut_xs
                    .iter()
                    .copied()
                    .min_by(|a, b| (a - old.x).abs().total_cmp(&(b - old.x).abs()))
                    .unwrap_or(old.x);
                new.x = c + [0.0, 0.0, -1e-3, 1e-3][rng.random_range(0..4)];
                new.y = old.y + rng.random_range(-1.0..1.0);
            } else if rng.random_bool(0.1) {
                new.x = path[i + 1].x;
            }
            let (prev, next) = (path[i - 1], path[i + 1]);
            let ok = point_free(scene, new)
                && triangle_free(scene, prev, old, new)
                && triangle_free(scene, old, new, next);
            if ok {
                // Did the move change which of the two segments crosses
                // which cut?
                let split = |v: Point| (ctx.signature(&[prev, v]), ctx.signature(&[v, next]));
                if split(old) != split(new) {
                    stats.crossing_changes += 1;
                }
                path[i] = new;
            }
            ok
        } else if kind < 8 && path.len() < 14 {
            let i = rng.random_range(0..path.len() - 1);
            let (a, b) = (path[i], path[i + 1]);
            let mut new = a + (b - a) * rng.random_range(0.0..1.0);
            let (lo, hi) = (a.x.min(b.x), a.x.max(b.x));
            if let Some(&c) = cut_xs.iter().find(|&&c| lo < c && c < hi)
                && rng.random_bool(0.5)
            {
                new = pt(c, a.y + (c - a.x) / (b.x - a.x) * (b.y - a.y));
            }
            let ok = point_free(scene, new) && triangle_free(scene, a, new, b);
            if ok {
                path.insert(i + 1, new);
            }
            ok
        } else if path.len() > 2 {
            let i = rng.random_range(1..path.len() - 1);
            let ok = triangle_free(scene, path[i - 1], path[i], path[i + 1]);
            if ok {
                path.remove(i);
            }
            ok
        } else {
            false
        };
        if accepted {
            stats.accepted += 1;
            check(path);
        }
    }
    stats
}

/// A random free path between two random free points.
fn random_path(rng: &mut ChaCha8Rng, scene: &Scene) -> Option<Vec<Point>> {
    let from = random_free_point(rng, scene);
    let to = random_free_point(rng, scene);
    let interior = rng.random_range(1..5);
    random_free_path(rng, scene, from, to, interior)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn signature_is_invariant_under_free_deformation(seed in any::<u64>(), scene_index in 0usize..4) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let scene = scene_for(scene_index, &mut rng);
        let ctx = HomotopyContext::new(&scene.workspace, &scene.obstacles).unwrap();
        let Some(mut p) = random_path(&mut rng, &scene) else {
            return Err(TestCaseError::reject("no free path found"));
        };
        let reference = ctx.signature(&p);
        let mut failure = None;
        homotopy_walk(&mut rng, &scene, &ctx, &mut p, 150, |q| {
            if failure.is_none() && ctx.signature(q) != reference {
                failure = Some((q.to_vec(), ctx.signature(q)));
            }
        });
        if let Some((q, s)) = failure {
            prop_assert!(false, "{}: {:?} became {} (was {}) at {:?}", scene.name, p, s, reference, q);
        }
    }

    #[test]
    fn winding_numbers_equal_minus_the_exponent_sums(seed in any::<u64>(), scene_index in 0usize..4) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let scene = scene_for(scene_index, &mut rng);
        let ctx = HomotopyContext::new(&scene.workspace, &scene.obstacles).unwrap();
        let base = random_free_point(&mut rng, &scene);
        let interior = rng.random_range(2..7);
        let Some(lp) = random_free_path(&mut rng, &scene, base, base, interior) else {
            return Err(TestCaseError::reject("no free loop found"));
        };
        let sig = ctx.signature(&lp);
        for (i, w) in windings(&scene, &lp).into_iter().enumerate() {
            let expected = if ctx.cut_x(i).is_some() { -exponent_sum(&sig, i) } else { 0 };
            prop_assert_eq!(w, expected, "{} obstacle {} loop {:?} word {}", scene.name, i, lp, sig);
        }
    }

    #[test]
    fn signatures_form_a_groupoid(seed in any::<u64>(), scene_index in 0usize..4) {
        // Any polylines, free or not, with many vertices exactly on cuts.
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let scene = scene_for(scene_index, &mut rng);
        let ctx = HomotopyContext::new(&scene.workspace, &scene.obstacles).unwrap();
        let cut_xs: Vec<f64> = ctx.pieces().iter().map(|p| p.segment().a.x).collect();
        let random_point = |rng: &mut ChaCha8Rng| {
            let mut p = pt(
                rng.random_range(-1.0..scene.workspace.width + 1.0),
                rng.random_range(-1.0..scene.workspace.height + 1.0),
            );
            if !cut_xs.is_empty() && rng.random_bool(0.3) {
                p.x = cut_xs[rng.random_range(0..cut_xs.len())];
            }
            p
        };
        let n = rng.random_range(1..10);
        let a: Vec<Point> = (0..n).map(|_| random_point(&mut rng)).collect();
        let mut b = vec![*a.last().unwrap()];
        b.extend((0..rng.random_range(0..10)).map(|_| random_point(&mut rng)));
        let (sa, sb) = (ctx.signature(&a), ctx.signature(&b));
        for s in [&sa, &sb] {
            prop_assert!(s.letters().windows(2).all(|w| w[0] != w[1].inverse()), "not reduced: {}", s);
        }
        prop_assert_eq!(ctx.signature(&join(&a, &b)), sa.concatenate(&sb));
        prop_assert_eq!(ctx.signature(&reversed(&a)), sa.inverse());
        prop_assert!(ctx.signature(&join(&a, &reversed(&a))).is_trivial());
        let mut buf = HomotopySignature::trivial();
        ctx.signature_into(&b, &mut buf);
        prop_assert_eq!(buf, sb);
    }

    #[test]
    fn path_word_push_and_pop_match_recomputation(seed in any::<u64>(), scene_index in 0usize..4) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let scene = scene_for(scene_index, &mut rng);
        let ctx = HomotopyContext::new(&scene.workspace, &scene.obstacles).unwrap();
        let mut p = vec![random_free_point(&mut rng, &scene)];
        let mut word = PathWord::new();
        for _ in 0..60 {
            if p.len() > 1 && rng.random_bool(0.4) {
                prop_assert!(word.pop_segment());
                p.pop();
            } else {
                let q = pt(
                    rng.random_range(0.0..scene.workspace.width),
                    rng.random_range(0.0..scene.workspace.height),
                );
                ctx.push_segment(&mut word, *p.last().unwrap(), q);
                p.push(q);
            }
            prop_assert_eq!(word.segment_count(), p.len() - 1);
            prop_assert_eq!(word.signature(), &ctx.signature(&p));
        }
        word.clear();
        prop_assert!(word.signature().is_trivial() && !word.pop_segment());
    }
}

#[test]
fn deformation_walks_are_not_vacuous() {
    // The invariance property above is only worth something if the walks
    // really move paths across cuts. Count, over fixed seeds, how many steps
    // are accepted and how many change which cuts the segments cross.
    let mut total = WalkStats::default();
    let mut paths = 0;
    for seed in 0..40u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let scene = scene_for((seed % 4) as usize, &mut rng);
        let ctx = HomotopyContext::new(&scene.workspace, &scene.obstacles).unwrap();
        let Some(mut p) = random_path(&mut rng, &scene) else {
            continue;
        };
        paths += 1;
        let reference = ctx.signature(&p);
        let stats = homotopy_walk(&mut rng, &scene, &ctx, &mut p, 150, |q| {
            assert_eq!(ctx.signature(q), reference);
        });
        total.accepted += stats.accepted;
        total.crossing_changes += stats.crossing_changes;
    }
    eprintln!("walk stats: {paths} paths, {total:?}");
    assert!(paths >= 35, "only {paths} start paths");
    assert!(total.accepted >= 40 * 150 / 4, "{total:?}");
    assert!(total.crossing_changes >= 200, "{total:?}");
}
