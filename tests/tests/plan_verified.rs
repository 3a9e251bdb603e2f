//! `hgpp plan` end to end: the JSON plan is re-verified here with the
//! geometry crate alone (own forward kinematics, own collision tests), not
//! with the planner's bookkeeping.

use geometry::{Point, Polygon, Segment, SweptRegion, Workspace, pt};
use hgpp_tests::{hgpp, plan_configurations as configurations, scene, write_scene};
use planner::Scene;
use serde_json::Value;

/// Forward kinematics written independently of the planner: relative angles,
/// θ1 from +x, link k along θ1 + … + θk.
fn joints(base: Point, links: &[f64], angles: &[f64]) -> Vec<Point> {
    let mut pts = vec![base];
    let mut heading = 0.0;
    let mut p = base;
    for (l, a) in links.iter().zip(angles) {
        heading += a;
        p = pt(p.x + l * heading.cos(), p.y + l * heading.sin());
        pts.push(p);
    }
    pts
}

/// Asserts that the straight joint-space motions between consecutive
/// `configs` (each joint the shorter way round), sampled every `step_deg`
/// degrees of the largest joint change, keep every link inside the
/// workspace and off every obstacle.
fn assert_interpolation_free(scene: &Scene, base: Point, configs: &[Vec<f64>], step_deg: f64) {
    for (i, w) in configs.windows(2).enumerate() {
        for (k, q) in fixtures::joint_motion_samples(&w[0], &w[1], step_deg)
            .iter()
            .enumerate()
        {
            let arm = joints(base, scene.robot().links(), q);
            for link in arm.windows(2).map(|p| Segment::new(p[0], p[1])) {
                assert!(
                    scene.workspace().contains_segment_strictly(&link)
                        && scene
                            .obstacles()
                            .polygons()
                            .iter()
                            .all(|o| !o.intersects_segment(&link)),
                    "motion {i} collides at sample {k}"
                );
            }
        }
    }
}

