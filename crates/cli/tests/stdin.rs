//! `-` as a scene path reads standard input (the binary itself, as a shell
//! pipeline runs it).

use std::io::Write;
use std::process::{Command, Stdio};

/// Runs the `hgpp` binary with `args`, `input` on its standard input.
fn hgpp_with_stdin(args: &[&str], input: &str) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hgpp"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("hgpp runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn bundled(file: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../scenes/{file}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn a_dash_reads_a_json_or_ron_scene_from_standard_input() {
    for file in ["large-obstacle.json", "large-obstacle.ron"] {
        let (status, out, err) = hgpp_with_stdin(&["check", "-"], &bundled(file));
        assert_eq!(status, 0, "{file}: {err}");
        assert!(out.contains("name       large-obstacle"), "{out}");
        assert!(out.contains("obstacles  3 (12 vertices)"), "{out}");
    }
}

#[test]
fn a_bad_scene_on_standard_input_is_named_and_placed() {
    let (status, _, err) = hgpp_with_stdin(&["check", "-"], "{\n \"name\": 1}");
    assert_eq!(status, 1, "{err}");
    assert!(
        err.contains("<stdin>:2:10: invalid type: integer `1`, expected a string"),
        "{err}"
    );
    assert!(
        err.contains("read as JSON: standard input starts with `{`"),
        "{err}"
    );
}

#[test]
fn help_says_a_dash_reads_standard_input() {
    let out = Command::new(env!("CARGO_BIN_EXE_hgpp"))
        .args(["plan", "--help"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("`-` reads standard input"), "{text}");
    assert!(text.contains("JSON if the name ends in .json"), "{text}");
}
