//! The bundled scenes load, and `hgpp check` / `hgpp render` work on them.

use geometry::pt;
use hgpp_tests::{hgpp, scene, temp_dir};
use planner::Scene;

#[test]
fn hgpp_check_accepts_both_paper_scenes() {
    let np = scene("narrow-passage");
    let lo = scene("large-obstacle");
    let out = hgpp(&["check", np.to_str().unwrap(), lo.to_str().unwrap()]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    assert!(out.stdout.contains("narrow-passage"));
    assert!(out.stdout.contains("large-obstacle"));
}

#[test]
fn narrow_passage_matches_the_issue_specification() {
    let s = Scene::load(scene("narrow-passage")).unwrap();
    assert_eq!((s.workspace().width, s.workspace().height), (67.0, 53.0));
    assert_eq!(s.obstacles().len(), 5);
    assert_eq!(s.robot().base(), pt(24.0, 2.0));
    assert_eq!(s.robot().links(), [8.0; 6]);
    // (w + h) / l = 2.5, the paper's goal spacing.
    assert_eq!((67.0 + 53.0) / s.robot().reach(), 2.5);
    let q = s.query().unwrap();
    assert_eq!((q.start, q.goal), (pt(8.0, 30.0), pt(46.0, 26.5)));
}

#[test]
fn large_obstacle_matches_the_issue_specification() {
    let s = Scene::load(scene("large-obstacle")).unwrap();
    assert_eq!((s.workspace().width, s.workspace().height), (60.0, 40.0));
    assert_eq!(s.obstacles().len(), 3);
    assert_eq!(s.robot().base(), pt(10.0, 4.0));
    let q = s.query().unwrap();
    assert_eq!((q.start, q.goal), (pt(14.0, 26.0), pt(45.0, 20.0)));
}

#[test]
fn render_writes_an_svg_with_every_obstacle_and_the_arm() {
    let dir = temp_dir("render");
    let file = dir.join("np.svg");
    let np = scene("narrow-passage");
    let out = hgpp(&[
        "render",
        np.to_str().unwrap(),
        "-o",
        file.to_str().unwrap(),
        "--config",
        "1.2,-0.3,0.2,0.1,-0.4,0.3",
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let svg = std::fs::read_to_string(&file).unwrap();
    assert!(svg.starts_with("<svg"));
    // Workspace + 5 obstacles.
    assert_eq!(svg.matches("<polygon").count(), 6);
    // The arm: one polyline with 7 points.
    let arm = svg.lines().find(|l| l.starts_with("<polyline")).unwrap();
    let pts = arm
        .split("points=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    assert_eq!(pts.split(' ').count(), 7);
}

#[test]
fn render_rejects_a_configuration_of_the_wrong_length() {
    let dir = temp_dir("render_bad");
    let np = scene("narrow-passage");
    let file = dir.join("x.svg");
    let out = hgpp(&[
        "render",
        np.to_str().unwrap(),
        "-o",
        file.to_str().unwrap(),
        "--config",
        "1.0,2.0",
    ]);
    assert_eq!(out.status, 1);
    assert!(out.stderr.contains("6 joints"), "{}", out.stderr);
}

#[test]
fn usage_errors_exit_with_status_2() {
    let out = hgpp(&["frobnicate"]);
    assert_eq!(out.status, 2);
}
