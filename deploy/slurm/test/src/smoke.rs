//! The smoke check: submit.sh's job array and dependent merge with a
//! stand-in for hgpp (../fake-hgpp.sh), all shards succeeding, then one
//! failing.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{Context, Result, ensure};

use crate::cluster::{Cluster, Submission};
use crate::files::{log_tails, mkdir, write_mode};

/// The stand-in for hgpp: `assemble` records its arguments and array task,
/// `merge-assemblies` concatenates the shards' task ids in the order given;
/// FAKE_FAIL_SHARD=k makes shard k fail.
const FAKE_HGPP: &str = include_str!("../fake-hgpp.sh");

/// The seed the smoke runs pass on.
const SEED: u64 = 7;

/// The stand-in and its (empty) inputs, written into the smoke directory.
#[derive(Debug)]
struct Inputs {
    dir: PathBuf,
    fake: PathBuf,
    task: PathBuf,
    catalogue: PathBuf,
}

impl Inputs {
    fn write(cluster: &Cluster) -> Result<Self> {
        let dir = cluster.dir().join("smoke");
        mkdir(&dir, 0o755)?;
        let fake = dir.join("fake-hgpp");
        write_mode(&fake, FAKE_HGPP.as_bytes(), 0o755)?;
        let task = dir.join("task.ron");
        let catalogue = dir.join("catalogue.ron");
        write_mode(&task, b"()\n", 0o644)?;
        write_mode(&catalogue, b"()\n", 0o644)?;
        Ok(Self {
            dir,
            fake,
            task,
            catalogue,
        })
    }

    /// The submission of the run `name` into smoke/OUT.
    fn submission<'a>(&'a self, name: &'a str, out: &'a Path, shards: u32) -> Submission<'a> {
        Submission {
            name,
            hgpp: &self.fake,
            task: &self.task,
            catalogue: &self.catalogue,
            out,
            shards,
            seed: SEED,
            env: &[],
        }
    }
}

/// The plumbing: submit.sh's array and dependent merge with the stand-in,
/// all shards succeeding, then one failing.
pub fn smoke(cluster: &Cluster, shards: u32, limit: Duration) -> Result<()> {
    let inputs = Inputs::write(cluster)?;
    all_succeed(cluster, &inputs, shards, limit)?;
    one_fails(cluster, &inputs, shards, limit)
}

/// Every array task must run with its arguments and the merge see them all.
fn all_succeed(cluster: &Cluster, inputs: &Inputs, shards: u32, limit: Duration) -> Result<()> {
    let out = inputs.dir.join("ok");
    let run = cluster.submit(&inputs.submission("smoke", &out, shards), limit)?;
    let context = || format!("{}{}", run.output, log_tails(&out.join("logs")));
    ensure!(run.success, "smoke: submit.sh --wait failed\n{}", context());
    for i in 1..=shards {
        check_shard(inputs, &out, i, shards, &context)?;
    }
    let merged = fs::read_to_string(out.join("merged/merged.txt"))
        .with_context(|| format!("smoke: the merge wrote nothing\n{}", context()))?;
    let expected: String = (1..=shards).map(|i| format!("{i}\n")).collect();
    ensure!(
        merged == expected,
        "smoke: the merge saw tasks {merged:?}, not {expected:?}"
    );
    println!(
        "slurm-test: smoke: {shards} array tasks ran with the right arguments and the merge saw all of them ({:.1} s)",
        run.wall.as_secs_f64()
    );
    Ok(())
}

/// Shard `i` must have run `hgpp assemble` with its arguments as array
/// task `i`; `context` is what the run printed and logged.
fn check_shard(
    inputs: &Inputs,
    out: &Path,
    i: u32,
    shards: u32,
    context: &dyn Fn() -> String,
) -> Result<()> {
    let shard = out.join(format!("shard-{i}"));
    let args = fs::read_to_string(shard.join("args.txt"))
        .with_context(|| format!("smoke: shard {i} wrote nothing\n{}", context()))?;
    let expected = format!(
        "{} --catalogue {} --seed {SEED} --threads 1 --shard {i}/{shards} --out {}",
        inputs.task.display(),
        inputs.catalogue.display(),
        shard.display()
    );
    ensure!(
        args.trim_end() == expected,
        "smoke: shard {i} ran `hgpp assemble {}`, not `hgpp assemble {expected}`",
        args.trim_end()
    );
    let id = fs::read_to_string(shard.join("task-id.txt"))?;
    ensure!(
        id.trim() == i.to_string(),
        "smoke: shard-{i} ran as array task {}",
        id.trim()
    );
    Ok(())
}

/// With a shard failing the merge must be cancelled and submit.sh fail.
fn one_fails(cluster: &Cluster, inputs: &Inputs, shards: u32, limit: Duration) -> Result<()> {
    let failing = shards.min(2).to_string();
    let out = inputs.dir.join("fail");
    let env = [("FAKE_FAIL_SHARD", failing.as_str())];
    let submission = Submission {
        env: &env,
        ..inputs.submission("smoke-fail", &out, shards)
    };
    let run = cluster.submit(&submission, limit)?;
    ensure!(
        !run.success,
        "smoke: submit.sh --wait succeeded although shard {failing} failed\n{}",
        run.output
    );
    ensure!(
        !out.join("merged").exists(),
        "smoke: the merge ran although shard {failing} failed"
    );
    println!(
        "slurm-test: smoke: with shard {failing} failing the merge was cancelled and submit.sh --wait failed ({:.1} s)",
        run.wall.as_secs_f64()
    );
    Ok(())
}
