//! JSON scenes: the shape `json.dump` writes loads to the same scene as
//! RON, and bad JSON is reported with the file, line:column and the problem.

use std::path::Path;

use scene::{Scene, SceneError};

fn bundled(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
}

/// The scene's parts, compared field by field (a `Scene` has no `PartialEq`).
fn same_scene(a: &Scene, b: &Scene) {
    assert_eq!(a.name(), b.name());
    assert_eq!(a.workspace().width, b.workspace().width);
    assert_eq!(a.workspace().height, b.workspace().height);
    assert_eq!(a.obstacles().polygons(), b.obstacles().polygons());
    assert_eq!(a.robot(), b.robot());
    assert_eq!(a.query(), b.query());
    assert_eq!(a.start_config(), b.start_config());
}

#[test]
fn the_bundled_json_scene_loads_to_the_ron_scene() {
    let ron = Scene::load(bundled("large-obstacle.ron")).unwrap();
    let json = Scene::load(bundled("large-obstacle.json")).unwrap();
    same_scene(&ron, &json);
    assert_eq!(json.obstacles().len(), 3);
}

/// A scene as Python's `json.dump` writes one, every optional field `null`.
const WITH_NULLS: &str = r#"{"name": "nulls", "workspace": {"width": 40.0, "height": 30.0},
 "obstacles": [[[10, 10], [20, 10], [20, 20], [10, 20]]],
 "robot": {"base": [5, 2], "links": [5, 5, 5], "thickness": null,
           "joint_limits": null, "self_collision": null},
 "query": {"start": [2.0, 25.0], "goal": [30.0, 5.0], "start_config": null}}"#;

#[test]
fn optional_fields_may_be_null_or_absent() {
    let nulls = Scene::parse_json(WITH_NULLS, "nulls.json").unwrap();
    let absent = Scene::parse_json(
        r#"{"name": "nulls", "workspace": {"width": 40, "height": 30},
            "obstacles": [[[10, 10], [20, 10], [20, 20], [10, 20]]],
            "robot": {"base": [5, 2], "links": [5, 5, 5]},
            "query": {"start": [2, 25], "goal": [30, 5]}}"#,
        "absent.json",
    )
    .unwrap();
    same_scene(&nulls, &absent);
    assert!(!nulls.robot().self_collision());
    let no_query = Scene::parse_json(
        r#"{"name": "q", "workspace": {"width": 40, "height": 30}, "obstacles": null,
            "robot": {"base": [5, 2], "links": [5, 5]}, "query": null}"#,
        "q.json",
    )
    .unwrap();
    assert!(no_query.query().is_none() && no_query.obstacles().is_empty());
}

#[test]
fn json_with_every_ron_field_matches_ron() {
    let ron = Scene::parse(
        r#"(name: "full", workspace: (width: 40.0, height: 30.0),
            obstacles: [[(10.0, 10.0), (20.0, 10.0), (20.0, 20.0), (10.0, 20.0)]],
            robot: (base: (5.0, 2.0), links: [5.0, 5.0, 5.0], thickness: Some([0.4, 0.3, 0.2]),
                    joint_limits: Some([3.0, 2.0, 2.0]), self_collision: true,
                    max_joint_velocity: [1.5, 1.0, 0.5], max_joint_acceleration: 3.0),
            query: Some((goal: (30.0, 5.0), start_config: Some([1.5, 0.1, 0.1]))))"#,
        "full.ron",
    )
    .unwrap();
    let json = Scene::parse_json(
        r#"{"name": "full", "workspace": {"width": 40, "height": 30},
            "obstacles": [[[10, 10], [20, 10], [20, 20], [10, 20]]],
            "robot": {"base": [5, 2], "links": [5, 5, 5], "thickness": [0.4, 0.3, 0.2],
                      "joint_limits": [3, 2, 2], "self_collision": true,
                      "max_joint_velocity": [1.5, 1, 0.5], "max_joint_acceleration": 3},
            "query": {"goal": [30, 5], "start_config": [1.5, 0.1, 0.1]}}"#,
        "full.json",
    )
    .unwrap();
    same_scene(&ron, &json);
    assert!(json.robot().self_collision() && json.robot().has_thickness());
    assert_eq!(json.robot().max_velocity(2), 0.5);
    assert_eq!(json.robot().max_acceleration(1), 3.0);
}

/// The one line of `e`, asserted to name `file:line:col:` and each needle.
fn assert_error(e: &SceneError, file: &str, line: usize, col: usize, needles: &[&str]) {
    let text = e.to_string();
    let place = format!("{file}:{line}:{col}: ");
    assert!(text.starts_with(&place), "expected {place} in {text}");
    for n in needles {
        assert!(text.contains(n), "expected {n:?} in {text}");
    }
}

