//! The output folder of an assembly search: records appended as they come
//! (so an interrupted run resumes), then the summary, the front as CSV and
//! SVG, and the best assembly's motions. Merging shard folders gives the
//! files of the unsharded run.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Duration;

use drawing::escape_xml as escape;
use serde_json::{Value, json};

use super::error::{AssemblyError, Result};
use super::files::{RECORDS, RUN, written_cost};
use super::folder;
use super::inputs::{Catalogue, Task};
use super::readback::{RecordCheck, RunFile, query_count};
use super::search::{
    AssemblyRecord, DEFAULT_PREPARE_TIME_LIMIT, PrepareStep, PreparedTask, Progress, Shard, Stop,
    rank,
};

/// Writes `contents` to `path` (never through a link there).
fn write(path: &Path, contents: impl AsRef<[u8]>) -> Result<()> {
    folder::write_file(path, contents.as_ref()).map_err(|source| AssemblyError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Creates the folder `path` (and its parents). Where a file is in the
/// way the error says which, not only the system's "File exists".
fn create_dir(path: &Path) -> Result<()> {
    std::fs::create_dir_all(path).map_err(|source| {
        let blocker = path
            .ancestors()
            .find(|a| !a.as_os_str().is_empty() && a.exists() && !a.is_dir());
        AssemblyError::Create {
            path: path.to_path_buf(),
            source: match blocker {
                Some(file) => std::io::Error::new(
                    source.kind(),
                    format!("{} exists and is not a folder", file.display()),
                ),
                None => source,
            },
        }
    })
}

/// `value` as pretty JSON and a newline (the same text as
/// `serde_json::to_string_pretty`, which cannot fail on a `Value`).
fn pretty(value: &Value) -> String {
    format!("{value:#}\n")
}

/// One run of `hgpp assemble`.
#[derive(Clone, Debug)]
pub struct RunSpec {
    /// The task file.
    pub task: PathBuf,
    /// The catalogue file.
    pub catalogue: PathBuf,
    /// The seed.
    pub seed: u64,
    /// The shard.
    pub shard: Shard,
    /// Worker threads (`None`: the current rayon pool). Not part of the
    /// result: any number gives the same.
    pub threads: Option<usize>,
}

/// A fingerprint of a file's bytes (FNV-1a, 64 bits): resuming or merging
/// outputs of other inputs is an error, not a mix.
fn fingerprint(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|source| AssemblyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
    }
    Ok(format!("{h:016x}"))
}

/// The run file of `spec` on `task`.
fn run_file(spec: &RunSpec, task: &Task) -> Result<RunFile> {
    Ok(RunFile {
        task: spec.task.clone(),
        catalogue: spec.catalogue.clone(),
        fingerprint: [
            fingerprint(&spec.task)?,
            fingerprint(&task.scene_file)?,
            fingerprint(&spec.catalogue)?,
        ],
        seed: spec.seed,
        shard: spec.shard,
    })
}

/// Reads the records of a folder, each checked by `check`; a last line
/// cut short by an interrupted write is dropped (with `repair`, the file
/// is rewritten without it).
fn read_records(dir: &Path, repair: bool, check: &RecordCheck<'_>) -> Result<Vec<AssemblyRecord>> {
    let path = dir.join(RECORDS);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(source) => return Err(AssemblyError::Read { path, source }),
    };
    let mut records = Vec::new();
    let mut good = String::new();
    let lines: Vec<&str> = text.lines().collect();
    for (k, line) in lines.iter().enumerate() {
        let parsed = serde_json::from_str::<Value>(line)
            .ok()
            .and_then(|v| AssemblyRecord::from_json(&v));
        match parsed {
            Some(mut r) => {
                if let Err(problem) = check.check(&mut r) {
                    let line = k + 1;
                    return Err(AssemblyError::BadRecord {
                        path,
                        line,
                        problem,
                    });
                }
                records.push(r);
                good.push_str(line);
                good.push('\n');
            }
            None if k + 1 == lines.len() && !text.ends_with('\n') => {}
            None => return Err(AssemblyError::NotARecord { path, line: k + 1 }),
        }
    }
    if repair && good.len() != text.len() {
        write(&path, good)?;
    }
    // One record per assembly: a repeat must say the same (wall times aside).
    records.sort_by_key(|r| r.assembly.id);
    let mut unique: Vec<AssemblyRecord> = Vec::with_capacity(records.len());
    for r in records {
        match unique.last() {
            Some(u) if u.assembly.id == r.assembly.id => {
                if !same_result(u, &r) {
                    let id = r.assembly.id;
                    return Err(AssemblyError::RecordsDisagree { path, id });
                }
            }
            _ => unique.push(r),
        }
    }
    Ok(unique)
}

