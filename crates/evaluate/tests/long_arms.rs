//! The long-arm benchmark: OMPL's worlds as the demo defines them, the
//! straight start free under the scene's own checker, split arms, and runs
//! in an order that does not depend on the thread count.

use evaluate::long_arms::{
    BASE_X, JOINT_LIMIT, Lineup, LongArmError, LongArmRun, World, constricted_gap,
    constricted_scene, corridor_gap, corridor_scene, goal_configurations, run_split, run_worlds,
    split_arm, straight, summarize,
};
use planner::{CollisionChecker, CollisionOptions, Point, Scene};

fn scene(name: &str) -> Scene {
    Scene::load(fixtures::scene_file(name)).unwrap()
}

/// The axis-aligned box of a polygon: (x0, y0, x1, y1).
fn bounds(vertices: &[Point]) -> (f64, f64, f64, f64) {
    vertices.iter().fold(
        (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), p| (a.min(p.x), b.min(p.y), c.max(p.x), d.max(p.y)),
    )
}

fn close(a: (f64, f64, f64, f64), b: (f64, f64, f64, f64)) -> bool {
    [(a.0, b.0), (a.1, b.1), (a.2, b.2), (a.3, b.3)]
        .iter()
        .all(|(x, y)| (x - y).abs() < 5e-5)
}

#[test]
fn the_constricted_world_at_10_links_is_the_demos() {
    // OMPL's README (shared/ompl-native, "Problem definitions"), n = 10:
    // [0,0.5]×[0,0.4], [0,0.5]×[0.6,1.25], [0.7,1.0]×[0.6,0.7]; goal (0.75,0.8).
    let s = constricted_scene(10).unwrap();
    assert!((constricted_gap(10) - 0.2).abs() < 1e-12);
    let boxes: Vec<_> = s
        .obstacles()
        .polygons()
        .iter()
        .map(|p| bounds(p.vertices()))
        .collect();
    let demo = [
        (0.0, 0.0, 0.5, 0.4),
        (0.0, 0.6, 0.5, 1.25),
        (0.7, 0.6, 1.0, 0.7),
    ];
    assert_eq!(boxes.len(), 3);
    for (b, d) in boxes.iter().zip(demo) {
        assert!(close(*b, d), "{b:?} is not the demo's {d:?}");
    }
    // Rectangles, four vertices each.
    assert!(
        s.obstacles()
            .polygons()
            .iter()
            .all(|p| p.vertices().len() == 4)
    );
    let q = s.query().unwrap();
    assert!((q.goal - Point::new(0.75, 0.8)).norm() < 1e-12);
    assert_eq!(s.workspace().width, 1.25);
    assert_eq!(s.workspace().height, 1.25);
    // The base: OMPL's (0, 0.5), BASE_X inside the wall.
    assert_eq!(s.robot().base(), Point::new(BASE_X, 0.5));
    // At n = 100 too: [0.54,1.0]×[0.52,0.54], goal (0.75,0.56).
    let s = constricted_scene(100).unwrap();
    let plate = bounds(s.obstacles().polygons()[2].vertices());
    assert!(close(plate, (0.54, 0.52, 1.0, 0.54)), "{plate:?}");
    assert!((s.query().unwrap().goal - Point::new(0.75, 0.56)).norm() < 1e-12);
}

#[test]
fn the_corridor_is_the_demos() {
    // n = 30: [0,0.5060]×[0.1190,1.1310] and [0.625,1.25]×[0.1190,1.1310];
    // base (0,0.0595); goal (0.5938,0.4759).
    let s = corridor_scene(30).unwrap();
    let boxes: Vec<_> = s
        .obstacles()
        .polygons()
        .iter()
        .map(|p| bounds(p.vertices()))
        .collect();
    assert!(
        close(boxes[0], (0.0, 0.1190, 0.5060, 1.1310)),
        "{:?}",
        boxes[0]
    );
    assert!(
        close(boxes[1], (0.625, 0.1190, 1.25, 1.1310)),
        "{:?}",
        boxes[1]
    );
    assert!((s.robot().base().y - 0.5 * corridor_gap(30)).abs() < 1e-15);
    assert!((s.query().unwrap().goal - Point::new(0.59375, 0.4759)).norm() < 5e-5);
}

