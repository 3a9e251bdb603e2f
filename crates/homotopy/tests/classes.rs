//! Hand-built scenes whose homotopy classes are known, checked against the
//! signatures and, where homology suffices, against independently computed
//! winding numbers.

mod common;

use common::*;
use fixtures::{poly, rect};
use geometry::{Point, Workspace, pt};
use homotopy::{HomotopyContext, HomotopyError, HomotopySignature, Letter};

fn context(scene: &Scene) -> HomotopyContext {
    HomotopyContext::new(&scene.workspace, &scene.obstacles).unwrap()
}

fn one_square() -> Scene {
    Scene {
        name: "one square",
        workspace: Workspace::new(10.0, 10.0),
        obstacles: vec![rect(4.0, 4.0, 6.0, 6.0)],
    }
}

fn two_squares() -> Scene {
    Scene {
        name: "two squares",
        workspace: Workspace::new(12.0, 10.0),
        obstacles: vec![rect(3.0, 4.0, 5.0, 6.0), rect(7.0, 4.0, 9.0, 6.0)],
    }
}

/// Counter-clockwise loops based at (6, 2) around each of [`two_squares`].
fn loops_around_two_squares() -> (Vec<Point>, Vec<Point>) {
    let around_a = path(&[(6.0, 2.0), (6.0, 7.0), (2.0, 7.0), (2.0, 2.0), (6.0, 2.0)]);
    let around_b = path(&[(6.0, 2.0), (10.0, 2.0), (10.0, 7.0), (6.0, 7.0), (6.0, 2.0)]);
    (around_a, around_b)
}

#[test]
fn paths_above_and_below_one_obstacle_differ() {
    let scene = one_square();
    let ctx = context(&scene);
    let above = path(&[(1.0, 5.0), (3.0, 8.0), (7.0, 8.0), (9.0, 5.0)]);
    let below = path(&[(1.0, 5.0), (3.0, 2.0), (7.0, 2.0), (9.0, 5.0)]);
    assert!(path_free(&scene, &above) && path_free(&scene, &below));
    // Independent evidence that they are not homotopic: their loop winds
    // once about the obstacle.
    assert_eq!(windings(&scene, &join(&above, &reversed(&below))), vec![-1]);
    assert_ne!(ctx.signature(&above), ctx.signature(&below));
    assert!(!ctx.homotopic(&above, &below));
    // A different route above is the same class.
    let above_too = path(&[(1.0, 5.0), (1.5, 9.5), (5.0, 6.5), (8.0, 9.0), (9.0, 5.0)]);
    assert!(path_free(&scene, &above_too));
    assert!(ctx.homotopic(&above, &above_too));
}

#[test]
fn appending_a_loop_around_an_obstacle_changes_the_signature() {
    let scene = one_square();
    let ctx = context(&scene);
    let below = path(&[(1.0, 5.0), (3.0, 2.0), (7.0, 2.0), (9.0, 5.0)]);
    // Clockwise loop around the square, based at (3, 2).
    let lp = path(&[(3.0, 2.0), (3.0, 8.0), (7.0, 8.0), (7.0, 2.0), (3.0, 2.0)]);
    assert_eq!(windings(&scene, &lp), vec![-1]);
    let with_loop = join(&join(&below[..2], &lp), &below[1..]);
    let with_two_loops = join(&join(&below[..2], &join(&lp, &lp)), &below[1..]);
    assert!(path_free(&scene, &with_loop));
    let (s0, s1, s2) = (
        ctx.signature(&below),
        ctx.signature(&with_loop),
        ctx.signature(&with_two_loops),
    );
    assert_ne!(s0, s1);
    assert_ne!(s1, s2);
    assert_ne!(s0, s2);
    assert_eq!(s1, s0.concatenate(&ctx.signature(&lp)));
}

