//! `hgpp plan`'s outputs for other tools, end to end: the trajectory (CSV
//! and ROS JSON) re-checked from its samples with our own forward
//! kinematics and the geometry crate, the HTML animation's motion, and the
//! option combinations that are usage errors.

use geometry::{Point, Segment, pt};
use hgpp_tests::{hgpp, plan_configurations, scene, temp_dir};
use planner::Scene;
use serde_json::Value;
use std::f64::consts::{PI, TAU};

/// Forward kinematics written independently of the planner.
fn joints(base: Point, links: &[f64], angles: &[f64]) -> Vec<Point> {
    let mut pts = vec![base];
    let (mut heading, mut p) = (0.0, base);
    for (l, a) in links.iter().zip(angles) {
        heading += a;
        p = pt(p.x + l * heading.cos(), p.y + l * heading.sin());
        pts.push(p);
    }
    pts
}

/// Whether the arm at `q` is inside the workspace and off every obstacle.
fn arm_free(scene: &Scene, q: &[f64]) -> bool {
    let arm = joints(scene.robot().base(), scene.robot().links(), q);
    arm.windows(2)
        .map(|p| Segment::new(p[0], p[1]))
        .all(|link| {
            scene.workspace().contains_segment_strictly(&link)
                && scene
                    .obstacles()
                    .polygons()
                    .iter()
                    .all(|o| !o.intersects_segment(&link))
        })
}

/// The same angle up to whole turns.
fn same_angle(a: f64, b: f64) -> bool {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d) < 1e-9
}

const SPEED: [f64; 6] = [0.5, 0.4, 0.6, 0.8, 1.0, 1.2];
const ACCEL: [f64; 6] = [1.0, 0.5, 2.0, 2.0, 3.0, 3.0];

