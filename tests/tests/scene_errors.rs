//! `hgpp check` on bad scene files: one file per error kind. Each must fail
//! with status 1 and a message that names the file, the line:column of the
//! offending value, and the problem.

use hgpp_tests::{hgpp, temp_dir};

/// A valid scene with `{OBSTACLES}`, `{LINKS}`, `{BASE}`, `{QUERY}` holes.
const TEMPLATE: &str = r#"(
    name: "bad",
    workspace: (width: 40.0, height: 30.0),
    obstacles: [
        [(10.0, 10.0), (20.0, 10.0), (20.0, 20.0), (10.0, 20.0)],
{OBSTACLES}
    ],
    robot: (base: {BASE}, links: {LINKS}),
    query: {QUERY},
)
"#;

struct Case<'a> {
    obstacles: &'a str,
    links: &'a str,
    base: &'a str,
    query: &'a str,
}

impl Default for Case<'_> {
    fn default() -> Self {
        Case {
            obstacles: "",
            links: "[5.0, 5.0, 5.0]",
            base: "(5.0, 2.0)",
            query: "Some((start: (2.0, 25.0), goal: (30.0, 5.0)))",
        }
    }
}

impl Case<'_> {
    fn text(&self) -> String {
        TEMPLATE
            .replace("{OBSTACLES}", self.obstacles)
            .replace("{LINKS}", self.links)
            .replace("{BASE}", self.base)
            .replace("{QUERY}", self.query)
    }
}

/// Writes `text` to `scene.ron` in the test's folder and runs `hgpp check`
/// on it.
fn check(test: &str, text: &str) -> (std::path::PathBuf, hgpp_tests::Outcome) {
    let file = temp_dir(test).join("scene.ron");
    std::fs::write(&file, text).unwrap();
    let out = hgpp(&["check", file.to_str().unwrap()]);
    (file, out)
}

/// Writes `text` to a file, checks it, and asserts failure with a message
/// containing `file:line:col:` and every one of `needles`.
fn assert_rejected(test: &str, text: &str, line: usize, col: usize, needles: &[&str]) {
    let (file, out) = check(test, text);
    assert_eq!(out.status, 1, "stderr: {}", out.stderr);
    let place = format!("{}:{line}:{col}:", file.display());
    assert!(
        out.stderr.contains(&place),
        "expected place {place} in:\n{}",
        out.stderr
    );
    for n in needles {
        assert!(out.stderr.contains(n), "expected {n:?} in:\n{}", out.stderr);
    }
    assert!(!out.stderr.contains("panicked"), "{}", out.stderr);
}

#[test]
fn the_template_itself_is_valid() {
    let dir = temp_dir("template_valid");
    let file = dir.join("scene.ron");
    std::fs::write(&file, Case::default().text()).unwrap();
    let out = hgpp(&["check", file.to_str().unwrap()]);
    assert_eq!(out.status, 0, "stderr: {}", out.stderr);
    assert!(out.stdout.contains("ok"));
}

#[test]
fn malformed_ron_names_the_syntax_error_position() {
    let text = Case::default()
        .text()
        .replace("(width: 40.0,", "(width: 40.0;");
    assert_rejected("malformed", &text, 3, 28, &["Expected"]);
}

#[test]
fn unknown_field_is_rejected() {
    let text = Case::default()
        .text()
        .replace("name: \"bad\",", "name: \"bad\", colour: 3,");
    assert_rejected("unknown_field", &text, 2, 18, &["colour"]);
}

#[test]
fn self_intersecting_polygon_names_obstacle_and_vertex() {
    let case = Case {
        obstacles: "        [(25.0, 2.0), (35.0, 8.0), (35.0, 2.0), (27.0, 8.0)],",
        ..Case::default()
    };
    // The edge from vertex 3 back to vertex 0 is fine; the bow-tie's edges
    // 0→1 and 2→3 cross: the error points at vertex 2.
    assert_rejected(
        "self_intersection",
        &case.text(),
        6,
        36,
        &["obstacle 1, vertex 2", "intersects itself"],
    );
}

#[test]
fn repeated_vertex_names_obstacle_and_vertex() {
    let case = Case {
        obstacles: "        [(25.0, 2.0), (35.0, 2.0), (35.0, 2.0), (25.0, 8.0)],",
        ..Case::default()
    };
    assert_rejected(
        "repeated_vertex",
        &case.text(),
        6,
        36,
        &["obstacle 1, vertex 2", "repeats"],
    );
}

