//! `Scene::new` validates as the loader does: every scene value is valid.

use planner::{Point, Polygon, Query, Robot, Scene, Workspace};

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
    fixtures::rect(x0, y0, x1, y1)
}

fn robot(base: Point, links: Vec<f64>) -> Robot {
    Robot::new(base, links).unwrap()
}

fn messages(e: planner::SceneError) -> Vec<String> {
    assert!(e.file.is_none());
    assert!(e.problems.iter().all(|p| p.position.is_none()));
    e.problems.into_iter().map(|p| p.message).collect()
}

#[test]
fn the_paper_scene_built_in_code_equals_the_loaded_file() {
    let paper = fixtures::narrow_passage();
    let built = Scene::new(
        paper.name.clone(),
        paper.workspace,
        paper.obstacles.clone(),
        robot(paper.base, paper.links.clone()),
        Some(Query {
            start: paper.start,
            goal: paper.goal,
        }),
    )
    .unwrap();
    let loaded = Scene::load(fixtures::scene_file("narrow-passage")).unwrap();
    assert_eq!(built.name(), loaded.name());
    assert_eq!(built.workspace(), loaded.workspace());
    assert_eq!(built.obstacles().polygons(), loaded.obstacles().polygons());
    assert_eq!(built.robot(), loaded.robot());
    assert_eq!(built.query(), loaded.query());
}

#[test]
fn every_problem_of_a_bad_scene_is_reported_without_positions() {
    let e = Scene::new(
        "bad",
        Workspace::new(20.0, 20.0),
        vec![
            rect(2.0, 2.0, 8.0, 8.0),
            rect(6.0, 6.0, 10.0, 10.0),
            rect(15.0, 15.0, 25.0, 18.0),
        ],
        robot(Point::new(3.0, 3.0), vec![4.0, 1.0, 1.0]),
        Some(Query {
            start: Point::new(30.0, 1.0),
            goal: Point::new(1.0, 1.0),
        }),
    )
    .unwrap_err();
    let m = messages(e).join("\n");
    for needle in [
        "obstacle 2, vertex",
        "outside the workspace",
        "obstacle 1 overlaps obstacle 0",
        "the robot base (3, 3) is inside obstacle 0",
        "the query start (30, 1) is outside the workspace",
    ] {
        assert!(m.contains(needle), "missing {needle:?} in\n{m}");
    }
}

#[test]
fn every_problem_of_a_bad_robot_is_reported_when_it_is_built() {
    let e = Robot::new(Point::new(3.0, 3.0), vec![4.0, -1.0, f64::NAN]).unwrap_err();
    let m = e.to_string();
    for needle in [
        "link 1: the length must be positive and finite, found -1",
        "link 2: the length must be positive and finite, found NaN",
    ] {
        assert!(m.contains(needle), "missing {needle:?} in\n{m}");
    }
    let no_links = Robot::new(Point::new(5.0, 5.0), vec![]).unwrap_err();
    assert!(no_links.to_string().contains("at least one link"));
    // As a scene's problems, they keep their messages.
    assert!(messages(no_links.into())[0].contains("at least one link"));
}

#[test]
fn a_workspace_out_of_range_is_refused() {
    for (w, h) in [(0.0, 10.0), (f64::INFINITY, 10.0), (2e4, 10.0)] {
        let e = Scene::new(
            "x",
            Workspace::new(w, h),
            vec![],
            robot(Point::new(5.0, 5.0), vec![1.0]),
            None,
        );
        assert!(
            messages(e.unwrap_err())[0].contains("workspace width"),
            "{w}"
        );
    }
}
