//! The errors of the assembly search's output folders and of the merge of
//! shards, each message pinned. The task's assemblies reach none of its
//! queries, so nothing is planned and each run takes milliseconds.

use std::error::Error as _;
use std::path::{Path, PathBuf};

use evaluate::assembly::{AssemblyError, RunSpec, Shard, assemble, merge};
use serde_json::Value;

/// An empty folder of its own for test `name`.
fn folder(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("assembly-errors")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A task on the large-obstacle scene and a catalogue of two assemblies
/// (`a` and `a-a`, reaching 1 and 2) that reach neither of its points,
/// written into `d`.
fn inputs(d: &Path) -> (PathBuf, PathBuf) {
    let scene = fixtures::scene_file("large-obstacle");
    let task = d.join("task.ron");
    std::fs::write(
        &task,
        format!(
            "(scene: {:?}, queries: [(start: (14.0, 26.0), goal: (45.0, 20.0))], required_success: 1.0)",
            scene.display().to_string()
        ),
    )
    .unwrap();
    let catalogue = d.join("catalogue.ron");
    std::fs::write(
        &catalogue,
        "(modules: [(name: \"a\", length: 1.0, cost: 1.0)], min_modules: 1, max_modules: 2)",
    )
    .unwrap();
    (task, catalogue)
}

fn run(
    (task, catalogue): &(PathBuf, PathBuf),
    shard: Shard,
    out: &Path,
) -> Result<Value, AssemblyError> {
    let spec = RunSpec {
        task: task.clone(),
        catalogue: catalogue.clone(),
        seed: 1,
        shard,
        threads: Some(1),
    };
    assemble(&spec, out, &mut |_| {}).map(|o| o.summary)
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

/// Rewrites the run file of `dir` with `edit`.
fn edit_run(dir: &Path, edit: impl FnOnce(&mut Value)) {
    let path = dir.join("run.json");
    let mut run: Value = serde_json::from_str(&read(&path)).unwrap();
    edit(&mut run);
    std::fs::write(&path, run.to_string()).unwrap();
}

/// A copy of the output folder `from` (its run and records files) at `to`.
fn copy(from: &Path, to: &Path) {
    let _ = std::fs::remove_dir_all(to);
    std::fs::create_dir_all(to).unwrap();
    for f in ["run.json", "assemblies.jsonl"] {
        std::fs::copy(from.join(f), to.join(f)).unwrap();
    }
}

#[test]
fn records_that_are_not_records_or_that_disagree_stop_a_resumed_run() {
    let d = folder("records");
    let inputs = inputs(&d);
    let out = d.join("out");
    let summary = run(&inputs, Shard::ALL, &out).unwrap();
    assert_eq!(summary["assemblies"], 2);
    assert_eq!(summary["out_of_reach"], 2);
    let records = out.join("assemblies.jsonl");
    let text = read(&records);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2);
    // A line that is not a record, and not a last line cut short.
    std::fs::write(&records, format!("{{\"id\": 0}}\n{}\n", lines[1])).unwrap();
    let e = run(&inputs, Shard::ALL, &out).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("{}:1: not an assembly record", records.display())
    );
    // A record whose cost is not the catalogue's.
    let dearer = lines[0].replace("\"cost\":1.0", "\"cost\":2.0");
    assert_ne!(dearer, lines[0]);
    std::fs::write(&records, format!("{}\n{dearer}\n", lines[0])).unwrap();
    let e = run(&inputs, Shard::ALL, &out).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:2: assembly 0: the cost 2.0 is not its cost, 1.0",
            records.display()
        )
    );
    // Two records of one assembly that say different things.
    let other = lines[0].replace("\"stopped\":\"out-of-reach\"", "\"stopped\":\"dominated\"");
    assert_ne!(other, lines[0]);
    std::fs::write(&records, format!("{}\n{other}\n", lines[0])).unwrap();
    let e = run(&inputs, Shard::ALL, &out).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: assembly 0 has two records that disagree",
            records.display()
        )
    );
    // Another seed into the same folder.
    std::fs::write(&records, &text).unwrap();
    let spec = RunSpec {
        task: inputs.0.clone(),
        catalogue: inputs.1.clone(),
        seed: 2,
        shard: Shard::ALL,
        threads: None,
    };
    let e = assemble(&spec, &out, &mut |_| {}).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{} holds a run of other inputs, seed or shard (the seed differs from its run.json); give another --out, or remove {} and {} to start afresh",
            out.display(),
            out.join("run.json").display(),
            out.join("assemblies.jsonl").display()
        )
    );
}