#[test]
fn polygon_with_too_few_vertices_is_rejected() {
    let case = Case {
        obstacles: "        [(25.0, 2.0), (35.0, 2.0)],",
        ..Case::default()
    };
    assert_rejected(
        "two_vertices",
        &case.text(),
        6,
        9,
        &["obstacle 1", "at least 3"],
    );
}

#[test]
fn zero_area_polygon_is_rejected() {
    let case = Case {
        obstacles: "        [(25.0, 2.0), (30.0, 2.0), (35.0, 2.0)],",
        ..Case::default()
    };
    assert_rejected(
        "zero_area",
        &case.text(),
        6,
        9,
        &["obstacle 1", "zero area"],
    );
}

#[test]
fn obstacle_outside_the_workspace_names_the_vertex() {
    let case = Case {
        obstacles: "        [(25.0, 2.0), (45.0, 2.0), (45.0, 8.0), (25.0, 8.0)],",
        ..Case::default()
    };
    assert_rejected(
        "outside",
        &case.text(),
        6,
        23,
        &["obstacle 1, vertex 1", "outside the workspace"],
    );
}

#[test]
fn overlapping_obstacles_are_rejected() {
    let case = Case {
        obstacles: "        [(15.0, 15.0), (25.0, 15.0), (25.0, 25.0), (15.0, 25.0)],",
        ..Case::default()
    };
    assert_rejected(
        "overlap",
        &case.text(),
        6,
        9,
        &["obstacle 1 overlaps obstacle 0"],
    );
}

#[test]
fn obstacles_touching_along_an_edge_or_a_wall_are_accepted() {
    let case = Case {
        obstacles: "        [(20.0, 10.0), (30.0, 10.0), (30.0, 20.0), (20.0, 20.0)],\n        [(32.0, 0.0), (40.0, 0.0), (40.0, 4.0), (32.0, 4.0)],",
        ..Case::default()
    };
    let dir = temp_dir("touching_ok");
    let file = dir.join("scene.ron");
    std::fs::write(&file, case.text()).unwrap();
    let out = hgpp(&["check", file.to_str().unwrap()]);
    assert_eq!(out.status, 0, "stderr: {}", out.stderr);
}

#[test]
fn non_positive_link_length_is_rejected() {
    let case = Case {
        links: "[5.0, -1.0, 5.0]",
        ..Case::default()
    };
    assert_rejected(
        "negative_link",
        &case.text(),
        8,
        44,
        &["link 1", "positive and finite", "-1"],
    );
}

#[test]
fn non_finite_link_length_is_rejected() {
    let case = Case {
        links: "[5.0, 5.0, inf]",
        ..Case::default()
    };
    assert_rejected("infinite_link", &case.text(), 8, 49, &["link 2", "finite"]);
}

#[test]
fn empty_link_list_is_rejected() {
    let case = Case {
        links: "[]",
        ..Case::default()
    };
    assert_rejected("no_links", &case.text(), 8, 38, &["at least one link"]);
}

#[test]
fn base_outside_the_workspace_is_rejected() {
    let case = Case {
        base: "(50.0, 2.0)",
        ..Case::default()
    };
    assert_rejected(
        "base_outside",
        &case.text(),
        8,
        19,
        &["robot base", "outside the workspace"],
    );
}

#[test]
fn base_inside_an_obstacle_is_rejected() {
    let case = Case {
        base: "(15.0, 15.0)",
        ..Case::default()
    };
    assert_rejected(
        "base_inside",
        &case.text(),
        8,
        19,
        &["robot base", "inside obstacle 0"],
    );
}

#[test]
fn query_start_outside_the_workspace_is_rejected() {
    let case = Case {
        query: "Some((start: (-2.0, 25.0), goal: (30.0, 5.0)))",
        ..Case::default()
    };
    assert_rejected(
        "start_outside",
        &case.text(),
        9,
        25,
        &["query start", "outside the workspace"],
    );
}

#[test]
fn query_goal_inside_an_obstacle_is_rejected() {
    let case = Case {
        query: "Some((start: (2.0, 25.0), goal: (12.0, 12.0)))",
        ..Case::default()
    };
    assert_rejected(
        "goal_inside",
        &case.text(),
        9,
        44,
        &["query goal", "inside obstacle 0"],
    );
}

#[test]
fn every_problem_of_a_file_is_reported_not_only_the_first() {
    let case = Case {
        links: "[0.0, 5.0]",
        base: "(15.0, 15.0)",
        ..Case::default()
    };
    let dir = temp_dir("many_problems");
    let file = dir.join("scene.ron");
    std::fs::write(&file, case.text()).unwrap();
    let out = hgpp(&["check", file.to_str().unwrap()]);
    assert_eq!(out.status, 1);
    assert!(out.stderr.contains("link 0"), "{}", out.stderr);
    assert!(out.stderr.contains("robot base"), "{}", out.stderr);
}