#[test]
fn commutator_loop_is_nontrivial_though_every_winding_number_is_zero() {
    let scene = two_squares();
    let ctx = context(&scene);
    let (a, b) = loops_around_two_squares();
    assert!(path_free(&scene, &a) && path_free(&scene, &b));
    assert_eq!(windings(&scene, &a), vec![1, 0]);
    assert_eq!(windings(&scene, &b), vec![0, 1]);
    let commutator = join(&join(&a, &b), &join(&reversed(&a), &reversed(&b)));
    // Homology sees nothing: a winding-number test would call this loop
    // contractible.
    assert_eq!(windings(&scene, &commutator), vec![0, 0]);
    let sig = ctx.signature(&commutator);
    assert!(!sig.is_trivial(), "commutator got the trivial word");
    assert_eq!(sig.len(), 4);
    // And as a detour inside a longer path it changes the class.
    let plain = path(&[(1.0, 1.0), (6.0, 2.0), (11.0, 1.0)]);
    let detour = join(&join(&plain[..2], &commutator), &plain[1..]);
    assert!(!ctx.homotopic(&plain, &detour));
    // The loop followed by its inverse is contractible.
    let back = join(&commutator, &reversed(&commutator));
    assert!(ctx.signature(&back).is_trivial());
}

#[test]
fn regression_matching_pair_not_adjacent_is_not_cancelled() {
    // The conjugate a b a⁻¹ of the loop around B has the same winding numbers
    // as the plain loop b, but is another class. Cancelling every letter
    // whose inverse appears anywhere would merge them.
    let scene = two_squares();
    let ctx = context(&scene);
    let (a, b) = loops_around_two_squares();
    let conjugate = join(&join(&a, &b), &reversed(&a));
    assert_eq!(windings(&scene, &conjugate), windings(&scene, &b));
    let sig = ctx.signature(&conjugate);
    assert_eq!(sig.len(), 3);
    assert_eq!(sig.letters()[0], sig.letters()[2].inverse());
    assert_ne!(sig, ctx.signature(&b));
}

#[test]
fn back_and_forth_detours_across_cuts_keep_the_signature() {
    let scene = two_squares();
    let ctx = context(&scene);
    let above = path(&[(1.0, 3.0), (1.0, 8.0), (11.0, 8.0), (11.0, 3.0)]);
    let reference = ctx.signature(&above);
    assert_eq!(reference.len(), 2);
    // Cross both cuts above the squares, then come straight back.
    let detour_both = path(&[
        (1.0, 3.0),
        (1.0, 8.0),
        (10.0, 9.0),
        (1.5, 8.5),
        (11.0, 8.0),
        (11.0, 3.0),
    ]);
    // Cross one cut at the very top and return along a different line, and
    // dip between the squares from above.
    let detour_one = path(&[
        (1.0, 3.0),
        (1.0, 8.0),
        (5.0, 9.9),
        (2.5, 9.0),
        (6.0, 8.0),
        (6.0, 3.5),
        (6.2, 8.0),
        (11.0, 8.0),
        (11.0, 3.0),
    ]);
    for p in [&detour_both, &detour_one] {
        assert!(path_free(&scene, p));
        assert_eq!(ctx.signature(p), reference);
    }
    // A detour that goes around a square instead does change the class.
    let around = path(&[
        (1.0, 3.0),
        (1.0, 8.0),
        (6.0, 8.0),
        (6.0, 3.0),
        (2.0, 3.0),
        (2.0, 8.0),
        (11.0, 8.0),
        (11.0, 3.0),
    ]);
    assert!(path_free(&scene, &around));
    assert_ne!(ctx.signature(&around), reference);
}

