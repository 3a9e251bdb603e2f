//! Arms made of modules: per-link widths, joint limits and self-collision,
//! end to end through `hgpp plan`. Every plan is re-verified here with the
//! geometry crate and this file's own kinematics: each configuration within
//! the limits, and each motion (limited joints interpolated the direct way,
//! free ones the shorter way round), sampled every 0.05°, keeping each
//! capsule clear of walls, obstacles and the arm's other links.

use fixtures::joint_motion_samples_within as samples;
use geometry::{Point, Polygon, Segment, pt, segment_distance};
use hgpp_tests::{hgpp, plan_configurations as configurations, root, temp_dir};
use planner::Scene;
use serde_json::Value;
use std::f64::consts::PI;

/// The bundled modular arm: widths 0.8 to 0.4, limits ±2.6 but the first
/// joint, self-collision on.
fn modular_scene() -> Scene {
    Scene::load(root().join("examples/modular-arm.ron")).unwrap()
}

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

/// The distance from a segment to a polygon (0 if they meet or it is inside).
fn polygon_distance(s: &Segment, o: &Polygon) -> f64 {
    if o.intersects_segment(s) || o.contains(s.a) {
        return 0.0;
    }
    o.edges()
        .map(|e| segment_distance(s, &e))
        .fold(f64::INFINITY, f64::min)
}

/// Whether the arm through `arm` is free, each link `k` a capsule of radius
/// `radii[k]`.
fn arm_is_free(scene: &Scene, arm: &[Point], radii: &[f64]) -> Result<(), String> {
    let ws = scene.workspace();
    let links: Vec<Segment> = arm.windows(2).map(|w| Segment::new(w[0], w[1])).collect();
    for (k, link) in links.iter().enumerate() {
        let r = radii[k];
        for p in [link.a, link.b] {
            let wall = p.x.min(p.y).min(ws.width - p.x).min(ws.height - p.y);
            if wall <= r {
                return Err(format!("link {k} within {wall} of a wall (radius {r})"));
            }
        }
        for (i, o) in scene.obstacles().polygons().iter().enumerate() {
            let d = polygon_distance(link, o);
            if d <= r {
                return Err(format!("link {k} within {d} of obstacle {i} (radius {r})"));
            }
        }
        for (j, other) in links.iter().enumerate().skip(k + 2) {
            let d = segment_distance(link, other);
            if d <= r + radii[j] {
                return Err(format!("links {k} and {j} {d} apart"));
            }
        }
    }
    Ok(())
}

/// The scene's widths and limits as this file reads them from the RON text,
/// not through the planner's accessors.
fn radii_and_limits() -> (Vec<f64>, Vec<f64>) {
    let text = std::fs::read_to_string(root().join("examples/modular-arm.ron")).unwrap();
    let list = |field: &str| -> Vec<f64> {
        let at = text.find(field).unwrap();
        let open = at + text[at..].find('[').unwrap();
        let close = open + text[open..].find(']').unwrap();
        text[open + 1..close]
            .split(',')
            .map(|x| x.trim().parse().unwrap())
            .collect()
    };
    let radii = list("thickness").iter().map(|w| w / 2.0).collect();
    (radii, list("joint_limits"))
}

fn plan(args: &[&str]) -> Value {
    let out = hgpp(args);
    assert!(out.stderr.is_empty(), "{}", out.stderr);
    serde_json::from_str(out.stdout.trim()).unwrap()
}

fn verify_limits(configs: &[Vec<f64>], limits: &[f64]) {
    for (i, q) in configs.iter().enumerate() {
        for (k, (&x, &l)) in q.iter().zip(limits).enumerate() {
            if l < PI {
                assert!(
                    x.abs() <= l + 1e-12,
                    "configuration {i}: joint {k} at {x}, limit {l}"
                );
            }
        }
    }
}

#[test]
fn certified_planners_keep_every_capsule_clear_and_every_joint_within_its_limits() {
    let scene = modular_scene();
    let (radii, limits) = radii_and_limits();
    let file = root().join("examples/modular-arm.ron");
    let file = file.to_str().unwrap();
    for planner in ["hgpp", "rrt-connect"] {
        for seed in ["1", "2"] {
            let p = plan(&["plan", file, "--planner", planner, "--seed", seed, "--json"]);
            assert_eq!(p["solved"], true, "{planner} seed {seed}");
            assert_eq!(p["certified"], true, "{planner} seed {seed}");
            let configs = configurations(&p);
            verify_limits(&configs, &limits);
            let base = scene.robot().base();
            for (i, w) in configs.windows(2).enumerate() {
                for q in samples(&w[0], &w[1], &limits, 0.05) {
                    verify_limits(std::slice::from_ref(&q), &limits);
                    let arm = joints(base, scene.robot().links(), &q);
                    if let Err(e) = arm_is_free(&scene, &arm, &radii) {
                        panic!("{planner} seed {seed}, motion {i}: {e}");
                    }
                }
            }
        }
    }
}

#[test]
fn the_paper_planner_keeps_its_genes_within_the_joint_limits() {
    let (radii, limits) = radii_and_limits();
    let scene = modular_scene();
    let file = root().join("examples/modular-arm.ron");
    let p = plan(&[
        "plan",
        file.to_str().unwrap(),
        "--planner",
        "paper",
        "--seed",
        "2",
        "--json",
    ]);
    assert_eq!(p["solved"], true);
    let configs = configurations(&p);
    verify_limits(&configs, &limits);
    for (i, q) in configs.iter().enumerate() {
        let arm = joints(scene.robot().base(), scene.robot().links(), q);
        if let Err(e) = arm_is_free(&scene, &arm, &radii) {
            panic!("configuration {i}: {e}");
        }
    }
}

#[test]
fn a_start_configuration_beyond_a_limit_is_refused_with_the_joint_named() {
    let file = root().join("examples/modular-arm.ron");
    let out = hgpp(&[
        "plan",
        file.to_str().unwrap(),
        "--start-config",
        "1.0,2.9,0,0,0,0",
    ]);
    assert_eq!(out.status, 1, "{}", out.stderr);
    assert!(
        out.stderr.contains("joint 1") && out.stderr.contains("limit"),
        "{}",
        out.stderr
    );
}

#[test]
fn widths_and_limits_in_a_scene_file_are_validated_with_their_positions() {
    let dir = temp_dir("modular_scene_errors");
    let text = std::fs::read_to_string(root().join("examples/modular-arm.ron"))
        .unwrap()
        .replace(
            "[0.8, 0.8, 0.6, 0.6, 0.4, 0.4]",
            "[0.8, 0.8, 0.6, -0.6, 0.4, 0.4]",
        )
        .replace("[3.2, 2.6, 2.6, 2.6, 2.6, 2.6]", "[3.2, 2.6, 2.6]");
    let path = dir.join("bad.ron");
    std::fs::write(&path, &text).unwrap();
    let out = hgpp(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status, 1);
    // The negative width, at its own line and column.
    let line = text.lines().position(|l| l.contains("-0.6")).unwrap() + 1;
    assert!(
        out.stderr.contains(&format!("bad.ron:{line}:"))
            && out
                .stderr
                .contains("link 3: the width must be finite and not negative"),
        "{}",
        out.stderr
    );
    // Three limits for six links.
    assert!(
        out.stderr.contains("6 links but 3 values in joint_limits"),
        "{}",
        out.stderr
    );
}