#[test]
fn a_missing_file_is_an_error_not_a_panic() {
    let out = hgpp(&["check", "/nonexistent/scene.ron"]);
    assert_eq!(out.status, 1);
    assert!(out.stderr.contains("/nonexistent/scene.ron"));
    assert!(out.stderr.contains("cannot read"));
}

#[test]
fn a_workspace_beyond_the_tolerance_range_is_rejected() {
    let text = Case::default().text().replace(
        "(width: 40.0, height: 30.0)",
        "(width: 40000.0, height: 30.0)",
    );
    assert_rejected(
        "huge_workspace",
        &text,
        3,
        24,
        &["workspace width", "rescale"],
    );
}

/// A valid file must load, however odd its comments and strings.
fn assert_accepted(test: &str, text: &str) {
    let (_, out) = check(test, text);
    assert_eq!(out.status, 0, "stderr: {}", out.stderr);
}

#[test]
fn regression_deeply_nested_block_comments_do_not_crash() {
    // Valid RON: block comments nest. The position scanner used to end the
    // comment at the first `*/` and recurse into the brackets after it
    // until the stack overflowed.
    let comment = format!(
        "{}{}{}",
        "/* [ ( ".repeat(20_000),
        "x",
        " */".repeat(20_000)
    );
    let text = Case::default()
        .text()
        .replace("name: \"bad\",", &format!("{comment}\n    name: \"bad\","));
    assert_accepted("nested_comments", &text);
    // And a problem after such a comment still gets its line and column.
    let bad = text.replace("links: [5.0, 5.0, 5.0]", "links: [5.0, -5.0, 5.0]");
    assert_rejected(
        "nested_comments_position",
        &bad,
        9,
        44,
        &["link 1", "positive"],
    );
}

#[test]
fn regression_raw_strings_holding_brackets_do_not_crash_or_shift_positions() {
    // Unbalanced brackets inside a raw string used to be read as structure.
    let name = format!("r#\"{}\"#", "[(".repeat(90));
    let text = Case::default().text().replace("\"bad\"", &name);
    assert_accepted("raw_string", &text);
    let bad = text.replace("links: [5.0, 5.0, 5.0]", "links: [5.0, -5.0, 5.0]");
    assert_rejected("raw_string_position", &bad, 8, 44, &["link 1", "positive"]);
}

#[test]
fn regression_an_endless_input_is_capped_not_read_until_memory_runs_out() {
    let out = hgpp(&["check", "/dev/zero"]);
    assert_eq!(out.status, 1, "stderr: {}", out.stderr);
    assert!(out.stderr.contains("/dev/zero"), "{}", out.stderr);
    assert!(out.stderr.contains("larger than 16 MiB"), "{}", out.stderr);
}

#[test]
fn a_file_that_is_not_utf8_is_an_error_not_a_panic() {
    let dir = temp_dir("not_utf8");
    let file = dir.join("scene.ron");
    std::fs::write(&file, b"(name: \"\xff\xfe\")").unwrap();
    let out = hgpp(&["check", file.to_str().unwrap()]);
    assert_eq!(out.status, 1, "stderr: {}", out.stderr);
    assert!(out.stderr.contains("not UTF-8"), "{}", out.stderr);
}

#[test]
fn regression_a_zero_nan_or_huge_cutoff_is_a_usage_error_echoing_the_input() {
    for c in ["0", "-1", "nan", "inf", "1e300", "far"] {
        let out = hgpp(&[
            "graph",
            hgpp_tests::root()
                .join("scenes/narrow-passage.ron")
                .to_str()
                .unwrap(),
            "--json",
            &format!("--cutoff={c}"),
        ]);
        assert_eq!(out.status, 2, "--cutoff {c}: {}", out.stderr);
        assert!(out.stderr.contains("--cutoff"), "{}", out.stderr);
        // The text as given, not 301 digits of 1e300.
        assert!(out.stderr.len() < 400, "{}", out.stderr);
    }
}

#[test]
fn regression_a_control_character_in_the_name_is_a_clear_error() {
    let text = Case::default()
        .text()
        .replace("\"bad\"", "\"bad\\u{1b}[31mred\"");
    assert_rejected(
        "control_name",
        &text,
        2,
        11,
        &["control character", "U+001B"],
    );
}

