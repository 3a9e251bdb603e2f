//! The backbone follower (hgpp's local planner for long arms) on OMPL's
//! planar-manipulator corridor: a unit-length arm of 100 links straight
//! along the floor of a channel three and a half links high, self-collision
//! on, to a goal up in the slot. hgpp's workspace stage solves it, and the
//! plan is checked independently of the planner's own certificates: every
//! motion sampled densely against the collision checker, the end effector at
//! the goal, the start the one given.

use planner::{
    CollisionChecker, CollisionOptions, PlannerOptions, PlanningContext, Problem, Query, Robot,
    Scene, Stage, Stop,
};

fn corridor(links: usize) -> (Scene, Problem) {
    let c = fixtures::corridor(links);
    let robot = Robot::builder(c.base, c.links)
        .self_collision(true)
        .build()
        .unwrap();
    let query = Query {
        start: c.start,
        goal: c.goal,
    };
    let scene = Scene::new(
        format!("corridor-{links}"),
        c.workspace,
        c.obstacles,
        robot.clone(),
        Some(query),
    )
    .unwrap();
    let problem = Problem::from_configuration(robot, vec![0.0; links], c.goal);
    (scene, problem)
}

#[test]
fn a_hundred_link_arm_threads_the_corridor_by_the_backbone_and_every_motion_is_free() {
    let (scene, problem) = corridor(100);
    let options = PlannerOptions {
        collision: Some(CollisionOptions {
            link_radius: 0.0,
            self_collision: true,
        }),
        ..PlannerOptions::default()
    };
    let ctx = PlanningContext::new(scene.clone()).unwrap();
    let hgpp = (planner::planner_entry("hgpp").unwrap().make)(&ctx, scene.robot(), &options);
    let plan = hgpp.plan(&problem, &Stop::never(), 3).unwrap();
    assert!(plan.certified(), "{:?}", plan.failure());
    assert_eq!(plan.stage(), Some(Stage::Backbone));
    let robot = scene.robot();
    assert_eq!(plan.configurations[0], vec![0.0; 100]);
    let last = plan.configurations.last().unwrap();
    assert!((robot.end_effector(last) - problem.goal).norm() < 1e-3);
    // The motions re-checked: 400 samples each, every joint the direct way
    // (no joint limits: the shorter way round, as the plan interpolates).
    let checker = CollisionChecker::for_robot(&scene, robot, options.collision.unwrap());
    for (m, w) in plan.configurations.windows(2).enumerate() {
        let d = robot.joint_steps(&w[0], &w[1]);
        for i in 0..=400 {
            let t = i as f64 / 400.0;
            let q: Vec<f64> = w[0].iter().zip(&d).map(|(a, dx)| a + t * dx).collect();
            assert!(
                !checker.collides(&robot.joint_points(&q)),
                "motion {m} collides at t = {t}: {:?}",
                checker.explain(&robot.joint_points(&q))
            );
        }
    }
}
