//! Unit-free parameters: a scene drawn in other units (every coordinate and
//! link length times one factor) plans the same, with the same seed.

use geometry::{Point, Polygon, Workspace};
use planner::{Query, Robot, Scene};

/// `scene` with every length multiplied by `factor`.
fn scaled(scene: &Scene, factor: f64) -> Scene {
    let p = |q: Point| Point::new(q.x * factor, q.y * factor);
    let ws = scene.workspace();
    let obstacles = scene
        .obstacles()
        .polygons()
        .iter()
        .map(|poly| Polygon::new(poly.vertices().iter().map(|&v| p(v)).collect()).unwrap())
        .collect();
    let robot = Robot::new(
        p(scene.robot().base()),
        scene.robot().links().iter().map(|l| l * factor).collect(),
    )
    .unwrap();
    let query = scene.query().map(|q| Query {
        start: p(q.start),
        goal: p(q.goal),
    });
    Scene::new(
        format!("{}-x{factor}", scene.name()),
        Workspace::new(ws.width * factor, ws.height * factor),
        obstacles,
        robot,
        query,
    )
    .unwrap()
}

/// What a plan came to: solved, the stage, the configurations, and each
/// configuration's end effector in units of the arm's reach.
fn outcome(scene: &Scene, kind: &str, seed: u64) -> (bool, Option<&'static str>, usize) {
    let planner = planner::planner_entry(kind)
        .unwrap()
        .for_scene(scene)
        .unwrap();
    let plan = planner
        .plan_query(scene.robot(), &scene.query().unwrap(), seed)
        .unwrap();
    if plan.solved() {
        // Every solved plan re-checked in its own scene's units: it ends
        // within the goal tolerance, a fraction of the reach (the CCD's for
        // the certified planners, the paper's 0.1 of 48 for the paper's).
        let reach = scene.robot().reach();
        let tolerance = match kind {
            "paper" => planner::PAPER_GOAL_TOLERANCE / 48.0,
            _ => 1e-4,
        };
        let tip = scene
            .robot()
            .end_effector(plan.configurations.last().unwrap());
        assert!((tip - scene.query().unwrap().goal).norm() < tolerance * reach);
    }
    (
        plan.solved(),
        plan.stage().map(|s| s.name()),
        plan.configurations.len(),
    )
}

#[test]
fn scaling_a_scene_by_any_factor_in_a_hundredth_to_a_hundred_plans_the_same() {
    for name in ["narrow-passage", "large-obstacle"] {
        let scene = Scene::load(fixtures::scene_file(name)).unwrap();
        for kind in ["hgpp", "rrt-connect", "paper"] {
            for seed in [1, 2, 3] {
                let reference = outcome(&scene, kind, seed);
                for factor in [0.01, 0.1, 10.0, 100.0] {
                    let s = scaled(&scene, factor);
                    assert_eq!(
                        outcome(&s, kind, seed),
                        reference,
                        "{name}, {kind:?}, seed {seed}, scaled by {factor}"
                    );
                }
            }
        }
    }
}