/// What [`assemble`] produced.
#[derive(Debug)]
pub struct AssembleOutcome {
    /// The summary written to `summary.json`.
    pub summary: Value,
    /// Records resumed from an earlier run.
    pub resumed: usize,
}

/// Makes `dir` ready for the outputs of the run `run` of `inputs`: created,
/// locked, with no output over an input or through a link, and no run
/// file or records of another run. Returns the lock and whether the folder
/// holds no run yet.
fn claim_folder(dir: &Path, inputs: &[&Path], run: &RunFile) -> Result<(folder::FolderLock, bool)> {
    create_dir(dir)?;
    folder::refuse_outputs_over_inputs(dir, inputs)?;
    let lock = folder::lock(dir)?;
    folder::refuse_links(dir)?;
    let run_path = dir.join(RUN);
    let fresh = match RunFile::read(&run_path)? {
        Some(old) => {
            if let Some(field) = old.differs(run) {
                return Err(AssemblyError::OtherRun {
                    dir: dir.to_path_buf(),
                    run: run_path,
                    field,
                });
            }
            false
        }
        None => true,
    };
    let records = dir.join(RECORDS);
    if fresh && std::fs::metadata(&records).is_ok_and(|m| !m.is_dir() && m.len() > 0) {
        return Err(AssemblyError::RecordsWithoutRun {
            dir: dir.to_path_buf(),
            records,
        });
    }
    Ok((lock, fresh))
}

/// Runs (or resumes) the search of `spec` into `dir`, and writes its files.
pub fn assemble(
    spec: &RunSpec,
    dir: &Path,
    progress: &mut dyn FnMut(Progress),
) -> Result<AssembleOutcome> {
    let limit = Duration::from_secs_f64(DEFAULT_PREPARE_TIME_LIMIT);
    assemble_with(spec, dir, limit, &mut |_| {}, progress)
}

/// [`assemble`], its preparation ([`PreparedTask::prepare`]) bounded by
/// `prepare_limit` and reported to `preparing`.
pub fn assemble_with(
    spec: &RunSpec,
    dir: &Path,
    prepare_limit: Duration,
    preparing: &mut dyn FnMut(PrepareStep),
    progress: &mut dyn FnMut(Progress),
) -> Result<AssembleOutcome> {
    let task = Task::load(&spec.task)?;
    let catalogue = Catalogue::load(&spec.catalogue)?;
    let run = run_file(spec, &task)?;
    let inputs = [spec.task.as_path(), &task.scene_file, &spec.catalogue];
    let (_lock, fresh) = claim_folder(dir, &inputs, &run)?;
    let check = RecordCheck::new(&catalogue, query_count(&task), spec.shard);
    let done = read_records(dir, true, &check)?;
    drop(check);
    let resumed = done.len();
    let prepared = PreparedTask::prepare(&task, &catalogue, prepare_limit, preparing)?;
    // Written once the task is prepared: a preparation that fails leaves
    // no run file (and no records) behind to block the folder.
    if fresh {
        write(&dir.join(RUN), pretty(&run.to_json()))?;
    }
    let queries = prepared.queries.len();
    let records_path = dir.join(RECORDS);
    let written = |source| AssemblyError::Write {
        path: records_path.clone(),
        source,
    };
    folder::refuse_link(&records_path)?;
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&records_path)
        .map_err(written)?;
    let pool = match spec.threads {
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(AssemblyError::Threads)?,
        ),
        None => None,
    };
    let records = prepared
        .search(
            spec.shard,
            spec.seed,
            pool.as_ref(),
            done,
            &mut |r| {
                // One line per record, flushed: an interruption loses at most
                // the assemblies in flight.
                writeln!(file, "{}", record_json(r, queries))?;
                file.flush()
            },
            progress,
        )
        .map_err(written)?;
    let summary = write_outputs(dir, &prepared, &records, spec.seed, &run.to_json())?;
    Ok(AssembleOutcome { summary, resumed })
}

