//! The real thing: the release hgpp's `assemble` on examples/assembly/,
//! unsharded on this machine and as a job array plus merge on the cluster;
//! the merged summary.json `ranking` and front.csv must equal the
//! unsharded run's.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail, ensure};

use crate::cluster::{Cluster, Submission};
use crate::files::{log_tails, root};
use crate::process::run_logged;
use crate::run::Args;

/// The seed of the cluster runs (the unsharded reference uses the same).
const SEED: u64 = 1;

/// The unsharded reference run: what it ran and how long it took.
#[derive(Debug)]
pub struct Reference {
    hgpp: PathBuf,
    task: PathBuf,
    catalogue: PathBuf,
    /// Its output directory.
    local: PathBuf,
    pub wall: Duration,
}

/// The cluster run: how long it took and whether it matched the reference.
#[derive(Debug, Clone, Copy)]
pub struct Compared {
    pub wall: Duration,
    pub same: bool,
}

/// Builds hgpp (unless given) and runs it unsharded into DIR/local.
pub fn reference(args: &Args, dir: &Path) -> Result<Reference> {
    let hgpp = match &args.hgpp {
        Some(p) => std::path::absolute(p)?,
        None => build_hgpp()?,
    };
    let (task, catalogue) = assembly_inputs(&hgpp, args)?;
    let local = dir.join("local");
    println!(
        "slurm-test: unsharded reference: hgpp assemble --seed {SEED} --out {}",
        local.display()
    );
    let t = Instant::now();
    let mut cmd = Command::new(&hgpp);
    cmd.arg("assemble")
        .arg(&task)
        .arg("--catalogue")
        .arg(&catalogue)
        .arg("--seed")
        .arg(SEED.to_string())
        .arg("--out")
        .arg(&local);
    run_logged(&mut cmd, &dir.join("local.log")).context("the unsharded hgpp assemble failed")?;
    let wall = t.elapsed();
    println!("slurm-test: unsharded run took {:.2} s", wall.as_secs_f64());
    Ok(Reference {
        hgpp,
        task,
        catalogue,
        local,
        wall,
    })
}

/// The reference's search through submit.sh as `shards` array tasks plus
/// the merge, into DIR/slurm, compared with the reference.
pub fn on_cluster(
    cluster: &Cluster,
    reference: &Reference,
    shards: u32,
    limit: Duration,
) -> Result<Compared> {
    let out = cluster.dir().join("slurm");
    let submission = Submission {
        name: "assemble",
        hgpp: &reference.hgpp,
        task: &reference.task,
        catalogue: &reference.catalogue,
        out: &out,
        shards,
        seed: SEED,
        env: &[],
    };
    let run = cluster.submit(&submission, limit)?;
    if !run.success {
        bail!(
            "the cluster run failed:\n{}{}",
            run.output,
            log_tails(&out.join("logs"))
        );
    }
    Ok(Compared {
        wall: run.wall,
        same: compare(&reference.local, &out, shards)?,
    })
}

/// Builds the release hgpp; its path.
fn build_hgpp() -> Result<PathBuf> {
    println!("slurm-test: cargo build --release -p hgpp-cli --bin hgpp");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "build",
            "--release",
            "-p",
            "hgpp-cli",
            "--bin",
            "hgpp",
            "--message-format=json-render-diagnostics",
        ])
        .current_dir(root())
        .stderr(Stdio::inherit())
        .output()
        .context("cannot run cargo")?;
    ensure!(out.status.success(), "building hgpp failed");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|v| v["reason"] == "compiler-artifact" && v["target"]["name"] == "hgpp")
        .find_map(|v| v["executable"].as_str().map(PathBuf::from))
        .context("cargo built no hgpp executable")
}

