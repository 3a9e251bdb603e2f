//! The global planner: classes of the paper scenes, agreement of the two
//! searches, and the behaviour on cluttered random scenes.

use geometry::{Point, pt};
use planner::{GlobalPlanner, GppConfig, Robot, Scene, Search};

fn scene(name: &str) -> Scene {
    Scene::load(fixtures::scene_file(name)).unwrap()
}

/// The height at which a polyline crosses the vertical line `x`, if it does.
fn crossing_height(path: &[Point], x: f64) -> Option<f64> {
    path.windows(2).find_map(|w| {
        let (a, b) = (w[0], w[1]);
        if (a.x - x) * (b.x - x) <= 0.0 && a.x != b.x {
            Some(a.y + (x - a.x) * (b.y - a.y) / (b.x - a.x))
        } else {
            None
        }
    })
}

fn path_length(p: &[Point]) -> f64 {
    p.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

#[test]
fn large_obstacle_query_has_a_class_above_and_a_class_below_the_big_obstacle() {
    let s = scene("large-obstacle");
    let q = s.query().unwrap();
    let gpp = GlobalPlanner::new(&s).unwrap();
    let found = gpp.classes(q.start, q.goal, &GppConfig::default()).unwrap();
    // The big obstacle is (20,12)–(40,36); look where each path crosses x = 30.
    let heights: Vec<f64> = found
        .classes
        .iter()
        .filter_map(|c| crossing_height(&c.path, 30.0))
        .collect();
    assert!(
        heights.iter().any(|&y| y > 36.0),
        "no class above: {heights:?}"
    );
    assert!(
        heights.iter().any(|&y| y < 12.0),
        "no class below: {heights:?}"
    );
    // As in the paper's Fig. 3, the shortest class goes above.
    assert!(crossing_height(&found.classes[0].path, 30.0).unwrap() > 36.0);
}

#[test]
fn classes_are_distinct_sorted_free_and_within_the_cutoff() {
    for name in ["narrow-passage", "large-obstacle"] {
        let s = scene(name);
        let q = s.query().unwrap();
        let gpp = GlobalPlanner::new(&s).unwrap();
        let found = gpp.classes(q.start, q.goal, &GppConfig::default()).unwrap();
        assert!(found.classes.len() >= 2, "{name}");
        assert!(!found.truncated);
        for w in found.classes.windows(2) {
            assert!(w[0].length <= w[1].length);
        }
        for (i, a) in found.classes.iter().enumerate() {
            // Independent checks: the reported length, the ends, freeness.
            assert!((path_length(&a.path) - a.length).abs() < 1e-9);
            assert!(a.length <= found.cutoff + 1e-9);
            assert_eq!(a.path[0], q.start);
            assert_eq!(*a.path.last().unwrap(), q.goal);
            for w in a.path.windows(2) {
                let seg = geometry::Segment::new(w[0], w[1]);
                for o in s.obstacles().polygons() {
                    assert!(
                        !o.segment_enters_interior(&seg),
                        "{name}: class {i} enters an obstacle"
                    );
                }
            }
            for b in &found.classes[i + 1..] {
                assert_ne!(a.signature, b.signature);
                assert!(!gpp.homotopy().homotopic(&a.path, &b.path));
            }
        }
    }
}

#[test]
fn the_cutoff_is_configurable() {
    let s = scene("large-obstacle");
    let q = s.query().unwrap();
    let gpp = GlobalPlanner::new(&s).unwrap();
    let wide = gpp.classes(q.start, q.goal, &GppConfig::default()).unwrap();
    let narrow = gpp
        .classes(
            q.start,
            q.goal,
            &GppConfig {
                cutoff_factor: 1.2,
                ..GppConfig::default()
            },
        )
        .unwrap();
    assert!(narrow.classes.len() < wide.classes.len());
    assert!(
        narrow
            .classes
            .iter()
            .all(|c| c.length <= 1.2 * s.robot().reach() + 1e-9)
    );
}

/// A random scene of `n` disjoint rectangles (on a jittered grid).
fn random_scene(n: usize, seed: u64) -> Scene {
    let (workspace, obstacles) = fixtures::jittered_grid(n, seed);
    let robot = Robot::new(pt(1.0, 1.0), vec![8.0; 6]).unwrap();
    Scene::new(
        format!("random-{n}-{seed}"),
        workspace,
        obstacles,
        robot,
        None,
    )
    .unwrap()
}

#[test]
fn best_first_finds_every_class_the_depth_first_search_finds_no_longer() {
    for seed in 0..6 {
        let s = random_scene(9, seed);
        let gpp = GlobalPlanner::new(&s).unwrap();
        let (start, goal) = (
            pt(2.0, 2.0),
            pt(s.workspace().width - 2.0, s.workspace().height - 2.0),
        );
        let config = |search| GppConfig {
            cutoff_factor: 1.6,
            search,
            ..GppConfig::default()
        };
        let dfs = gpp
            .classes(start, goal, &config(Search::DepthFirst))
            .unwrap();
        let bfs = gpp
            .classes(start, goal, &config(Search::BestFirst))
            .unwrap();
        assert!(!dfs.truncated && !bfs.truncated);
        assert!(!dfs.classes.is_empty());
        for c in &dfs.classes {
            let twin = bfs
                .classes
                .iter()
                .find(|b| b.signature == c.signature)
                .unwrap_or_else(|| panic!("seed {seed}: class {} missing", c.signature));
            assert!(twin.length <= c.length + 1e-9);
        }
        // The shortest path of all is the same (it is simple).
        assert!((dfs.classes[0].length - bfs.classes[0].length).abs() < 1e-9);
    }
}

#[test]
fn enumeration_on_a_25_obstacle_scene_completes_without_truncation() {
    let s = random_scene(25, 3);
    let gpp = GlobalPlanner::new(&s).unwrap();
    let (start, goal) = (
        pt(2.0, 2.0),
        pt(s.workspace().width - 2.0, s.workspace().height - 2.0),
    );
    let found = gpp.classes(start, goal, &GppConfig::default()).unwrap();
    assert!(!found.truncated);
    assert!(found.classes.len() > 10, "{}", found.classes.len());
    for w in found.classes.windows(2) {
        assert!(w[0].length <= w[1].length);
        assert_ne!(w[0].signature, w[1].signature);
    }
}

#[test]
fn a_query_point_inside_an_obstacle_is_an_error_not_a_panic() {
    let s = scene("large-obstacle");
    let gpp = GlobalPlanner::new(&s).unwrap();
    assert!(
        gpp.classes(pt(30.0, 30.0), pt(45.0, 20.0), &GppConfig::default())
            .is_err()
    );
}

// Classes on demand, and the limits that hold from the first step.

#[test]
fn the_class_stream_yields_the_full_search_classes_in_order() {
    let s = random_scene(25, 3);
    let gpp = GlobalPlanner::new(&s).unwrap();
    let (start, goal) = (
        pt(2.0, 2.0),
        pt(s.workspace().width - 2.0, s.workspace().height - 2.0),
    );
    let all = gpp.classes(start, goal, &GppConfig::default()).unwrap();
    let reach = s.robot().reach();
    let first: Vec<_> = gpp
        .class_stream(start, goal, reach, &GppConfig::default(), None)
        .unwrap()
        .take(5)
        .collect();
    assert_eq!(first.len(), 5);
    for (a, b) in first.iter().zip(&all.classes) {
        assert_eq!(a.signature, b.signature);
        assert!((a.length - b.length).abs() < 1e-9);
        // Each path re-measured: its length is what the stream says.
        assert!((path_length(&a.path) - a.length).abs() < 1e-9);
    }
}

#[test]
fn asking_for_one_class_stops_the_search_early() {
    let s = random_scene(25, 3);
    let gpp = GlobalPlanner::new(&s).unwrap();
    let (start, goal) = (
        pt(2.0, 2.0),
        pt(s.workspace().width - 2.0, s.workspace().height - 2.0),
    );
    let reach = s.robot().reach();
    let all = gpp.classes(start, goal, &GppConfig::default()).unwrap();
    let one = gpp
        .first_classes(start, goal, reach, &GppConfig::default(), Some(1), None)
        .unwrap();
    assert_eq!(one.classes.len(), 1);
    assert_eq!(one.classes[0].signature, all.classes[0].signature);
    assert_eq!(one.stopped_by, Some(planner::SearchStop::Enough));
    assert!(
        one.expansions * 10 < all.expansions,
        "{} of {} expansions",
        one.expansions,
        all.expansions
    );
}

#[test]
fn the_memory_cap_stops_the_search_and_says_so() {
    let s = random_scene(25, 3);
    let gpp = GlobalPlanner::new(&s).unwrap();
    let (start, goal) = (
        pt(2.0, 2.0),
        pt(s.workspace().width - 2.0, s.workspace().height - 2.0),
    );
    for search in [Search::BestFirst, Search::DepthFirst] {
        let config = GppConfig {
            max_states: 50,
            search,
            ..GppConfig::default()
        };
        let found = gpp.classes(start, goal, &config).unwrap();
        assert_eq!(
            found.stopped_by,
            Some(planner::SearchStop::Memory),
            "{search:?}"
        );
        assert!(found.truncated);
        assert!(found.classes.len() <= 50);
    }
}

#[test]
fn a_passed_deadline_stops_the_search_at_once() {
    let s = random_scene(25, 3);
    let gpp = GlobalPlanner::new(&s).unwrap();
    let (start, goal) = (
        pt(2.0, 2.0),
        pt(s.workspace().width - 2.0, s.workspace().height - 2.0),
    );
    let past = std::time::Instant::now();
    for search in [Search::BestFirst, Search::DepthFirst] {
        let config = GppConfig {
            search,
            ..GppConfig::default()
        };
        let found = gpp
            .first_classes(start, goal, s.robot().reach(), &config, None, Some(past))
            .unwrap();
        assert_eq!(
            found.stopped_by,
            Some(planner::SearchStop::Deadline),
            "{search:?}"
        );
        assert!(found.classes.is_empty());
        assert!(found.expansions <= 1024);
    }
}
