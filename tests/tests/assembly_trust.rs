//! `hgpp assemble` and `hgpp merge-assemblies` trust nothing on disk
//! (issue 20): forged records, missing, tampered or corrupt run files, a
//! second run on a locked folder, outputs over inputs, planted links,
//! the required success, negative zeros, CSV injection and time limits.

use std::path::{Path, PathBuf};

use hgpp_tests::{Outcome, hgpp, root, temp_dir};
use serde_json::Value;

fn example(name: &str) -> String {
    root()
        .join("examples/assembly")
        .join(name)
        .to_str()
        .unwrap()
        .to_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `hgpp assemble TASK --catalogue CATALOGUE --out OUT EXTRA...`.
fn assemble(task: &str, catalogue: &str, out: &Path, extra: &[&str]) -> Outcome {
    let mut args = vec!["assemble", task, "--catalogue", catalogue, "--out", s(out)];
    args.extend_from_slice(extra);
    hgpp(&args)
}

/// The example task and catalogue, shard 1/7 (a small, quick run), into `out`.
fn example_shard(out: &Path, extra: &[&str]) -> Outcome {
    let mut args = vec!["--shard", "1/7"];
    args.extend_from_slice(extra);
    assemble(&example("task.ron"), &example("catalogue.ron"), out, &args)
}

fn ok(o: Outcome) -> Outcome {
    assert_eq!(o.status, 0, "{}", o.stderr);
    o
}

fn refused(o: &Outcome, status: u8, parts: &[&str]) {
    assert_eq!(o.status, status, "{}", o.stderr);
    for p in parts {
        assert!(o.stderr.contains(p), "{p:?} not in: {}", o.stderr);
    }
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn ranking(dir: &Path) -> Value {
    json(&dir.join("summary.json"))["ranking"].clone()
}

/// A copy of the run files of `from` in the new folder `to`.
fn copy_run(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for f in ["run.json", "assemblies.jsonl"] {
        std::fs::copy(from.join(f), to.join(f)).unwrap();
    }
}

/// A task in `dir` on the narrow-passage scene (its path absolute) with
/// `queries` (RON) and `extra` fields.
fn task_file(dir: &Path, name: &str, scene: &str, queries: &str, extra: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(
        &path,
        format!("(scene: {scene:?}, queries: [{queries}], required_success: 1.0, {extra})"),
    )
    .unwrap();
    path
}

fn narrow_passage() -> String {
    root()
        .join("scenes/narrow-passage.ron")
        .to_str()
        .unwrap()
        .to_owned()
}

/// A query close to the base of the narrow passage (24, 2), between its
/// obstacles: any arm of four 5-long links solves it.
const EASY_QUERY: &str = "(start: (22.0, 14.0), goal: (26.0, 14.0))";

/// A catalogue of one module (four of it: one assembly).
fn one_module_catalogue(dir: &Path, name: &str, cost: &str) -> PathBuf {
    let path = dir.join("catalogue.ron");
    std::fs::write(
        &path,
        format!(
            "(modules: [(name: \"{}\", length: 5.0, cost: {cost})], min_modules: 4, max_modules: 4)",
            name.replace('\\', "\\\\").replace('"', "\\\"")
        ),
    )
    .unwrap();
    path
}

fn edit_records(dir: &Path, edit: impl FnOnce(&mut Vec<Value>)) {
    let path = dir.join("assemblies.jsonl");
    let mut records: Vec<Value> = std::fs::read_to_string(&path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    edit(&mut records);
    let text: String = records.iter().map(|r| format!("{r}\n")).collect();
    std::fs::write(path, text).unwrap();
}

#[test]
fn regression_forged_record_with_module_indices_out_of_range_is_refused_with_its_line() {
    let dir = temp_dir("trust_forged_records");
    // The seven shards of the example: shard 1 is forged, the others
    // complete a merge.
    let shards: Vec<PathBuf> = (1..=7)
        .map(|i| {
            let d = dir.join(format!("clean-{i}"));
            ok(assemble(
                &example("task.ron"),
                &example("catalogue.ron"),
                &d,
                &["--shard", &format!("{i}/7")],
            ));
            d
        })
        .collect();
    let clean = &shards[0];
    let lines = std::fs::read_to_string(clean.join("assemblies.jsonl"))
        .unwrap()
        .lines()
        .count();
    type Forgery = (&'static str, fn(&mut Vec<Value>), usize, &'static str);
    let forgeries: [Forgery; 5] = [
        (
            "indices",
            |r| {
                let mut forged = r[0].clone();
                forged["module_indices"] = serde_json::json!([9, 9]);
                r.push(forged);
            },
            0,
            "module_indices [9, 9] are not its modules",
        ),
        (
            "cost",
            |r| r[3]["cost"] = serde_json::json!(0.5),
            4,
            "the cost 0.5 is not its cost",
        ),
        (
            "outcomes",
            |r| {
                let k = r.iter().position(|x| x["tried"] != 0).unwrap();
                let o = r[k]["outcomes"][0].clone();
                r[k]["outcomes"] = Value::Array(vec![o; 50]);
            },
            0,
            "50 outcomes, but the task has 5 queries",
        ),
        (
            "id",
            |r| r[1]["id"] = serde_json::json!(99_999),
            2,
            "the catalogue has 1053 assemblies",
        ),
        (
            "shard",
            |r| r[1]["id"] = serde_json::json!(1),
            2,
            "assembly 1 is not in shard 1/7",
        ),
    ];
    for (what, forge, line, message) in forgeries {
        let d = dir.join(what);
        copy_run(clean, &d);
        edit_records(&d, forge);
        // The forged line: the last one when appended.
        let line = if line == 0 {
            let text = std::fs::read_to_string(d.join("assemblies.jsonl")).unwrap();
            let forged = text
                .lines()
                .position(|l| l.contains("[9,9]") || l.matches("\"solved\"").count() > 40)
                .unwrap();
            forged + 1
        } else {
            line
        };
        let at = format!("assemblies.jsonl:{line}:");
        let o = example_shard(&d, &[]);
        refused(&o, 1, &[&at, message]);
        assert!(
            !d.join("summary.json").exists(),
            "{what}: a summary written from forged records"
        );
        // merge-assemblies checks the records too.
        let merged = dir.join(format!("{what}-merged"));
        let mut args = vec!["merge-assemblies", s(&d)];
        args.extend(shards[1..].iter().map(|d| s(d)));
        args.extend(["--out", s(&merged)]);
        let o = hgpp(&args);
        refused(&o, 1, &[&at, message]);
        assert!(!merged.join("summary.json").exists(), "{what}: merged");
    }
    assert!(lines > 5);
}

#[test]
fn regression_records_without_their_run_json_are_refused_and_the_message_says_what_to_remove() {
    let dir = temp_dir("trust_records_without_run");
    let out = dir.join("out");
    ok(example_shard(&out, &[]));
    let o = example_shard(&out, &["--seed", "9"]);
    refused(
        &o,
        1,
        &["seed differs", "remove", "run.json", "assemblies.jsonl"],
    );
    // Deleting only run.json (what the message once said) does not make
    // the old records count for another seed.
    std::fs::remove_file(out.join("run.json")).unwrap();
    let o = example_shard(&out, &["--seed", "9"]);
    refused(&o, 1, &["holds assembly records but no run.json", "remove"]);
    // Removing what it says gives the true run of seed 9.
    std::fs::remove_file(out.join("assemblies.jsonl")).unwrap();
    ok(example_shard(&out, &["--seed", "9"]));
    let fresh = dir.join("fresh");
    ok(example_shard(&fresh, &["--seed", "9"]));
    assert_eq!(ranking(&out), ranking(&fresh));
}

#[test]
fn regression_tampered_run_json_shard_in_merge_is_a_clean_error() {
    let dir = temp_dir("trust_tampered_run");
    let clean = dir.join("clean");
    ok(example_shard(&clean, &[]));
    for (k, shard) in [
        "[1, 1000000000000]",
        "[1, 18446744073709551615]",
        "[18446744073709551615, 18446744073709551615]",
        "[0, 7]",
        "[1, \"7\"]",
        "7",
    ]
    .iter()
    .enumerate()
    {
        let d = dir.join(format!("t{k}"));
        copy_run(&clean, &d);
        let mut run = json(&d.join("run.json"));
        run["shard"] = serde_json::from_str(shard).unwrap();
        std::fs::write(d.join("run.json"), run.to_string()).unwrap();
        let o = hgpp(&["merge-assemblies", s(&d), "--out", s(&dir.join("m"))]);
        refused(&o, 1, &["run.json", "\"shard\" must be [i, n]"]);
        let o = example_shard(&d, &[]);
        refused(&o, 1, &["run.json", "\"shard\" must be [i, n]"]);
    }
}

#[test]
fn regression_corrupt_or_empty_run_json_says_what_is_wrong_with_it() {
    let dir = temp_dir("trust_corrupt_run");
    let clean = dir.join("clean");
    ok(example_shard(&clean, &[]));
    for (k, (text, message)) in [
        ("", "the run file is empty"),
        ("{\"task\": ", "not JSON: EOF while parsing"),
        ("[1, 2]", "a JSON object was expected, found [1,2]"),
        ("{\"seed\": 1}", "\"task\" must be a string"),
        (
            "{\"task\": \"t\", \"catalogue\": \"c\", \"fingerprint\": {}, \"seed\": 1, \"shard\": [1, 7]}",
            "\"fingerprint\" must have the string \"task\"",
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let d = dir.join(format!("c{k}"));
        copy_run(&clean, &d);
        std::fs::write(d.join("run.json"), text).unwrap();
        let o = example_shard(&d, &[]);
        refused(&o, 1, &["run.json: ", message]);
        assert!(!o.stderr.contains("other inputs"), "{}", o.stderr);
    }
}

#[test]
fn regression_a_failed_preparation_leaves_no_run_json_to_block_the_folder() {
    let dir = temp_dir("trust_failed_preparation");
    let scene = narrow_passage();
    let task = task_file(
        &dir,
        "task.ron",
        &scene,
        "",
        "random_queries: Some((count: 1, seed: 1)), time_limit: Some(1.0)",
    );
    // One link far longer than the workspace: no random point is reached.
    let long = dir.join("long.ron");
    std::fs::write(
        &long,
        "(modules: [(name: \"l\", length: 1000.0, cost: 1.0)], min_modules: 1, max_modules: 1)",
    )
    .unwrap();
    let out = dir.join("out");
    let o = assemble(s(&task), s(&long), &out, &[]);
    refused(&o, 1, &["random query 0"]);
    assert!(!out.join("run.json").exists(), "a run file of no run");
    // The folder takes the run that can be prepared.
    let short = one_module_catalogue(&dir, "x", "1.0");
    ok(assemble(s(&task), s(&short), &out, &[]));
}

#[test]
fn regression_the_same_inputs_through_dotdot_or_a_symlinked_folder_resume() {
    let dir = temp_dir("trust_same_content");
    let out = dir.join("out");
    ok(example_shard(&out, &[]));
    let dotdot = root().join("examples/assembly/../assembly");
    let link = dir.join("link");
    std::os::unix::fs::symlink(root().join("examples/assembly"), &link).unwrap();
    for folder in [dotdot, link.clone()] {
        let o = assemble(
            s(&folder.join("task.ron")),
            s(&folder.join("catalogue.ron")),
            &out,
            &["--shard", "1/7"],
        );
        let o = ok(o);
        assert!(o.stderr.contains("resumed"), "{}", o.stderr);
    }
    // Shards run through differently spelled paths merge.
    let half = |i: &str, folder: &Path| {
        let d = dir.join(format!("half-{}", &i[..1]));
        ok(assemble(
            s(&folder.join("task.ron")),
            s(&folder.join("catalogue.ron")),
            &d,
            &["--shard", i],
        ));
        d
    };
    let a = half("1/2", &root().join("examples/assembly"));
    let b = half("2/2", &link);
    let merged = dir.join("merged");
    ok(hgpp(&[
        "merge-assemblies",
        s(&a),
        s(&b),
        "--out",
        s(&merged),
    ]));
    let whole = dir.join("whole");
    ok(assemble(
        &example("task.ron"),
        &example("catalogue.ron"),
        &whole,
        &[],
    ));
    assert_eq!(ranking(&merged), ranking(&whole));
}

#[test]
fn regression_a_second_run_on_a_locked_out_folder_is_refused_and_a_crashed_runs_lock_is_not() {
    let dir = temp_dir("trust_lock");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let lock_path = out.join("run.lock");
    std::fs::write(&lock_path, "4242\n").unwrap();
    {
        // Another run holds the lock, as a running `hgpp assemble` does.
        let held = std::fs::File::open(&lock_path).unwrap();
        held.try_lock().unwrap();
        let o = example_shard(&out, &[]);
        refused(&o, 1, &["in use by another run", "process 4242"]);
        assert!(!out.join("assemblies.jsonl").exists());
    }
    // The lock of a run that died (its file left behind, with its process
    // id) does not block the folder.
    ok(example_shard(&out, &[]));
    // Nor does that of a run that ended.
    ok(example_shard(&out, &[]));
}

#[test]
fn regression_outputs_never_overwrite_the_task_catalogue_or_scene() {
    let dir = temp_dir("trust_outputs_over_inputs");
    let scene = dir.join("front.svg");
    std::fs::copy(narrow_passage(), &scene).unwrap();
    let task = task_file(&dir, "front.csv", "front.svg", EASY_QUERY, "");
    let catalogue = dir.join("summary.json");
    std::fs::copy(one_module_catalogue(&dir, "x", "1.0"), &catalogue).unwrap();
    let before: Vec<String> = [&task, &catalogue, &scene]
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    // `assemble front.csv --catalogue summary.json --out .`, and only the
    // scene over an output.
    let o = assemble(s(&task), s(&catalogue), &dir, &[]);
    refused(&o, 2, &["would overwrite the input"]);
    let other = dir.join("task.ron");
    std::fs::copy(&task, &other).unwrap();
    let o = assemble(s(&other), s(&dir.join("catalogue.ron")), &dir, &[]);
    refused(&o, 2, &["would overwrite the input", "front.svg"]);
    let after: Vec<String> = [&task, &catalogue, &scene]
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    assert_eq!(before, after);
    // merge-assemblies refuses a folder of another run, and clears the
    // stale motions of its own.
    let a = dir.join("a");
    let b = dir.join("b");
    let (task, catalogue) = (s(&other), s(&dir).to_owned() + "/catalogue.ron");
    ok(assemble(task, &catalogue, &a, &[]));
    ok(assemble(task, &catalogue, &b, &["--seed", "9"]));
    let o = hgpp(&["merge-assemblies", s(&a), "--out", s(&b)]);
    refused(&o, 1, &["holds a run of other inputs"]);
    let o = hgpp(&["merge-assemblies", s(&a), "--out", s(&a)]);
    refused(&o, 2, &["is one of the folders merged"]);
    let c = dir.join("c");
    std::fs::create_dir_all(&c).unwrap();
    std::fs::write(c.join("best-query-77.svg"), "stale").unwrap();
    let o = hgpp(&["merge-assemblies", s(&b), "--out", s(&c)]);
    ok(o);
    assert!(!c.join("best-query-77.svg").exists(), "a stale motion kept");
}

#[test]
fn regression_a_symlink_planted_in_out_is_not_followed() {
    let dir = temp_dir("trust_planted_link");
    let victim = dir.join("victim.txt");
    for name in ["summary.json", "assemblies.jsonl", "run.lock"] {
        std::fs::write(&victim, "precious").unwrap();
        let out = dir.join(format!("out-{name}"));
        std::fs::create_dir_all(&out).unwrap();
        std::os::unix::fs::symlink(&victim, out.join(name)).unwrap();
        let o = example_shard(&out, &[]);
        refused(&o, 1, &["is a symbolic link", name]);
        assert_eq!(
            std::fs::read_to_string(&victim).unwrap(),
            "precious",
            "{name}"
        );
    }
}

#[test]
fn regression_required_success_1e_13_put_an_assembly_that_solved_0_of_1_on_the_front() {
    let dir = temp_dir("trust_required_success");
    // A free point 60 from the base: beyond any arm of four 5-long links.
    let task = task_file(
        &dir,
        "task.ron",
        &narrow_passage(),
        "(start: (60.0, 50.0), goal: (22.0, 14.0))",
        "",
    );
    let text = std::fs::read_to_string(&task)
        .unwrap()
        .replace("required_success: 1.0", "required_success: 1e-13");
    std::fs::write(&task, text).unwrap();
    let catalogue = one_module_catalogue(&dir, "x", "1.0");
    let out = dir.join("out");
    ok(assemble(s(&task), s(&catalogue), &out, &[]));
    let summary = json(&out.join("summary.json"));
    let records: Vec<Value> = std::fs::read_to_string(out.join("assemblies.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    for id in summary["front"].as_array().unwrap() {
        let r = records.iter().find(|r| &r["id"] == id).unwrap();
        let solved = r["outcomes"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|o| o["solved"] == true)
            .count();
        assert!(solved >= 1, "on the front with {solved} of 1 solved: {r}");
    }
}

#[test]
fn regression_negative_zero_cost_printed_as_minus_0_and_sorted_before_0() {
    let dir = temp_dir("trust_negative_zero");
    let task = task_file(&dir, "task.ron", &narrow_passage(), EASY_QUERY, "");
    let catalogue = one_module_catalogue(&dir, "x", "-0.0");
    let out = dir.join("out");
    ok(assemble(s(&task), s(&catalogue), &out, &[]));
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["front"].as_array().unwrap().len(), 1, "{summary}");
    for file in ["summary.json", "front.csv", "assemblies.jsonl"] {
        let text = std::fs::read_to_string(out.join(file)).unwrap();
        assert!(!text.contains("-0"), "a negative zero in {file}: {text}");
    }
    let cost = summary["best"]["cost"].as_f64().unwrap();
    assert!(cost == 0.0 && cost.is_sign_positive(), "{cost}");
}

/// Parses RFC 4180 CSV (quoted fields, doubled quotes).
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for line in text.lines() {
        let mut fields = Vec::new();
        let mut field = String::new();
        let (mut quoted, mut chars) = (false, line.chars().peekable());
        while let Some(c) = chars.next() {
            match (quoted, c) {
                (true, '"') if chars.peek() == Some(&'"') => {
                    field.push('"');
                    chars.next();
                }
                (true, '"') => quoted = false,
                (false, '"') if field.is_empty() => quoted = true,
                (false, '"') => panic!("a bare quote in an unquoted field: {line}"),
                (false, ',') => fields.push(std::mem::take(&mut field)),
                (_, c) => field.push(c),
            }
        }
        assert!(!quoted, "an unterminated quote: {line}");
        fields.push(field);
        rows.push(fields);
    }
    rows
}

#[test]
fn regression_front_csv_was_never_quoted_and_ran_formulas() {
    let dir = temp_dir("trust_front_csv");
    let task = task_file(&dir, "task.ron", &narrow_passage(), EASY_QUERY, "");
    let names = ["=HYPERLINK(\"http://x\")", "@SUM(A1)", "+1", "say\"hi\""];
    for (k, name) in names.into_iter().enumerate() {
        let catalogue = one_module_catalogue(&dir, name, "1.0");
        let out = dir.join(format!("out{k}"));
        ok(assemble(s(&task), s(&catalogue), &out, &[]));
        let rows = parse_csv(&std::fs::read_to_string(out.join("front.csv")).unwrap());
        assert_eq!(rows.len(), 2, "{rows:?}");
        assert!(rows.iter().all(|r| r.len() == 9), "{rows:?}");
        let field = &rows[1][2];
        assert!(
            !field.starts_with(['=', '+', '-', '@']),
            "a formula: {field}"
        );
        let written = field.strip_prefix('\'').unwrap_or(field);
        assert_eq!(written, [name; 4].join("-"));
    }
    // Direction overrides and zero-width characters are refused.
    for bad in ["ab\u{202E}cd", "a\u{200B}b", "\u{2066}x"] {
        let catalogue = one_module_catalogue(&dir, bad, "1.0");
        let o = assemble(s(&task), s(&catalogue), &dir.join("bad"), &[]);
        refused(
            &o,
            1,
            &["catalogue.ron:1:", "invisible direction or zero-width"],
        );
    }
}

#[test]
fn regression_outcomes_that_hit_the_time_limit_are_counted_and_warned_of() {
    let dir = temp_dir("trust_time_limit");
    let task = task_file(
        &dir,
        "task.ron",
        &narrow_passage(),
        &format!("{EASY_QUERY}, (start: (8.0, 30.0), goal: (46.0, 26.5))"),
        "time_limit: Some(0.000001)",
    );
    let catalogue = example("catalogue.ron");
    let out = dir.join("out");
    let o = ok(assemble(s(&task), &catalogue, &out, &["--shard", "1/7"]));
    let hit = std::fs::read_to_string(out.join("assemblies.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap())
        .flat_map(|r| r["outcomes"].as_array().unwrap().clone())
        .filter(|o| o["failure"] == "time-limit")
        .count();
    assert!(hit > 0, "no outcome hit a limit of 1 µs");
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["time_limit_outcomes"], hit);
    assert!(
        o.stderr
            .contains(&format!("warning: {hit} query outcomes hit")),
        "{}",
        o.stderr
    );
    assert!(
        o.stderr.contains("may depend on the machine"),
        "{}",
        o.stderr
    );
}
