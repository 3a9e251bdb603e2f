//! `prove_infeasible`: it must never claim that a feasible query has no
//! motion (checked on queries made feasible by construction: two
//! configurations joined by a certified motion), and it finds the proof for
//! an arm boxed into a slot.

use geometry::{Point, Polygon, Workspace, pt};
use planner::{
    Cell, CollisionChecker, CollisionOptions, DEFAULT_GRID, Query, Robot, Scene, cell_map,
    certify_motion, proof_ruled_out, prove_infeasible,
};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A horizontal passage 3 wide from x = 10 to 30, the base in its middle,
/// a 3-link arm of reach 15: neither link 1 nor link 2 can turn round in
/// it, so the arm leaves it on the side its links point to.
fn slot() -> Scene {
    Scene::new(
        "slot",
        Workspace::new(40.0, 30.0),
        vec![
            Polygon::rectangle(10.0, 0.0, 30.0, 13.5).unwrap(),
            Polygon::rectangle(10.0, 16.5, 30.0, 30.0).unwrap(),
        ],
        Robot::new(pt(20.0, 15.0), vec![5.0, 5.0, 5.0]).unwrap(),
        None,
    )
    .unwrap()
}

fn random_free<R: Rng>(scene: &Scene, robot: &Robot, rng: &mut R) -> Vec<f64> {
    let checker = CollisionChecker::for_robot(scene, robot, CollisionOptions::default());
    loop {
        let q: Vec<f64> = (0..robot.dof())
            .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
            .collect();
        if !checker.collides(&robot.joint_points(&q)) {
            return q;
        }
    }
}

