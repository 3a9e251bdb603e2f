//! Issue 20, "wrong answers and messages": every error names its file or
//! option (item 18), a byte-order mark is accepted (19), scene and query
//! checks (20), numbers printed compactly (22), and a goal within the goal
//! tolerance beyond the reach is planned (23). Each test is named after the
//! item it pins.

use std::io::Write;
use std::path::{Path, PathBuf};

use geometry::Point;
use hgpp_tests::{hgpp, plan_configurations, root, scene, temp_dir};
use serde_json::Value;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A one-query task on narrow-passage and a catalogue of one module, whose
/// only assembly is out of reach: `assemble` on them is quick.
fn tiny_inputs(dir: &Path) -> (PathBuf, PathBuf) {
    let task = dir.join("task.ron");
    std::fs::write(
        &task,
        format!(
            "(scene: {:?}, queries: [(start: (8.0, 30.0), goal: (46.0, 26.5))], required_success: 1.0)",
            s(&scene("narrow-passage"))
        ),
    )
    .unwrap();
    let catalogue = dir.join("catalogue.ron");
    std::fs::write(
        &catalogue,
        "(modules: [(name: \"short\", length: 5.0, cost: 1.0)], min_modules: 1, max_modules: 1)",
    )
    .unwrap();
    (task, catalogue)
}

/// Standard output that is full, as `> /dev/full` makes it.
struct FullDisk;

impl Write for FullDisk {
    fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
        Err(std::io::Error::from_raw_os_error(28))
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Err(std::io::Error::from_raw_os_error(28))
    }
}

#[test]
fn item18_a_full_disk_names_what_could_not_be_written() {
    // Standard output on a full disk: `hgpp check SCENE > /dev/full`.
    let mut err = Vec::new();
    let np = scene("narrow-passage");
    let status = hgpp_cli::run(["hgpp", "check", s(&np)], &mut FullDisk, &mut err);
    let err = String::from_utf8(err).unwrap();
    assert_eq!(status, 1, "{err}");
    assert!(
        err.contains("cannot write standard output") && err.contains("No space left on device"),
        "{err}"
    );
    // A file on a full disk: /dev/full given as the output.
    for args in [
        vec!["render", s(&np), "-o", "/dev/full"],
        vec!["plan", s(&np), "--svg", "/dev/full", "--time-limit", "5"],
    ] {
        let out = hgpp(&args);
        assert_eq!(out.status, 1, "{args:?}: {}", out.stderr);
        assert!(
            out.stderr.contains("cannot write /dev/full")
                && out.stderr.contains("No space left on device"),
            "{args:?}: {}",
            out.stderr
        );
    }
}