#[test]
fn half_open_rule_a_vertex_exactly_on_a_cut_is_classified_like_its_shifted_copies() {
    let scene = one_square();
    let ctx = context(&scene);
    let c = ctx.cut_x(0).unwrap();
    assert!(c > 4.0 && c < 6.0);
    let shifts = [0.0, 1e-9, -1e-9, 1e-6, -1e-6, 0.3, -0.3];
    // Templates with one vertex at x = c + shift: through the cut from
    // either side, touching it and turning back from either side, and one
    // segment lying along the cut.
    let templates: Vec<Box<dyn Fn(f64) -> Vec<Point>>> = vec![
        Box::new(|x| path(&[(1.0, 8.0), (x, 8.0), (9.0, 8.0)])),
        Box::new(|x| path(&[(9.0, 8.0), (x, 8.0), (1.0, 8.0)])),
        Box::new(|x| path(&[(1.0, 8.0), (x, 8.0), (1.0, 9.0)])),
        Box::new(|x| path(&[(9.0, 8.0), (x, 8.0), (9.0, 9.0)])),
        Box::new(|x| path(&[(1.0, 7.0), (x, 7.0), (x, 9.0), (9.0, 9.0)])),
        Box::new(|x| path(&[(9.0, 7.0), (x, 7.0), (x, 9.0), (9.0, 9.0)])),
        Box::new(|x| path(&[(1.0, 7.0), (x, 7.0), (x, 9.0), (1.0, 9.0)])),
    ];
    for (i, make) in templates.iter().enumerate() {
        let reference = ctx.signature(&make(c + 0.3));
        for s in shifts {
            let p = make(c + s);
            assert!(path_free(&scene, &p));
            assert_eq!(ctx.signature(&p), reference, "template {i}, shift {s}");
        }
    }
    // The expected words, independently: through once, touch-and-return
    // contractible.
    assert_eq!(ctx.signature(&templates[0](c)).len(), 1);
    assert!(ctx.signature(&templates[2](c)).is_trivial());
    assert!(ctx.signature(&templates[3](c)).is_trivial());
}

#[test]
fn half_open_rule_path_ends_on_a_cut_consistently() {
    // Two paths ending exactly on the cut, one from the left above the
    // square and one around its right side. Their loop winds about the
    // square; moving the shared end point slightly to either side is a
    // homotopy of that loop, so the loop's word must not change.
    let scene = one_square();
    let ctx = context(&scene);
    let c = ctx.cut_x(0).unwrap();
    let make = |x: f64| {
        let direct = path(&[(1.0, 8.0), (x, 8.0)]);
        let around = path(&[(1.0, 8.0), (3.0, 2.0), (7.0, 2.0), (7.0, 8.0), (x, 8.0)]);
        (direct, around)
    };
    let (d, a) = make(c);
    let lp = join(&d, &reversed(&a));
    assert_eq!(windings(&scene, &lp), vec![-1]);
    assert!(!ctx.homotopic(&d, &a));
    let reference = ctx.signature(&d).concatenate(&ctx.signature(&a).inverse());
    assert_eq!(reference.len(), 1);
    for s in [1e-9, -1e-9, 1e-4, -1e-4] {
        let (d, a) = make(c + s);
        assert!(!ctx.homotopic(&d, &a));
        let w = ctx.signature(&d).concatenate(&ctx.signature(&a).inverse());
        assert_eq!(w, reference, "shift {s}");
    }
}

#[test]
fn regression_crossing_decided_by_crossing_point_y_not_endpoint_y() {
    let scene = one_square();
    let ctx = context(&scene);
    // Starts above the square's top and ends below its bottom, passing
    // below-left of it: crosses x = 5 at y = 2, under the cut.
    let under = path(&[(0.0, 7.0), (7.0, 0.0)]);
    // Starts above and ends below, passing above-right: crosses at y = 8.
    let over = path(&[(3.0, 10.0), (10.0, 3.0)]);
    assert!(path_free(&scene, &under) && path_free(&scene, &over));
    assert!(ctx.signature(&under).is_trivial());
    assert_eq!(ctx.signature(&over).letters(), &[Letter::new(0, 0, true)]);
    // Closed up, they make a counter-clockwise loop round the square.
    let lp = path(&[(0.0, 7.0), (7.0, 0.0), (10.0, 3.0), (3.0, 10.0), (0.0, 7.0)]);
    assert_eq!(windings(&scene, &lp), vec![1]);
    assert_eq!(exponent_sum(&ctx.signature(&lp), 0), -1);
}