/// large-obstacle with per-joint speed and acceleration limits.
fn limited_scene(test: &str) -> std::path::PathBuf {
    let list = |xs: &[f64]| {
        let items: Vec<String> = xs.iter().map(|x| format!("{x:?}")).collect();
        format!("[{}]", items.join(", "))
    };
    let text = std::fs::read_to_string(scene("large-obstacle"))
        .unwrap()
        .replace(
            "links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0])",
            &format!(
                "links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0], max_joint_velocity: {}, max_joint_acceleration: {})",
                list(&SPEED),
                list(&ACCEL)
            ),
        );
    let path = temp_dir(test).join("limited.ron");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_csv_trajectory_keeps_the_scene_limits_and_collides_nowhere() {
    let path = limited_scene("trajectory_csv");
    let csv_path = path.with_file_name("t.csv");
    let out = hgpp(&[
        "plan",
        path.to_str().unwrap(),
        "--json",
        "--trajectory",
        "0.02",
        "--trajectory-out",
        csv_path.to_str().unwrap(),
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let plan: Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(plan["certified"], true);
    let configs = plan_configurations(&plan);
    let scene = Scene::load(&path).unwrap();
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,q1,q2,q3,q4,q5,q6,v1,v2,v3,v4,v5,v6,a1,a2,a3,a4,a5,a6"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > configs.len());
    let tol = |limit: f64| limit * (1.0 + 1e-9) + 1e-12;
    for (k, row) in rows.iter().enumerate() {
        let (q, v, a) = (&row[1..7], &row[7..13], &row[13..19]);
        for j in 0..6 {
            assert!(
                v[j].abs() <= tol(SPEED[j]),
                "row {k}: joint {j} at {}",
                v[j]
            );
            assert!(
                a[j].abs() <= tol(ACCEL[j]),
                "row {k}: joint {j} at {}",
                a[j]
            );
        }
        assert!(arm_free(&scene, q), "row {k}: the arm collides");
        if k > 0 {
            let prev = &rows[k - 1];
            let dt = row[0] - prev[0];
            assert!(dt > 0.0 && dt <= 0.02 + 1e-12, "row {k}: a step of {dt} s");
            for j in 0..6 {
                let mean = (q[j] - prev[1 + j]) / dt;
                assert!(
                    mean.abs() <= tol(SPEED[j]),
                    "row {k}: joint {j} moved at {mean}"
                );
            }
        }
    }
    // It starts at the plan's start and ends at its goal, at rest.
    let (first, last) = (&rows[0], rows.last().unwrap());
    assert_eq!(first[1..7], configs[0][..]);
    for j in 0..6 {
        assert!(same_angle(last[1 + j], configs.last().unwrap()[j]));
        assert_eq!([first[7 + j], last[7 + j]], [0.0, 0.0]);
    }
}

#[test]
fn a_ros_json_trajectory_goes_to_stdout() {
    let out = hgpp(&[
        "plan",
        scene("large-obstacle").to_str().unwrap(),
        "--trajectory",
        "0.1",
        "--trajectory-format",
        "ros-json",
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    // Nothing but the message on stdout.
    let msg: Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(msg["joint_names"].as_array().unwrap().len(), 6);
    let points = msg["points"].as_array().unwrap();
    let time = |p: &Value| {
        let t = &p["time_from_start"];
        t["sec"].as_u64().unwrap() as f64 + t["nanosec"].as_u64().unwrap() as f64 * 1e-9
    };
    assert_eq!(time(&points[0]), 0.0);
    for w in points.windows(2) {
        assert!(time(&w[1]) > time(&w[0]));
        // The default limits: 1 rad/s and 2 rad/s².
        for (field, limit) in [("velocities", 1.0), ("accelerations", 2.0)] {
            for x in w[1][field].as_array().unwrap() {
                assert!(x.as_f64().unwrap().abs() <= limit + 1e-9, "{field}: {x}");
            }
        }
    }
}

#[test]
fn a_bad_trajectory_period_or_output_combination_is_a_usage_error() {
    let s = scene("large-obstacle");
    let s = s.to_str().unwrap();
    for dt in ["0", "-1", "nan", "inf", "1e-9", "fast"] {
        let out = hgpp(&["plan", s, "--trajectory", dt]);
        assert_eq!(out.status, 2, "--trajectory {dt}: {}", out.stderr);
        assert!(out.stderr.contains("--trajectory"), "{}", out.stderr);
    }
    let out = hgpp(&["plan", s, "--trajectory", "0.1", "--json"]);
    assert_eq!(out.status, 2);
    assert!(
        out.stderr.contains("both print to stdout"),
        "{}",
        out.stderr
    );
    let out = hgpp(&["plan", s, "--trajectory-out", "x.csv"]);
    assert_eq!(out.status, 2, "{}", out.stderr);
    let out = hgpp(&["plan", s, "--trajectory", "0.1", "--trajectory-out", s]);
    assert_eq!(out.status, 2);
    assert!(
        out.stderr.contains("is the scene file itself"),
        "{}",
        out.stderr
    );
}

#[test]
fn regression_policy_shortest_was_silently_ignored_by_planners_that_do_not_read_it() {
    let s = scene("large-obstacle");
    for planner in ["hgpp", "rrt-connect"] {
        let out = hgpp(&[
            "plan",
            s.to_str().unwrap(),
            "--planner",
            planner,
            "--policy",
            "shortest",
        ]);
        assert_eq!(out.status, 2, "{planner}: {}", out.stderr);
        assert!(
            out.stderr
                .contains("--policy applies only to --planner paper")
                && out.stderr.contains(planner),
            "{}",
            out.stderr
        );
    }
}

/// The array after `const NAME = ` in the page's script.
fn script_array(page: &str, name: &str) -> Value {
    let start = page.find(&format!("const {name} = ")).unwrap() + name.len() + 9;
    let end = start + page[start..].find(";\n").unwrap();
    serde_json::from_str(&page[start..end]).unwrap()
}

#[test]
fn regression_the_html_animation_jumped_between_raw_configurations() {
    let dir = temp_dir("plan_html_motion");
    let html = dir.join("p.html");
    let path = scene("narrow-passage");
    let out = hgpp(&[
        "plan",
        path.to_str().unwrap(),
        "--json",
        "--html",
        html.to_str().unwrap(),
        "--speed",
        "2",
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let plan: Value = serde_json::from_str(&out.stdout).unwrap();
    let configs = plan_configurations(&plan);
    let page = std::fs::read_to_string(&html).unwrap();
    // 1-based: the first of n.
    assert!(
        page.contains(&format!("configuration 1 / {}<", configs.len())),
        "{page}"
    );
    let shown: Vec<Vec<f64>> =
        serde_json::from_value(script_array(&page, "configurations")).unwrap();
    let times: Vec<f64> = serde_json::from_value(script_array(&page, "times")).unwrap();
    assert_eq!((shown.len(), times.len()), (configs.len(), configs.len()));
    let scene = Scene::load(&path).unwrap();
    for k in 0..configs.len() {
        assert!(
            configs[k]
                .iter()
                .zip(&shown[k])
                .all(|(a, b)| same_angle(*a, *b))
        );
        if k == 0 {
            continue;
        }
        // Each joint the shorter way round, the fastest at 2 rad/s.
        let step: Vec<f64> = (0..6).map(|j| shown[k][j] - shown[k - 1][j]).collect();
        assert!(
            step.iter().all(|d| d.abs() <= PI + 1e-9),
            "motion {k}: {step:?}"
        );
        let largest = step.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
        assert!((times[k] - times[k - 1] - largest / 2.0).abs() < 1e-9);
        // What the page draws between them, linearly, is free (0.5° steps).
        let samples = (largest / 0.5f64.to_radians()).ceil().max(1.0) as usize;
        for i in 0..=samples {
            let u = i as f64 / samples as f64;
            let q: Vec<f64> = (0..6).map(|j| shown[k - 1][j] + u * step[j]).collect();
            assert!(arm_free(&scene, &q), "motion {k} collides at {u}");
        }
    }
}

#[test]
fn an_unsolved_plan_has_no_trajectory() {
    // The paper's planner given only the class above the obstacle fails.
    let out = hgpp(&[
        "plan",
        scene("large-obstacle").to_str().unwrap(),
        "--planner",
        "paper",
        "--max-classes",
        "1",
        "--trajectory",
        "0.1",
    ]);
    assert_eq!(out.status, 3, "{}", out.stderr);
    assert_eq!(out.stdout, "");
    assert!(
        out.stderr.contains("no trajectory: the plan is not solved"),
        "{}",
        out.stderr
    );
}
