//! Shared helpers for hgpp's end-to-end tests (the tests are in `tests/`).
//!
//! [`hgpp`] runs the command line in process, through the same `run` function
//! the binary calls, and captures its exit status and both streams.

use std::path::{Path, PathBuf};

/// What one `hgpp` invocation produced.
#[derive(Debug)]
pub struct Outcome {
    /// Exit status.
    pub status: u8,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

/// Runs `hgpp ARGS...`.
pub fn hgpp(args: &[&str]) -> Outcome {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let argv = std::iter::once("hgpp").chain(args.iter().copied());
    let status = hgpp_cli::run(argv, &mut out, &mut err);
    Outcome {
        status,
        stdout: String::from_utf8_lossy(&out).into_owned(),
        stderr: String::from_utf8_lossy(&err).into_owned(),
    }
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ is inside the workspace")
        .to_path_buf()
}

/// A bundled scene file by name, e.g. `scene("narrow-passage")`.
pub fn scene(name: &str) -> PathBuf {
    fixtures::scene_file(name)
}

/// A fresh temporary directory for one test (under target/, removed first).
pub fn temp_dir(test: &str) -> PathBuf {
    let dir = root().join("target/e2e-tmp").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create temp dir");
    dir
}

/// The `configurations` of a plan printed by `hgpp plan --json`, as
/// joint-angle lists.
pub fn plan_configurations(plan: &serde_json::Value) -> Vec<Vec<f64>> {
    plan["configurations"]
        .as_array()
        .expect("a plan has configurations")
        .iter()
        .map(|c| {
            c.as_array()
                .expect("a configuration is a list")
                .iter()
                .map(|a| a.as_f64().expect("an angle is a number"))
                .collect()
        })
        .collect()
}

/// Writes a scene file of `obstacles` in `workspace` with the RON texts of
/// `robot` and `query`, in the test's folder; its path.
pub fn write_scene(
    test: &str,
    workspace: &geometry::Workspace,
    obstacles: &[geometry::Polygon],
    robot: &str,
    query: &str,
) -> std::path::PathBuf {
    let mut text = format!(
        "(name: \"{test}\", workspace: (width: {}, height: {}), obstacles: [",
        workspace.width, workspace.height
    );
    for o in obstacles {
        text.push('[');
        for v in o.vertices() {
            text.push_str(&format!("({}, {}),", v.x, v.y));
        }
        text.push_str("],");
    }
    text.push_str(&format!("], robot: {robot}, query: {query})"));
    let file = temp_dir(test).join("scene.ron");
    std::fs::write(&file, text).unwrap();
    file
}