#[test]
fn an_output_folder_that_cannot_be_made_or_written_names_its_path() {
    let d = folder("io");
    let inputs = inputs(&d);
    let file = d.join("a-file");
    std::fs::write(&file, "").unwrap();
    let e = run(&inputs, Shard::ALL, &file.join("out")).unwrap_err();
    assert!(matches!(e, AssemblyError::Create { .. }), "{e:?}");
    assert_eq!(
        e.to_string(),
        format!("cannot create {}", file.join("out").display())
    );
    assert!(e.source().is_some_and(|s| s.is::<std::io::Error>()));
    // A summary that cannot be written (a folder is in its place).
    let out = d.join("out");
    std::fs::create_dir_all(out.join("summary.json")).unwrap();
    let e = run(&inputs, Shard::ALL, &out).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("cannot write {}", out.join("summary.json").display())
    );
    assert!(e.source().is_some_and(|s| s.is::<std::io::Error>()));
}

#[test]
fn merges_of_folders_that_do_not_fit_together_are_refused() {
    let d = folder("merge");
    let inputs = inputs(&d);
    let shard = |index| {
        let out = d.join(format!("shard-{index}"));
        run(&inputs, Shard { index, count: 2 }, &out).unwrap();
        out
    };
    let (one, two) = (shard(1), shard(2));
    let merged = d.join("merged");
    let merge_of = |dirs: &[&PathBuf]| {
        let dirs: Vec<PathBuf> = dirs.iter().map(|&p| p.clone()).collect();
        merge(&dirs, &merged)
    };
    let message = |dirs: &[&PathBuf]| merge_of(dirs).unwrap_err().to_string();
    assert_eq!(merge_of(&[&one, &two]).unwrap()["assemblies"], 2);
    assert_eq!(message(&[]), "no folders to merge");
    assert_eq!(message(&[&one]), "shard 2/2 is missing");
    let forged = d.join("forged");
    copy(&one, &forged);
    assert_eq!(
        message(&[&one, &forged]),
        format!("{}: shard 1/2 is given twice", forged.display())
    );
    // A forged shard count.
    edit_run(&forged, |r| r["shard"] = serde_json::json!([2, 3]));
    assert_eq!(
        message(&[&one, &forged]),
        format!(
            "{}: shard 2/3 does not belong to a split into 2",
            forged.display()
        )
    );
    // A run of another seed.
    copy(&two, &forged);
    edit_run(&forged, |r| r["seed"] = 2.into());
    assert_eq!(
        message(&[&one, &forged]),
        format!(
            "{} is a run of other inputs than {} (the seed differs)",
            forged.display(),
            one.display()
        )
    );
    // A run file that is not JSON, and none at all.
    std::fs::write(forged.join("run.json"), "not JSON").unwrap();
    let e = merge_of(&[&one, &forged]).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!(
            "{}: not JSON: expected ident at line 1 column 2; ",
            forged.join("run.json").display()
        )),
        "{e}"
    );
    std::fs::remove_file(forged.join("run.json")).unwrap();
    let e = merge_of(&[&one, &forged]).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{} is not an assembly output folder (no run.json)",
            forged.display()
        )
    );
    assert!(e.source().is_some_and(|s| s.is::<std::io::Error>()));
    // The second shard without its records.
    copy(&two, &forged);
    std::fs::write(forged.join("assemblies.jsonl"), "").unwrap();
    assert_eq!(
        message(&[&one, &forged]),
        "the shards hold 1 of the 2 assemblies: a shard did not finish (rerun it to resume)"
    );
    // The second shard holding the first's record.
    let first = read(&one.join("assemblies.jsonl"));
    let records = forged.join("assemblies.jsonl");
    std::fs::write(&records, read(&two.join("assemblies.jsonl")) + &first).unwrap();
    assert_eq!(
        message(&[&one, &forged]),
        format!(
            "{}:2: assembly 0 is not in shard 2/2, the folder's",
            records.display()
        )
    );
    // The catalogue edited since the shards ran.
    let catalogue = read(&inputs.1).replace("cost: 1.0", "cost: 1.5");
    std::fs::write(&inputs.1, catalogue).unwrap();
    assert_eq!(
        message(&[&one, &two]),
        "the task, scene or catalogue changed since the shards ran"
    );
}