/// Merges shard folders into `out`: exactly the files of the unsharded run
/// (the records' wall times aside).
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Value> {
    if dirs.is_empty() {
        return Err(AssemblyError::NoFolders);
    }
    let mut runs = Vec::new();
    for d in dirs {
        let path = d.join(RUN);
        match RunFile::read(&path) {
            Ok(Some(run)) => runs.push(run),
            Ok(None) => {
                return Err(AssemblyError::NotAnOutputFolder {
                    dir: d.clone(),
                    source: std::io::ErrorKind::NotFound.into(),
                });
            }
            Err(AssemblyError::Read { source, .. }) => {
                return Err(AssemblyError::NotAnOutputFolder {
                    dir: d.clone(),
                    source,
                });
            }
            Err(e) => return Err(e),
        }
    }
    let first = &runs[0];
    for (d, r) in dirs.iter().zip(&runs) {
        // The shard aside, the same run: inputs by content, not by path.
        let other_shard = RunFile {
            shard: first.shard,
            ..r.clone()
        };
        if let Some(field) = first.differs(&other_shard) {
            return Err(AssemblyError::OtherInputs {
                dir: d.clone(),
                first: dirs[0].clone(),
                field,
            });
        }
    }
    let count = first.shard.count;
    let mut seen = std::collections::BTreeSet::new();
    for (d, r) in dirs.iter().zip(&runs) {
        let Shard { index: i, count: n } = r.shard;
        if n != count {
            return Err(AssemblyError::ForeignShard {
                dir: d.clone(),
                index: i,
                count: n,
                split: count,
            });
        }
        if !seen.insert(i) {
            return Err(AssemblyError::RepeatedShard {
                dir: d.clone(),
                index: i,
                count: n,
            });
        }
    }
    // At most one more index to look at than there are folders.
    if let Some(index) = (1..=count).find(|i| !seen.contains(i)) {
        return Err(AssemblyError::MissingShard { index, count });
    }
    let spec = RunSpec {
        task: first.task.clone(),
        catalogue: first.catalogue.clone(),
        seed: first.seed,
        shard: Shard::ALL,
        threads: None,
    };
    let task = Task::load(&spec.task)?;
    let catalogue = Catalogue::load(&spec.catalogue)?;
    let run = run_file(&spec, &task)?;
    if run.fingerprint != first.fingerprint {
        return Err(AssemblyError::InputsChanged);
    }
    let mut inputs = vec![spec.task.as_path(), &task.scene_file, &spec.catalogue];
    for d in dirs {
        inputs.push(d.as_path());
    }
    let (_lock, _) = claim_folder(out, &inputs, &run)?;
    let mut check = RecordCheck::new(&catalogue, query_count(&task), Shard::ALL);
    let expected = check.assemblies();
    let mut records = Vec::new();
    for (d, r) in dirs.iter().zip(&runs) {
        check.for_shard(r.shard);
        records.extend(read_records(d, false, &check)?);
    }
    drop(check);
    records.sort_by_key(|r| r.assembly.id);
    for w in records.windows(2) {
        if w[0].assembly.id == w[1].assembly.id && !same_result(&w[0], &w[1]) {
            let id = w[0].assembly.id;
            return Err(AssemblyError::ShardsDisagree { id });
        }
    }
    records.dedup_by_key(|r| r.assembly.id);
    if records.len() != expected {
        return Err(AssemblyError::Unfinished {
            records: records.len(),
            expected,
        });
    }
    let prepared = PreparedTask::new(&task, &catalogue)?;
    write(&out.join(RUN), pretty(&run.to_json()))?;
    write_outputs(out, &prepared, &records, spec.seed, &run.to_json())
}

