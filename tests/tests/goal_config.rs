//! Goals in joint space: plans to a goal configuration end exactly there
//! (each angle up to whole turns), every motion re-certified and sampled
//! free; bad goal configurations are refused by name; the scene field
//! `goal_config` loads and its errors carry line:column.

use std::f64::consts::{PI, TAU};
use std::time::Duration;

use planner::validity::motion_is_free;
use planner::{
    CollisionChecker, CollisionOptions, PlannerOptions, PlanningContext, Problem, QueryError,
    Robot, Scene, Start, Stop, certify_motion, planner_entry,
};

/// A seeded generator (splitmix64): the goals are the same on every run.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A random collision-free configuration within the joint limits.
    fn free_configuration(&mut self, robot: &Robot, checker: &CollisionChecker<'_>) -> Vec<f64> {
        loop {
            let q: Vec<f64> = (0..robot.dof())
                .map(|k| (2.0 * self.unit() - 1.0) * robot.joint_limit(k).min(PI))
                .collect();
            if !checker.collides(&robot.joint_points(&q)) {
                return q;
            }
        }
    }
}

/// `a` and `b` differ by whole turns only, joint by joint.
fn same_up_to_turns(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            let d = (x - y).rem_euclid(TAU);
            d.min(TAU - d) < 1e-9
        })
}

#[test]
fn plans_to_goal_configurations_end_there_with_every_motion_certified() {
    for name in ["large-obstacle", "narrow-passage"] {
        let scene = Scene::load(hgpp_tests::scene(name)).unwrap();
        let robot = scene.robot().clone();
        let checker = CollisionChecker::for_robot(&scene, &robot, CollisionOptions::default());
        let ctx = PlanningContext::new(scene.clone()).unwrap();
        let options = PlannerOptions {
            rrt_iterations: Some(20_000),
            ..PlannerOptions::default()
        };
        let mut rng = Rng(7);
        for planner_name in ["hgpp", "rrt-connect"] {
            let planner = (planner_entry(planner_name).unwrap().make)(&ctx, &robot, &options);
            let mut solved = 0;
            for trial in 0..4u64 {
                let goal = rng.free_configuration(&robot, &checker);
                let start = Start::Point(scene.query().unwrap().start);
                let problem = Problem::to_configuration(robot.clone(), start, goal.clone());
                let stop = Stop::after(Duration::from_secs(30));
                let plan = planner.plan(&problem, &stop, trial).unwrap();
                if !plan.solved() {
                    continue;
                }
                solved += 1;
                let last = plan.configurations.last().unwrap();
                assert!(
                    same_up_to_turns(last, &goal),
                    "{name}, {planner_name}, trial {trial}: ends at {last:?}, not {goal:?}"
                );
                let tip = robot.end_effector(&goal);
                assert!((plan.query.goal - tip).norm() < 1e-9);
                assert!(!plan.configurations.is_empty());
                for (k, w) in plan.configurations.windows(2).enumerate() {
                    assert!(
                        certify_motion(&robot, &checker, &w[0], &w[1]).certified,
                        "{name}, {planner_name}, trial {trial}: motion {k} is not certified"
                    );
                    assert!(
                        motion_is_free(&robot, &checker, &w[0], &w[1], 0.1f64.to_radians()),
                        "{name}, {planner_name}, trial {trial}: motion {k} collides"
                    );
                }
            }
            assert!(
                solved >= 2,
                "{name}, {planner_name}: solved only {solved} of 4"
            );
        }
    }
}

#[test]
fn the_paper_refuses_a_goal_configuration_by_name() {
    let s = Scene::load(hgpp_tests::scene("large-obstacle")).unwrap();
    let paper = planner_entry("paper").unwrap().for_scene(&s).unwrap();
    let problem = Problem::to_configuration(
        s.robot().clone(),
        Start::Point(s.query().unwrap().start),
        vec![0.1; 6],
    );
    let e = paper.plan(&problem, &Stop::never(), 1).unwrap_err();
    assert_eq!(
        e,
        QueryError::GoalConfigurationNotAccepted { planner: "paper" }
    );
}

/// A goal configuration of `angles` on large-obstacle, through the binary.
fn plan_to(angles: &str, more: &[&str]) -> hgpp_tests::Outcome {
    let scene = hgpp_tests::scene("large-obstacle");
    let mut args = vec!["plan", scene.to_str().unwrap(), "--goal-config", angles];
    args.extend_from_slice(more);
    hgpp_tests::hgpp(&args)
}

