//! The configurations of a plan's JSON, interpolated *linearly* (as
//! `numpy.interp` or a joint-trajectory controller does), are collision-free:
//! 200 plans of random queries on the paper scenes, by hgpp and
//! rrt-connect, each motion sampled so that no joint moves more than 0.1°
//! between samples and every sample checked with the collision checker.

use std::time::Duration;

use planner::{
    CollisionChecker, CollisionOptions, PlannerOptions, PlanningContext, Point, Problem, Query,
    Scene, Stop, planner_entry,
};

/// A seeded generator (splitmix64): the queries are the same on every run.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A free point of `scene` within 90% of the arm's reach of its base.
    fn free_point(&mut self, scene: &Scene) -> Point {
        let (ws, robot) = (scene.workspace(), scene.robot());
        loop {
            let p = Point::new(self.unit() * ws.width, self.unit() * ws.height);
            if (p - robot.base()).norm() < 0.9 * robot.reach() && scene.check_free_point(p).is_ok()
            {
                return p;
            }
        }
    }
}

/// The plans' configurations as the JSON gives them, parsed back.
fn json_configurations(value: &serde_json::Value) -> Vec<Vec<f64>> {
    hgpp_tests::plan_configurations(value)
}

/// What checking one plan found.
#[derive(Default)]
struct Tally {
    plans: usize,
    samples: usize,
    /// Motions in which some joint's wrapped angles are more than π apart:
    /// linear interpolation of wrapped angles would take the long way there.
    wrapped_long_way: usize,
}

/// Plans `per_planner` solved random queries on `scene` with each planner
/// and checks every linearly interpolated JSON motion.
fn check_scene(name: &str, per_planner: usize, seed: u64) -> Tally {
    let scene = Scene::load(hgpp_tests::scene(name)).unwrap();
    let robot = scene.robot().clone();
    let checker = CollisionChecker::for_robot(&scene, &robot, CollisionOptions::default());
    let ctx = PlanningContext::new(scene.clone()).unwrap();
    let options = PlannerOptions {
        rrt_iterations: Some(20_000),
        ..PlannerOptions::default()
    };
    let mut rng = Rng(seed);
    let mut tally = Tally::default();
    for planner_name in ["hgpp", "rrt-connect"] {
        let planner = (planner_entry(planner_name).unwrap().make)(&ctx, &robot, &options);
        let mut solved = 0;
        for trial in 0..20 * per_planner {
            if solved == per_planner {
                break;
            }
            let query = Query {
                start: rng.free_point(&scene),
                goal: rng.free_point(&scene),
            };
            let problem = Problem::from_query(robot.clone(), query);
            // The iteration cap decides; the deadline is only a safety net.
            let stop = Stop::after(Duration::from_secs(30));
            let Ok(plan) = planner.plan(&problem, &stop, trial as u64) else {
                continue;
            };
            if !plan.solved() {
                continue;
            }
            solved += 1;
            let text = serde_json::to_string(&plan.json(&robot)).unwrap();
            let value: serde_json::Value = serde_json::from_str(&text).unwrap();
            let configurations = json_configurations(&value);
            assert_eq!(configurations.len(), plan.configurations.len());
            for (k, w) in configurations.windows(2).enumerate() {
                let (a, b) = (&w[0], &w[1]);
                let wrapped = (&plan.configurations[k], &plan.configurations[k + 1]);
                if wrapped
                    .0
                    .iter()
                    .zip(wrapped.1)
                    .any(|(x, y)| (y - x).abs() > std::f64::consts::PI)
                {
                    tally.wrapped_long_way += 1;
                }
                let largest = a
                    .iter()
                    .zip(b)
                    .fold(0.0f64, |m, (x, y)| m.max((y - x).abs()));
                let steps = ((largest / 0.1f64.to_radians()).ceil() as usize).max(1);
                for i in 0..=steps {
                    let t = i as f64 / steps as f64;
                    let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
                    let points = robot.joint_points(&q);
                    assert!(
                        !checker.collides(&points),
                        "{name}, {planner_name}, trial {trial}: motion {k} collides at t = {t} \
                         ({:?})",
                        checker.explain(&points)
                    );
                    tally.samples += 1;
                }
            }
            tally.plans += 1;
        }
        assert_eq!(
            solved, per_planner,
            "{name}, {planner_name}: too few solved"
        );
    }
    tally
}

#[test]
fn regression_linear_interpolation_of_plan_json_drove_arms_through_obstacles() {
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| check_scene("large-obstacle", 50, 1));
        let b = s.spawn(|| check_scene("narrow-passage", 50, 2));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!(a.plans + b.plans, 200);
    // The plans cross ±π often enough that wrapped angles would have failed.
    assert!(
        a.wrapped_long_way + b.wrapped_long_way > 0,
        "no motion crosses ±π: the test does not exercise the unwrapping"
    );
    eprintln!(
        "200 plans, {} samples, {} motions that wrapped angles would interpolate the long way",
        a.samples + b.samples,
        a.wrapped_long_way + b.wrapped_long_way
    );
}