fn point(v: &Value) -> Point {
    pt(v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

/// Checks a solved plan: every configuration free of obstacles (closed) and
/// walls, the ends within 0.1; for the paper's planner no obstacle vertex
/// swept between consecutive configurations (its criterion), for the
/// certified planners every motion free at 0.05° steps (the joint-space
/// interpolation, each joint the shorter way round) and `certified` true.
fn verify(scene: &Scene, plan: &Value) {
    assert_eq!(plan["solved"], true, "{plan}");
    let base = point(&plan["base"]);
    let start = point(&plan["start"]);
    let goal = point(&plan["goal"]);
    let configs = configurations(plan);
    assert!(configs.len() >= 2);
    let obstacles: &[Polygon] = scene.obstacles().polygons();
    let ws: Workspace = scene.workspace();
    let arms: Vec<Vec<Point>> = configs
        .iter()
        .map(|c| joints(base, scene.robot().links(), c))
        .collect();
    for (i, arm) in arms.iter().enumerate() {
        for w in arm.windows(2) {
            let link = Segment::new(w[0], w[1]);
            assert!(
                ws.contains_segment_strictly(&link),
                "configuration {i}: a link touches a wall"
            );
            for (k, o) in obstacles.iter().enumerate() {
                assert!(
                    !o.intersects_segment(&link),
                    "configuration {i}: a link touches obstacle {k}"
                );
            }
        }
    }
    let first = *arms[0].last().unwrap();
    let last = *arms.last().unwrap().last().unwrap();
    assert!(
        (first - start).norm() < 0.1,
        "start missed by {}",
        (first - start).norm()
    );
    assert!(
        (last - goal).norm() < 0.1,
        "goal missed by {}",
        (last - goal).norm()
    );
    if plan["planner"] == "paper" {
        for (i, w) in arms.windows(2).enumerate() {
            let region = SweptRegion::new(&w[0], &w[1]);
            for o in obstacles {
                for v in o.vertices() {
                    assert!(!region.contains(*v), "motion {i} sweeps over vertex {v:?}");
                }
            }
        }
    } else {
        assert_eq!(plan["certified"], true);
        assert_interpolation_free(scene, base, &configs, 0.05);
    }
    // The reported end-effector trace matches the configurations.
    let trace = plan["end_effector"].as_array().unwrap();
    assert_eq!(trace.len(), arms.len());
    for (t, arm) in trace.iter().zip(&arms) {
        assert!((point(t) - *arm.last().unwrap()).norm() < 1e-9);
    }
}

fn plan_json(args: &[&str]) -> (u8, Value) {
    let out = hgpp(args);
    assert!(out.stderr.is_empty() || out.status != 0, "{}", out.stderr);
    let v: Value = serde_json::from_str(out.stdout.trim())
        .unwrap_or_else(|e| panic!("not one JSON object ({e}): {}", out.stdout));
    (out.status, v)
}

#[test]
fn narrow_passage_default_query_is_solved_and_verified() {
    let path = scene("narrow-passage");
    let s = Scene::load(&path).unwrap();
    let (status, plan) = plan_json(&["plan", path.to_str().unwrap(), "--json", "--seed", "1"]);
    assert_eq!(status, 0);
    verify(&s, &plan);
}

#[test]
fn large_obstacle_default_query_is_solved_and_verified() {
    let path = scene("large-obstacle");
    let s = Scene::load(&path).unwrap();
    let (status, plan) = plan_json(&["plan", path.to_str().unwrap(), "--json", "--seed", "1"]);
    assert_eq!(status, 0);
    verify(&s, &plan);
}

#[test]
fn json_has_every_documented_field() {
    let path = scene("large-obstacle");
    let (_, plan) = plan_json(&["plan", path.to_str().unwrap(), "--json"]);
    for field in [
        "solved",
        "base",
        "start",
        "goal",
        "configurations",
        "end_effector",
        "class_index",
        "classes_tried",
        "failure",
        "time_ms",
        "generations",
        "evaluations",
        "continuous_valid",
        "path",
        "classes_found",
        "attempts",
        "failure_kind",
        "generations_per_goal",
        "joint_variation",
        "seed",
        "policy",
        "scene",
    ] {
        assert!(plan.get(field).is_some(), "missing {field}");
    }
}

/// On the large-obstacle query the shortest class runs above the big
/// obstacle, which the arm cannot reach over (the paper's Fig. 3); the class
/// below is feasible.
#[test]
fn all_classes_solves_what_shortest_only_cannot() {
    let path = scene("large-obstacle");
    let s = Scene::load(&path).unwrap();
    for seed in ["1", "2", "3"] {
        let (status, shortest) = plan_json(&[
            "plan",
            path.to_str().unwrap(),
            "--json",
            "--seed",
            seed,
            "--planner",
            "paper",
            "--policy",
            "shortest",
        ]);
        assert_eq!(status, 3, "seed {seed}: {shortest}");
        assert_eq!(shortest["solved"], false);
        assert_eq!(shortest["classes_tried"], 1);
        let (status, all) = plan_json(&[
            "plan",
            path.to_str().unwrap(),
            "--json",
            "--seed",
            seed,
            "--planner",
            "paper",
        ]);
        assert_eq!(status, 0, "seed {seed}");
        verify(&s, &all);
        assert!(all["class_index"].as_u64().unwrap() >= 1);
        // The class that worked passes below the obstacle (20,12)–(40,36):
        // its end-effector trace crosses x = 30 under y = 12.
        let trace: Vec<Point> = all["end_effector"]
            .as_array()
            .unwrap()
            .iter()
            .map(point)
            .collect();
        let crossing = trace
            .windows(2)
            .find(|w| (w[0].x - 30.0) * (w[1].x - 30.0) <= 0.0)
            .expect("the trace crosses x = 30");
        assert!(crossing[0].y < 12.0 && crossing[1].y < 12.0);
    }
}

#[test]
fn the_same_seed_gives_the_same_plan() {
    let path = scene("large-obstacle");
    let (_, a) = plan_json(&["plan", path.to_str().unwrap(), "--json", "--seed", "7"]);
    let (_, b) = plan_json(&["plan", path.to_str().unwrap(), "--json", "--seed", "7"]);
    assert_eq!(a["configurations"], b["configurations"]);
    assert_eq!(a["evaluations"], b["evaluations"]);
}

/// Runs `hgpp plan` on a bundled scene with `extra` arguments and asserts
/// the exit status and that standard error contains each of `needles`.
fn assert_plan_refused(scene_name: &str, extra: &[&str], status: u8, needles: &[&str]) {
    let path = scene(scene_name);
    let mut args = vec!["plan", path.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = hgpp(&args);
    assert_eq!(out.status, status, "{}", out.stderr);
    for n in needles {
        assert!(out.stderr.contains(n), "expected {n:?} in {}", out.stderr);
    }
}

#[test]
fn a_start_out_of_reach_is_a_clear_error() {
    assert_plan_refused(
        "large-obstacle",
        &["--start", "59,39"],
        1,
        &["start is out of reach", "large-obstacle.ron"],
    );
}

#[test]
fn a_goal_inside_an_obstacle_is_a_clear_error() {
    assert_plan_refused(
        "large-obstacle",
        &["--goal", "30,30"],
        1,
        &["goal (30, 30) is inside obstacle 0"],
    );
}

#[test]
fn a_base_inside_an_obstacle_is_a_clear_error() {
    assert_plan_refused(
        "narrow-passage",
        &["--base", "16,20"],
        1,
        &["base (16, 20) is inside obstacle 0"],
    );
}

#[test]
fn a_malformed_point_is_a_usage_error() {
    assert_plan_refused(
        "narrow-passage",
        &["--start", "3;4"],
        2,
        &["expected `x,y`"],
    );
}

#[test]
fn svg_and_html_outputs_are_written() {
    let dir = hgpp_tests::temp_dir("plan_outputs");
    let path = scene("large-obstacle");
    let svg = dir.join("p.svg");
    let html = dir.join("p.html");
    let out = hgpp(&[
        "plan",
        path.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("<input id=\"slider\"") && page.contains("const configurations"));
}

#[test]
fn max_classes_limits_the_classes_tried() {
    let path = scene("large-obstacle");
    let (status, plan) = plan_json(&[
        "plan",
        path.to_str().unwrap(),
        "--json",
        "--max-classes",
        "1",
        "--planner",
        "paper",
    ]);
    // The only class tried is the one above the obstacle, which fails.
    assert_eq!(status, 3);
    assert_eq!(plan["classes_tried"], 1);
}

#[test]
fn a_tiny_time_limit_stops_before_the_classes() {
    let path = scene("large-obstacle");
    let (status, plan) = plan_json(&[
        "plan",
        path.to_str().unwrap(),
        "--json",
        "--time-limit",
        "0.000001",
    ]);
    assert_eq!(status, 3);
    assert_eq!(plan["failure_kind"], "time-limit");
    assert_eq!(plan["classes_tried"], 0);
}

/// With `--continuous` the straight joint-space motion between consecutive
/// configurations must be collision-free; re-checked here every 0.25°.
#[test]
fn continuous_plans_interpolate_without_collision() {
    let path = scene("large-obstacle");
    let s = Scene::load(&path).unwrap();
    let (status, plan) = plan_json(&[
        "plan",
        path.to_str().unwrap(),
        "--json",
        "--seed",
        "1",
        "--continuous",
    ]);
    assert_eq!(status, 0, "{plan}");
    verify(&s, &plan);
    assert_eq!(plan["continuous_valid"], true);
    let base = point(&plan["base"]);
    let configs = configurations(&plan);
    assert_interpolation_free(&s, base, &configs, 0.25);
}

#[test]
fn mutation_rates_are_given_as_base_comma_distal() {
    let path = scene("large-obstacle");
    let s = Scene::load(&path).unwrap();
    let (status, plan) = plan_json(&[
        "plan",
        path.to_str().unwrap(),
        "--json",
        "--rates",
        "0.4,0.9",
    ]);
    assert_eq!(status, 0, "{plan}");
    verify(&s, &plan);
    let out = hgpp(&["plan", path.to_str().unwrap(), "--rates", "0.4,1.5"]);
    assert_eq!(out.status, 2);
    assert!(out.stderr.contains("[0, 1]"), "{}", out.stderr);
}

#[test]
fn an_enormous_time_limit_is_refused_not_a_panic() {
    assert_plan_refused(
        "large-obstacle",
        &["--time-limit", "1e20"],
        2,
        &["--time-limit"],
    );
}

#[test]
fn a_zero_negative_or_nan_time_limit_is_a_usage_error() {
    for t in ["0", "-1", "nan", "inf", "soon"] {
        assert_plan_refused("large-obstacle", &["--time-limit", t], 2, &["--time-limit"]);
    }
}

#[test]
fn an_unknown_planner_is_a_usage_error() {
    assert_plan_refused("large-obstacle", &["--planner", "prm"], 2, &["--planner"]);
}

#[test]
fn every_planner_solves_the_default_queries_and_the_plans_verify() {
    for name in ["narrow-passage", "large-obstacle"] {
        let path = scene(name);
        let s = Scene::load(&path).unwrap();
        for planner in ["hgpp", "rrt-connect", "paper"] {
            let (status, plan) = plan_json(&[
                "plan",
                path.to_str().unwrap(),
                "--json",
                "--planner",
                planner,
            ]);
            assert_eq!(status, 0, "{name} {planner}: {plan}");
            assert_eq!(plan["planner"], planner);
            verify(&s, &plan);
            let motions = plan["motions"].as_array().unwrap();
            assert_eq!(
                motions.len() + 1,
                plan["configurations"].as_array().unwrap().len()
            );
        }
    }
}

/// A start given as joint angles: the plan begins exactly there.
#[test]
fn a_plan_from_a_start_configuration_begins_there() {
    let path = scene("large-obstacle");
    let s = Scene::load(&path).unwrap();
    let (_, first) = plan_json(&["plan", path.to_str().unwrap(), "--json"]);
    let q0 = configurations(&first).swap_remove(0);
    let angles = q0
        .iter()
        .map(|a| a.to_string())
        .collect::<Vec<_>>()
        .join(",");
    for planner in ["hgpp", "rrt-connect"] {
        let (status, plan) = plan_json(&[
            "plan",
            path.to_str().unwrap(),
            "--json",
            "--planner",
            planner,
            "--start-config",
            &angles,
        ]);
        assert_eq!(status, 0, "{planner}: {plan}");
        verify(&s, &plan);
        assert_eq!(plan["configurations"][0], first["configurations"][0]);
    }
    // A configuration of the wrong length is refused clearly.
    let out = hgpp(&["plan", path.to_str().unwrap(), "--start-config", "0.1,0.2"]);
    assert_eq!(out.status, 1, "{}", out.stderr);
    assert!(
        out.stderr.contains("2 angles but the robot has 6 joints"),
        "{}",
        out.stderr
    );
}

/// The large-obstacle query's shortest class runs above the big obstacle,
/// out of the arm's reach: hgpp's tracking of it is blocked, and a bridge
/// (a short c-space search to another posture at the blocked goal, then
/// tracking on) solves the query along the second class, certified. Before
/// the bridges, the c-space fallback solved it.
#[test]
fn a_bridge_solves_what_tracking_alone_fails() {
    let path = scene("large-obstacle");
    let s = Scene::load(&path).unwrap();
    for seed in ["1", "2"] {
        let (status, plan) = plan_json(&["plan", path.to_str().unwrap(), "--json", "--seed", seed]);
        assert_eq!(status, 0, "seed {seed}: {plan}");
        assert_eq!(plan["stage"], "bridge");
        assert!(plan["attempts"][0]["failure_kind"].is_string(), "{plan}");
        verify(&s, &plan);
        let stages = motion_stages(&plan);
        assert!(stages.contains(&"bridge"), "{stages:?}");
        assert!(!stages.contains(&"fallback"), "{stages:?}");
    }
}

/// Trial 36 of the robustness run (seed 1) on large-obstacle: both classes
/// are blocked where no bridge gets past, and the c-space fallback solves
/// the query, certified.
#[test]
fn the_fallback_solves_what_the_classes_fail() {
    let path = scene("large-obstacle");
    let s = Scene::load(&path).unwrap();
    for seed in ["1", "2"] {
        let (status, plan) = plan_json(&[
            "plan",
            path.to_str().unwrap(),
            "--base",
            "39.28935908830245,4.658703025486366",
            "--start",
            "54.399924474139944,36.52510300146767",
            "--goal",
            "4.593066839866232,10.045569954965677",
            "--json",
            "--seed",
            seed,
        ]);
        assert_eq!(status, 0, "seed {seed}: {plan}");
        assert_eq!(plan["stage"], "fallback");
        let attempts = plan["attempts"].as_array().unwrap();
        assert_eq!(attempts.len(), 2, "{plan}");
        assert!(
            attempts.iter().all(|a| a["failure_kind"].is_string()),
            "{plan}"
        );
        verify(&s, &plan);
        let stages = motion_stages(&plan);
        assert!(stages.contains(&"fallback"), "{stages:?}");
    }
}

/// The stage of each motion of a plan's JSON.
fn motion_stages(plan: &Value) -> Vec<&str> {
    plan["motions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["stage"].as_str().unwrap())
        .collect()
}

/// Trial 2 of the robustness run (seed 1): a motion along the shortest class
/// does not certify, and a repair (subdivision or a short c-space search)
/// replaces it; the plan stays certified.
#[test]
fn a_motion_that_does_not_certify_is_repaired() {
    let path = scene("large-obstacle");
    let s = Scene::load(&path).unwrap();
    let (status, plan) = plan_json(&[
        "plan",
        path.to_str().unwrap(),
        "--json",
        "--base",
        "52.58364735032212,27.30963446125103",
        "--start",
        "46.927357409588225,21.875280039355694",
        "--goal",
        "44.6419359847174,5.8149988427192625",
        "--seed",
        "9416239355138253506",
    ]);
    assert_eq!(status, 0, "{plan}");
    assert_eq!(plan["stage"], "repair");
    verify(&s, &plan);
    let repaired = plan["motions"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["stage"] == "repair")
        .count();
    assert!(repaired > 0);
}

/// A scene's query may start from a joint configuration (`start_config`):
/// the plan begins exactly there, and a configuration of the wrong length is
/// a scene error with its position.
#[test]
fn a_scene_query_may_give_a_start_configuration() {
    let dir = hgpp_tests::temp_dir("scene-start-config");
    let text = std::fs::read_to_string(scene("narrow-passage")).unwrap();
    let q = "2.0631791040344853, 2.239362482528437, -2.5609358072084336, 0.6979662288309757, -0.4735692155775801, -0.5860818346401956";
    let with = |config: &str| {
        text.replace(
            "query: Some((start: (8.0, 30.0), goal: (46.0, 26.5))),",
            &format!("query: Some((start_config: Some([{config}]), goal: (46.0, 26.5))),"),
        )
    };
    let good = dir.join("good.ron");
    std::fs::write(&good, with(q)).unwrap();
    let s = Scene::load(&good).unwrap();
    assert_eq!(s.start_config().unwrap().len(), 6);
    let (status, plan) = plan_json(&["plan", good.to_str().unwrap(), "--json"]);
    assert_eq!(status, 0, "{plan}");
    verify(&s, &plan);
    let first = configurations(&plan).swap_remove(0);
    assert_eq!(first.as_slice(), s.start_config().unwrap());
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, with("0.1, 0.2")).unwrap();
    let out = hgpp(&["check", bad.to_str().unwrap()]);
    assert_eq!(out.status, 1);
    assert!(
        out.stderr.contains("bad.ron:14:") && out.stderr.contains("needs 6 angles"),
        "{}",
        out.stderr
    );
}

/// A scene file of a `k × k` grid of small squares (many homotopy classes:
/// at k = 4 the full search stops at the memory cap after 27,000).
fn grid_scene(test: &str, k: usize) -> std::path::PathBuf {
    let cell = 10.0;
    let size = k as f64 * cell + 10.0;
    let mut obstacles = Vec::new();
    for i in 0..k {
        for j in 0..k {
            let (x, y) = (10.0 + i as f64 * cell, 10.0 + j as f64 * cell);
            obstacles.push(fixtures::rect(x, y, x + 2.0, y + 2.0));
        }
    }
    let robot = "(base: (5.0, 5.0), links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0])";
    let query = "Some((start: (6.0, 30.0), goal: (35.0, 35.0)))";
    write_scene(test, &Workspace::new(size, size), &obstacles, robot, query)
}

#[test]
fn regression_max_classes_limits_the_class_search_itself() {
    // The class search used to run to completion (gigabytes on a grid)
    // before --max-classes or --time-limit was looked at.
    let file = grid_scene("max_classes", 4);
    let f = file.to_str().unwrap();
    for planner in ["paper", "hgpp"] {
        let (_, plan) = plan_json(&[
            "plan",
            f,
            "--json",
            "--planner",
            planner,
            "--max-classes",
            "1",
            "--time-limit",
            "1",
        ]);
        assert!(
            plan["classes_found"].as_u64().is_some_and(|n| n <= 1),
            "{planner}: {}",
            plan["classes_found"]
        );
    }
    let out = hgpp(&["graph", f, "--json", "--classes", "3"]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let graph: Value = serde_json::from_str(&out.stdout).unwrap();
    let classes = graph["classes"].as_array().unwrap();
    assert_eq!(classes.len(), 3);
    assert_eq!(graph["stopped_by"], "enough");
    let lengths: Vec<f64> = classes
        .iter()
        .map(|c| c["length"].as_f64().unwrap())
        .collect();
    assert!(lengths.windows(2).all(|w| w[0] <= w[1]), "{lengths:?}");
}

#[test]
fn regression_the_time_limit_covers_building_the_global_planner() {
    // A thousand obstacles take far longer than a millisecond to decompose:
    // the plan stops there, not solved, instead of running past its limit.
    let (ws, obstacles) = fixtures::jittered_grid(1000, 1);
    let file = write_scene(
        "build_time_limit",
        &ws,
        &obstacles,
        "(base: (14.5, 14.5), links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0])",
        "Some((start: (14.5, 38.5), goal: (38.5, 14.5)))",
    );
    let (status, plan) = plan_json(&[
        "plan",
        file.to_str().unwrap(),
        "--json",
        "--time-limit",
        "0.001",
    ]);
    assert_eq!(status, 3, "{plan}");
    assert_eq!(plan["solved"], false);
    assert_eq!(plan["failure_kind"], "time-limit");
}

#[test]
fn a_query_with_no_motion_is_reported_infeasible_with_its_proof() {
    // The base in a passage 3 wide and 20 long, links of 5: neither link 1
    // nor link 2 can turn round inside it, so the arm cannot leave it on
    // both sides. The start is out of the left end, the goal out of the
    // right end: each is reachable, the motion between them does not exist.
    let file = write_scene(
        "infeasible_slot",
        &Workspace::new(40.0, 30.0),
        &[
            Polygon::rectangle(10.0, 0.0, 30.0, 13.5).unwrap(),
            Polygon::rectangle(10.0, 16.5, 30.0, 30.0).unwrap(),
        ],
        "(base: (20.0, 15.0), links: [5.0, 5.0, 5.0])",
        "Some((start: (5.873, 17.823), goal: (34.127, 17.823)))",
    );
    let (status, plan) = plan_json(&["plan", file.to_str().unwrap(), "--json"]);
    assert_eq!(status, 3, "{plan}");
    assert_eq!(plan["solved"], false);
    assert_eq!(plan["failure_kind"], "infeasible", "{plan}");
    assert!(
        plan["failure"]
            .as_str()
            .unwrap()
            .contains("no collision-free motion exists")
    );
    // The baseline does not look for proofs: its search, bounded by the
    // time limit, runs out of time (or, capped, fails).
    for (args, kind) in [
        (["--time-limit", "0.3"], "time-limit"),
        (["--iterations", "2000"], "search-failed"),
    ] {
        let mut argv = vec!["plan", file.to_str().unwrap(), "--json"];
        argv.extend(["--planner", "rrt-connect"]);
        argv.extend(args);
        let (status, plan) = plan_json(&argv);
        assert_eq!(status, 3, "{plan}");
        assert_eq!(plan["failure_kind"], kind, "{plan}");
    }
}
