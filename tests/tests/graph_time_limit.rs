//! `hgpp graph --time-limit`: the same parser as `plan --time-limit`, and a
//! clear error (exit 1) when the limit runs out while the decomposition,
//! the visibility graph or the class search is running.

use geometry::{Polygon, Workspace};
use hgpp_tests::{hgpp, scene};

/// Writes the scene of `obstacles` with a six-link arm at a corridor
/// crossing of `fixtures::jittered_grid` and its usual query.
fn write_grid_scene(test: &str, workspace: &Workspace, obstacles: &[Polygon]) -> String {
    let file = hgpp_tests::write_scene(
        test,
        workspace,
        obstacles,
        "(base: (14.5, 14.5), links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0])",
        "Some((start: (14.5, 38.5), goal: (38.5, 14.5)))",
    );
    file.to_str().unwrap().to_owned()
}

#[test]
fn a_tiny_graph_time_limit_on_a_large_scene_is_a_clear_error() {
    let (ws, obstacles) = fixtures::jittered_grid(1000, 1);
    let file = write_grid_scene("graph_time_limit_large", &ws, &obstacles);
    let out = hgpp(&["graph", &file, "--json", "--time-limit", "0.001"]);
    assert_eq!(out.status, 1, "stdout {} stderr {}", out.stdout, out.stderr);
    assert!(out.stdout.is_empty(), "{}", out.stdout);
    assert!(
        out.stderr
            .contains("error: the time limit of 0.001 s ran out"),
        "{}",
        out.stderr
    );
    assert!(out.stderr.contains(&file), "{}", out.stderr);
}

#[test]
fn a_class_search_past_the_graph_time_limit_is_a_clear_error() {
    // A 16-obstacle grid holds tens of thousands of classes within 6 arm
    // lengths: the search runs far longer than the limit, the build not.
    let (ws, obstacles) = fixtures::jittered_grid(16, 1);
    let file = write_grid_scene("graph_time_limit_search", &ws, &obstacles);
    let out = hgpp(&[
        "graph",
        &file,
        "--json",
        "--cutoff",
        "6",
        "--classes",
        "100000",
        "--time-limit",
        "0.05",
    ]);
    assert_eq!(out.status, 1, "stdout {} stderr {}", out.stdout, out.stderr);
    assert!(
        out.stderr
            .contains("error: the time limit of 0.05 s ran out during the class search"),
        "{}",
        out.stderr
    );
}

#[test]
fn a_generous_graph_time_limit_changes_nothing() {
    let path = scene("narrow-passage");
    let path = path.to_str().unwrap();
    let free = hgpp(&["graph", path, "--json"]);
    let limited = hgpp(&["graph", path, "--json", "--time-limit", "1000"]);
    assert_eq!(free.status, 0, "{}", free.stderr);
    assert_eq!(limited.status, 0, "{}", limited.stderr);
    assert_eq!(free.stdout, limited.stdout);
}

#[test]
fn a_zero_negative_nan_or_huge_graph_time_limit_is_a_usage_error() {
    let path = scene("narrow-passage");
    for t in ["0", "-1", "nan", "inf", "1e20", "soon"] {
        let out = hgpp(&["graph", path.to_str().unwrap(), "--json", "--time-limit", t]);
        assert_eq!(out.status, 2, "--time-limit {t}: {}", out.stderr);
        assert!(out.stderr.contains("--time-limit"), "{}", out.stderr);
        assert!(out.stdout.is_empty(), "{}", out.stdout);
    }
}
