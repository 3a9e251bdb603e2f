//! `hgpp assemble` and `hgpp merge-assemblies` end to end: shards merge into
//! exactly the unsharded ranking, an interrupted run resumes, and the front
//! is re-checked against the records.

use hgpp_tests::{hgpp, root, temp_dir};
use serde_json::Value;

fn example(name: &str) -> String {
    root()
        .join("examples/assembly")
        .join(name)
        .to_str()
        .unwrap()
        .to_owned()
}

fn assemble(out: &std::path::Path, extra: &[&str]) -> Value {
    let out_s = out.to_str().unwrap();
    let task = example("task.ron");
    let catalogue = example("catalogue.ron");
    let mut args = vec![
        "assemble",
        &task,
        "--catalogue",
        &catalogue,
        "--out",
        out_s,
        "--json",
    ];
    args.extend_from_slice(extra);
    let o = hgpp(&args);
    assert_eq!(o.status, 0, "{}", o.stderr);
    serde_json::from_str(&o.stdout).unwrap()
}

/// `hgpp assemble TASK --catalogue CATALOGUE --out OUT`, as it exits.
fn assemble_into(
    task: &str,
    catalogue: &std::path::Path,
    out: &std::path::Path,
) -> hgpp_tests::Outcome {
    hgpp(&[
        "assemble",
        task,
        "--catalogue",
        catalogue.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

fn ranking(dir: &std::path::Path) -> String {
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    serde_json::to_string(&s["ranking"]).unwrap()
}

#[test]
fn shards_merge_into_exactly_the_unsharded_ranking_for_1_3_and_7() {
    let dir = temp_dir("assembly_shards");
    let whole = dir.join("whole");
    let summary = assemble(&whole, &["--threads", "2"]);
    assert!(
        !summary["front"].as_array().unwrap().is_empty(),
        "{summary}"
    );
    let reference = ranking(&whole);
    let csv = std::fs::read_to_string(whole.join("front.csv")).unwrap();
    for n in [1, 3, 7] {
        let shards: Vec<String> = (1..=n)
            .map(|i| {
                let d = dir.join(format!("n{n}-shard-{i}"));
                assemble(&d, &["--shard", &format!("{i}/{n}"), "--threads", "1"]);
                d.to_str().unwrap().to_owned()
            })
            .collect();
        let merged = dir.join(format!("n{n}-merged"));
        let mut args: Vec<&str> = vec!["merge-assemblies"];
        args.extend(shards.iter().map(String::as_str));
        args.extend(["--out", merged.to_str().unwrap()]);
        let o = hgpp(&args);
        assert_eq!(o.status, 0, "{}", o.stderr);
        assert_eq!(ranking(&merged), reference, "n = {n}");
        assert_eq!(
            std::fs::read_to_string(merged.join("front.csv")).unwrap(),
            csv,
            "n = {n}"
        );
    }
    // A missing shard is an error, not a smaller result.
    let o = hgpp(&[
        "merge-assemblies",
        dir.join("n3-shard-1").to_str().unwrap(),
        dir.join("n3-shard-2").to_str().unwrap(),
        "--out",
        dir.join("incomplete").to_str().unwrap(),
    ]);
    assert_eq!(o.status, 1);
    assert!(o.stderr.contains("shard 3/3 is missing"), "{}", o.stderr);
}

#[test]
fn the_front_is_the_pareto_front_of_the_completed_records() {
    let dir = temp_dir("assembly_front");
    let summary = assemble(&dir, &[]);
    let required = summary["required_success"].as_f64().unwrap();
    let records: Vec<Value> = std::fs::read_to_string(dir.join("assemblies.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let done: Vec<(u64, f64, f64)> = records
        .iter()
        .filter(|r| r["stopped"] == "completed")
        .map(|r| {
            let solved = r["outcomes"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|o| o["solved"] == true)
                .count();
            (
                r["id"].as_u64().unwrap(),
                solved as f64 / r["queries"].as_f64().unwrap(),
                r["cost"].as_f64().unwrap(),
            )
        })
        .filter(|&(_, s, _)| s >= required)
        .collect();
    let front: Vec<u64> = summary["front"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    for &(id, s, c) in &done {
        let beaten = done
            .iter()
            .any(|&(_, s2, c2)| s2 >= s && c2 <= c && (s2 > s || c2 < c));
        assert_eq!(front.contains(&id), !beaten, "assembly {id}");
    }
    // Every assembly stopped as dominated is beaten by a front member.
    for r in records.iter().filter(|r| r["stopped"] == "dominated") {
        let c = r["cost"].as_f64().unwrap();
        assert!(
            done.iter()
                .any(|&(id, _, c2)| front.contains(&id) && c2 <= c),
            "{r}"
        );
    }
    // The best assembly's motions are drawn.
    assert!(dir.join("best-query-0.svg").exists() && dir.join("best-query-0.html").exists());
    assert!(
        std::fs::read_to_string(dir.join("front.svg"))
            .unwrap()
            .starts_with("<svg")
    );
}

#[test]
fn an_interrupted_run_resumes_from_its_records_without_replanning_them() {
    let dir = temp_dir("assembly_resume");
    let full = dir.join("full");
    assemble(&full, &[]);
    let reference = ranking(&full);
    // Keep the first half of the records and a line cut short, as a kill
    // mid-write leaves them.
    let part = dir.join("part");
    std::fs::create_dir_all(&part).unwrap();
    std::fs::copy(full.join("run.json"), part.join("run.json")).unwrap();
    let text = std::fs::read_to_string(full.join("assemblies.jsonl")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let kept = lines.len() / 2;
    let mut cut = lines[..kept].join("\n");
    cut.push('\n');
    cut.push_str(&lines[kept][..lines[kept].len() / 2]);
    std::fs::write(part.join("assemblies.jsonl"), cut).unwrap();
    let task = example("task.ron");
    let catalogue = example("catalogue.ron");
    let o = hgpp(&[
        "assemble",
        &task,
        "--catalogue",
        &catalogue,
        "--out",
        part.to_str().unwrap(),
    ]);
    assert_eq!(o.status, 0, "{}", o.stderr);
    assert!(
        o.stderr.contains(&format!("resumed {kept} assemblies")),
        "{}",
        o.stderr
    );
    assert_eq!(ranking(&part), reference);
    // Another seed into the same folder is refused.
    let o = hgpp(&[
        "assemble",
        &task,
        "--catalogue",
        &catalogue,
        "--out",
        part.to_str().unwrap(),
        "--seed",
        "9",
    ]);
    assert_eq!(o.status, 1);
    assert!(
        o.stderr.contains("holds a run of other inputs"),
        "{}",
        o.stderr
    );
}

#[test]
fn bad_catalogues_and_shards_are_clear_errors() {
    let dir = temp_dir("assembly_errors");
    let bad = dir.join("bad.ron");
    std::fs::write(
        &bad,
        "(\n    modules: [\n        (name: \"a\", length: -1.0, cost: 1.0),\n    ],\n    min_modules: 3,\n    max_modules: 2,\n)\n",
    )
    .unwrap();
    let task = example("task.ron");
    let o = assemble_into(&task, &bad, &dir.join("o"));
    assert_eq!(o.status, 1);
    assert!(
        o.stderr.contains("bad.ron:3:") && o.stderr.contains("module 0: the length"),
        "{}",
        o.stderr
    );
    assert!(
        o.stderr.contains("bad.ron:6:")
            && o.stderr
                .contains("max_modules (2) is below min_modules (3)"),
        "{}",
        o.stderr
    );
    let catalogue = example("catalogue.ron");
    for shard in ["0/3", "4/3", "x", "1/0"] {
        let o = hgpp(&[
            "assemble",
            &task,
            "--catalogue",
            &catalogue,
            "--shard",
            shard,
        ]);
        assert_eq!(o.status, 2, "{shard}: {}", o.stderr);
    }
}

/// Regressions from a review: a catalogue whose caps allow no assembly once
/// hung the enumeration, a huge random count overflowed, and costs whose
/// sum is infinite wrote records that could not be read back.
#[test]
fn regression_hostile_catalogues_and_tasks_are_refused_at_once() {
    let dir = temp_dir("assembly_hostile");
    let task = example("task.ron");
    let modules: Vec<String> = (0..20)
        .map(|k| format!("(name: \"m{k}\", length: 1.0, cost: 1.0, max_count: Some(1))"))
        .collect();
    let caps = dir.join("caps.ron");
    std::fs::write(
        &caps,
        format!(
            "(modules: [{}], min_modules: 21, max_modules: 21)",
            modules.join(", ")
        ),
    )
    .unwrap();
    let o = assemble_into(&task, &caps, &dir.join("o"));
    assert_eq!(o.status, 1);
    assert!(o.stderr.contains("describes no assembly"), "{}", o.stderr);
    let costly = dir.join("costly.ron");
    std::fs::write(
        &costly,
        "(modules: [(name: \"a\", length: 9.0, cost: 1e308)], min_modules: 4, max_modules: 4)",
    )
    .unwrap();
    let o = assemble_into(&task, &costly, &dir.join("o"));
    assert_eq!(o.status, 1);
    assert!(
        o.stderr.contains("module 0: the cost must be in"),
        "{}",
        o.stderr
    );
    let huge = dir.join("huge.ron");
    let text = std::fs::read_to_string(&task)
        .unwrap()
        .replace("count: 4", "count: 18446744073709551615")
        .replace("../../scenes/", &format!("{}/scenes/", root().display()));
    std::fs::write(&huge, text).unwrap();
    let o = hgpp(&[
        "assemble",
        huge.to_str().unwrap(),
        "--catalogue",
        &example("catalogue.ron"),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert_eq!(o.status, 1);
    assert!(o.stderr.contains("queries; at most"), "{}", o.stderr);
}

#[test]
fn regression_assemblies_jsonl_printed_costs_as_3_5999999999999996_and_times_as_minus_zero() {
    let dir = temp_dir("assembly_tidy_numbers");
    assemble(&dir, &["--shard", "1/7"]);
    let text = std::fs::read_to_string(dir.join("assemblies.jsonl")).unwrap();
    let records: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // Assemblies that planned nothing (out of reach) have an empty time sum.
    assert!(
        records.iter().any(|r| r["tried"] == 0),
        "the shard has an assembly that planned nothing"
    );
    assert!(
        !text.contains("-0.0"),
        "a negative zero in assemblies.jsonl"
    );
    for r in &records {
        // Module costs are short decimals: their sum prints in at most 12
        // significant digits, not as the nearest double's 17.
        let cost = r["cost"].as_f64().unwrap();
        let short: f64 = format!("{cost:.11e}").parse().unwrap();
        assert_eq!(cost, short, "cost {cost} of {}", r["modules"]);
    }
}
