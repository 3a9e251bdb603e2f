//! Issue 20, item 18: `--threads` more than the system will start names
//! the option, not only the system's "Resource temporarily unavailable".
//! The binary runs under an address-space limit (`ulimit -v`, which binds
//! root too), too small for 1024 thread stacks.

use std::process::Command;

#[test]
fn item18_threads_that_cannot_start_name_the_option() {
    let dir = std::env::temp_dir().join(format!("hgpp-threads-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/narrow-passage.ron"
    );
    let task = dir.join("task.ron");
    std::fs::write(
        &task,
        format!(
            "(scene: {scene:?}, queries: [(start: (8.0, 30.0), goal: (46.0, 26.5))], required_success: 1.0)"
        ),
    )
    .unwrap();
    let catalogue = dir.join("catalogue.ron");
    std::fs::write(
        &catalogue,
        "(modules: [(name: \"short\", length: 5.0, cost: 1.0)], min_modules: 1, max_modules: 1)",
    )
    .unwrap();
    let out = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 400000 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_hgpp"))
        .args(["assemble", task.to_str().unwrap(), "--catalogue"])
        .arg(&catalogue)
        .arg("--out")
        .arg(dir.join("out"))
        .args(["--threads", "1024"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--threads 1024: the system would not start 1024 worker threads"),
        "{stderr}"
    );
}
