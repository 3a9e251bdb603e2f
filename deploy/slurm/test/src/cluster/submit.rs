//! One run of deploy/slurm/submit.sh on the cluster: submitted, waited for
//! within a time limit, and its jobs cancelled if they take longer.

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, ensure};

use super::Cluster;
use crate::files::{log_tails, root};

/// What `submit.sh --wait TASK CATALOGUE OUT SHARDS SEED` is run with.
#[derive(Debug, Clone, Copy)]
pub struct Submission<'a> {
    /// The run's name in the messages and its log's (submit-NAME.log).
    pub name: &'a str,
    /// `HGPP`, the binary the jobs run.
    pub hgpp: &'a Path,
    pub task: &'a Path,
    pub catalogue: &'a Path,
    pub out: &'a Path,
    pub shards: u32,
    pub seed: u64,
    /// More environment of submit.sh (and so of the jobs).
    pub env: &'a [(&'a str, &'a str)],
}

/// The outcome of one `submit.sh --wait`.
#[derive(Debug)]
pub struct Submitted {
    pub success: bool,
    pub wall: Duration,
    /// What submit.sh printed.
    pub output: String,
}

impl Cluster {
    /// Runs `deploy/slurm/submit.sh --wait TASK CATALOGUE OUT SHARDS SEED`
    /// with `HGPP=hgpp` and `env`, cancelling the jobs if it takes longer
    /// than `limit`.
    pub fn submit(&self, s: &Submission, limit: Duration) -> Result<Submitted> {
        let log = self.dir.join(format!("submit-{}.log", s.name));
        let mut cmd = self.submit_command(s, &log)?;
        println!(
            "slurm-test: [{}] submit.sh --wait {} {} {} {} {}",
            s.name,
            s.task.display(),
            s.catalogue.display(),
            s.out.display(),
            s.shards,
            s.seed
        );
        let t = Instant::now();
        let mut child = cmd.spawn().context("cannot run deploy/slurm/submit.sh")?;
        let status = loop {
            if let Some(status) = child.try_wait()? {
                break status;
            }
            if t.elapsed() > limit {
                let _ = child.kill();
                let _ = child.wait();
                return Err(self.timed_out(s, &log, limit));
            }
            std::thread::sleep(Duration::from_millis(200));
        };
        let wall = t.elapsed();
        let output = fs::read_to_string(&log).unwrap_or_default();
        for line in output.lines() {
            println!("    {line}");
        }
        ensure!(
            output.contains("ARRAY_JOB_ID=") && output.contains("MERGE_JOB_ID="),
            "[{}] submit.sh did not submit both jobs ({status})",
            s.name
        );
        Ok(Submitted {
            success: status.success(),
            wall,
            output,
        })
    }

    /// The submit.sh command of `s`, its output into `log`.
    fn submit_command(&self, s: &Submission, log: &Path) -> Result<Command> {
        let file = fs::File::create(log)?;
        let mut cmd = self.command("bash");
        cmd.arg(root().join("deploy/slurm/submit.sh"))
            .arg("--wait")
            .arg(s.task)
            .arg(s.catalogue)
            .arg(s.out)
            .arg(s.shards.to_string())
            .arg(s.seed.to_string())
            .env("HGPP", s.hgpp)
            .env("CPUS_PER_TASK", "1")
            .env("WAIT_POLL", "1")
            .envs(s.env.iter().copied())
            .current_dir(&self.dir)
            .stdin(Stdio::null())
            .stdout(file.try_clone()?)
            .stderr(file);
        Ok(cmd)
    }

    /// Cancels the jobs submit.sh said it submitted (its output in `log`);
    /// the error, with the queue and the logs.
    fn timed_out(&self, s: &Submission, log: &Path, limit: Duration) -> anyhow::Error {
        let output = fs::read_to_string(log).unwrap_or_default();
        let ids: Vec<&str> = output
            .lines()
            .filter_map(|l| {
                l.strip_prefix("ARRAY_JOB_ID=")
                    .or_else(|| l.strip_prefix("MERGE_JOB_ID="))
            })
            .collect();
        if !ids.is_empty() {
            let _ = self.command("scancel").args(&ids).status();
        }
        let queue = self
            .command("squeue")
            .output()
            .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
            .unwrap_or_default();
        anyhow::anyhow!(
            "[{}] the jobs did not finish within {} s (cancelled {ids:?})\n{output}\nsqueue:\n{queue}{}{}",
            s.name,
            limit.as_secs(),
            log_tails(&s.out.join("logs")),
            self.tails()
        )
    }
}