/// A record's line of assemblies.jsonl: its JSON with the cost as
/// written, and no negative zeros (the time of an assembly that planned
/// nothing is an empty sum, which in floating point is −0.0).
fn record_json(r: &AssemblyRecord, queries: usize) -> Value {
    let mut value = r.to_json(queries);
    if let Some(cost) = value["cost"].as_f64() {
        value["cost"] = json!(written_cost(cost));
    }
    positive_zeros(&mut value);
    value
}

/// `value` with every −0.0 made 0.0.
fn positive_zeros(value: &mut Value) {
    match value {
        Value::Number(x) if x.as_f64() == Some(0.0) && x.is_f64() => *value = json!(0.0),
        Value::Array(items) => items.iter_mut().for_each(positive_zeros),
        Value::Object(fields) => fields.values_mut().for_each(positive_zeros),
        _ => {}
    }
}

/// The failure kind of an outcome that hit the time limit.
const TIME_LIMIT_FAILURE: &str = "time-limit";

/// `text` as one CSV field: quoted per RFC 4180 when it holds a quote, a
/// comma or a line break, and with a leading `=`, `+`, `-`, `@`, tab or
/// carriage return made text by a `'` (a spreadsheet would run it as a
/// formula).
fn csv_field(text: &str) -> String {
    let text = if text.starts_with(['=', '+', '-', '@', '\t', '\r']) {
        format!("'{text}")
    } else {
        text.to_owned()
    };
    if text.contains(['"', ',', '\n', '\r', '\'']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text
    }
}

/// Whether two records of one assembly say the same, wall times aside.
fn same_result(a: &AssemblyRecord, b: &AssemblyRecord) -> bool {
    let strip = |r: &AssemblyRecord| {
        let mut r = r.clone();
        r.outcomes.iter_mut().for_each(|o| o.time_ms = 0.0);
        r
    };
    strip(a) == strip(b)
}

fn front_entry(r: &AssemblyRecord, queries: usize) -> Value {
    json!({
        "id": r.assembly.id,
        "modules": r.name,
        "links": r.links,
        "cost": r.cost,
        "success": r.success(queries),
        "solved": r.solved(),
        "certified": r.outcomes.iter().filter(|o| o.certified).count(),
        "queries": queries,
        "joint_travel": r.joint_travel(),
    })
}