/// Queries between two configurations that a certified motion joins, in
/// the bundled scenes from random free bases and in the slot: every one is
/// feasible, so none may be proven infeasible, as points or from the start
/// configuration.
#[test]
fn never_proves_a_query_that_a_certified_motion_solves() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut checked = 0;
    for name in ["narrow-passage", "large-obstacle"] {
        let scene = Scene::load(fixtures::scene_file(name)).unwrap();
        let ws = scene.workspace();
        for _ in 0..40 {
            let base: Point = loop {
                let p = pt(
                    rng.random_range(0.0..ws.width),
                    rng.random_range(0.0..ws.height),
                );
                if !scene.obstacles().contains(p) && p.x > 0.5 && p.y > 0.5 {
                    break p;
                }
            };
            let robot = scene.robot().on_base(base);
            let checker = CollisionChecker::for_robot(&scene, &robot, CollisionOptions::default());
            let a = random_free(&scene, &robot, &mut rng);
            // Small and large moves: the large ones rarely certify, but
            // those that do swing the first joints far.
            let spread = if rng.random_bool(0.5) { 0.3 } else { 2.5 };
            let b: Vec<f64> = a
                .iter()
                .map(|x| x + rng.random_range(-spread..spread))
                .collect();
            if !certify_motion(&robot, &checker, &a, &b).certified {
                continue;
            }
            let query = Query {
                start: robot.end_effector(&a),
                goal: robot.end_effector(&b),
            };
            for grid in [64, DEFAULT_GRID] {
                assert_eq!(
                    prove_infeasible(&scene, &robot, &query, None, grid, 1e-6),
                    None,
                    "{name} {base:?} {a:?} → {b:?}"
                );
                assert_eq!(
                    prove_infeasible(&scene, &robot, &query, Some(&a), grid, 1e-6),
                    None,
                    "{name} {base:?} from {a:?}"
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 20, "only {checked} certified pairs");
}

/// The slot: a start out of its left end and a goal out of its right end
/// are each reachable, but not from one another.
#[test]
fn proves_an_arm_boxed_into_a_slot() {
    let scene = slot();
    let robot = scene.robot().clone();
    let checker = CollisionChecker::for_robot(&scene, &robot, CollisionOptions::default());
    // Both ends are reachable by free configurations.
    let left = [std::f64::consts::PI, 0.0, -0.6];
    let right = [0.0, 0.0, 0.6];
    for q in [&left[..], &right[..]] {
        assert!(!checker.collides(&robot.joint_points(q)));
    }
    let query = Query {
        start: robot.end_effector(&left),
        goal: robot.end_effector(&right),
    };
    let proof = prove_infeasible(&scene, &robot, &query, None, DEFAULT_GRID, 1e-6)
        .expect("no motion leaves the slot on both sides");
    assert!(
        proof.components >= 2 && proof.start_cells > 0 && proof.goal_cells > 0,
        "{proof:?}"
    );
    // From a start configuration too, and on a coarse grid.
    assert!(prove_infeasible(&scene, &robot, &query, Some(&left), 64, 1e-6).is_some());
    // The same side is feasible: no proof.
    let near_left = Query {
        start: robot.end_effector(&left),
        goal: robot.end_effector(&[std::f64::consts::PI, 0.0, 0.6]),
    };
    assert_eq!(
        prove_infeasible(&scene, &robot, &near_left, None, DEFAULT_GRID, 1e-6),
        None
    );
}

/// Free configurations that random certified motions reach from `q`.
fn certified_walk<R: Rng>(
    scene: &Scene,
    robot: &Robot,
    q: &[f64],
    steps: usize,
    rng: &mut R,
) -> Vec<Vec<f64>> {
    let checker = CollisionChecker::for_robot(scene, robot, CollisionOptions::default());
    let mut reached = vec![q.to_vec()];
    for _ in 0..steps {
        let from = reached[rng.random_range(0..reached.len())].clone();
        let to: Vec<f64> = from
            .iter()
            .map(|&a| a + rng.random_range(-0.3..0.3))
            .collect();
        if certify_motion(robot, &checker, &from, &to).certified {
            reached.push(to);
        }
    }
    reached
}

fn first_two(walk: &[Vec<f64>]) -> impl Iterator<Item = (f64, f64)> + '_ {
    walk.iter().map(|q| (q[0], q[1]))
}

/// A search's trees rule the cell-map proof out (so hgpp skips it) only
/// where the proof fails: in the slot, where it succeeds, configurations
/// that certified motions reach from the left and the right ends never
/// rule it out; on the slot's left side, where it fails, they do.
#[test]
fn the_trees_rule_the_proof_out_only_where_it_fails() {
    let scene = slot();
    let robot = scene.robot().clone();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let left = [std::f64::consts::PI, 0.0, -0.6];
    let right = [0.0, 0.0, 0.6];
    let left_walk = certified_walk(&scene, &robot, &left, 400, &mut rng);
    let right_walk = certified_walk(&scene, &robot, &right, 400, &mut rng);
    assert!(left_walk.len() > 100 && right_walk.len() > 100);
    let across = Query {
        start: robot.end_effector(&left),
        goal: robot.end_effector(&right),
    };
    for grid in [64, 256, DEFAULT_GRID] {
        assert!(prove_infeasible(&scene, &robot, &across, None, grid, 1e-6).is_some());
        assert!(!proof_ruled_out(
            grid,
            first_two(&left_walk),
            first_two(&right_walk)
        ));
        assert!(!proof_ruled_out(
            grid,
            first_two(&right_walk),
            first_two(&left_walk)
        ));
    }
    // From another configuration of the left side, ten cells away in both
    // joints, by a walk of its own: the walks meet, and the proof fails.
    let other = [std::f64::consts::PI - 0.25, 0.25, 0.3];
    let checker = CollisionChecker::for_robot(&scene, &robot, CollisionOptions::default());
    assert!(!checker.collides(&robot.joint_points(&other)));
    let other_walk = certified_walk(&scene, &robot, &other, 400, &mut rng);
    let along = Query {
        start: robot.end_effector(&left),
        goal: robot.end_effector(&other),
    };
    for grid in [64, 256] {
        assert!(proof_ruled_out(
            grid,
            first_two(&left_walk),
            first_two(&other_walk)
        ));
        assert_eq!(
            prove_infeasible(&scene, &robot, &along, None, grid, 1e-6),
            None
        );
    }
    // The argument's premise, on the cell map itself: every configuration
    // a walk reaches lies in an open cell, and one walk's cells are in one
    // connected set.
    let map = cell_map(&scene, &robot, &across, None, 256, 1e-6).unwrap();
    let cell = |q: &[f64]| {
        let index = |a: f64| {
            let a = (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU);
            ((a / (std::f64::consts::TAU / 256.0)) as usize).min(255)
        };
        map.cells[index(q[0]) * 256 + index(q[1])]
    };
    for walk in [&left_walk, &right_walk] {
        let sets: std::collections::BTreeSet<usize> = walk
            .iter()
            .map(|q| match cell(q) {
                Cell::Open { component, .. } => component,
                Cell::Excluded => panic!("a free configuration in an excluded cell: {q:?}"),
            })
            .collect();
        assert_eq!(sets.len(), 1, "{sets:?}");
    }
    // Nothing found on a side rules nothing out.
    assert!(!proof_ruled_out(256, first_two(&[]), first_two(&left_walk)));
}

/// A non-convex obstacle: no proof is attempted (the distance bound holds
/// for convex obstacles only).
#[test]
fn attempts_no_proof_round_a_non_convex_obstacle() {
    let scene = Scene::new(
        "l-shape",
        Workspace::new(40.0, 30.0),
        vec![
            Polygon::rectangle(10.0, 0.0, 30.0, 13.5).unwrap(),
            Polygon::new(vec![
                pt(10.0, 16.5),
                pt(30.0, 16.5),
                pt(30.0, 30.0),
                pt(25.0, 30.0),
                pt(25.0, 20.0),
                pt(10.0, 20.0),
            ])
            .unwrap(),
        ],
        Robot::new(pt(20.0, 15.0), vec![5.0, 5.0, 5.0]).unwrap(),
        None,
    )
    .unwrap();
    let robot = scene.robot().clone();
    let query = Query {
        start: robot.end_effector(&[std::f64::consts::PI, 0.0, -0.6]),
        goal: robot.end_effector(&[0.0, 0.0, 0.6]),
    };
    assert_eq!(
        prove_infeasible(&scene, &robot, &query, None, DEFAULT_GRID, 1e-6),
        None
    );
}

/// `prove_before_fallback` changes only when the proof is tried: a plan
/// that succeeds is the same plan, and a query with no motion fails with
/// the proof either way.
#[test]
fn proving_before_the_fallback_changes_no_outcome() {
    use planner::{Hgpp, HgppConfig, PlanFailure, Planner, PlanningContext};
    let slot = slot();
    let paper = Scene::load(fixtures::scene_file("narrow-passage")).unwrap();
    for (scene, query) in [
        (
            &slot,
            Query {
                start: pt(5.873, 17.823),
                goal: pt(34.127, 17.823),
            },
        ),
        (&paper, paper.query().unwrap()),
        (
            &paper,
            Query {
                start: pt(8.0, 30.0),
                goal: pt(50.0, 40.0),
            },
        ),
    ] {
        let plans: Vec<_> = [false, true]
            .into_iter()
            .map(|first| {
                let mut config = HgppConfig::for_robot(scene, scene.robot());
                config.prove_before_fallback = first;
                let ctx = PlanningContext::new((*scene).clone()).unwrap();
                Hgpp::new(ctx, config)
                    .plan_query(scene.robot(), &query, 3)
                    .unwrap()
            })
            .collect();
        assert_eq!(plans[0].solved(), plans[1].solved(), "{}", scene.name());
        assert_eq!(
            plans[0].configurations,
            plans[1].configurations,
            "{}",
            scene.name()
        );
        if !plans[0].solved() {
            assert!(
                plans.iter().all(|p| matches!(
                    p.failure(),
                    Some(PlanFailure::Infeasible { .. } | PlanFailure::BeyondReach { .. })
                )),
                "{:?}",
                plans[0].failure()
            );
        }
    }
}

/// A goal a tolerance away behind a wall thinner than the tolerance: the
/// arm's end effector already reaches it (a motion of length zero), so no
/// proof may exist. (The proof once added the tolerance after bounding the
/// way to the goal as a point, and proved this query infeasible.)
#[test]
fn regression_a_goal_within_tolerance_behind_a_thin_wall_is_not_proven_infeasible() {
    let wall = Polygon::rectangle(50.0, 1.0, 50.00005, 90.0).unwrap();
    let block = Polygon::rectangle(20.0, 12.0, 48.0, 60.0).unwrap();
    let (p2, p3, tip) = (pt(17.0, 10.0), pt(48.5, 11.5), pt(49.99995, 50.0));
    let (d3, d4) = (p3 - p2, tip - p3);
    let (h3, h4) = (d3.y.atan2(d3.x), d4.y.atan2(d4.x));
    let robot = Robot::new(pt(10.0, 10.0), vec![3.5, 3.5, d3.norm(), d4.norm()]).unwrap();
    let scene = Scene::new(
        "thin",
        Workspace::new(100.0, 100.0),
        vec![wall, block],
        robot.clone(),
        None,
    )
    .unwrap();
    let q = [0.0, 0.0, h3, h4 - h3];
    let checker = CollisionChecker::for_robot(&scene, &robot, CollisionOptions::default());
    assert!(!checker.collides(&robot.joint_points(&q)));
    let goal = pt(50.000075, 50.0);
    let tolerance = 2e-6 * robot.reach();
    assert!((robot.end_effector(&q) - goal).norm() < tolerance);
    let query = Query {
        start: robot.end_effector(&q),
        goal,
    };
    assert_eq!(
        prove_infeasible(&scene, &robot, &query, Some(&q), DEFAULT_GRID, tolerance),
        None
    );
    assert_eq!(
        prove_infeasible(&scene, &robot, &query, None, DEFAULT_GRID, tolerance),
        None
    );
}

/// A 30-link arm whose free configuration ends 0.05 from the goal, within
/// the GA's goal tolerance (0.0625 for this arm) though not CCD's: a proof
/// at the tolerance the planner accepts must not exist. (hgpp once proved at
/// CCD's tolerance, which rules out goal configurations its own IK returns.)
#[test]
fn regression_a_proof_at_the_planners_loosest_tolerance_keeps_its_goal_configurations() {
    let block = Polygon::rectangle(20.0, 10.005, 30.0, 30.0).unwrap();
    let robot = Robot::new(pt(10.0, 10.0), vec![1.0; 30]).unwrap();
    let scene = Scene::new(
        "long",
        Workspace::new(60.0, 40.0),
        vec![block],
        robot.clone(),
        None,
    )
    .unwrap();
    let a: f64 = 0.05;
    let goal = pt(30.0, 10.005) + geometry::Vector2::new(a.sin(), a.cos()) * 10.045;
    let mut q = vec![0.0; 30];
    let d = goal - pt(30.0, 10.0);
    q[20] = d.y.atan2(d.x);
    let checker = CollisionChecker::for_robot(&scene, &robot, CollisionOptions::default());
    assert!(!checker.collides(&robot.joint_points(&q)));
    // The tolerance hgpp proves at for this arm.
    let loosest = planner::HgppConfig::for_robot(&scene, &robot).reach_tolerance();
    assert!((robot.end_effector(&q) - goal).norm() < loosest);
    let query = Query {
        start: robot.end_effector(&q),
        goal,
    };
    assert_eq!(
        prove_infeasible(&scene, &robot, &query, Some(&q), DEFAULT_GRID, loosest),
        None
    );
}

/// The reach bound round the obstacles never exceeds a free path's length:
/// for random free configurations of the bundled scenes' arms from random
/// bases, the polyline of the arm itself (free, from the base to the end
/// effector) is at least as long as the bound to its end effector.
#[test]
fn the_reach_bound_is_below_every_free_arm_to_the_point() {
    use planner::geodesic_from_base;
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut checked = 0;
    for name in ["narrow-passage", "large-obstacle"] {
        let scene = Scene::load(fixtures::scene_file(name)).unwrap();
        let ws = scene.workspace();
        for _ in 0..200 {
            let base = pt(
                rng.random_range(0.5..ws.width - 0.5),
                rng.random_range(0.5..ws.height - 0.5),
            );
            if scene.obstacles().contains(base) {
                continue;
            }
            let robot = scene.robot().on_base(base);
            let q = random_free(&scene, &robot, &mut rng);
            let tip = robot.end_effector(&q);
            let bound = geodesic_from_base(&scene, base, tip, 0.0).unwrap();
            assert!(
                bound <= robot.reach() + 1e-9,
                "{name}: base {base:?}, {q:?}: bound {bound} beyond the arm {}",
                robot.reach()
            );
            checked += 1;
        }
    }
    assert!(checked > 300, "{checked}");
}

/// A goal 14 from the base in a straight line but behind a wall the arm
/// must go round (at least 22 of its reach 15): hgpp fails at once with
/// the reach proof, before any inverse kinematics, and no sampled free
/// configuration of the arm comes near the goal.
#[test]
fn proves_a_goal_beyond_the_reach_round_a_wall() {
    use planner::{Hgpp, PlanFailure, Planner};
    let scene = Scene::new(
        "wall",
        Workspace::new(40.0, 30.0),
        vec![Polygon::rectangle(19.0, 2.0, 21.0, 28.0).unwrap()],
        Robot::new(pt(13.0, 15.0), vec![5.0, 5.0, 5.0]).unwrap(),
        Some(Query {
            start: pt(8.0, 15.0),
            goal: pt(27.0, 15.0),
        }),
    )
    .unwrap();
    let robot = scene.robot().clone();
    let plan = Hgpp::for_scene(&scene)
        .unwrap()
        .plan_query(&robot, &scene.query().unwrap(), 1)
        .unwrap();
    match plan.failure() {
        Some(PlanFailure::BeyondReach {
            point,
            distance,
            reach,
        }) => {
            assert_eq!(*point, "goal");
            assert!(*distance > 20.0 && *reach == 15.0, "{distance} {reach}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(plan.total_generations(), 0, "no IK ran");
    // Independently: no free configuration among many puts the tip near
    // the goal.
    let checker = CollisionChecker::for_robot(&scene, &robot, CollisionOptions::default());
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let goal = pt(27.0, 15.0);
    for _ in 0..20_000 {
        let q = random_free(&scene, &robot, &mut rng);
        assert!(!checker.collides(&robot.joint_points(&q)));
        assert!((robot.end_effector(&q) - goal).norm() > 1.0, "{q:?}");
    }
}

/// The proof asks a connected set of cells whether it may hold the start
/// and the goal only until one cell does (`prove_infeasible`'s lazy
/// verdict). On random queries of both bundled scenes and the slot, some
/// proven and most not, its answer, figures included, is the full cell
/// map's (`cell_map(..).proof()`).
#[test]
fn the_lazy_verdict_is_the_full_cell_maps() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut proven, mut open) = (0, 0);
    let mut scenes: Vec<Scene> = ["narrow-passage", "large-obstacle"]
        .iter()
        .map(|n| Scene::load(fixtures::scene_file(n)).unwrap())
        .collect();
    scenes.push(slot());
    for scene in &scenes {
        let ws = scene.workspace();
        let free_point = |rng: &mut ChaCha8Rng| loop {
            let p = pt(
                rng.random_range(0.5..ws.width - 0.5),
                rng.random_range(0.5..ws.height - 0.5),
            );
            if !scene.obstacles().contains(p) {
                break p;
            }
        };
        for _ in 0..30 {
            let base = if scene.name() == "slot" {
                scene.robot().base()
            } else {
                free_point(&mut rng)
            };
            let robot = scene.robot().on_base(base);
            let query = Query {
                start: free_point(&mut rng),
                goal: free_point(&mut rng),
            };
            let start = random_free(scene, &robot, &mut rng);
            for from in [None, Some(start.as_slice())] {
                let lazy = prove_infeasible(scene, &robot, &query, from, 64, 1e-6);
                let full = planner::cell_map(scene, &robot, &query, from, 64, 1e-6)
                    .and_then(|m| m.proof());
                assert_eq!(lazy, full, "{} {base:?} {query:?}", scene.name());
                if lazy.is_some() {
                    proven += 1;
                } else {
                    open += 1;
                }
            }
        }
    }
    assert!(proven >= 10 && open >= 10, "{proven} proven, {open} not");
}