#[test]
fn regression_render_refuses_to_overwrite_its_scene_and_plan_its_other_output() {
    let dir = temp_dir("clash");
    let file = dir.join("scene.ron");
    std::fs::write(&file, Case::default().text()).unwrap();
    let f = file.to_str().unwrap();
    let out = hgpp(&["render", f, "-o", f]);
    assert_eq!(out.status, 2, "{}", out.stderr);
    assert!(out.stderr.contains("scene file itself"), "{}", out.stderr);
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        Case::default().text()
    );
    let both = dir.join("plan.out");
    let b = both.to_str().unwrap();
    let out = hgpp(&["plan", f, "--svg", b, "--html", b]);
    assert_eq!(out.status, 2, "{}", out.stderr);
    assert!(
        out.stderr.contains("--svg and --html name the same file"),
        "{}",
        out.stderr
    );
}

#[test]
fn regression_a_huge_configuration_angle_draws_a_finite_arm() {
    let dir = temp_dir("huge_config");
    let file = dir.join("scene.ron");
    std::fs::write(&file, Case::default().text()).unwrap();
    let svg = dir.join("arm.svg");
    let out = hgpp(&[
        "render",
        file.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--config",
        "1e300,0,0",
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
}

/// Checks `text` and returns the error output, asserting status 1.
fn rejected(test: &str, text: &str) -> String {
    let (_, out) = check(test, text);
    assert_eq!(out.status, 1, "stderr: {}", out.stderr);
    assert!(!out.stderr.contains("panicked"), "{}", out.stderr);
    out.stderr
}

#[test]
fn regression_a_base_error_names_the_right_obstacle_after_an_invalid_one() {
    // Obstacle 1 is invalid (two vertices); the base is inside obstacle 2.
    let case = Case {
        obstacles: "        [(25.0, 25.0), (26.0, 26.0)],\n        [(30.0, 2.0), (35.0, 2.0), (35.0, 8.0), (30.0, 8.0)],",
        base: "(32.0, 5.0)",
        ..Case::default()
    };
    let err = rejected("wrong_obstacle", &case.text());
    assert!(err.contains("inside obstacle 2"), "{err}");
    assert!(!err.contains("inside obstacle 1"), "{err}");
}

#[test]
fn regression_huge_coordinates_are_outside_the_workspace_not_zero_area() {
    let case = Case {
        obstacles: "        [(1e300, 1.0), (2e300, 1.0), (2e300, 3.0)],",
        ..Case::default()
    };
    let err = rejected("huge_vertex", &case.text());
    assert!(err.contains("obstacle 1, vertex 0"), "{err}");
    assert!(err.contains("outside the workspace"), "{err}");
    assert!(!err.contains("zero area"), "{err}");
    // Printed short, not as 301 digits.
    assert!(err.contains("1e300"), "{err}");
    assert!(err.len() < 600, "{err}");
}

#[test]
fn regression_an_invalid_workspace_does_not_hide_other_problems() {
    let text = Case {
        links: "[5.0, -1.0, 5.0]",
        obstacles: "        [(25.0, 25.0), (26.0, 26.0)],",
        ..Case::default()
    }
    .text()
    .replace(
        "(width: 40.0, height: 30.0)",
        "(width: -40.0, height: 30.0)",
    );
    let err = rejected("bad_workspace", &text);
    assert!(err.contains("workspace width"), "{err}");
    assert!(err.contains("link 1"), "{err}");
    assert!(err.contains("obstacle 1"), "{err}");
}

#[test]
fn regression_a_point_on_an_obstacle_edge_is_on_its_boundary_not_inside() {
    let case = Case {
        base: "(10.0, 15.0)",
        ..Case::default()
    };
    let err = rejected("on_edge", &case.text());
    assert!(err.contains("on the boundary of obstacle 0"), "{err}");
    assert!(!err.contains("inside"), "{err}");
}

#[test]
fn regression_link_count_and_length_are_bounded() {
    let many = format!("[{}]", vec!["0.001"; 100_000].join(", "));
    let err = rejected(
        "many_links",
        &Case {
            links: &many,
            ..Case::default()
        }
        .text(),
    );
    assert!(err.contains("at most 1000"), "{err}");
    let err = rejected(
        "huge_link",
        &Case {
            links: "[1e300, 1e300]",
            ..Case::default()
        }
        .text(),
    );
    assert!(err.contains("link 0") && err.contains("1e300"), "{err}");
}

#[test]
fn regression_subnormal_numbers_are_printed_short() {
    let case = Case {
        links: "[-5e-320, 5.0]",
        ..Case::default()
    };
    let err = rejected("subnormal", &case.text());
    assert!(err.contains("-5e-320"), "{err}");
    assert!(err.len() < 400, "{err}");
}