/// A wide obstacle A below a narrower B, whose cut runs up through B.
fn a_below_b() -> Scene {
    Scene {
        name: "A below B",
        workspace: Workspace::new(10.0, 10.0),
        obstacles: vec![rect(2.0, 2.0, 8.0, 3.0), rect(3.0, 5.0, 7.0, 6.0)],
    }
}

#[test]
fn cut_through_another_obstacle_gives_three_classes_below_between_and_above() {
    let scene = a_below_b();
    let ctx = context(&scene);
    // A's cut is split by B into a piece in the gap and a piece above B.
    let a_pieces = ctx.pieces_of(0);
    assert_eq!(a_pieces.len(), 2);
    assert_eq!(a_pieces[0].segment().a.y, 3.0);
    assert_eq!(a_pieces[0].segment().b.y, 5.0);
    assert_eq!(a_pieces[1].segment().a.y, 6.0);
    assert_eq!(a_pieces[1].segment().b.y, 10.0);

    let below = path(&[(1.0, 4.0), (1.0, 1.0), (9.0, 1.0), (9.0, 4.0)]);
    let between = path(&[(1.0, 4.0), (9.0, 4.0)]);
    let above = path(&[(1.0, 4.0), (1.0, 8.0), (9.0, 8.0), (9.0, 4.0)]);
    for p in [&below, &between, &above] {
        assert!(path_free(&scene, p));
    }
    // Independent: each pair's loop winds about exactly one obstacle.
    assert_eq!(
        windings(&scene, &join(&between, &reversed(&below))),
        vec![-1, 0]
    );
    assert_eq!(
        windings(&scene, &join(&above, &reversed(&between))),
        vec![0, -1]
    );
    let (sb, sm, sa) = (
        ctx.signature(&below),
        ctx.signature(&between),
        ctx.signature(&above),
    );
    assert_ne!(sb, sm);
    assert_ne!(sm, sa);
    assert_ne!(sb, sa);
    assert_eq!(sa.to_string(), "a1 b0");

    // Above B, whether or not the path first dips into the gap and crosses
    // A's lower piece there and back.
    let dip_then_above = path(&[
        (1.0, 4.0),
        (6.5, 4.0),
        (1.5, 4.5),
        (1.5, 8.0),
        (9.0, 8.0),
        (9.0, 4.0),
    ]);
    // Between, whether or not it climbs on the right of B before the goal.
    let between_then_up = path(&[(1.0, 4.0), (7.5, 4.0), (7.5, 8.0), (9.0, 8.0), (9.0, 4.0)]);
    assert!(path_free(&scene, &dip_then_above) && path_free(&scene, &between_then_up));
    assert_eq!(ctx.signature(&dip_then_above), sa);
    assert_eq!(ctx.signature(&between_then_up), sm);

    // "Between, then back above B" is the loop around B alone, drawn another
    // way.
    let loop_b = path(&[
        (1.0, 4.0),
        (8.5, 4.0),
        (8.5, 7.0),
        (2.5, 7.0),
        (2.5, 4.0),
        (1.0, 4.0),
    ]);
    assert!(path_free(&scene, &loop_b));
    assert_eq!(windings(&scene, &loop_b), vec![0, 1]);
    assert_eq!(
        ctx.signature(&join(&between, &reversed(&above))),
        ctx.signature(&loop_b)
    );
}

