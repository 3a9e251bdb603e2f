//! Issue 20 items 9 to 11: the assembly search's preparation (building the
//! global planner, drawing random queries, the class searches) has its own
//! bound and reports its progress, and a catalogue whose assemblies would
//! not fit in memory is refused on loading. The bound is the product's
//! promise, so it is asserted with a margin far above any machine's
//! jitter; the speed is not.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use evaluate::assembly::{Catalogue, PrepareError, PrepareStep, PreparedTask, Task};

/// An empty folder of its own for test `name`.
fn folder(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("assembly-limits")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(path: &Path, text: &str) -> PathBuf {
    std::fs::write(path, text).unwrap();
    path.to_path_buf()
}

/// The example catalogue (three modules, 4 to 6 of them).
fn example_catalogue() -> Catalogue {
    Catalogue::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/assembly/catalogue.ron"
    ))
    .unwrap()
}

/// Prepares `task` with `limit`, recording the steps; the result, the
/// steps and how long it took.
fn prepare(
    task: &Task,
    catalogue: &Catalogue,
    limit: Duration,
) -> (
    Result<Vec<planner::Query>, PrepareError>,
    Vec<PrepareStep>,
    Duration,
) {
    let mut steps = Vec::new();
    let t0 = Instant::now();
    let prepared = PreparedTask::prepare(task, catalogue, limit, &mut |s| steps.push(s));
    (prepared.map(|p| p.queries), steps, t0.elapsed())
}

#[test]
fn assemble_preparation_of_a_huge_polygon_keeps_its_own_bound() {
    // A scene of one 10⁴-vertex polygon: building its global planner took
    // minutes, which the task's per-query time_limit did not cover.
    let d = folder("huge-polygon");
    let n = 10_000;
    let vertices: Vec<String> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let r = if k % 2 == 0 { 12.0 } else { 10.0 };
            format!("({:.9}, {:.9})", 33.5 + r * a.cos(), 26.5 + r * a.sin())
        })
        .collect();
    let scene = write(
        &d.join("scene.ron"),
        &format!(
            "(name: \"star\", workspace: (width: 67.0, height: 53.0), obstacles: [[{}]], \
             robot: (base: (5.0, 5.0), links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0]))",
            vertices.join(", ")
        ),
    );
    let task = write(
        &d.join("task.ron"),
        &format!(
            "(scene: {:?}, queries: [(start: (5.0, 45.0), goal: (45.0, 5.0))], required_success: 1.0, time_limit: Some(1.0))",
            scene.display().to_string()
        ),
    );
    let task = Task::load(&task).unwrap();
    let limit = Duration::from_millis(300);
    let (prepared, steps, took) = prepare(&task, &example_catalogue(), limit);
    assert!(
        matches!(
            prepared,
            Err(PrepareError::TimeLimit {
                step: "building the global planner",
                ..
            })
        ),
        "{prepared:?}"
    );
    assert_eq!(steps, [PrepareStep::GlobalPlanner]);
    assert!(
        took < limit + Duration::from_secs(2),
        "a {limit:?} bound took {took:?}"
    );
}

#[test]
fn drawing_10000_random_queries_reports_progress_and_keeps_the_bound() {
    let d = folder("random-queries");
    let task = write(
        &d.join("task.ron"),
        &format!(
            "(scene: {:?}, queries: [], random_queries: Some((count: 10000, seed: 1)), required_success: 1.0)",
            fixtures::scene_file("narrow-passage").display().to_string()
        ),
    );
    let task = Task::load(&task).unwrap();
    let limit = Duration::from_millis(1500);
    let (prepared, steps, took) = prepare(&task, &example_catalogue(), limit);
    assert!(
        matches!(
            prepared,
            Err(PrepareError::TimeLimit {
                step: "drawing the random queries",
                ..
            })
        ),
        "{prepared:?}"
    );
    assert!(
        took < limit + Duration::from_secs(2),
        "a {limit:?} bound took {took:?}"
    );
    // The build, then every query as it begins, from the first, in order.
    assert_eq!(steps[0], PrepareStep::GlobalPlanner);
    let drawn: Vec<usize> = steps[1..]
        .iter()
        .map(|s| match *s {
            PrepareStep::RandomQueries {
                drawn,
                total: 10000,
            } => drawn,
            other => panic!("unexpected step {other:?}"),
        })
        .collect();
    assert!(drawn.len() >= 2, "{steps:?}");
    assert!(drawn.iter().enumerate().all(|(k, &n)| n == k), "{drawn:?}");
}

#[test]
fn a_bound_that_is_not_reached_changes_no_preparation() {
    let task = Task::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/assembly/task.ron"
    ))
    .unwrap();
    let catalogue = example_catalogue();
    let unbounded = PreparedTask::new(&task, &catalogue).unwrap().queries;
    let (bounded, steps, _) = prepare(&task, &catalogue, Duration::from_secs(3600));
    assert_eq!(bounded.unwrap(), unbounded);
    // 1 + 4 queries, three class searches each.
    assert_eq!(unbounded.len(), 5);
    assert_eq!(
        steps.last(),
        Some(&PrepareStep::ClassSearches {
            done: 15,
            total: 15
        })
    );
}

/// Sequences of `len` modules of which at most `b` are the capped one.
fn sequences(len: u64, b: u64) -> u64 {
    // C(len, k) for k = 0..=b, in exact integers.
    (0..=b)
        .map(|k| (0..k).fold(1u64, |c, i| c * (len - i) / (i + 1)))
        .sum()
}

#[test]
fn a_catalogue_of_1914133_assemblies_of_62_to_64_modules_is_refused_not_out_of_memory() {
    let text = "(modules: [(name: \"a\", length: 1.0, cost: 1.0), \
                (name: \"b\", length: 1.0, cost: 2.0, max_count: Some(4))], \
                min_modules: 62, max_modules: 64)";
    // Under the assembly cap, far over the memory the search would take.
    let assemblies: u64 = (62..=64).map(|len| sequences(len, 4)).sum();
    assert_eq!(assemblies, 1_914_133);
    assert!(assemblies < evaluate::assembly::inputs::MAX_ASSEMBLIES as u64);
    assert!(assemblies * 62 > evaluate::assembly::inputs::MAX_ASSEMBLY_MODULES as u64);
    let e = Catalogue::parse(text, "huge.ron").unwrap_err().to_string();
    assert!(e.starts_with("huge.ron:1:"), "{e}");
    assert!(e.contains("1914133 assemblies"), "{e}");
    assert!(e.contains("memory"), "{e}");
    assert!(e.contains("max_count"), "{e}");
    // The same modules to 8 modules are a few hundred assemblies: accepted.
    let small = text.replace(
        "min_modules: 62, max_modules: 64",
        "min_modules: 6, max_modules: 8",
    );
    assert!(Catalogue::parse(&small, "small.ron").is_ok());
}