/// Writes the summary, the front (CSV and SVG) and the best assembly's
/// motions into `dir`, and the records sorted by id; returns the summary.
fn write_outputs(
    dir: &Path,
    prepared: &PreparedTask<'_>,
    records: &[AssemblyRecord],
    seed: u64,
    run: &Value,
) -> Result<Value> {
    let n = prepared.queries.len();
    // Ranked, summarised and written with the costs as written, so that a
    // resumed run (its costs read back) ranks exactly as a fresh one.
    let records: Vec<AssemblyRecord> = records
        .iter()
        .cloned()
        .map(|mut r| {
            r.cost = written_cost(r.cost);
            r
        })
        .collect();
    let records = &records[..];
    let required = prepared.task.required_success;
    let (front, rest) = rank(records, n, required);
    let index: std::collections::HashMap<usize, &AssemblyRecord> =
        records.iter().map(|r| (r.assembly.id, r)).collect();
    let by_id = |id: usize| index[&id];
    let mut ranking: Vec<Value> = front.iter().map(|&id| front_entry(by_id(id), n)).collect();
    ranking.extend(rest.iter().map(|&id| {
        let r = by_id(id);
        json!({ "id": id, "modules": r.name, "cost": r.cost, "links": r.links.len() })
    }));
    let count = |s: Stop| records.iter().filter(|r| r.stop == s).count();
    let time_limited = records
        .iter()
        .flat_map(|r| &r.outcomes)
        .filter(|o| o.failure.as_deref() == Some(TIME_LIMIT_FAILURE))
        .count();
    let mut summary = json!({
        "task": run["task"],
        "catalogue": run["catalogue"],
        "seed": seed,
        "required_success": required,
        "queries": prepared.queries.iter().map(|q| json!({
            "start": [q.start.x, q.start.y], "goal": [q.goal.x, q.goal.y]
        })).collect::<Vec<_>>(),
        "assemblies": records.len(),
        "out_of_reach": count(Stop::OutOfReach),
        // Outcomes that hit the task's time limit: with any, the result
        // may depend on the machine (its speed, its load, the threads).
        "time_limit_outcomes": time_limited,
        "time_limit_s": prepared.task.time_limit,
        "front": front,
        "ranking": ranking,
        "best": front.first().map(|&id| front_entry(by_id(id), n)),
        // How this run got there: differs between sharded and unsharded
        // runs (early rejection sees only its own shard), unlike the above.
        "run": {
            "shard": run["shard"],
            "completed": count(Stop::Completed),
            "below_required_success": count(Stop::BelowRequired),
            "dominated": count(Stop::Dominated),
            "queries_planned": records.iter().map(|r| r.outcomes.len()).sum::<usize>(),
            "planning_s": records.iter().map(|r| r.time_ms()).sum::<f64>() / 1e3,
        },
    });
    positive_zeros(&mut summary);
    write(&dir.join("summary.json"), pretty(&summary))?;
    let mut lines = String::new();
    for r in records {
        lines.push_str(&record_json(r, n).to_string());
        lines.push('\n');
    }
    write(&dir.join(RECORDS), lines)?;
    let mut csv = String::from("rank,id,modules,links,cost,success,solved,queries,joint_travel\n");
    for (k, &id) in front.iter().enumerate() {
        let r = by_id(id);
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{:.6}",
            k + 1,
            id,
            csv_field(&r.name),
            r.links.len(),
            r.cost,
            r.success(n),
            r.solved(),
            n,
            r.joint_travel()
        );
    }
    write(&dir.join("front.csv"), csv)?;
    folder::remove_best_queries(dir)?;
    write(
        &dir.join("front.svg"),
        front_chart(
            records,
            &front.iter().map(|&id| by_id(id)).collect::<Vec<_>>(),
            n,
        ),
    )?;
    if let Some(&best) = front.first() {
        let record = by_id(best);
        for k in 0..n {
            if let Some((robot, plan)) = prepared.replan(record, k, seed) {
                let scene = &prepared.task.scene;
                write(
                    &dir.join(format!("best-query-{k}.svg")),
                    drawing::plan_figure(scene, &robot, &plan, 1),
                )?;
                write(
                    &dir.join(format!("best-query-{k}.html")),
                    drawing::plan_html(scene, &robot, &plan),
                )?;
            }
        }
    }
    Ok(summary)
}

