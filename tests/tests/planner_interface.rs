//! The one planner interface: the registry feeds the command line, every
//! planner plans through the trait, a planner owns what it needs, a plan's
//! JSON is the command line's, and bad queries get typed errors.

use hgpp_tests::{hgpp, scene};
use planner::{
    Collision, Hgpp, PlanFailure, Planner, PlanningContext, Problem, QueryError, Scene, Start,
    Stop, registry,
};
use serde_json::Value;

fn load(name: &str) -> Scene {
    Scene::load(scene(name)).unwrap()
}

#[test]
fn the_command_line_offers_exactly_the_registered_planners() {
    let names: Vec<&str> = registry().iter().map(|e| e.name).collect();
    assert_eq!(names, ["hgpp", "paper", "rrt-connect"]);
    let out = hgpp(&[
        "plan",
        scene("large-obstacle").to_str().unwrap(),
        "--planner",
        "nope",
    ]);
    assert_eq!(out.status, 2, "{}", out.stderr);
    for name in &names {
        assert!(
            out.stderr.contains(name),
            "{name} missing in {}",
            out.stderr
        );
    }
}

#[test]
fn every_registered_planner_plans_through_the_trait_and_its_certified_plans_certify() {
    let s = load("large-obstacle");
    let ctx = PlanningContext::new(s.clone()).unwrap();
    let query = s.query().unwrap();
    for entry in registry() {
        let planner = (entry.make)(&ctx, s.robot(), &Default::default());
        assert_eq!(planner.name(), entry.name);
        assert_eq!(planner.specs(), entry.specs);
        let plan = planner
            .plan(
                &Problem::from_query(s.robot().clone(), query),
                &Stop::never(),
                1,
            )
            .unwrap();
        assert!(
            plan.solved(),
            "{} did not solve the scene's query",
            entry.name
        );
        let tip = s.robot().end_effector(plan.configurations.last().unwrap());
        assert!((tip - query.goal).norm() < 0.1, "{}", entry.name);
        if entry.specs.certified {
            // Re-certified independently of the plan's own bookkeeping.
            let checker = planner::CollisionChecker::for_robot(
                &s,
                s.robot(),
                planner::CollisionOptions::default(),
            );
            for w in plan.configurations.windows(2) {
                assert!(planner::certify_motion(s.robot(), &checker, &w[0], &w[1]).certified);
            }
            assert!(plan.certified());
        }
    }
}

#[test]
fn a_planner_owns_its_context_and_can_be_sent_to_another_thread() {
    let s = load("narrow-passage");
    let planner: Box<dyn Planner> = Box::new(Hgpp::for_scene(&s).unwrap());
    drop(s);
    let query_seed = std::thread::spawn(move || {
        let s = planner.context().scene();
        let q = s.query().unwrap();
        planner.plan_query(s.robot(), &q, 2).unwrap().solved()
    });
    assert!(query_seed.join().unwrap());
}

#[test]
fn a_plan_serializes_to_the_json_of_the_command_line() {
    let file = scene("large-obstacle");
    let out = hgpp(&["plan", file.to_str().unwrap(), "--seed", "3", "--json"]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let mut cli: Value = serde_json::from_str(&out.stdout).unwrap();
    let s = load("large-obstacle");
    let plan = Hgpp::for_scene(&s)
        .unwrap()
        .plan_query(s.robot(), &s.query().unwrap(), 3)
        .unwrap();
    let mut lib = serde_json::to_value(plan.json(s.robot())).unwrap();
    // The command line adds what the plan does not know.
    for (key, value) in [
        ("scene", "large-obstacle"),
        ("planner", "hgpp"),
        ("policy", "all"),
    ] {
        assert_eq!(cli[key], value);
        cli.as_object_mut().unwrap().remove(key);
    }
    assert_eq!(cli["seed"], 3);
    cli.as_object_mut().unwrap().remove("seed");
    // Times differ between two runs.
    for v in [&mut cli, &mut lib] {
        v["time_ms"] = Value::Null;
        for a in v["attempts"].as_array_mut().unwrap() {
            a["finished_after_ms"] = Value::Null;
        }
    }
    assert_eq!(cli, lib);
}

#[test]
fn a_colliding_start_configuration_names_the_link_and_the_obstacle() {
    let s = load("large-obstacle");
    let planner = Hgpp::for_scene(&s).unwrap();
    // Straight at 45° from the base (10, 4): link 1, from (15.7, 9.7) to
    // (21.3, 15.3), enters obstacle 0 ([20, 40] × [12, 36]) at x = 20.
    let mut diagonal = vec![0.0; s.robot().dof()];
    diagonal[0] = std::f64::consts::FRAC_PI_4;
    let e = planner
        .plan(
            &Problem::from_configuration(s.robot().clone(), diagonal, s.query().unwrap().goal),
            &Stop::never(),
            1,
        )
        .unwrap_err();
    assert_eq!(
        e,
        QueryError::StartCollides(Collision::Obstacle {
            link: 1,
            obstacle: 0
        })
    );
    assert!(e.to_string().contains("link 1 touches obstacle 0"), "{e}");
}

#[test]
fn the_paper_refuses_a_start_configuration_by_name() {
    let s = load("large-obstacle");
    let paper = planner::planner_entry("paper")
        .unwrap()
        .for_scene(&s)
        .unwrap();
    let problem = Problem {
        robot: s.robot().clone(),
        start: Start::Configuration(vec![0.1; 6]),
        goal: s.query().unwrap().goal,
        goal_configuration: None,
    };
    let e = paper.plan(&problem, &Stop::never(), 1).unwrap_err();
    assert_eq!(
        e,
        QueryError::StartConfigurationNotAccepted { planner: "paper" }
    );
}

#[test]
fn a_stop_condition_already_past_gives_an_unsolved_time_limit_plan() {
    let s = load("narrow-passage");
    let planner = Hgpp::for_scene(&s).unwrap();
    let past = Stop::at(std::time::Instant::now());
    std::thread::sleep(std::time::Duration::from_millis(2));
    let plan = planner
        .plan(
            &Problem::from_query(s.robot().clone(), s.query().unwrap()),
            &past,
            1,
        )
        .unwrap();
    assert!(!plan.solved());
    assert_eq!(plan.failure(), Some(&PlanFailure::TimeLimit));
}

#[test]
fn a_cancelled_stop_condition_stops_every_planner_before_it_plans_a_class() {
    use std::sync::Arc;
    use std::sync::atomic::AtomicBool;
    let s = load("narrow-passage");
    let ctx = PlanningContext::new(s.clone()).unwrap();
    let stop = Stop::never().with_cancel(Arc::new(AtomicBool::new(true)));
    for entry in registry() {
        let planner = (entry.make)(&ctx, s.robot(), &Default::default());
        let plan = planner
            .plan(
                &Problem::from_query(s.robot().clone(), s.query().unwrap()),
                &stop,
                1,
            )
            .unwrap();
        assert!(!plan.solved(), "{}", entry.name);
        assert!(plan.attempts.is_empty(), "{}", entry.name);
    }
}
