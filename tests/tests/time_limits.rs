//! Issue 20 item 7: `--time-limit` with thick links. The start's inverse
//! kinematics (3000 sampled attempts, 100 CCD restarts) and the paper's
//! local planner ran unwatched, and a 0.05 s limit took 1.4 s. The limit
//! is the product's promise, so the test asserts it, at the issue's
//! criterion (20% + 50 ms) for the planners and with a wider margin for
//! loading (the figures are in docs/performance.md); the speed is not
//! asserted.

use std::time::{Duration, Instant};

use hgpp_tests::{hgpp, scene, temp_dir};

/// narrow-passage with every link `width` wide.
fn thick_scene(test: &str, width: f64) -> String {
    let text = std::fs::read_to_string(scene("narrow-passage")).unwrap();
    let links = "links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0])";
    assert!(text.contains(links));
    let widths = vec![width.to_string(); 6].join(", ");
    let thick = text.replace(
        links,
        &format!("links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0], thickness: Some([{widths}]))"),
    );
    let path = temp_dir(test).join("thick.ron");
    std::fs::write(&path, thick).unwrap();
    path.to_str().unwrap().to_owned()
}

#[test]
fn thick_links_time_limit_is_kept_by_every_planner() {
    let file = thick_scene("thick_links_time_limit", 3.5);
    let checked = hgpp(&["check", &file]);
    assert_eq!(checked.status, 0, "{}", checked.stderr);
    assert!(
        checked.stdout.contains("link widths 3.5"),
        "{}",
        checked.stdout
    );
    let limit = 0.05;
    for planner in ["hgpp", "paper", "rrt-connect"] {
        for seed in ["1", "2", "3"] {
            let t0 = Instant::now();
            let out = hgpp(&[
                "plan",
                &file,
                "--planner",
                planner,
                "--seed",
                seed,
                "--time-limit",
                &limit.to_string(),
                "--json",
            ]);
            let took = t0.elapsed();
            // Solved (0) or not (3), never a crash.
            assert!(
                out.status == 0 || out.status == 3,
                "{planner} seed {seed}: {}",
                out.stderr
            );
            // The criterion, 20% + 50 ms: before the fix these
            // took 125 to 190 ms in the test build (1.4 s in the issue),
            // now about 49 ms.
            assert!(
                took < Duration::from_secs_f64(limit * 1.2) + Duration::from_millis(50),
                "{planner} seed {seed}: a {limit} s limit took {took:?}"
            );
        }
    }
}

/// Issue 20 item 8, loading: a scene of one polygon of 3.6·10⁵ vertices
/// (11 MB, under the 16 MiB cap) takes longer to load than a small
/// `--time-limit` (about 1 s in a release build), and the limit was looked
/// at only after it. Now `graph` and `plan` give up at the deadline while
/// the scene is still loading.
#[test]
fn item8_a_huge_scene_still_loading_keeps_the_time_limit() {
    let n = 360_000;
    let star: Vec<geometry::Point> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let r = if k % 2 == 0 { 12.0 } else { 10.0 };
            geometry::Point::new(33.5 + r * a.cos(), 26.5 + r * a.sin())
        })
        .collect();
    let file = hgpp_tests::write_scene(
        "huge_scene_loading",
        &geometry::Workspace::new(67.0, 53.0),
        &[geometry::Polygon::new(star).unwrap()],
        "(base: (3.0, 3.0), links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0])",
        "Some((start: (3.0, 40.0), goal: (60.0, 5.0)))",
    );
    let file = file.to_str().unwrap();
    for command in [
        vec!["graph", file, "--json", "--time-limit", "0.2"],
        vec!["plan", file, "--time-limit", "0.2"],
    ] {
        let t0 = Instant::now();
        let out = hgpp(&command);
        let took = t0.elapsed();
        assert_eq!(out.status, 1, "{command:?}: {}", out.stderr);
        assert!(
            out.stderr
                .contains("the time limit of 0.2 s ran out while loading the scene"),
            "{command:?}: {}",
            out.stderr
        );
        assert!(out.stderr.contains(file), "{}", out.stderr);
        // The margin is far above jitter, and below the loading time.
        assert!(
            took < Duration::from_millis(800),
            "{command:?} took {took:?}"
        );
    }
}