/// The task and catalogue (by default the example's), after checking that
/// this hgpp has the assemble and merge-assemblies commands.
fn assembly_inputs(hgpp: &Path, args: &Args) -> Result<(PathBuf, PathBuf)> {
    for command in ["assemble", "merge-assemblies"] {
        let ok = Command::new(hgpp)
            .args([command, "--help"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        ensure!(
            ok,
            "{} has no `{command}` command (this checkout predates it): run `cargo xtask slurm-test --smoke` for the cluster plumbing alone",
            hgpp.display()
        );
    }
    let example = root().join("examples/assembly");
    let given_or = |given: &Option<PathBuf>, default: &str| match given {
        Some(p) => std::path::absolute(p),
        None => Ok(example.join(default)),
    };
    let task = given_or(&args.task, "task.ron")?;
    let catalogue = given_or(&args.catalogue, "catalogue.ron")?;
    for f in [&task, &catalogue] {
        ensure!(f.is_file(), "no {}", f.display());
    }
    Ok((task, catalogue))
}

/// Compares the merged cluster run in `out` with the unsharded run in
/// `local`: summary.json's ranking and front.csv must be the same.
fn compare(local: &Path, out: &Path, shards: u32) -> Result<bool> {
    let merged = out.join("merged");
    let same_ranking = same_ranking(local, &merged)?;
    let same_front = same_front(local, &merged)?;
    note_records(local, out, shards);
    Ok(same_ranking && same_front)
}

/// Whether the two runs' summary.json have the same `ranking`, and says so.
fn same_ranking(local: &Path, merged: &Path) -> Result<bool> {
    let (a, b) = (ranking(local)?, ranking(merged)?);
    let same = a == b;
    let entries = |v: &serde_json::Value| v.as_array().map_or(1, Vec::len);
    println!(
        "slurm-test: summary.json ranking: {} ({} entries unsharded, {} merged)",
        if same { "same" } else { "DIFFERENT" },
        entries(&a),
        entries(&b)
    );
    Ok(same)
}

/// The `ranking` of a run's summary.json.
fn ranking(dir: &Path) -> Result<serde_json::Value> {
    let path = dir.join("summary.json");
    let text =
        fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{} is not JSON", path.display()))?;
    summary
        .get("ranking")
        .cloned()
        .with_context(|| format!("{} has no `ranking`", path.display()))
}

/// Whether the two runs' front.csv are byte for byte the same, and says so
/// (printing both if not).
fn same_front(local: &Path, merged: &Path) -> Result<bool> {
    let read = |d: &Path| {
        let p = d.join("front.csv");
        fs::read(&p).with_context(|| format!("cannot read {}", p.display()))
    };
    let (fa, fb) = (read(local)?, read(merged)?);
    let same = fa == fb;
    println!(
        "slurm-test: front.csv: {} ({} and {} bytes)",
        if same {
            "byte for byte the same"
        } else {
            "DIFFERENT"
        },
        fa.len(),
        fb.len()
    );
    if !same {
        let mut stdout = std::io::stdout().lock();
        let _ = writeln!(stdout, "unsharded:\n{}", String::from_utf8_lossy(&fa));
        let _ = writeln!(stdout, "merged:\n{}", String::from_utf8_lossy(&fb));
    }
    Ok(same)
}

/// The records: each assembly evaluated in exactly one shard (a note, the
/// contract is the ranking and the front).
fn note_records(local: &Path, out: &Path, shards: u32) {
    let Some(all) = line_count(&local.join("assemblies.jsonl")) else {
        return;
    };
    let sharded: Option<usize> = (1..=shards)
        .map(|i| line_count(&out.join(format!("shard-{i}/assemblies.jsonl"))))
        .sum();
    let merged = line_count(&out.join("merged/assemblies.jsonl"));
    let shown = |n: Option<usize>| n.map_or("?".into(), |n| n.to_string());
    println!(
        "slurm-test: assemblies.jsonl records: {all} unsharded, {} over the shards, {} merged",
        shown(sharded),
        shown(merged)
    );
}

/// Lines of a file, if it is there.
fn line_count(path: &Path) -> Option<usize> {
    fs::read_to_string(path).ok().map(|t| t.lines().count())
}