/// The Pareto chart: success against cost of every completed assembly,
/// the front marked and joined.
fn front_chart(records: &[AssemblyRecord], front: &[&AssemblyRecord], queries: usize) -> String {
    let (w, h, left, right, top, bottom) = (720.0, 460.0, 70.0, 30.0, 50.0, 60.0);
    let done: Vec<&AssemblyRecord> = records
        .iter()
        .filter(|r| r.stop == Stop::Completed)
        .collect();
    // The cost axis spans the completed assemblies' costs, with a margin.
    let lo = done.iter().map(|r| r.cost).fold(f64::INFINITY, f64::min);
    let hi = done.iter().map(|r| r.cost).fold(0.0, f64::max);
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let pad = ((hi - lo) * 0.1).max(0.5);
    let (min_cost, max_cost) = ((lo - pad).max(0.0), hi + pad);
    let x = |c: f64| left + (c - min_cost) / (max_cost - min_cost) * (w - left - right);
    let y = |s: f64| h - bottom - s * (h - top - bottom);
    let font = r#"font-family="Helvetica, Arial, sans-serif""#;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}"><rect width="100%" height="100%" fill="white"/>"#
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="28" text-anchor="middle" font-size="17" {font}>Assemblies: success against cost ({} completed, {} on the front)</text>"#,
        w / 2.0,
        done.len(),
        front.len()
    );
    for k in 0..=4 {
        let v = k as f64 / 4.0;
        let _ = writeln!(
            s,
            r##"<line x1="{left}" y1="{0}" x2="{1}" y2="{0}" stroke="#ddd"/><text x="{2}" y="{3}" text-anchor="end" font-size="12" {font}>{4:.0}%</text>"##,
            y(v),
            w - right,
            left - 6.0,
            y(v) + 4.0,
            v * 100.0
        );
        let c = min_cost + (max_cost - min_cost) * k as f64 / 4.0;
        let _ = writeln!(
            s,
            r##"<text x="{}" y="{}" text-anchor="middle" font-size="12" {font}>{:.1}</text>"##,
            x(c),
            h - bottom + 18.0,
            c
        );
    }
    let _ = writeln!(
        s,
        r##"<line x1="{left}" y1="{0}" x2="{1}" y2="{0}" stroke="#333"/><line x1="{left}" y1="{2}" x2="{left}" y2="{0}" stroke="#333"/>"##,
        h - bottom,
        w - right,
        top
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle" font-size="13" {font}>cost</text><text x="18" y="{}" text-anchor="middle" font-size="13" transform="rotate(-90 18 {})" {font}>success rate</text>"#,
        (left + w - right) / 2.0,
        h - 16.0,
        (top + h - bottom) / 2.0,
        (top + h - bottom) / 2.0
    );
    for r in &done {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.2}" cy="{:.2}" r="4" fill="#9aa5b1" fill-opacity="0.6"><title>{}</title></circle>"##,
            x(r.cost),
            y(r.success(queries)),
            escape(&r.name)
        );
    }
    let pts: Vec<(f64, f64)> = front
        .iter()
        .map(|r| (x(r.cost), y(r.success(queries))))
        .collect();
    if pts.len() > 1 {
        let mut sorted = pts.clone();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        let path: Vec<String> = sorted
            .iter()
            .map(|(a, b)| format!("{a:.2},{b:.2}"))
            .collect();
        let _ = writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#d62828" stroke-width="2"/>"##,
            path.join(" ")
        );
    }
    // Members at one point are labelled one under another, at most
    // LABELS_PER_POINT of them, then a count of the rest.
    const LABELS_PER_POINT: usize = 3;
    let points: Vec<(f64, f64)> = front
        .iter()
        .map(|r| (x(r.cost), y(r.success(queries))))
        .collect();
    let near = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1.0 && (a.1 - b.1).abs() < 1.0;
    for (k, (r, &(cx, cy))) in front.iter().zip(&points).enumerate() {
        let below = points[..k].iter().filter(|&&p| near(p, (cx, cy))).count();
        let at_point = points.iter().filter(|&&p| near(p, (cx, cy))).count();
        let label = match below {
            b if b < LABELS_PER_POINT => {
                format!("{}{}", if k == 0 { "best: " } else { "" }, escape(&r.name))
            }
            b if b == LABELS_PER_POINT => format!("and {} more", at_point - LABELS_PER_POINT),
            _ => String::new(),
        };
        let _ = write!(
            s,
            r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="6" fill="#d62828"><title>{}</title></circle>"##,
            escape(&r.name)
        );
        if !label.is_empty() {
            let _ = write!(
                s,
                r##"<text x="{:.2}" y="{:.2}" font-size="12" {font}>{label}</text>"##,
                (cx + 9.0).min(w - right - 220.0),
                cy - 8.0 + 15.0 * below as f64,
            );
        }
        s.push('\n');
    }
    s.push_str("</svg>\n");
    s
}