#[test]
fn obstacle_touching_the_top_wall_has_no_cut_and_blocks_the_cut_below() {
    let scene = Scene {
        name: "stalactite",
        workspace: Workspace::new(10.0, 10.0),
        obstacles: vec![rect(4.0, 6.0, 6.0, 10.0), rect(3.0, 2.0, 7.0, 4.0)],
    };
    let ctx = context(&scene);
    assert!(ctx.pieces_of(0).is_empty());
    assert_eq!(ctx.cut_x(0), None);
    // The lower obstacle's cut ends at the bottom of the one above.
    let pieces = ctx.pieces_of(1);
    assert_eq!(pieces.len(), 1);
    assert_eq!(
        (pieces[0].segment().a.y, pieces[0].segment().b.y),
        (4.0, 6.0)
    );

    let below = path(&[(1.0, 5.0), (2.0, 1.0), (8.0, 1.0), (9.0, 5.0)]);
    let between = path(&[(1.0, 5.0), (9.0, 5.0)]);
    let between_wiggly = path(&[
        (1.0, 5.0),
        (3.0, 9.0),
        (3.5, 5.5),
        (6.5, 4.5),
        (7.0, 9.5),
        (9.0, 5.0),
    ]);
    for p in [&below, &between, &between_wiggly] {
        assert!(path_free(&scene, p));
    }
    assert_eq!(
        windings(&scene, &join(&between, &reversed(&below))),
        vec![0, -1]
    );
    assert!(!ctx.homotopic(&below, &between));
    assert!(ctx.homotopic(&between, &between_wiggly));
    // Going up beside the wall obstacle and back down is contractible.
    let up_and_back = path(&[(1.0, 5.0), (3.5, 9.9), (3.9, 9.0), (1.0, 5.0)]);
    assert!(ctx.signature(&up_and_back).is_trivial());
}

#[test]
fn obstacle_touching_the_bottom_wall_needs_no_cut() {
    let scene = Scene {
        name: "stalagmite",
        workspace: Workspace::new(10.0, 10.0),
        obstacles: vec![rect(4.0, 0.0, 6.0, 4.0), rect(3.0, 6.0, 7.0, 7.0)],
    };
    let ctx = context(&scene);
    assert!(ctx.pieces_of(0).is_empty());
    let between = path(&[(1.0, 5.0), (9.0, 5.0)]);
    let between_low = path(&[
        (1.0, 5.0),
        (3.0, 1.0),
        (4.0, 4.5),
        (6.0, 4.5),
        (7.0, 1.0),
        (9.0, 5.0),
    ]);
    let above = path(&[(1.0, 5.0), (2.0, 9.0), (8.0, 9.0), (9.0, 5.0)]);
    for p in [&between, &between_low, &above] {
        assert!(path_free(&scene, p));
    }
    assert!(ctx.homotopic(&between, &between_low));
    assert!(!ctx.homotopic(&between, &above));
    assert_eq!(
        windings(&scene, &join(&above, &reversed(&between))),
        vec![0, -1]
    );
}