#[test]
fn item18_an_output_that_cannot_be_a_folder_names_it_and_the_problem() {
    let dir = temp_dir("item18_folders");
    let (task, catalogue) = tiny_inputs(&dir);
    let file = dir.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let assemble = |out: &Path| {
        hgpp(&[
            "assemble",
            s(&task),
            "--catalogue",
            s(&catalogue),
            "--out",
            s(out),
        ])
    };
    // An output path under a regular file (also what a read-only folder
    // is made of when the tests run as root, where permissions do not bite).
    let under = file.join("x.svg");
    let out = hgpp(&["render", s(&scene("narrow-passage")), "-o", s(&under)]);
    assert_eq!(out.status, 1);
    assert!(
        out.stderr
            .contains(&format!("{} exists and is not a folder", file.display())),
        "{}",
        out.stderr
    );
    let out = assemble(&file.join("out"));
    assert_eq!(out.status, 1);
    assert!(
        out.stderr
            .contains(&format!("{} exists and is not a folder", file.display())),
        "{}",
        out.stderr
    );
    // `--out` a device: /dev/full is no folder.
    let out = assemble(Path::new("/dev/full"));
    assert_eq!(out.status, 1);
    assert!(
        out.stderr.contains("/dev/full exists and is not a folder"),
        "{}",
        out.stderr
    );
    // `--out /proc/self/fd`: the file that cannot be written is named.
    let out = assemble(Path::new("/proc/self/fd"));
    assert_eq!(out.status, 1);
    assert!(
        // The lock is the first file written there.
        out.stderr.contains("cannot write /proc/self/fd/run.lock"),
        "{}",
        out.stderr
    );
    // assemblies.jsonl a folder.
    let jd = dir.join("records-a-folder");
    std::fs::create_dir_all(jd.join("assemblies.jsonl")).unwrap();
    let out = assemble(&jd);
    assert_eq!(out.status, 1);
    assert!(
        out.stderr.contains(&format!(
            "cannot read {}",
            jd.join("assemblies.jsonl").display()
        )) && out.stderr.contains("Is a directory"),
        "{}",
        out.stderr
    );
    // merge-assemblies --out a file.
    let run = dir.join("run");
    let done = assemble(&run);
    assert_eq!(done.status, 0, "{}", done.stderr);
    let out = hgpp(&["merge-assemblies", s(&run), "--out", s(&file)]);
    assert_eq!(out.status, 1, "{}", out.stderr);
    assert!(
        out.stderr
            .contains(&format!("cannot create {}", file.display()))
            && out.stderr.contains("exists and is not a folder"),
        "{}",
        out.stderr
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");
    // A read-only folder, where permissions bite (not as root).
    let ro = dir.join("read-only");
    std::fs::create_dir_all(&ro).unwrap();
    let mut perms = std::fs::metadata(&ro).unwrap().permissions();
    perms.set_readonly(true);
    std::fs::set_permissions(&ro, perms.clone()).unwrap();
    if std::fs::write(ro.join("probe"), "").is_ok() {
        eprintln!("skipping the read-only folder: running as root, permissions do not bite");
    } else {
        let target = ro.join("x.svg");
        let out = hgpp(&["render", s(&scene("narrow-passage")), "-o", s(&target)]);
        assert_eq!(out.status, 1);
        assert!(
            out.stderr
                .contains(&format!("cannot write {}", target.display()))
                && out.stderr.contains("Permission denied"),
            "{}",
            out.stderr
        );
    }
    #[allow(clippy::permissions_set_readonly_false)]
    perms.set_readonly(false);
    std::fs::set_permissions(&ro, perms).unwrap();
}

/// `text` with a UTF-8 byte-order mark in front.
fn with_bom(text: &str) -> String {
    format!("\u{feff}{text}")
}

#[test]
fn item19_a_file_that_starts_with_a_byte_order_mark_is_accepted() {
    let dir = temp_dir("item19_bom");
    // Scenes, RON and JSON.
    for name in ["narrow-passage.ron", "large-obstacle.json"] {
        let text = std::fs::read_to_string(root().join("scenes").join(name)).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, with_bom(&text)).unwrap();
        let out = hgpp(&["check", s(&path)]);
        assert_eq!(out.status, 0, "{name}: {}", out.stderr);
        let plain = hgpp(&["check", s(&root().join("scenes").join(name))]);
        assert_eq!(
            out.stdout.lines().skip(1).collect::<Vec<_>>(),
            plain.stdout.lines().skip(1).collect::<Vec<_>>(),
            "{name}: the same scene"
        );
    }
    // A problem in a file with a mark is placed as in the editor: the mark
    // counts for no column.
    let text = std::fs::read_to_string(scene("narrow-passage"))
        .unwrap()
        .replace("links: [8.0, 8.0,", "links: [-8.0, 8.0,");
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, with_bom(&text)).unwrap();
    let plain = dir.join("bad-plain.ron");
    std::fs::write(&plain, &text).unwrap();
    let (a, b) = (hgpp(&["check", s(&bad)]), hgpp(&["check", s(&plain)]));
    assert_eq!(a.status, 1);
    let place = |e: &str, file: &Path| {
        let name = format!("{}:", file.display());
        e.lines()
            .find_map(|l| {
                l.strip_prefix(&name)
                    .map(|r| r.split(' ').next().unwrap().to_owned())
            })
            .unwrap_or_else(|| panic!("no place in {e}"))
    };
    assert_eq!(place(&a.stderr, &bad), place(&b.stderr, &plain));
    assert!(a.stderr.contains("link 0"), "{}", a.stderr);
    // A task and a catalogue.
    let (task, catalogue) = tiny_inputs(&dir);
    for f in [&task, &catalogue] {
        let t = std::fs::read_to_string(f).unwrap();
        std::fs::write(f, with_bom(&t)).unwrap();
    }
    let out = hgpp(&[
        "assemble",
        s(&task),
        "--catalogue",
        s(&catalogue),
        "--out",
        s(&dir.join("run")),
        "--json",
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let summary: Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(summary["assemblies"], 1, "{summary}");
    // A plan file for `hgpp verify`.
    let np = scene("narrow-passage");
    let plan = hgpp(&["plan", s(&np), "--json"]);
    assert_eq!(plan.status, 0, "{}", plan.stderr);
    let plan_file = dir.join("plan.json");
    std::fs::write(&plan_file, with_bom(&plan.stdout)).unwrap();
    let out = hgpp(&["verify", s(&np), s(&plan_file)]);
    assert_eq!(out.status, 0, "{}{}", out.stdout, out.stderr);
}

/// narrow-passage with its robot line or query line replaced.
fn narrow_passage_with(dir: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(scene("narrow-passage")).unwrap();
    assert!(text.contains(from));
    let path = dir.join(name);
    std::fs::write(&path, text.replace(from, to)).unwrap();
    path
}

const LINKS: &str = "links: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0]";
const QUERY: &str = "query: Some((start: (8.0, 30.0), goal: (46.0, 26.5))),";

#[test]
fn item20_empty_width_and_limit_lists_are_refused_with_their_place() {
    let dir = temp_dir("item20_empty_lists");
    for field in ["thickness", "joint_limits"] {
        let path = narrow_passage_with(
            &dir,
            &format!("{field}.ron"),
            LINKS,
            &format!("{LINKS}, {field}: Some([])"),
        );
        let out = hgpp(&["check", s(&path)]);
        assert_eq!(out.status, 1, "{field}: {}", out.stdout);
        // The place is the list's: line 13, the column of `Some`.
        let line = std::fs::read_to_string(&path)
            .unwrap()
            .lines()
            .nth(12)
            .unwrap()
            .to_owned();
        let col = line.find(&format!("{field}: Some")).unwrap() + field.len() + 3;
        assert!(
            out.stderr
                .contains(&format!("{}:13:{col}:", path.display()))
                && out.stderr.contains(&format!("0 values in {field}")),
            "{field}: {}",
            out.stderr
        );
    }
}

#[test]
fn item20_a_start_configuration_names_the_angle_that_is_not_finite() {
    let dir = temp_dir("item20_nan");
    let path = narrow_passage_with(
        &dir,
        "nan.ron",
        QUERY,
        "query: Some((start_config: Some([1.0, 0.5, NaN, 0.0, 0.0, 0.0]), goal: (46.0, 26.5))),",
    );
    let out = hgpp(&["check", s(&path)]);
    assert_eq!(out.status, 1);
    assert!(
        out.stderr.contains("joint 2's start angle is not finite"),
        "{}",
        out.stderr
    );
    assert!(!out.stderr.contains("found 6"), "{}", out.stderr);
}

#[test]
fn item20_huge_start_angles_follow_one_rule_in_a_scene_and_on_the_command_line() {
    let dir = temp_dir("item20_huge");
    let huge = "1e300, 0.5, 0.0, 0.0, 0.0, 0.0";
    let path = narrow_passage_with(
        &dir,
        "huge.ron",
        QUERY,
        &format!("query: Some((start_config: Some([{huge}]), goal: (46.0, 26.5))),"),
    );
    let out = hgpp(&["check", s(&path)]);
    assert_eq!(out.status, 1);
    let rule = "start angles are at most 1000000 rad either way";
    assert!(
        out.stderr.contains("joint 0's start angle is 1e300") && out.stderr.contains(rule),
        "{}",
        out.stderr
    );
    let out = hgpp(&[
        "plan",
        s(&scene("narrow-passage")),
        "--start-config",
        &huge.replace(' ', ""),
    ]);
    assert_eq!(out.status, 2, "{}{}", out.stdout, out.stderr);
    assert!(out.stderr.contains(rule), "{}", out.stderr);
    // Angles within the rule are taken in both: a known free start, its
    // first joint a turn further round.
    let turns = "8.346364411214071,2.239362482528437,-2.5609358072084336,0.6979662288309757,-0.4735692155775801,-0.5860818346401956";
    let scene_ok = narrow_passage_with(
        &dir,
        "turns.ron",
        QUERY,
        &format!("query: Some((start_config: Some([{turns}]), goal: (46.0, 26.5))),"),
    );
    let out = hgpp(&["check", s(&scene_ok)]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let out = hgpp(&["plan", s(&scene_ok), "--json", "--start-config", turns]);
    assert_eq!(out.status, 0, "{}", out.stderr);
}

#[test]
fn item20_start_config_with_start_or_with_the_paper_planner_is_a_usage_error() {
    let np = scene("narrow-passage");
    let q = "2.0631791040344853,2.239362482528437,-2.5609358072084336,0.6979662288309757,-0.4735692155775801,-0.5860818346401956";
    let out = hgpp(&["plan", s(&np), "--start", "8,30", "--start-config", q]);
    assert_eq!(out.status, 2, "{}{}", out.stdout, out.stderr);
    assert!(
        out.stderr.contains("--start") && out.stderr.contains("--start-config"),
        "{}",
        out.stderr
    );
    let out = hgpp(&["plan", s(&np), "--planner", "paper", "--start-config", q]);
    assert_eq!(out.status, 2, "{}{}", out.stdout, out.stderr);
    assert!(
        out.stderr
            .contains("--start-config does not apply to --planner paper"),
        "{}",
        out.stderr
    );
}

/// Whether `text` holds a run of `n` digits (a number printed in full).
fn has_digit_run(text: &str, n: usize) -> bool {
    text.as_bytes()
        .split(|b| !b.is_ascii_digit())
        .any(|run| run.len() >= n)
}

#[test]
fn item22_numbers_in_error_messages_are_printed_compactly() {
    let dir = temp_dir("item22_numbers");
    let (task, catalogue) = tiny_inputs(&dir);
    let mut cases: Vec<(Vec<String>, &str)> = Vec::new();
    // A catalogue: length, cost, joint limit and thickness.
    for (field, value) in [
        ("length: 5.0", "length: 1e300"),
        ("cost: 1.0", "cost: 1e300"),
        ("cost: 1.0", "cost: 1.0, joint_limit: Some(-1e300)"),
        ("cost: 1.0", "cost: 1.0, thickness: Some(1e300)"),
    ] {
        let t = std::fs::read_to_string(&catalogue)
            .unwrap()
            .replace(field, value);
        let c = dir.join(format!("catalogue-{}.ron", cases.len()));
        std::fs::write(&c, t).unwrap();
        cases.push((
            [
                "assemble",
                s(&task),
                "--catalogue",
                s(&c),
                "--out",
                s(&dir.join("o")),
            ]
            .map(String::from)
            .to_vec(),
            "e300",
        ));
    }
    // A task: required success and time limit.
    for value in [
        "required_success: 1e300",
        "required_success: 1.0, time_limit: Some(1e300)",
    ] {
        let t = std::fs::read_to_string(&task)
            .unwrap()
            .replace("required_success: 1.0", value);
        let f = dir.join(format!("task-{}.ron", cases.len()));
        std::fs::write(&f, t).unwrap();
        cases.push((
            [
                "assemble",
                s(&f),
                "--catalogue",
                s(&catalogue),
                "--out",
                s(&dir.join("o")),
            ]
            .map(String::from)
            .to_vec(),
            "e300",
        ));
    }
    // The command line's mutation rates.
    let np = scene("narrow-passage");
    cases.push((
        ["plan", s(&np), "--rates", "1e300,0.5"]
            .map(String::from)
            .to_vec(),
        "1e300",
    ));
    // A path for `hgpp verify` with a huge angle, and one beyond a limit.
    let path = dir.join("path.txt");
    std::fs::write(&path, "1e300 0 0 0 0 0\n").unwrap();
    cases.push((
        ["verify", s(&np), s(&path)].map(String::from).to_vec(),
        "1e300",
    ));
    for (args, needle) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = hgpp(&args);
        assert_ne!(out.status, 0, "{args:?}");
        // `verify` says its failure on stdout, the others on stderr.
        let said = format!("{}{}", out.stdout, out.stderr);
        assert!(
            said.contains(needle) && !has_digit_run(&said, 20),
            "{args:?}: {said}"
        );
    }
}

/// The end effector of relative angles `q` from `base` (forward kinematics
/// written out here, independently of the scene crate's).
fn end_effector(base: Point, links: &[f64], q: &[f64]) -> Point {
    let (mut p, mut heading) = (base, 0.0f64);
    for (l, a) in links.iter().zip(q) {
        heading += a;
        p = Point::new(p.x + l * heading.cos(), p.y + l * heading.sin());
    }
    p
}

#[test]
fn item23_a_goal_within_the_tolerance_beyond_the_reach_is_planned() {
    // narrow-passage's arm reaches 48 from (24, 2); straight up is free.
    let np = scene("narrow-passage");
    let base = Point::new(24.0, 2.0);
    let goal = Point::new(24.0, 50.025);
    assert!((goal - base).norm() > 48.0);
    let out = hgpp(&["plan", s(&np), "--goal", "24,50.025", "--json"]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let plan: Value = serde_json::from_str(&out.stdout).unwrap();
    let configs = plan_configurations(&plan);
    let last = configs.last().unwrap();
    let tip = end_effector(base, &[8.0; 6], last);
    assert!(
        (tip - goal).norm() <= 0.1,
        "ends {} from the goal",
        (tip - goal).norm()
    );
    // The whole plan passes the independent re-check (every motion certified
    // and sampled, the end within the 0.1 tolerance of the goal).
    let dir = temp_dir("item23_reach");
    let file = dir.join("plan.json");
    std::fs::write(&file, &out.stdout).unwrap();
    let v = hgpp(&[
        "verify",
        s(&np),
        s(&file),
        "--start",
        "8,30",
        "--goal",
        "24,50.025",
    ]);
    assert_eq!(v.status, 0, "{}{}", v.stdout, v.stderr);
    // Beyond reach plus tolerance, it is out of reach, and said so.
    let out = hgpp(&["plan", s(&np), "--goal", "24,50.2"]);
    assert_eq!(out.status, 1, "{}", out.stdout);
    assert!(
        out.stderr
            .contains("the goal is out of reach: it is 48.2 from the base")
            && out.stderr.contains("within 0.1"),
        "{}",
        out.stderr
    );
}