#[test]
fn the_binary_refuses_bad_goal_configurations_by_name() {
    let scene = Scene::load(hgpp_tests::scene("large-obstacle")).unwrap();
    let robot = scene.robot();
    let checker = CollisionChecker::for_robot(&scene, robot, CollisionOptions::default());
    // A colliding configuration: the stretched arm turned until it does.
    let colliding = (0..360)
        .map(|d| {
            let mut q = vec![0.0; 6];
            q[0] = f64::from(d).to_radians();
            q
        })
        .find(|q| checker.collides(&robot.joint_points(q)))
        .expect("the stretched arm crosses an obstacle somewhere");
    let text: Vec<String> = colliding.iter().map(|a| a.to_string()).collect();
    let out = plan_to(&text.join(","), &[]);
    assert_eq!(out.status, 1, "{out:?}");
    assert!(
        out.stderr.contains("the goal configuration collides"),
        "{}",
        out.stderr
    );
    let collision = checker.explain(&robot.joint_points(&colliding)).unwrap();
    assert!(
        out.stderr.contains(&collision.to_string()),
        "{}",
        out.stderr
    );
    assert!(out.stderr.contains("link"), "{}", out.stderr);

    let out = plan_to("0.1,0.2", &[]);
    assert_eq!(out.status, 1, "{out:?}");
    assert!(
        out.stderr
            .contains("the goal configuration has 2 angles but the robot has 6 joints"),
        "{}",
        out.stderr
    );

    let out = plan_to("0,0,0,0,0,0", &["--planner", "paper"]);
    assert_eq!(out.status, 1, "{out:?}");
    assert!(out.stderr.contains("paper planner"), "{}", out.stderr);

    let out = plan_to("0,0,0,0,0,0", &["--goal", "1,1"]);
    assert_eq!(out.status, 2, "{out:?}");
    assert!(out.stderr.contains("--goal"), "{}", out.stderr);
}

#[test]
fn the_binary_ends_at_the_goal_configuration_and_says_so() {
    let scene = Scene::load(hgpp_tests::scene("large-obstacle")).unwrap();
    let robot = scene.robot();
    let checker = CollisionChecker::for_robot(&scene, robot, CollisionOptions::default());
    let goal = Rng(11).free_configuration(robot, &checker);
    let text: Vec<String> = goal.iter().map(|a| a.to_string()).collect();
    let out = plan_to(&text.join(","), &["--json", "--iterations", "20000"]);
    assert_eq!(out.status, 0, "{out:?}");
    let value: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    let said: Vec<f64> = value["goal_config"]
        .as_array()
        .expect("the JSON names the goal configuration")
        .iter()
        .map(|a| a.as_f64().unwrap())
        .collect();
    assert!(same_up_to_turns(&said, &goal), "{said:?} vs {goal:?}");
    let configurations = hgpp_tests::plan_configurations(&value);
    assert!(same_up_to_turns(configurations.last().unwrap(), &goal));
}

/// large-obstacle's text with `query` as its query.
fn with_query(query: &str) -> String {
    let text = std::fs::read_to_string(hgpp_tests::scene("large-obstacle")).unwrap();
    let at = text.find("query:").expect("the scene has a query");
    format!("{}{query}\n)\n", &text[..at])
}

#[test]
fn a_scene_goal_config_loads_and_its_errors_carry_line_and_column() {
    let original = Scene::load(hgpp_tests::scene("large-obstacle")).unwrap();
    let start = original.query().unwrap().start;
    let robot = original.robot();
    let checker = CollisionChecker::for_robot(&original, robot, CollisionOptions::default());
    let goal = Rng(3).free_configuration(robot, &checker);
    let tip = robot.end_effector(&goal);
    let q = format!(
        "query: Some((start: ({}, {}), goal_config: Some({goal:?})))",
        start.x, start.y
    );
    let scene = Scene::parse(&with_query(&q), "goal.ron").unwrap();
    assert_eq!(scene.goal_config(), Some(&goal[..]));
    assert!((scene.query().unwrap().goal - tip).norm() < 1e-12);

    // The wrong count, at the field's place.
    let text = with_query(&format!(
        "query: Some((start: ({}, {}),\n goal_config: Some([0.1, 0.2])))",
        start.x, start.y
    ));
    let e = Scene::parse(&text, "goal.ron").unwrap_err().to_string();
    let line = text
        .lines()
        .position(|l| l.contains("goal_config"))
        .unwrap()
        + 1;
    assert!(e.contains(&format!("goal.ron:{line}:")), "{e}");
    assert!(e.contains("the goal configuration needs 6 angles"), "{e}");

    // A goal point that disagrees with the configuration: both named.
    let text = with_query(&format!(
        "query: Some((start: ({}, {}), goal: (1, 1), goal_config: Some({goal:?})))",
        start.x, start.y
    ));
    let e = Scene::parse(&text, "goal.ron").unwrap_err().to_string();
    assert!(
        e.contains("is not where the goal configuration puts"),
        "{e}"
    );
    assert!(e.contains("(1, 1)"), "{e}");

    // The JSON twin.
    let json = r#"{"name": "j", "workspace": {"width": 10, "height": 10},
"robot": {"base": [5, 5], "links": [1, 1], "joint_limits": [1, 1]},
"query": {"start": [7, 5], "goal_config": [0.5, 1.5]}}"#;
    let e = Scene::parse_json(json, "goal.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("goal.json:3:"), "{e}");
    assert!(e.contains("turns joint 1 to 1.5, beyond its limit"), "{e}");
}
