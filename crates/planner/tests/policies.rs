//! The two policies: `ShortestOnly` read off an `AllClasses` plan is the plan
//! a separate `ShortestOnly` run makes, and `AllClasses` solves whatever
//! `ShortestOnly` solves.

use std::time::Duration;

use planner::{Paper, PaperConfig, Plan, Planner, PlanningContext, Policy, Query, Scene};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn scene(name: &str) -> Scene {
    Scene::load(fixtures::scene_file(name)).unwrap()
}

/// The plan with its wall-clock fields zeroed: they are the only ones that
/// differ between identical runs.
fn untimed(mut plan: Plan) -> Plan {
    plan.time = Duration::ZERO;
    for a in &mut plan.attempts {
        a.finished_after = Duration::ZERO;
    }
    plan
}

/// `count` queries from bases on a fixed random stream, each accepted by the
/// planner's own query check.
fn queries(planner: &Paper, count: usize, seed: u64) -> Vec<(planner::Robot, Query)> {
    let scene = planner.scene();
    let ws = scene.workspace();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < count {
        let mut point = || {
            planner::Point::new(
                rng.random_range(0.0..ws.width),
                rng.random_range(0.0..ws.height),
            )
        };
        let robot = scene.robot().on_base(point());
        let query = Query {
            start: point(),
            goal: point(),
        };
        if planner.check_query(&robot, &query).is_ok() {
            out.push((robot, query));
        }
    }
    out
}

#[test]
fn shortest_only_read_off_all_classes_equals_a_separate_run() {
    for (name, class_attempts) in [("large-obstacle", 1), ("narrow-passage", 2)] {
        let s = scene(name);
        let mut config = PaperConfig::for_robot(&s, s.robot(), Policy::AllClasses);
        config.class_attempts = class_attempts;
        let ctx = PlanningContext::new(s.clone()).unwrap();
        let all = Paper::new(ctx.clone(), config.clone());
        config.policy = Policy::ShortestOnly;
        let shortest = Paper::new(ctx, config);
        let (mut derived_failures, mut later_class_tried) = (0, 0);
        for (i, (robot, query)) in queries(&all, 10, 7).iter().enumerate() {
            let seed = 100 + i as u64;
            let plan = all.plan_query(robot, query, seed).unwrap();
            let direct = shortest.plan_query(robot, query, seed).unwrap();
            let derived = plan.shortest_only();
            assert_eq!(
                untimed(derived.clone()),
                untimed(direct.clone()),
                "{name} query {i}"
            );
            // The derived plan of a ShortestOnly plan is the plan itself.
            assert_eq!(untimed(direct.shortest_only()), untimed(direct.clone()));
            // AllClasses solves whatever ShortestOnly solves.
            assert!(!direct.solved() || plan.solved(), "{name} query {i}");
            derived_failures += usize::from(!direct.solved());
            later_class_tried += usize::from(plan.attempts.iter().any(|a| a.class_index > 0));
        }
        // The comparison covered the interesting case: class 0 failed and
        // AllClasses went on to other classes.
        assert!(derived_failures > 0, "{name}: no ShortestOnly failure");
        assert!(
            later_class_tried > 0,
            "{name}: no plan tried a second class"
        );
    }
}

#[test]
fn following_the_shortest_class_of_a_prepared_query_repeats_the_plans_first_attempt() {
    let s = scene("narrow-passage");
    let planner = Paper::for_scene(&s, Policy::ShortestOnly).unwrap();
    let config = planner.config().clone();
    let q = s.query().unwrap();
    let plan = planner.plan_query(s.robot(), &q, 3).unwrap();
    let prepared = planner.prepare(s.robot(), &q, 3).unwrap();
    assert!(prepared.start.reached);
    let run = planner.follow_class(&prepared, 0, &config.lmp).unwrap();
    assert_eq!(run.configurations, plan.configurations);
    assert_eq!(run.failure, plan.attempts[0].failure);
    let classes = prepared.classes.as_ref().unwrap().classes.len();
    assert!(
        planner
            .follow_class(&prepared, classes, &config.lmp)
            .is_none()
    );
}