#[test]
fn the_demos_corridor_has_its_goal_inside_a_block_from_112_links() {
    assert!(corridor_scene(111).is_ok());
    for n in [112, 200, 1000] {
        let Err(LongArmError::Scene(e)) = corridor_scene(n) else {
            panic!("corridor-{n} should have no scene");
        };
        let text = e.to_string();
        assert!(
            text.contains("goal") && text.contains("inside obstacle 0"),
            "{text}"
        );
    }
}

#[test]
fn both_worlds_arms_are_unit_chains_with_limits_and_self_collision_and_start_free() {
    for (world, n) in [10, 30, 100, 111]
        .map(|n| (World::Corridor, n))
        .into_iter()
        .chain([10, 30, 100, 200, 500, 1000].map(|n| (World::Constricted, n)))
    {
        {
            let s = world.scene(n).unwrap();
            let robot = s.robot();
            assert_eq!(robot.dof(), n);
            assert!((robot.reach() - 1.0).abs() < 1e-9);
            assert!(robot.self_collision());
            assert!(robot.has_joint_limits(), "{}: limited joints", s.name());
            assert!((0..n).all(|k| robot.joint_limit(k) == JOINT_LIMIT));
            const { assert!(JOINT_LIMIT < std::f64::consts::PI) };
            // The straight start is free under the planners' checker of
            // the scene's arm (self-collision from the robot), and its end effector is the
            // query's start.
            let checker = CollisionChecker::for_robot(&s, robot, CollisionOptions::default());
            let points = robot.joint_points(&straight(n));
            assert!(
                !checker.collides(&points),
                "{}: the start collides",
                s.name()
            );
            assert_eq!(s.query().unwrap().start, *points.last().unwrap());
            // A folded arm collides with itself: self-collision is on.
            let mut folded = straight(n);
            folded[n / 2] = 3.0;
            folded[n / 2 + 1] = 3.0;
            assert!(
                checker.collides(&robot.joint_points(&folded)),
                "{}",
                s.name()
            );
        }
    }
}

#[test]
fn split_arm_keeps_the_base_the_length_and_the_query() {
    for name in ["large-obstacle", "narrow-passage"] {
        let s = scene(name);
        for links in [6, 12, 96] {
            let split = split_arm(&s, links).unwrap();
            let (a, b) = (s.robot(), split.robot());
            assert_eq!(b.dof(), links);
            assert_eq!(b.base(), a.base());
            assert!((b.reach() - a.reach()).abs() < 1e-9 * a.reach());
            assert!(b.links().iter().all(|&l| l == b.links()[0]));
            assert_eq!(b.self_collision(), a.self_collision());
            assert_eq!(split.query(), s.query());
            assert_eq!(split.obstacles().polygons(), s.obstacles().polygons());
            assert_eq!(split.name(), format!("{name}-{links}"));
        }
    }
    assert!(split_arm(&scene("large-obstacle"), 0).is_err());
}

/// What identifies a run, and its outcome but for the clock.
fn key(r: &LongArmRun) -> (String, usize, String, usize, u64) {
    (
        r.world.clone(),
        r.links,
        r.record.planner.clone(),
        r.record.trial.index,
        r.record.trial.plan_seed,
    )
}

fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// `run` on a pool of `threads` threads, given the lineup of both
/// certified planners held to 300 ms a run.
fn with_lineup<T: Send>(threads: usize, run: impl FnOnce(&Lineup<'_>) -> T + Send) -> T {
    let planners = ["hgpp", "rrt-connect"].map(|n| planner::planner_entry(n).unwrap());
    on_threads(threads, || {
        run(&Lineup {
            planners: &planners,
            options: &Default::default(),
            time_limit: Some(std::time::Duration::from_millis(300)),
        })
    })
}

#[test]
fn world_runs_come_in_the_same_order_on_one_and_two_threads() {
    let run = |threads| {
        with_lineup(threads, |lineup| {
            run_worlds(
                &[(World::Corridor, 10), (World::Constricted, 10)],
                lineup,
                0..2,
            )
            .unwrap()
        })
    };
    let one = run(1);
    let two = run(2);
    let keys: Vec<_> = one.iter().map(key).collect();
    assert_eq!(keys, two.iter().map(key).collect::<Vec<_>>());
    // World, arm, seed, planner.
    let order: Vec<(String, usize, String)> = keys
        .iter()
        .map(|k| (k.0.clone(), k.3, k.2.clone()))
        .collect();
    let mut expected = Vec::new();
    for w in ["corridor", "constricted"] {
        for seed in 0..2 {
            for p in ["hgpp", "rrt-connect"] {
                expected.push((w.to_string(), seed, p.to_string()));
            }
        }
    }
    assert_eq!(order, expected);
    // A solved run's goal is within the tolerance, its configuration kept.
    for r in one.iter().chain(&two) {
        assert_eq!(r.record.solved, r.goal_configuration.is_some());
        if let Some(e) = r.goal_error {
            assert!(e < evaluate::long_arms::GOAL_TOLERANCE, "{e}");
        }
    }
    let summaries = summarize(&one, &["hgpp", "rrt-connect"]);
    assert_eq!(summaries.len(), 2);
    assert!(
        summaries
            .iter()
            .all(|s| s.planners.iter().all(|p| p.trials == 2))
    );
    // A goal configuration per world where hgpp solved a seed, from the
    // lowest seed it solved.
    for (world, n, seed, q) in goal_configurations(&one, "hgpp") {
        let lowest = one
            .iter()
            .filter(|r| r.world == world && r.record.planner == "hgpp" && r.record.solved)
            .map(|r| r.record.trial.index as u64)
            .min();
        assert_eq!(Some(seed), lowest);
        assert_eq!(q.len(), n);
    }
}

#[test]
fn split_runs_come_in_the_same_order_on_one_and_two_threads() {
    let s = scene("large-obstacle");
    let run = |threads| {
        with_lineup(threads, |lineup| {
            run_split(&s, &[6, 12], lineup, 0..3, 1, &|| {}).unwrap()
        })
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one.len(), 2 * 3 * 2);
    let keys: Vec<_> = one.iter().map(key).collect();
    assert_eq!(keys, two.iter().map(key).collect::<Vec<_>>());
    // Split, trial, planner; the same trials for every split.
    for (k, r) in one.iter().enumerate() {
        assert_eq!(r.links, [6, 12][k / 6]);
        assert_eq!(r.record.trial.index, (k / 2) % 3);
        assert_eq!(r.record.planner, ["hgpp", "rrt-connect"][k % 2]);
        assert_eq!(r.record.trial, one[k % 6].record.trial);
    }
}

/// hgpp follows a long arm's classes in parallel where a thread is idle:
/// the plan is the same on one and on two threads (the constricted world,
/// where the shortest class fails and the second wins, and the corridor,
/// where the shortest wins), and every motion is free when re-checked by
/// sampling.
#[test]
fn parallel_classes_give_the_same_plan_on_one_and_two_threads() {
    use evaluate::long_arms::plan_world;
    use planner::PlannerOptions;
    use planner::validity::motion_is_free;
    let entry = planner::planner_entry("hgpp").unwrap();
    let options = PlannerOptions::default();
    for (world, links) in [(World::Constricted, 40), (World::Corridor, 40)] {
        for seed in 0..3 {
            let plan = |threads| {
                on_threads(threads, || {
                    let (scene, _, plan) =
                        plan_world(world, links, entry, &options, None, seed).unwrap();
                    (scene, plan.unwrap())
                })
            };
            let (scene, one) = plan(1);
            let (_, two) = plan(2);
            assert!(one.certified(), "{world:?}-{links} seed {seed}");
            assert_eq!(one.configurations, two.configurations);
            assert_eq!(one.class_index, two.class_index);
            let attempts = |p: &planner::Plan| -> Vec<_> {
                p.attempts
                    .iter()
                    .map(|a| (a.class_index, a.goals_reached, a.failure.clone()))
                    .collect()
            };
            assert_eq!(attempts(&one), attempts(&two));
            if world == World::Constricted {
                assert_eq!(one.class_index, Some(1), "the second class wins");
            }
            let robot = scene.robot();
            let checker = CollisionChecker::for_robot(&scene, robot, CollisionOptions::default());
            for w in one.configurations.windows(2) {
                assert!(motion_is_free(robot, &checker, &w[0], &w[1], 0.002));
            }
        }
    }
}

/// Regression: where no free layout exists along the string (mostly a
/// string far too short for the arm, its end near the base, which no
/// zigzag or meander folds into; or one passing an obstacle too closely),
/// the backbone follower halved its step down to nothing and gave the
/// trial to the c-space fallback (25 to 35 ms at 48 links). It now carries
/// the arm to the first free layout further on with hgpp's repair. Three
/// large-obstacle protocol trials (seed 1) that fell back at 48 links now
/// finish on the workspace's guidance; checked here without the planner's
/// bookkeeping: the chain starts at the trial's start point and ends at
/// its goal, every motion is free under a fine sampled check, and the
/// motions that are not the backbone's own are repairs.
#[test]
fn regression_a_long_arm_with_no_layout_ahead_is_repaired_to_the_next_one_not_sent_to_the_fallback()
{
    use planner::Stage;
    assert_finished_on_the_workspace_guidance(
        "large-obstacle",
        48,
        &[6, 9, 70],
        &[Stage::Repair],
        &[Stage::Backbone, Stage::Repair, Stage::Lmp],
    );
}

/// Plans trials `indices` of the paper's protocol (seed 1) on `scene_name`
/// with the arm split into `links` equal links and checks each plan
/// without the planner's bookkeeping: solved and certified, credited to
/// one of `outcome` and every motion made by one of `motions` (none the
/// c-space fallback's), the chain from the trial's start point to its
/// goal, every motion free under a fine sampled check.
fn assert_finished_on_the_workspace_guidance(
    scene_name: &str,
    links: usize,
    indices: &[usize],
    outcome: &[planner::Stage],
    motions: &[planner::Stage],
) {
    use evaluate::TrialProtocol;
    use planner::validity::motion_is_free;
    use planner::{Outcome, PlannerOptions, PlanningContext, Problem, Stop};
    let s = scene(scene_name);
    let paper = evaluate::long_arms::protocol_planner(&s).unwrap();
    let protocol = TrialProtocol::new(&paper, 1);
    let split = split_arm(&s, links).unwrap();
    let ctx = PlanningContext::new(split.clone()).unwrap();
    let entry = planner::planner_entry("hgpp").unwrap();
    let hgpp = (entry.make)(&ctx, split.robot(), &PlannerOptions::default());
    for &index in indices {
        let trial = protocol.draw(index).unwrap();
        let robot = trial.robot(split.robot());
        let problem = Problem::from_query(robot.clone(), trial.query());
        let stop = Stop::after(std::time::Duration::from_secs(10));
        let plan = hgpp.plan(&problem, &stop, trial.plan_seed).unwrap();
        assert!(
            matches!(
                plan.outcome,
                Outcome::Solved { stage, certified: true } if outcome.contains(&stage)
            ),
            "{scene_name} trial {index}: {:?}",
            plan.outcome
        );
        assert!(
            plan.motions.iter().all(|m| motions.contains(&m.stage)),
            "{scene_name} trial {index}: {:?}",
            plan.motions.iter().map(|m| m.stage).collect::<Vec<_>>()
        );
        let first = plan.configurations.first().unwrap();
        let last = plan.configurations.last().unwrap();
        assert!((robot.end_effector(first) - trial.start).norm() < 1e-3);
        assert!((robot.end_effector(last) - trial.goal).norm() < 1e-3);
        let checker = CollisionChecker::for_robot(&split, &robot, CollisionOptions::default());
        for w in plan.configurations.windows(2) {
            assert!(
                motion_is_free(&robot, &checker, &w[0], &w[1], 0.002),
                "{scene_name} trial {index}"
            );
        }
    }
}

/// Regression: where no layout fits on the last stretch to the goal (the
/// goal beside a wall or an obstacle, where a 48-link arm's slack has no
/// room to fold into), the backbone follower halved its step to nothing,
/// `lay_ahead` found no free layout before the path's end, and the trial
/// went to the c-space fallback. The follower now tracks the end effector
/// along the rest of the path by least-squares moves of the arm as it is.
/// Three large-obstacle and two narrow-passage protocol trials that fell
/// back at 48 links finish on the workspace's guidance.
#[test]
fn regression_a_long_arm_with_no_layout_on_the_last_stretch_tracks_its_end_effector_there() {
    use planner::Stage::{Backbone, Repair};
    let guided = [Backbone, Repair];
    assert_finished_on_the_workspace_guidance(
        "large-obstacle",
        48,
        &[13, 21, 38],
        &guided,
        &guided,
    );
    assert_finished_on_the_workspace_guidance("narrow-passage", 48, &[27, 73], &guided, &guided);
}

/// Regression: a start point whose first layout (along the shortest class
/// from the base) leaves every class of the query out of the arm's reach
/// (its final string longer than the arm: the start wound round an
/// obstacle the wrong way for the goal) went to the c-space fallback. The
/// start is now laid along the next classes from the base and the same
/// classes followed from there. Two narrow-passage protocol trials that
/// fell back at 48 links finish on the workspace's guidance.
#[test]
fn regression_a_long_arm_start_wound_the_wrong_way_is_laid_along_another_class_from_the_base() {
    use planner::Stage::{Backbone, Repair};
    let guided = [Backbone, Repair];
    assert_finished_on_the_workspace_guidance("narrow-passage", 48, &[55, 99], &guided, &guided);
}

/// The rounds from another start layout keep the rule that a seed gives
/// the same plan on any number of threads: the two narrow-passage trials
/// of the regression above, planned on one and on two threads, give the
/// same configurations and the same attempts, some of them from the
/// second layout (attempt 1).
#[test]
fn another_start_layout_gives_the_same_plan_on_one_and_two_threads() {
    use evaluate::TrialProtocol;
    use planner::{PlannerOptions, PlanningContext, Problem, Stop};
    let s = scene("narrow-passage");
    let paper = evaluate::long_arms::protocol_planner(&s).unwrap();
    let protocol = TrialProtocol::new(&paper, 1);
    let split = split_arm(&s, 48).unwrap();
    let ctx = PlanningContext::new(split.clone()).unwrap();
    let entry = planner::planner_entry("hgpp").unwrap();
    for index in [55, 99] {
        let trial = protocol.draw(index).unwrap();
        let plan = |threads| {
            on_threads(threads, || {
                let hgpp = (entry.make)(&ctx, split.robot(), &PlannerOptions::default());
                let problem = Problem::from_query(trial.robot(split.robot()), trial.query());
                hgpp.plan(&problem, &Stop::never(), trial.plan_seed)
                    .unwrap()
            })
        };
        let (one, two) = (plan(1), plan(2));
        assert!(one.certified(), "trial {index}");
        assert_eq!(one.configurations, two.configurations, "trial {index}");
        let attempts = |p: &planner::Plan| -> Vec<_> {
            p.attempts
                .iter()
                .map(|a| (a.attempt, a.class_index, a.goals_reached, a.failure.clone()))
                .collect()
        };
        assert_eq!(attempts(&one), attempts(&two), "trial {index}");
        assert!(
            one.attempts.iter().any(|a| a.attempt == 1),
            "trial {index}: {:?}",
            attempts(&one)
        );
        assert!(one.classes_tried() <= one.classes_found, "trial {index}");
    }
}
