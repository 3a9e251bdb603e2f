//! The certified planners' c-space search is bounded by the query's
//! deadline, as OMPL's planners are, not by an iteration count: with a
//! deadline and no iteration count given, it runs until it finds a path or
//! the deadline passes; with no deadline it keeps a finite cap
//! ([`RrtConfig::ITERATIONS_WITHOUT_DEADLINE`]), so that it always ends;
//! an explicit count (`PlannerOptions::rrt_iterations`) caps it either way.
//!
//! The problem: the 30-link arm straight along OMPL's planar-manipulator
//! corridor (`fixtures::corridor`, the scene of `evaluate::long_arms`),
//! self-collision on, to the goal up in the slot. On the seed below,
//! RRT-Connect fails within the old cap of 20,000 iterations and solves
//! with more. No time is asserted: the deadline is generous, only there to
//! lift the cap.

use std::time::Duration;

use planner::{
    CollisionOptions, PlanFailure, Planner, PlannerOptions, PlanningContext, Problem, Query, Robot,
    RrtConfig, Scene, Stop,
};

const LINKS: usize = 30;
/// A seed on which RRT-Connect needs more than 20,000 iterations.
const SEED: u64 = 1;
/// Generous: far more than a solve takes, even in a debug build.
const DEADLINE: Duration = Duration::from_secs(300);

fn corridor() -> (Scene, Problem) {
    let c = fixtures::corridor(LINKS);
    let robot = Robot::new(c.base, c.links).unwrap();
    let query = Query {
        start: c.start,
        goal: c.goal,
    };
    let scene = Scene::new(
        "corridor-30",
        c.workspace,
        c.obstacles,
        robot.clone(),
        Some(query),
    )
    .unwrap();
    let problem = Problem::from_configuration(robot, vec![0.0; LINKS], c.goal);
    (scene, problem)
}

fn planner(scene: &Scene, name: &str, rrt_iterations: Option<usize>) -> Box<dyn Planner> {
    let options = PlannerOptions {
        collision: Some(CollisionOptions {
            link_radius: 0.0,
            self_collision: true,
        }),
        rrt_iterations,
        ..PlannerOptions::default()
    };
    let ctx = PlanningContext::new(scene.clone()).unwrap();
    let entry = planner::planner_entry(name).unwrap();
    (entry.make)(&ctx, scene.robot(), &options)
}

#[test]
fn the_search_is_bounded_by_the_deadline_not_the_old_iteration_cap() {
    let (scene, problem) = corridor();
    let old_cap = Some(RrtConfig::ITERATIONS_WITHOUT_DEADLINE);
    // The old cap, given explicitly, still binds under a deadline ...
    let capped = planner(&scene, "rrt-connect", old_cap)
        .plan(&problem, &Stop::after(DEADLINE), SEED)
        .unwrap();
    assert_eq!(capped.failure(), Some(&PlanFailure::SearchFailed));
    // ... and is what a query without a deadline gets, the same search.
    let never = planner(&scene, "rrt-connect", None)
        .plan(&problem, &Stop::never(), SEED)
        .unwrap();
    assert_eq!(never.failure(), Some(&PlanFailure::SearchFailed));
    assert_eq!(never.configurations, capped.configurations);
    // With a deadline and no count, the search goes on and solves it.
    let bounded = planner(&scene, "rrt-connect", None)
        .plan(&problem, &Stop::after(DEADLINE), SEED)
        .unwrap();
    assert!(bounded.certified(), "{:?}", bounded.failure());
}

#[test]
fn hgpp_solves_the_30_link_corridor_given_a_deadline() {
    let (scene, problem) = corridor();
    let plan = planner(&scene, "hgpp", None)
        .plan(&problem, &Stop::after(DEADLINE), SEED)
        .unwrap();
    assert!(plan.certified(), "{:?}", plan.failure());
}