#[test]
fn touching_obstacles_form_one_barrier_without_zero_length_pieces() {
    // The upper rectangle rests on the lower one: the lower one's cut leaves
    // it straight into the upper one, so its only piece starts at the top of
    // the upper rectangle.
    let scene = Scene {
        name: "resting",
        workspace: Workspace::new(10.0, 10.0),
        obstacles: vec![rect(3.0, 3.0, 7.0, 4.0), rect(4.0, 4.0, 6.0, 6.0)],
    };
    let ctx = context(&scene);
    let lower = ctx.pieces_of(0);
    assert_eq!(lower.len(), 1);
    assert_eq!(
        (lower[0].segment().a.y, lower[0].segment().b.y),
        (6.0, 10.0)
    );

    let above = path(&[(1.0, 5.0), (2.0, 8.0), (8.0, 8.0), (9.0, 5.0)]);
    let below = path(&[(1.0, 5.0), (2.0, 1.0), (8.0, 1.0), (9.0, 5.0)]);
    // Into the corner between the two and out again, above the lower one.
    let corner = path(&[
        (1.0, 5.0),
        (3.9, 4.1),
        (3.9, 5.5),
        (2.0, 8.0),
        (8.0, 8.0),
        (6.1, 4.05),
        (9.0, 5.0),
    ]);
    for p in [&above, &below, &corner] {
        assert!(path_free(&scene, p));
    }
    assert_eq!(
        windings(&scene, &join(&above, &reversed(&below))),
        vec![-1, -1]
    );
    assert!(!ctx.homotopic(&above, &below));
    assert!(ctx.homotopic(&above, &corner));
    // Side by side, sharing part of an edge.
    let scene = Scene {
        name: "side by side",
        workspace: Workspace::new(10.0, 10.0),
        obstacles: vec![rect(3.0, 4.0, 5.0, 6.0), rect(5.0, 4.5, 7.0, 5.5)],
    };
    let ctx = context(&scene);
    let over_both = path(&[(1.0, 5.0), (2.0, 8.0), (8.0, 8.0), (9.0, 5.0)]);
    let over_left_then_down = path(&[
        (1.0, 5.0),
        (4.0, 7.0),
        (5.5, 5.8),
        (6.5, 5.7),
        (7.5, 5.6),
        (8.0, 5.0),
        (9.0, 5.0),
    ]);
    let under = path(&[(1.0, 5.0), (2.0, 2.0), (8.0, 2.0), (9.0, 5.0)]);
    for p in [&over_both, &over_left_then_down, &under] {
        assert!(path_free(&scene, p));
    }
    assert!(ctx.homotopic(&over_both, &over_left_then_down));
    assert!(!ctx.homotopic(&over_both, &under));
}

/// A U open upwards whose cut runs up through the pocket.
fn u_scene() -> Scene {
    Scene {
        name: "U",
        workspace: Workspace::new(12.0, 10.0),
        obstacles: vec![poly(&[
            (3.0, 2.0),
            (9.0, 2.0),
            (9.0, 8.0),
            (8.0, 8.0),
            (8.0, 3.0),
            (4.0, 3.0),
            (4.0, 8.0),
            (3.0, 8.0),
        ])],
    }
}

#[test]
fn paths_into_a_u_pocket_and_out_again_are_contractible() {
    let scene = u_scene();
    let ctx = context(&scene);
    let c = ctx.cut_x(0).unwrap();
    assert!(
        c > 4.0 && c < 8.0,
        "cut at {c} should rise through the pocket"
    );
    let lp = path(&[
        (1.0, 9.0),
        (6.5, 9.0),
        (5.0, 3.5),
        (7.0, 4.0),
        (7.5, 9.5),
        (1.0, 9.0),
    ]);
    assert!(path_free(&scene, &lp));
    assert!(ctx.signature(&lp).is_trivial());
    // Round the pocket's floor several times, crossing the cut each time.
    let stirring = path(&[
        (1.0, 9.0),
        (5.0, 9.0),
        (4.5, 7.5),
        (7.5, 3.5),
        (4.5, 3.5),
        (7.5, 7.5),
        (4.5, 5.0),
        (7.5, 5.0),
        (6.0, 9.5),
        (1.0, 9.0),
    ]);
    assert!(path_free(&scene, &stirring));
    assert!(ctx.signature(&stirring).is_trivial());

    let over = path(&[(1.0, 5.0), (2.0, 9.0), (10.0, 9.0), (11.0, 5.0)]);
    let over_via_pocket = path(&[
        (1.0, 5.0),
        (2.0, 9.0),
        (5.0, 8.5),
        (7.0, 3.5),
        (7.5, 9.0),
        (10.0, 9.0),
        (11.0, 5.0),
    ]);
    let under = path(&[(1.0, 5.0), (2.0, 1.0), (10.0, 1.0), (11.0, 5.0)]);
    for p in [&over, &over_via_pocket, &under] {
        assert!(path_free(&scene, p));
    }
    assert!(ctx.homotopic(&over, &over_via_pocket));
    assert!(!ctx.homotopic(&over, &under));
    assert_eq!(windings(&scene, &join(&over, &reversed(&under))), vec![-1]);
}