#[test]
fn malformed_json_names_the_place_and_the_assumed_format() {
    let text = "{\"name\": \"x\",\n \"workspace\": {\"width\": 40 \"height\": 30}}";
    let e = Scene::parse_json(text, "bad.json").unwrap_err();
    assert_error(
        &e,
        "bad.json",
        2,
        28,
        &["invalid JSON", "expected", "read as JSON"],
    );
    // Truncated text.
    let e = Scene::parse_json("{\"name\": \"x\",\n \"workspace\": {", "cut.json").unwrap_err();
    assert_error(&e, "cut.json", 2, 15, &["invalid JSON", "EOF"]);
}

#[test]
fn a_json_file_says_it_was_read_as_json_by_its_name() {
    let dir = std::env::temp_dir().join(format!("hgpp-json-scenes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("scene.JSON");
    std::fs::write(&json, "{\"name\": 1}").unwrap();
    let e = Scene::load(&json).unwrap_err();
    assert_error(
        &e,
        &json.display().to_string(),
        1,
        10,
        &[
            "invalid type: integer `1`, expected a string",
            "the file name ends in .json",
        ],
    );
    // The same JSON text in a file without the extension is read as RON, and says so.
    let ron = dir.join("scene.ron");
    std::fs::write(&ron, "{\"name\": 1}").unwrap();
    let e = Scene::load(&ron).unwrap_err();
    assert!(e.to_string().contains("read as RON"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn wrong_json_types_name_the_value() {
    // A link length given as a string.
    let text = WITH_NULLS.replace("\"links\": [5, 5, 5]", "\"links\": [5, \"5\", 5]");
    let e = Scene::parse_json(&text, "t.json").unwrap_err();
    assert_error(
        &e,
        "t.json",
        3,
        41,
        &["invalid type: string \"5\", expected f64"],
    );
    // A point with three coordinates.
    let text = WITH_NULLS.replace("\"base\": [5, 2]", "\"base\": [5, 2, 1]");
    let e = Scene::parse_json(&text, "t.json").unwrap_err();
    assert_error(
        &e,
        "t.json",
        3,
        20,
        &["invalid length 3, expected a point [x, y]"],
    );
    // An unknown field.
    let text = WITH_NULLS.replace("\"self_collision\"", "\"selfcollision\"");
    let e = Scene::parse_json(&text, "t.json").unwrap_err();
    assert!(
        e.to_string().contains("unknown field `selfcollision`"),
        "{e}"
    );
    // A missing field.
    let e = Scene::parse_json("{\"name\": \"x\"}", "m.json").unwrap_err();
    assert_error(&e, "m.json", 1, 1, &["missing field `workspace`"]);
}

#[test]
fn an_invalid_polygon_in_json_names_the_obstacle_and_vertex_where_it_is() {
    // A bow tie: edges 0 and 2 cross.
    let text = WITH_NULLS.replace(
        "[[10, 10], [20, 10], [20, 20], [10, 20]]",
        "[[10, 10], [20, 20], [20, 10], [10, 20]]",
    );
    let e = Scene::parse_json(&text, "p.json").unwrap_err();
    assert_eq!(e.problems.len(), 1, "{e}");
    let s = e.to_string();
    assert!(s.starts_with("p.json:2:"), "{s}");
    assert!(
        s.contains("obstacle 0") && s.contains("invalid polygon"),
        "{s}"
    );
    // An obstacle outside the workspace, on its own line.
    let text = WITH_NULLS.replace(
        "[[10, 10], [20, 10], [20, 20], [10, 20]]",
        "[[10, 10], [20, 10],\n   [20, 99], [10, 20]]",
    );
    let e = Scene::parse_json(&text, "o.json").unwrap_err();
    assert_error(
        &e,
        "o.json",
        3,
        4,
        &["obstacle 0, vertex 2", "outside the workspace"],
    );
}

#[test]
fn hostile_json_texts_are_errors_not_panics() {
    for text in [
        "",
        "null",
        "[]",
        "{",
        "\"",
        "{\"name\": \"\\u0000\"}",
        &"[".repeat(100_000),
        &format!("{{\"name\": {}}}", "[".repeat(10_000)),
        "{\"name\": \"x\", \"workspace\": {\"width\": 1e999, \"height\": -0}}",
        "{\"name\": \"x\", \"workspace\": {\"width\": NaN, \"height\": 1}}",
    ] {
        let e = Scene::parse_json(text, "h.json").unwrap_err();
        assert!(e.to_string().starts_with("h.json:"), "{e}");
    }
}
