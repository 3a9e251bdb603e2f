//! `hgpp verify` and `hgpp render --config`: plans and paths re-checked,
//! hgpp's own and OMPL's accepted, crafted bad ones rejected with the
//! motion and the obstacle named. Collisions the command reports are
//! confirmed here with the geometry crate's predicates alone.

use geometry::{Point, Polygon, Segment};
use hgpp_tests::{hgpp, plan_configurations, root, scene, temp_dir};
use serde_json::Value;

/// The joint points of relative angles `q` from `base` (forward kinematics
/// written out here, independently of the scene crate's).
fn joint_points(base: Point, links: &[f64], q: &[f64]) -> Vec<Point> {
    let (mut p, mut heading) = (base, 0.0f64);
    let mut out = vec![p];
    for (l, a) in links.iter().zip(q) {
        heading += a;
        p = Point::new(p.x + l * heading.cos(), p.y + l * heading.sin());
        out.push(p);
    }
    out
}

/// Whether `segment` touches the closed polygon `o`.
fn touches(segment: &Segment, o: &Polygon) -> bool {
    let v = o.vertices();
    (0..v.len()).any(|k| segment.intersects(&Segment::new(v[k], v[(k + 1) % v.len()])))
        || o.contains(segment.a)
}

fn plan_json(scene_file: &str, planner: &str, seed: u64) -> Value {
    let path = scene(scene_file);
    let seed = seed.to_string();
    let out = hgpp(&[
        "plan",
        path.to_str().unwrap(),
        "--json",
        "--planner",
        planner,
        "--seed",
        &seed,
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    serde_json::from_str(&out.stdout).unwrap()
}

fn verify(scene_file: &str, plan: &std::path::Path, extra: &[&str]) -> hgpp_tests::Outcome {
    let s = scene(scene_file);
    let mut args = vec!["verify", s.to_str().unwrap(), plan.to_str().unwrap()];
    args.extend_from_slice(extra);
    hgpp(&args)
}

#[test]
fn verify_accepts_hgpps_own_plans() {
    let dir = temp_dir("verify_own");
    for scene_file in ["large-obstacle", "narrow-passage"] {
        for planner in ["hgpp", "rrt-connect"] {
            for seed in 1..=3 {
                let plan = plan_json(scene_file, planner, seed);
                let file = dir.join(format!("{scene_file}-{planner}-{seed}.json"));
                std::fs::write(&file, plan.to_string()).unwrap();
                let out = verify(scene_file, &file, &[]);
                assert_eq!(
                    out.status, 0,
                    "{scene_file} {planner} {seed}: {}",
                    out.stdout
                );
                assert!(out.stdout.ends_with("verified\n"), "{}", out.stdout);
                let n = plan["configurations"].as_array().unwrap().len();
                assert!(
                    out.stdout.contains(&format!("{} certified", n - 1)),
                    "{}",
                    out.stdout
                );
            }
        }
    }
}

/// The joint points of `scene`'s arm at `t` along the straight motion
/// between the two configurations of `crafted`.
fn joints_at(scene: &planner::Scene, crafted: &[Vec<f64>], t: f64) -> Vec<Point> {
    let at: Vec<f64> = crafted[0]
        .iter()
        .zip(&crafted[1])
        .map(|(a, b)| a + t * (b - a))
        .collect();
    joint_points(scene.robot().base(), scene.robot().links(), &at)
}

/// The first and last configurations of hgpp's large-obstacle plan of
/// `seed`, joined directly (a swing through whatever lies between), written
/// into a fresh folder `dir`, and `verify --json`'s report of it, which
/// must reject it (exit 1).
fn crafted_swing(seed: u64, dir: &str) -> (Vec<Vec<f64>>, std::path::PathBuf, Value) {
    let plan = plan_json("large-obstacle", "hgpp", seed);
    let q = plan_configurations(&plan);
    let crafted = vec![q[0].clone(), q[q.len() - 1].clone()];
    let file = temp_dir(dir).join("crafted.json");
    std::fs::write(&file, serde_json::to_string(&crafted).unwrap()).unwrap();
    let out = verify("large-obstacle", &file, &["--json"]);
    assert_eq!(out.status, 1, "{}", out.stderr);
    let report = serde_json::from_str(&out.stdout).unwrap();
    (crafted, file, report)
}

#[test]
fn verify_rejects_a_crafted_colliding_plan_naming_the_motion_and_the_obstacle() {
    // The first and last configurations of a good plan, joined directly:
    // the arm swings through the large obstacle. (Seed 1's swing reaches a
    // wall first: `verify_names_the_wall_a_crafted_motion_reaches`.)
    let (crafted, file, report) = crafted_swing(2, "verify_crafted");
    assert_eq!(report["verified"], false);
    let failure = &report["failure"];
    assert_eq!(failure["kind"], "motion-collides", "{failure}");
    assert_eq!(failure["motion"], 0);
    let message = failure["message"].as_str().unwrap();
    assert!(
        message.starts_with("motion 0 (configuration 0 to 1) collides"),
        "{message}"
    );
    let link = failure["collision"]["link"].as_u64().unwrap() as usize;
    let obstacle = failure["collision"]["obstacle"].as_u64().unwrap() as usize;
    assert!(message.contains(&format!("link {link} touches obstacle {obstacle}")));
    // Where it says, the link does touch the obstacle.
    let s = planner::Scene::load(scene("large-obstacle")).unwrap();
    let pts = joints_at(&s, &crafted, failure["t"].as_f64().unwrap());
    let segment = Segment::new(pts[link], pts[link + 1]);
    assert!(touches(&segment, &s.obstacles().polygons()[obstacle]));
    // The text report says the same.
    let out = verify("large-obstacle", &file, &[]);
    assert_eq!(out.status, 1);
    assert!(
        out.stdout.contains(&format!("NOT VERIFIED: {message}")),
        "{}",
        out.stdout
    );
}

/// A crafted motion that leaves the workspace is named with the link and
/// the wall, and the link is indeed outside the workspace where it says.
#[test]
fn verify_names_the_wall_a_crafted_motion_reaches() {
    let (crafted, _, report) = crafted_swing(1, "verify_wall");
    let failure = &report["failure"];
    assert_eq!(failure["kind"], "motion-collides", "{failure}");
    assert_eq!(failure["collision"]["wall"], true, "{failure}");
    let link = failure["collision"]["link"].as_u64().unwrap() as usize;
    let message = failure["message"].as_str().unwrap();
    assert!(
        message.contains(&format!("link {link} reaches a workspace wall")),
        "{message}"
    );
    // Just past where it says, the link leaves the workspace.
    let s = planner::Scene::load(scene("large-obstacle")).unwrap();
    let ws = s.workspace();
    let pts = joints_at(&s, &crafted, failure["t"].as_f64().unwrap() + 1e-3);
    let outside = |p: Point| p.x < 0.0 || p.y < 0.0 || p.x > ws.width || p.y > ws.height;
    assert!(
        outside(pts[link]) || outside(pts[link + 1]),
        "{:?} {:?}",
        pts[link],
        pts[link + 1]
    );
}

#[test]
fn verify_rejects_a_plan_whose_last_configuration_misses_the_goal() {
    let plan = plan_json("large-obstacle", "hgpp", 2);
    let q = plan_configurations(&plan);
    let cut = &q[..q.len() - 1];
    let file = temp_dir("verify_misses_goal").join("cut.json");
    std::fs::write(&file, serde_json::to_string(cut).unwrap()).unwrap();
    let out = verify("large-obstacle", &file, &["--json"]);
    assert_eq!(out.status, 1, "{}", out.stderr);
    let report: Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(report["failure"]["kind"], "misses-goal");
    // Independently: the cut path's last tip is farther than the tolerance.
    let s = planner::Scene::load(scene("large-obstacle")).unwrap();
    let pts = joint_points(s.robot().base(), s.robot().links(), cut.last().unwrap());
    let goal = s.query().unwrap().goal;
    let d = (pts[pts.len() - 1] - goal).norm();
    assert!(d > 0.1);
    assert!((report["failure"]["distance"].as_f64().unwrap() - d).abs() < 1e-6);
    // A looser tolerance that covers the miss accepts it.
    let loose = format!("{}", d + 0.01);
    let out = verify("large-obstacle", &file, &["--tolerance", &loose]);
    assert_eq!(out.status, 0, "{}", out.stdout);
}

#[test]
fn verify_accepts_ompl_paths_interpolated_as_ompl_does() {
    for scene_file in ["large-obstacle", "narrow-passage"] {
        let file = root().join(format!("tests/fixtures/ompl/{scene_file}.path.txt"));
        let out = verify(scene_file, &file, &["--interpolation", "shorter"]);
        assert_eq!(out.status, 0, "{scene_file}: {}{}", out.stdout, out.stderr);
        assert!(out.stdout.contains("OMPL printAsMatrix"), "{}", out.stdout);
    }
    // Read linearly, OMPL's SO2 path is another motion, and it collides.
    let file = root().join("tests/fixtures/ompl/large-obstacle.path.txt");
    let out = verify("large-obstacle", &file, &[]);
    assert_eq!(out.status, 1, "{}", out.stdout);
    assert!(out.stdout.contains("collides at t ="), "{}", out.stdout);
}

#[test]
fn regression_wrapped_plan_angles_interpolated_linearly_cross_obstacles() {
    // The README's plan with its angles wrapped to (-π, π], as hgpp's JSON
    // wrote them: read linearly it collides, read the shorter way round (as
    // it was certified) it passes, and hgpp's own (unwrapped) JSON passes.
    let plan = plan_json("large-obstacle", "hgpp", 1);
    let q = plan_configurations(&plan);
    let wrapped: Vec<Vec<f64>> = q
        .iter()
        .map(|c| {
            c.iter()
                .map(|a| {
                    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI
                })
                .collect()
        })
        .collect();
    assert_ne!(
        wrapped, q,
        "the plan does not cross ±π: the test shows nothing"
    );
    let dir = temp_dir("verify_wrapped");
    let file = dir.join("wrapped.json");
    std::fs::write(&file, serde_json::to_string(&wrapped).unwrap()).unwrap();
    assert_eq!(verify("large-obstacle", &file, &[]).status, 1);
    assert_eq!(
        verify("large-obstacle", &file, &["--interpolation", "shorter"]).status,
        0
    );
    let own = dir.join("own.json");
    std::fs::write(&own, plan.to_string()).unwrap();
    assert_eq!(verify("large-obstacle", &own, &[]).status, 0);
}

#[test]
fn verify_reports_unusable_input_with_its_place_and_status_2() {
    let dir = temp_dir("verify_unusable");
    for (name, text, place, problem) in [
        ("cut.json", "[[1, 2],\n", ":2:1:", "EOF while parsing"),
        (
            "type.json",
            "{\"configurations\": [[1, \"a\"]]}",
            ":1:",
            "invalid type: string \"a\"",
        ),
        (
            "rows.txt",
            "0 0 0 0 0 0\n0 0 x 0 0 0\n",
            ":2:5:",
            "`x` is not a number",
        ),
        (
            "ragged.txt",
            "0 0 0 0 0 0\n0 0 0\n",
            ":2:1:",
            "this row has 3 values",
        ),
    ] {
        let file = dir.join(name);
        std::fs::write(&file, text).unwrap();
        let out = verify("large-obstacle", &file, &[]);
        assert_eq!(out.status, 2, "{name}: {}", out.stderr);
        let expected = format!("{}{place}", file.display());
        assert!(out.stderr.contains(&expected), "{name}: {}", out.stderr);
        assert!(out.stderr.contains(problem), "{name}: {}", out.stderr);
        assert!(!out.stderr.contains("panicked"));
    }
    // Configurations of the wrong length are a failed check, named.
    let file = dir.join("short.json");
    std::fs::write(&file, "[[0.1, 0.2]]").unwrap();
    let out = verify("large-obstacle", &file, &[]);
    assert_eq!(out.status, 1);
    assert!(
        out.stdout
            .contains("configuration 0: it has 2 angles, the arm has 6 joints"),
        "{}",
        out.stdout
    );
}

#[test]
fn render_config_warns_of_and_marks_the_links_that_collide() {
    let dir = temp_dir("render_marks");
    let s = planner::Scene::load(scene("large-obstacle")).unwrap();
    let svg = dir.join("bad.svg");
    // The README's example configuration.
    let config = [1.2, -0.3, 0.2, 0.1, -0.4, 0.3];
    let out = hgpp(&[
        "render",
        scene("large-obstacle").to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--config",
        "1.2,-0.3,0.2,0.1,-0.4,0.3",
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    // Which links touch an obstacle, by the geometry alone.
    let pts = joint_points(s.robot().base(), s.robot().links(), &config);
    let hitting: Vec<usize> = (0..config.len())
        .filter(|&k| {
            let seg = Segment::new(pts[k], pts[k + 1]);
            s.obstacles().polygons().iter().any(|o| touches(&seg, o))
        })
        .collect();
    assert!(!hitting.is_empty());
    for k in &hitting {
        assert!(
            out.stderr.contains(&format!(
                "warning: --config collides: link {k} touches obstacle"
            )),
            "link {k}: {}",
            out.stderr
        );
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.matches("class=\"colliding-link\"").count() >= hitting.len(),
        "{text}"
    );
    // A free configuration (a plan's first) draws no mark and warns of nothing.
    let plan = plan_json("large-obstacle", "hgpp", 1);
    let q = plan_configurations(&plan);
    let free: Vec<String> = q[0].iter().map(|a| a.to_string()).collect();
    let svg = dir.join("good.svg");
    let out = hgpp(&[
        "render",
        scene("large-obstacle").to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--config",
        &free.join(","),
    ]);
    assert_eq!(out.status, 0);
    assert!(!out.stderr.contains("warning"), "{}", out.stderr);
    assert!(
        !std::fs::read_to_string(&svg)
            .unwrap()
            .contains("colliding-link")
    );
}
