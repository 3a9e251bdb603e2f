//! The robot's speed and acceleration limits in scene files: one number or
//! one per joint, and every bad value reported at its line and column.

use scene::{DEFAULT_MAX_JOINT_VELOCITY, Scene};

fn scene_with(robot_extra: &str) -> String {
    format!(
        "(\n    name: \"rates\",\n    workspace: (width: 10.0, height: 10.0),\n    robot: (\n        base: (5.0, 5.0),\n        links: [1.0, 1.0, 1.0],\n{robot_extra}\n    ),\n)\n"
    )
}

#[test]
fn rates_are_one_number_or_one_per_joint() {
    let text = scene_with(
        "        max_joint_velocity: 0.5,\n        max_joint_acceleration: [1.0, 2, 3.0],",
    );
    let scene = Scene::parse(&text, "rates.ron").unwrap();
    let r = scene.robot();
    assert_eq!(
        (0..3).map(|k| r.max_velocity(k)).collect::<Vec<_>>(),
        [0.5; 3]
    );
    assert_eq!(
        (0..3).map(|k| r.max_acceleration(k)).collect::<Vec<_>>(),
        [1.0, 2.0, 3.0]
    );
    let plain = Scene::parse(&scene_with(""), "plain.ron").unwrap();
    assert_eq!(plain.robot().max_velocity(2), DEFAULT_MAX_JOINT_VELOCITY);
}

#[test]
fn non_positive_or_non_finite_rates_are_errors_at_their_line_and_column() {
    let text = scene_with(
        "        max_joint_velocity: -1.0,\n        max_joint_acceleration: [1.0, 0.0, inf],",
    );
    let e = Scene::parse(&text, "bad.ron").unwrap_err().to_string();
    let lines: Vec<&str> = e.lines().collect();
    assert_eq!(lines.len(), 3, "{e}");
    assert_eq!(
        lines[0],
        "bad.ron:7:29: every joint: max_joint_velocity must be positive and finite, found -1"
    );
    assert_eq!(
        lines[1],
        "bad.ron:8:39: joint 1: max_joint_acceleration must be positive and finite, found 0"
    );
    assert!(lines[2].starts_with("bad.ron:8:44: joint 2: "), "{e}");
    let text = scene_with("        max_joint_velocity: [1.0, 2.0],");
    let e = Scene::parse(&text, "count.ron").unwrap_err().to_string();
    assert!(
        e.starts_with("count.ron:7:29: the robot has 3 joints but 2 values in max_joint_velocity"),
        "{e}"
    );
}