#[test]
fn paths_into_a_c_pocket_and_out_again_are_contractible() {
    // A C open to the right: the cut starts in the upper arm, above the pocket.
    let scene = Scene {
        name: "C",
        workspace: Workspace::new(12.0, 10.0),
        obstacles: vec![poly(&[
            (2.0, 2.0),
            (8.0, 2.0),
            (8.0, 3.0),
            (3.0, 3.0),
            (3.0, 7.0),
            (8.0, 7.0),
            (8.0, 8.0),
            (2.0, 8.0),
        ])],
    };
    let ctx = context(&scene);
    let base = ctx.cut_base(0).unwrap();
    assert!(scene.obstacles[0].contains_strictly(base));
    let lp = path(&[(10.0, 5.0), (4.0, 6.0), (3.5, 3.5), (7.5, 4.0), (10.0, 5.0)]);
    assert!(path_free(&scene, &lp));
    assert!(ctx.signature(&lp).is_trivial());
    let over = path(&[(1.0, 5.0), (1.0, 9.0), (10.0, 9.0), (10.0, 5.0)]);
    let under = path(&[(1.0, 5.0), (1.0, 1.0), (10.0, 1.0), (10.0, 5.0)]);
    let over_via_pocket = join(&over, &lp);
    assert!(path_free(&scene, &over_via_pocket) && path_free(&scene, &under));
    assert!(ctx.homotopic(&over, &over_via_pocket));
    assert!(!ctx.homotopic(&over, &under));
}

#[test]
fn obstacle_inside_an_arch_has_a_piece_in_the_pocket_and_one_above() {
    let scene = &scenes()[1];
    let ctx = context(scene);
    let square = ctx.pieces_of(1);
    assert_eq!(square.len(), 2);
    // From the square's top to the arch's underside, then above the arch.
    assert_eq!(
        (square[0].segment().a.y, square[0].segment().b.y),
        (5.0, 7.0)
    );
    assert_eq!(
        (square[1].segment().a.y, square[1].segment().b.y),
        (8.0, 10.0)
    );
    // Circling the square inside the arch vs circling square and arch.
    let start = pt(5.0, 1.0);
    let inner = path(&[
        (5.0, 1.0),
        (6.5, 3.5),
        (6.5, 6.0),
        (3.5, 6.0),
        (3.5, 3.5),
        (5.0, 1.0),
    ]);
    let outer = path(&[
        (5.0, 1.0),
        (8.5, 1.0),
        (8.5, 9.0),
        (1.5, 9.0),
        (1.5, 1.0),
        (5.0, 1.0),
    ]);
    assert!(path_free(scene, &inner) && path_free(scene, &outer));
    assert_eq!(inner[0], start);
    let w_inner = windings(scene, &inner);
    let w_outer = windings(scene, &outer);
    assert_eq!((w_inner[0], w_inner[1]), (0, 1));
    assert_eq!((w_outer[0], w_outer[1]), (1, 1));
    let (si, so) = (ctx.signature(&inner), ctx.signature(&outer));
    assert!(!si.is_trivial() && !so.is_trivial());
    assert_ne!(si, so);
}

#[test]
fn reversed_path_has_the_inverse_signature() {
    let scene = a_below_b();
    let ctx = context(&scene);
    let p = path(&[
        (1.0, 4.0),
        (9.0, 4.0),
        (9.0, 8.0),
        (1.0, 8.0),
        (1.0, 1.0),
        (9.5, 1.0),
    ]);
    let s = ctx.signature(&p);
    assert_eq!(s.len(), 3);
    assert_eq!(ctx.signature(&reversed(&p)), s.inverse());
}

#[test]
fn signature_into_and_extend_agree_with_signature() {
    let scene = a_below_b();
    let ctx = context(&scene);
    let p = path(&[(1.0, 4.0), (9.0, 4.0), (9.0, 8.0), (1.0, 8.0), (1.0, 4.0)]);
    let mut buf = HomotopySignature::from_letters([Letter::new(7, 7, true)]);
    ctx.signature_into(&p, &mut buf);
    assert_eq!(buf, ctx.signature(&p));
    let mut grown = HomotopySignature::trivial();
    for w in p.windows(2) {
        ctx.extend(&mut grown, w[0], w[1]);
    }
    assert_eq!(grown, buf);
}

#[test]
fn homotopic_requires_the_same_end_points() {
    let scene = one_square();
    let ctx = context(&scene);
    let a = path(&[(1.0, 5.0), (1.0, 9.0)]);
    let b = path(&[(1.0, 5.0), (2.0, 7.0), (1.0, 9.0)]);
    let c = path(&[(1.0, 5.0), (2.0, 7.0), (1.0, 9.5)]);
    assert!(ctx.homotopic(&a, &b));
    assert!(!ctx.homotopic(&a, &c));
    assert!(!ctx.homotopic(&a, &[]));
    assert!(ctx.homotopic(&a[..1], &a[..1]));
}

#[test]
fn paths_outside_the_model_do_not_panic() {
    let scene = &scenes()[0];
    let ctx = context(scene);
    let weird = [
        vec![],
        vec![pt(1.0, 1.0)],
        path(&[(0.0, 5.0), (20.0, 5.0), (0.0, 11.0)]), // through obstacles
        path(&[(-100.0, -50.0), (300.0, 400.0), (5.0, 1e300)]),
        vec![
            pt(f64::NAN, 1.0),
            pt(5.0, 5.0),
            pt(f64::INFINITY, f64::NEG_INFINITY),
        ],
        vec![pt(5.0, f64::NAN), pt(15.0, 5.0), pt(5.0, 5.0)],
        path(&[(5.0, 5.0), (5.0, 5.0), (5.0 + 1e-300, 1e300)]),
    ];
    for p in &weird {
        let s = ctx.signature(p);
        // Whatever the word, reversal must still invert it.
        assert_eq!(ctx.signature(&reversed(p)), s.inverse(), "{p:?}");
    }
}

#[test]
fn invalid_workspace_is_an_error() {
    for (w, h) in [
        (0.0, 1.0),
        (1.0, -1.0),
        (f64::NAN, 1.0),
        (1.0, f64::INFINITY),
    ] {
        let r = HomotopyContext::new(&Workspace::new(w, h), &[]);
        assert!(
            matches!(r, Err(HomotopyError::InvalidWorkspace { .. })),
            "{w} × {h}"
        );
    }
}

#[test]
fn no_obstacles_means_every_path_is_trivial() {
    let ctx = HomotopyContext::new(&Workspace::new(5.0, 5.0), &[]).unwrap();
    assert!(ctx.pieces().is_empty());
    let p = path(&[(1.0, 1.0), (4.0, 4.0), (1.0, 3.0), (4.0, 1.0)]);
    assert!(ctx.signature(&p).is_trivial());
}

#[test]
fn pieces_are_vertical_free_segments_ordered_by_x_then_y() {
    for scene in scenes() {
        let ctx = context(&scene);
        let pieces = ctx.pieces();
        assert!(!pieces.is_empty(), "{}", scene.name);
        for w in pieces.windows(2) {
            let (s, t) = (w[0].segment(), w[1].segment());
            assert!(
                s.a.x < t.a.x || (s.a.x == t.a.x && s.b.y <= t.a.y),
                "{}",
                scene.name
            );
        }
        for p in pieces {
            let s = p.segment();
            assert_eq!(s.a.x, s.b.x);
            assert!(s.a.y < s.b.y);
            assert!(
                segment_free(&scene, s.a, s.b),
                "{}: piece {p:?} not free",
                scene.name
            );
            // Its obstacle's base point is below it and inside the obstacle.
            let base = ctx.cut_base(p.obstacle()).unwrap();
            assert_eq!(base.x, s.a.x);
            assert!(base.y < s.a.y);
            assert!(scene.obstacles[p.obstacle()].contains_strictly(base));
        }
    }
}
