//! `cargo xtask slurm-test`: the Slurm deployment (deploy/slurm/) end to end
//! on a throw-away single-node cluster.
//!
//! It installs slurm-wlm and munge if they are missing (apt-get, as root),
//! starts munged, slurmctld and slurmd of its own in a temporary directory
//! (own key, socket, ports, state, logs; no cgroups, no accounting), and
//! then
//! 1. the smoke check: deploy/slurm/submit.sh with a stand-in for hgpp, once
//!    with every shard succeeding (each array task records its
//!    SLURM_ARRAY_TASK_ID and its arguments, the dependent merge job
//!    concatenates them) and once with a failing shard (the merge must be
//!    cancelled and `submit.sh --wait` must fail);
//! 2. unless `--smoke`: the real thing. It builds the release hgpp, runs
//!    `hgpp assemble` on examples/assembly/ unsharded, runs it through
//!    submit.sh as `--shards` array tasks plus the merge, and compares the
//!    merged summary.json `ranking` and front.csv with the unsharded run.
//!
//! The daemons are stopped at the end, on failure too (a guard's Drop), and
//! any process left over that carries this cluster's SLURM_CONF is killed.

use std::fs;
use std::io::Write;
use std::net::TcpListener;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use anyhow::{Context, Result, bail, ensure};

use crate::files::root;

/// Arguments of the slurm-test task.
#[derive(clap::Args, Debug)]
pub struct SlurmTestArgs {
    /// Shards (array tasks) of the cluster runs.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=64))]
    shards: u32,
    /// Keep the temporary directory (configuration, logs, outputs) and say where it is.
    #[arg(long)]
    keep: bool,
    /// Never install slurm-wlm and munge; fail if they are missing.
    #[arg(long)]
    skip_install: bool,
    /// Only the cluster plumbing (submit.sh, the job array, the dependent merge) with a stand-in hgpp.
    #[arg(long)]
    smoke: bool,
    /// The hgpp binary to test (default: build the workspace's release hgpp).
    #[arg(long)]
    hgpp: Option<PathBuf>,
    /// The task of the assemble runs (default: examples/assembly/task.ron).
    #[arg(long)]
    task: Option<PathBuf>,
    /// The catalogue of the assemble runs (default: examples/assembly/catalogue.ron).
    #[arg(long)]
    catalogue: Option<PathBuf>,
    /// Seconds to wait for the jobs of one cluster run.
    #[arg(long, default_value_t = 600, value_parser = clap::value_parser!(u64).range(1..))]
    timeout: u64,
}

/// The programs the test drives.
const PROGRAMS: [&str; 9] = [
    "munged",
    "slurmctld",
    "slurmd",
    "sbatch",
    "sinfo",
    "squeue",
    "scontrol",
    "scancel",
    "bash",
];

/// The seed of the cluster runs (the unsharded reference uses the same).
const SEED: u64 = 1;

pub fn run(args: &SlurmTestArgs) -> Result<()> {
    let timeout = Duration::from_secs(args.timeout);
    let install = ensure_installed(args.skip_install)?;
    let dir = TempDir::new(args.keep)?;
    println!("slurm-test: working in {}", dir.path.display());

    // Before the cluster: build hgpp and run the unsharded reference.
    let reference = if args.smoke {
        None
    } else {
        let hgpp = match &args.hgpp {
            Some(p) => std::path::absolute(p)?,
            None => build_hgpp()?,
        };
        let (task, catalogue) = assembly_inputs(&hgpp, args)?;
        let local = dir.path.join("local");
        println!(
            "slurm-test: unsharded reference: hgpp assemble --seed {SEED} --out {}",
            local.display()
        );
        let t = Instant::now();
        let log = dir.path.join("local.log");
        let mut cmd = Command::new(&hgpp);
        cmd.arg("assemble")
            .arg(&task)
            .arg("--catalogue")
            .arg(&catalogue)
            .arg("--seed")
            .arg(SEED.to_string())
            .arg("--out")
            .arg(&local);
        run_logged(&mut cmd, &log).context("the unsharded hgpp assemble failed")?;
        let wall = t.elapsed();
        println!("slurm-test: unsharded run took {:.2} s", wall.as_secs_f64());
        Some((hgpp, task, catalogue, local, wall))
    };

    let t = Instant::now();
    let cluster = Cluster::start(&dir.path)?;
    let startup = t.elapsed();
    println!("slurm-test: cluster up in {:.1} s", startup.as_secs_f64());

    let t = Instant::now();
    smoke(&cluster, args.shards, timeout)?;
    let smoke_time = t.elapsed();
    println!(
        "slurm-test: smoke check PASS in {:.1} s",
        smoke_time.as_secs_f64()
    );

    let mut passed = true;
    let mut cluster_wall = None;
    if let Some((hgpp, task, catalogue, local, _)) = &reference {
        let out = dir.path.join("slurm");
        let run = cluster.submit(
            "assemble",
            hgpp,
            task,
            catalogue,
            &out,
            args.shards,
            SEED,
            &[],
            timeout,
        )?;
        if !run.success {
            bail!(
                "the cluster run failed:\n{}{}",
                run.output,
                log_tails(&out.join("logs"))
            );
        }
        cluster_wall = Some(run.wall);
        passed = compare(local, &out, args.shards)?;
    }

    drop(cluster);

    println!("slurm-test figures:");
    match install {
        Some(d) => println!(
            "  install (apt-get update + install): {:.1} s",
            d.as_secs_f64()
        ),
        None => println!("  install: already installed"),
    }
    println!("  cluster start: {:.1} s", startup.as_secs_f64());
    println!(
        "  smoke check ({} shards, twice): {:.1} s",
        args.shards,
        smoke_time.as_secs_f64()
    );
    if let (Some((.., local_wall)), Some(cluster_wall)) = (&reference, cluster_wall) {
        println!(
            "  hgpp assemble unsharded: {:.2} s",
            local_wall.as_secs_f64()
        );
        println!(
            "  hgpp assemble on the cluster ({} shards + merge, submission to merged): {:.2} s",
            args.shards,
            cluster_wall.as_secs_f64()
        );
    }
    if args.smoke {
        println!("slurm-test: PASS (smoke check only)");
        Ok(())
    } else if passed {
        println!("slurm-test: PASS");
        Ok(())
    } else {
        println!("slurm-test: FAIL");
        bail!(
            "the merged cluster run differs from the unsharded run (rerun with --keep to inspect)"
        )
    }
}

/// Installs slurm-wlm and munge if a program is missing; the time it took.
fn ensure_installed(skip: bool) -> Result<Option<Duration>> {
    let missing = || -> Vec<&str> {
        PROGRAMS
            .iter()
            .copied()
            .filter(|p| program(p).is_none())
            .collect()
    };
    let absent = missing();
    if absent.is_empty() {
        return Ok(None);
    }
    let how = "apt-get install --no-install-recommends slurm-wlm munge";
    if skip {
        bail!(
            "missing {} and --skip-install given: install them ({how})",
            absent.join(", ")
        );
    }
    let uid = capture(Command::new("id").arg("-u"))?;
    if uid.trim() != "0" {
        bail!(
            "missing {}; installing them needs root: run as root, or `sudo {how}` first",
            absent.join(", ")
        );
    }
    ensure!(
        program("apt-get").is_some(),
        "missing {} and there is no apt-get to install them with: install Slurm and MUNGE",
        absent.join(", ")
    );
    println!(
        "slurm-test: missing {}: apt-get update && DEBIAN_FRONTEND=noninteractive {}",
        absent.join(", "),
        how.replace("install", "install -y")
    );
    let t = Instant::now();
    run_checked(
        Command::new("apt-get")
            .args(["update", "-q"])
            .env("DEBIAN_FRONTEND", "noninteractive"),
    )?;
    run_checked(
        Command::new("apt-get")
            .args([
                "install",
                "-y",
                "-q",
                "--no-install-recommends",
                "slurm-wlm",
                "munge",
            ])
            .env("DEBIAN_FRONTEND", "noninteractive"),
    )?;
    let took = t.elapsed();
    println!("slurm-test: installed in {:.1} s", took.as_secs_f64());
    let still = missing();
    ensure!(
        still.is_empty(),
        "still missing after the install: {}",
        still.join(", ")
    );
    Ok(Some(took))
}

/// A program on PATH or in the sbin directories (not on a user's PATH).
fn program(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(["/usr/local/sbin", "/usr/sbin", "/sbin"].map(PathBuf::from))
        .map(|d| d.join(name))
        .find(|p| {
            p.metadata()
                .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        })
}

/// Runs a command with inherited output; fails unless it succeeds.
fn run_checked(cmd: &mut Command) -> Result<()> {
    let status = cmd
        .status()
        .with_context(|| format!("cannot run {:?}", cmd.get_program()))?;
    ensure!(status.success(), "{cmd:?} failed: {status}");
    Ok(())
}

/// Runs a command with its output into `log`; fails (with the log's tail) unless it succeeds.
fn run_logged(cmd: &mut Command, log: &Path) -> Result<()> {
    let file = fs::File::create(log).with_context(|| format!("cannot create {}", log.display()))?;
    let status = cmd
        .stdout(file.try_clone()?)
        .stderr(file)
        .status()
        .with_context(|| format!("cannot run {:?}", cmd.get_program()))?;
    ensure!(
        status.success(),
        "{cmd:?} failed: {status}\n{}",
        tail(log, 30)
    );
    Ok(())
}

/// A command's standard output; fails unless it succeeds.
fn capture(cmd: &mut Command) -> Result<String> {
    let out = cmd
        .output()
        .with_context(|| format!("cannot run {:?}", cmd.get_program()))?;
    ensure!(
        out.status.success(),
        "{cmd:?} failed: {}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The last `n` lines of a file, indented, under its name.
fn tail(path: &Path, n: usize) -> String {
    let text = fs::read_to_string(path).unwrap_or_else(|e| format!("(cannot read: {e})"));
    let lines: Vec<&str> = text.lines().collect();
    let mut s = format!("--- {} (last {n} lines)\n", path.display());
    for line in &lines[lines.len().saturating_sub(n)..] {
        s.push_str("    ");
        s.push_str(line);
        s.push('\n');
    }
    s
}

/// The tails of every log in a directory.
fn log_tails(dir: &Path) -> String {
    let mut files: Vec<PathBuf> = fs::read_dir(dir)
        .map(|r| r.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.sort();
    files.iter().map(|f| tail(f, 20)).collect()
}

/// Creates a directory with the given permissions.
fn mkdir(path: &Path, mode: u32) -> Result<()> {
    fs::create_dir_all(path).with_context(|| format!("cannot create {}", path.display()))?;
    fs::set_permissions(path, fs::Permissions::from_mode(mode))
        .with_context(|| format!("cannot chmod {}", path.display()))
}

/// Writes a file with the given permissions.
fn write_mode(path: &Path, contents: &[u8], mode: u32) -> Result<()> {
    fs::write(path, contents).with_context(|| format!("cannot write {}", path.display()))?;
    fs::set_permissions(path, fs::Permissions::from_mode(mode))
        .with_context(|| format!("cannot chmod {}", path.display()))
}

/// The temporary directory of a test run, removed at the end unless kept.
#[derive(Debug)]
struct TempDir {
    path: PathBuf,
    keep: bool,
}

impl TempDir {
    fn new(keep: bool) -> Result<Self> {
        let nanos = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let path =
            std::env::temp_dir().join(format!("hgpp-slurm-test-{}-{nanos:09}", std::process::id()));
        fs::create_dir(&path).with_context(|| format!("cannot create {}", path.display()))?;
        // Others may pass through (munged wants its socket's directories
        // executable by all) but not list it.
        fs::set_permissions(&path, fs::Permissions::from_mode(0o711))?;
        Ok(Self { path, keep })
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if self.keep {
            println!("slurm-test: kept {}", self.path.display());
        } else if let Err(e) = fs::remove_dir_all(&self.path) {
            eprintln!("slurm-test: cannot remove {}: {e}", self.path.display());
        }
    }
}

/// A daemon the test started.
#[derive(Debug)]
struct Daemon {
    name: &'static str,
    child: Child,
    /// Its standard output and error.
    log: PathBuf,
}

/// The throw-away cluster. Dropping it cancels its jobs, stops its daemons
/// and kills anything left over that carries its SLURM_CONF.
#[derive(Debug)]
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
    node: String,
    daemons: Vec<Daemon>,
    /// Daemon logs of their own (not standard output).
    logs: Vec<PathBuf>,
}

/// The outcome of one `submit.sh --wait`.
#[derive(Debug)]
struct Submitted {
    success: bool,
    wall: Duration,
    /// What submit.sh printed.
    output: String,
}

impl Cluster {
    fn start(dir: &Path) -> Result<Self> {
        let node = short_hostname()?;
        let user = capture(Command::new("id").arg("-un"))?.trim().to_string();
        let key_dir = dir.join("munge-key");
        let munge_dir = dir.join("munge");
        let socket_dir = dir.join("munge-socket");
        let log_dir = dir.join("log");
        mkdir(&key_dir, 0o700)?;
        mkdir(&munge_dir, 0o700)?;
        mkdir(&socket_dir, 0o711)?;
        mkdir(&log_dir, 0o755)?;
        mkdir(&dir.join("state"), 0o700)?;
        mkdir(&dir.join("spool"), 0o755)?;
        let key = key_dir.join("munge.key");
        munge_key(&key)?;
        let socket = socket_dir.join("munge.socket");
        let conf = dir.join("slurm.conf");

        // From here on the guard stops whatever has been started.
        let mut cluster = Self {
            dir: dir.to_path_buf(),
            conf: conf.clone(),
            node: node.clone(),
            daemons: Vec::new(),
            logs: vec![
                munge_dir.join("munged.log"),
                log_dir.join("slurmctld.log"),
                log_dir.join("slurmd.log"),
            ],
        };

        let mut munged = Command::new(program("munged").expect("checked"));
        munged
            .arg("--foreground")
            .arg(format!("--key-file={}", key.display()))
            .arg(format!("--socket={}", socket.display()))
            .arg(format!(
                "--pid-file={}",
                munge_dir.join("munged.pid").display()
            ))
            .arg(format!(
                "--log-file={}",
                munge_dir.join("munged.log").display()
            ))
            .arg(format!(
                "--seed-file={}",
                munge_dir.join("munged.seed").display()
            ));
        cluster.spawn("munged", munged)?;
        cluster.wait_for("munged's socket", Duration::from_secs(15), |_| {
            Ok(socket.exists())
        })?;

        let (ctld_port, slurmd_port) = free_ports()?;
        let (hardware, memory) = node_hardware();
        let conf_text = format!(
            "# The throw-away single-node cluster of `cargo xtask slurm-test`.
ClusterName=hgpptest
SlurmctldHost={node}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
SlurmUser={user}
SlurmdUser={user}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={socket}
StateSaveLocation={dir}/state
SlurmdSpoolDir={dir}/spool
SlurmctldPidFile={dir}/slurmctld.pid
SlurmdPidFile={dir}/slurmd.pid
SlurmctldLogFile={dir}/log/slurmctld.log
SlurmdLogFile={dir}/log/slurmd.log
# No cgroups (a container has no cgroup control): track processes by
# their parents, bind no tasks, gather no accounting.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
# Keep finished jobs in scontrol (there is no accounting database).
MinJobAge=3600
# Cancel a job whose dependency can never be satisfied.
DependencyParameters=kill_invalid_depend
NodeName={node} NodeAddr=127.0.0.1 {hardware} RealMemory={memory} State=UNKNOWN
PartitionName=debug Default=YES Nodes=ALL MaxTime=INFINITE State=UP
",
            socket = socket.display(),
            dir = dir.display(),
        );
        write_mode(&conf, conf_text.as_bytes(), 0o644)?;

        let mut slurmctld = Command::new(program("slurmctld").expect("checked"));
        slurmctld.arg("-D").arg("-f").arg(&conf);
        cluster.spawn("slurmctld", slurmctld)?;
        let mut slurmd = Command::new(program("slurmd").expect("checked"));
        slurmd.arg("-D").arg("-f").arg(&conf).arg("-N").arg(&node);
        cluster.spawn("slurmd", slurmd)?;

        let mut last = String::new();
        cluster
            .wait_for(
                &format!("node {node} idle in sinfo"),
                Duration::from_secs(60),
                |c| {
                    let out = c
                        .command("sinfo")
                        .args(["-h", "-n", &c.node, "-o", "%T"])
                        .output()?;
                    last = String::from_utf8_lossy(&out.stdout).trim().to_string();
                    if last.is_empty() {
                        last = String::from_utf8_lossy(&out.stderr).trim().to_string();
                    }
                    Ok(out.status.success() && last == "idle")
                },
            )
            .with_context(|| format!("the last sinfo said: {last}"))?;
        println!("slurm-test: node {node} idle ({hardware}, RealMemory={memory})");
        Ok(cluster)
    }

    /// A command with this cluster's SLURM_CONF and none of the caller's
    /// Slurm variables (say, when run inside a job of another cluster).
    fn command(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        let mut cmd = Command::new(program);
        for (k, _) in std::env::vars_os() {
            let k = k.to_string_lossy();
            if k.starts_with("SLURM_") || k.starts_with("SBATCH_") || k.starts_with("SALLOC_") {
                cmd.env_remove(&*k);
            }
        }
        cmd.env("SLURM_CONF", &self.conf);
        cmd
    }

    fn spawn(&mut self, name: &'static str, cmd: Command) -> Result<()> {
        let log = self.dir.join("log").join(format!("{name}.out"));
        let file =
            fs::File::create(&log).with_context(|| format!("cannot create {}", log.display()))?;
        let mut cmd = {
            let mut c = self.command(cmd.get_program());
            c.args(cmd.get_args());
            c
        };
        let child = cmd
            .stdin(Stdio::null())
            .stdout(file.try_clone()?)
            .stderr(file)
            .spawn()
            .with_context(|| format!("cannot start {name}"))?;
        println!("slurm-test: started {name} (pid {})", child.id());
        self.daemons.push(Daemon { name, child, log });
        Ok(())
    }

    /// Waits until `ready`, failing with the daemons' logs if a daemon
    /// exits or the time runs out.
    fn wait_for(
        &mut self,
        what: &str,
        limit: Duration,
        mut ready: impl FnMut(&Self) -> Result<bool>,
    ) -> Result<()> {
        let t = Instant::now();
        loop {
            let mut exited = None;
            for d in &mut self.daemons {
                if let Some(status) = d.child.try_wait()? {
                    exited = Some((d.name, status));
                    break;
                }
            }
            if let Some((name, status)) = exited {
                bail!(
                    "{name} exited ({status}) while waiting for {what}\n{}",
                    self.tails()
                );
            }
            if ready(self)? {
                return Ok(());
            }
            if t.elapsed() > limit {
                bail!(
                    "timed out after {} s waiting for {what}\n{}",
                    limit.as_secs(),
                    self.tails()
                );
            }
            std::thread::sleep(Duration::from_millis(250));
        }
    }

    /// The tails of the daemons' logs.
    fn tails(&self) -> String {
        let mut s = String::new();
        for d in &self.daemons {
            s.push_str(&tail(&d.log, 20));
        }
        for l in &self.logs {
            if l.exists() {
                s.push_str(&tail(l, 20));
            }
        }
        s
    }

    /// Runs `deploy/slurm/submit.sh --wait TASK CATALOGUE OUT SHARDS SEED`
    /// with `HGPP=hgpp` and `env`, cancelling the jobs if it takes longer
    /// than `limit`.
    #[allow(clippy::too_many_arguments)]
    fn submit(
        &self,
        name: &str,
        hgpp: &Path,
        task: &Path,
        catalogue: &Path,
        out: &Path,
        shards: u32,
        seed: u64,
        env: &[(&str, &str)],
        limit: Duration,
    ) -> Result<Submitted> {
        let log = self.dir.join(format!("submit-{name}.log"));
        let file = fs::File::create(&log)?;
        let mut cmd = self.command("bash");
        cmd.arg(root().join("deploy/slurm/submit.sh"))
            .arg("--wait")
            .arg(task)
            .arg(catalogue)
            .arg(out)
            .arg(shards.to_string())
            .arg(seed.to_string())
            .env("HGPP", hgpp)
            .env("CPUS_PER_TASK", "1")
            .env("WAIT_POLL", "1")
            .envs(env.iter().copied())
            .current_dir(&self.dir)
            .stdin(Stdio::null())
            .stdout(file.try_clone()?)
            .stderr(file);
        println!(
            "slurm-test: [{name}] submit.sh --wait {} {} {} {shards} {seed}",
            task.display(),
            catalogue.display(),
            out.display()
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
                let output = fs::read_to_string(&log).unwrap_or_default();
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
                bail!(
                    "[{name}] the jobs did not finish within {} s (cancelled {ids:?})\n{output}\nsqueue:\n{queue}{}{}",
                    limit.as_secs(),
                    log_tails(&out.join("logs")),
                    self.tails()
                );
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
            "[{name}] submit.sh did not submit both jobs ({status})"
        );
        Ok(Submitted {
            success: status.success(),
            wall,
            output,
        })
    }

    /// Cancels this cluster's jobs and waits a little for them to go.
    fn cancel_jobs(&self) {
        let Ok(out) = self.command("squeue").args(["-h", "-o", "%i"]).output() else {
            return;
        };
        let ids: Vec<String> = String::from_utf8_lossy(&out.stdout)
            .split_whitespace()
            .map(str::to_string)
            .collect();
        if ids.is_empty() {
            return;
        }
        println!("slurm-test: cancelling jobs {}", ids.join(" "));
        let _ = self.command("scancel").args(&ids).status();
        let t = Instant::now();
        while t.elapsed() < Duration::from_secs(15) {
            match self.command("squeue").args(["-h", "-o", "%i"]).output() {
                Ok(o) if !o.stdout.iter().all(u8::is_ascii_whitespace) => {
                    std::thread::sleep(Duration::from_millis(250));
                }
                _ => break,
            }
        }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let running = self
            .daemons
            .iter_mut()
            .filter_map(|d| matches!(d.child.try_wait(), Ok(None)).then_some(()))
            .count();
        if running == self.daemons.len() && running > 0 {
            self.cancel_jobs();
        }
        // slurmd, slurmctld, munged: the reverse of their start.
        while let Some(mut d) = self.daemons.pop() {
            if let Ok(Some(_)) = d.child.try_wait() {
                continue;
            }
            let pid = d.child.id().to_string();
            let _ = Command::new("kill").args(["-TERM", &pid]).status();
            let t = Instant::now();
            let exited = loop {
                match d.child.try_wait() {
                    Ok(Some(_)) => break true,
                    Ok(None) if t.elapsed() < Duration::from_secs(10) => {
                        std::thread::sleep(Duration::from_millis(100));
                    }
                    _ => break false,
                }
            };
            if !exited {
                let _ = d.child.kill();
                let _ = d.child.wait();
            }
            println!(
                "slurm-test: stopped {} (pid {pid}{})",
                d.name,
                if exited { "" } else { ", killed" }
            );
        }
        let strays = processes_with_env(&format!("SLURM_CONF={}", self.conf.display()));
        if strays.is_empty() {
            println!("slurm-test: no stray processes");
        } else {
            println!("slurm-test: killing stray processes {strays:?}");
            for pid in strays {
                let _ = Command::new("kill")
                    .args(["-KILL", &pid.to_string()])
                    .status();
            }
        }
    }
}

/// The processes (other than this one) whose environment holds `entry`.
fn processes_with_env(entry: &str) -> Vec<u32> {
    let me = std::process::id();
    let Ok(dir) = fs::read_dir("/proc") else {
        return Vec::new();
    };
    dir.filter_map(|e| e.ok()?.file_name().to_str()?.parse::<u32>().ok())
        .filter(|&pid| pid != me)
        .filter(|pid| {
            fs::read(format!("/proc/{pid}/environ"))
                .is_ok_and(|env| env.split(|&b| b == 0).any(|v| v == entry.as_bytes()))
        })
        .collect()
}

/// `hostname -s` (Slurm's node name for this machine).
fn short_hostname() -> Result<String> {
    let name = capture(Command::new("hostname").arg("-s"))
        .or_else(|_| -> Result<String> { Ok(fs::read_to_string("/proc/sys/kernel/hostname")?) })?;
    let name = name.trim().split('.').next().unwrap_or("").to_string();
    ensure!(!name.is_empty(), "cannot tell this machine's host name");
    Ok(name)
}

/// Two free TCP ports for slurmctld and slurmd (not Slurm's defaults, which
/// a real cluster on this machine would hold).
fn free_ports() -> Result<(u16, u16)> {
    let a = TcpListener::bind("127.0.0.1:0")?;
    let b = TcpListener::bind("127.0.0.1:0")?;
    Ok((a.local_addr()?.port(), b.local_addr()?.port()))
}

/// The node's layout as `slurmd -C` sees it (CPUs, boards, sockets, cores,
/// threads) and a small RealMemory (MB) slurmd will not find too large.
fn node_hardware() -> (String, u64) {
    let seen = program("slurmd")
        .and_then(|p| Command::new(p).arg("-C").output().ok())
        .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
        .unwrap_or_default();
    let first = seen.lines().next().unwrap_or("");
    let field = |key: &str| {
        first
            .split_whitespace()
            .find_map(|f| f.strip_prefix(key)?.strip_prefix('='))
    };
    let layout: Vec<String> = [
        "CPUs",
        "Boards",
        "SocketsPerBoard",
        "CoresPerSocket",
        "ThreadsPerCore",
    ]
    .iter()
    .filter_map(|k| field(k).map(|v| format!("{k}={v}")))
    .collect();
    let hardware = if layout.len() == 5 {
        layout.join(" ")
    } else {
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        format!("CPUs={cpus}")
    };
    let memory = field("RealMemory")
        .and_then(|m| m.parse::<u64>().ok())
        .map_or(512, |m| m.min(1024));
    (hardware, memory)
}

/// A MUNGE key at `path`, readable by its owner only: `mungekey` if there
/// is one, else 1024 random bytes.
fn munge_key(path: &Path) -> Result<()> {
    if let Some(mungekey) = program("mungekey") {
        let ok = Command::new(mungekey)
            .arg("--create")
            .arg(format!("--keyfile={}", path.display()))
            .stdout(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if ok && path.exists() {
            fs::set_permissions(path, fs::Permissions::from_mode(0o400))?;
            return Ok(());
        }
    }
    let mut key = vec![0u8; 1024];
    use std::io::Read;
    fs::File::open("/dev/urandom")
        .and_then(|mut f| f.read_exact(&mut key))
        .context("cannot read /dev/urandom for the munge key")?;
    write_mode(path, &key, 0o400)
}

/// The stand-in for hgpp of the smoke check: `assemble` records its
/// arguments and array task, `merge-assemblies` concatenates the shards'
/// task ids in the order given; FAKE_FAIL_SHARD=k makes shard k fail.
const FAKE_HGPP: &str = r#"#!/bin/sh
set -eu
cmd=$1
shift
case "$cmd" in
assemble)
    all="$*"
    shard=""
    out=""
    while [ $# -gt 0 ]; do
        case "$1" in
        --shard) shard=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        *) shift ;;
        esac
    done
    mkdir -p "$out"
    printf '%s\n' "$all" > "$out/args.txt"
    printf '%s\n' "${SLURM_ARRAY_TASK_ID:-none}" > "$out/task-id.txt"
    if [ "${FAKE_FAIL_SHARD:-}" = "${shard%%/*}" ]; then
        echo "failing shard $shard on purpose" >&2
        exit 3
    fi
    ;;
merge-assemblies)
    out=""
    dirs=""
    while [ $# -gt 0 ]; do
        case "$1" in
        --out) out=$2; shift 2 ;;
        *) dirs="$dirs $1"; shift ;;
        esac
    done
    mkdir -p "$out"
    for d in $dirs; do cat "$d/task-id.txt"; done > "$out/merged.txt"
    ;;
*)
    echo "fake hgpp: unknown command $cmd" >&2
    exit 2
    ;;
esac
"#;

/// The plumbing: submit.sh's array and dependent merge with the stand-in,
/// all shards succeeding, then one failing.
fn smoke(cluster: &Cluster, shards: u32, limit: Duration) -> Result<()> {
    let dir = cluster.dir.join("smoke");
    mkdir(&dir, 0o755)?;
    let fake = dir.join("fake-hgpp");
    write_mode(&fake, FAKE_HGPP.as_bytes(), 0o755)?;
    let task = dir.join("task.ron");
    let catalogue = dir.join("catalogue.ron");
    write_mode(&task, b"()\n", 0o644)?;
    write_mode(&catalogue, b"()\n", 0o644)?;
    let seed = 7;

    let out = dir.join("ok");
    let run = cluster.submit(
        "smoke",
        &fake,
        &task,
        &catalogue,
        &out,
        shards,
        seed,
        &[],
        limit,
    )?;
    let context = || format!("{}{}", run.output, log_tails(&out.join("logs")));
    ensure!(run.success, "smoke: submit.sh --wait failed\n{}", context());
    for i in 1..=shards {
        let shard = out.join(format!("shard-{i}"));
        let args = fs::read_to_string(shard.join("args.txt"))
            .with_context(|| format!("smoke: shard {i} wrote nothing\n{}", context()))?;
        let expected = format!(
            "{} --catalogue {} --seed {seed} --threads 1 --shard {i}/{shards} --out {}",
            task.display(),
            catalogue.display(),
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

    let failing = shards.min(2).to_string();
    let out = dir.join("fail");
    let run = cluster.submit(
        "smoke-fail",
        &fake,
        &task,
        &catalogue,
        &out,
        shards,
        seed,
        &[("FAKE_FAIL_SHARD", &failing)],
        limit,
    )?;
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
fn assembly_inputs(hgpp: &Path, args: &SlurmTestArgs) -> Result<(PathBuf, PathBuf)> {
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
    let task = match &args.task {
        Some(p) => std::path::absolute(p)?,
        None => example.join("task.ron"),
    };
    let catalogue = match &args.catalogue {
        Some(p) => std::path::absolute(p)?,
        None => example.join("catalogue.ron"),
    };
    for f in [&task, &catalogue] {
        ensure!(f.is_file(), "no {}", f.display());
    }
    Ok((task, catalogue))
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

/// Lines of a file, if it is there.
fn line_count(path: &Path) -> Option<usize> {
    fs::read_to_string(path).ok().map(|t| t.lines().count())
}

/// Compares the merged cluster run in `out` with the unsharded run in
/// `local`: summary.json's ranking and front.csv must be the same.
fn compare(local: &Path, out: &Path, shards: u32) -> Result<bool> {
    let merged = out.join("merged");
    let (a, b) = (ranking(local)?, ranking(&merged)?);
    let same_ranking = a == b;
    let entries = |v: &serde_json::Value| v.as_array().map_or(1, Vec::len);
    println!(
        "slurm-test: summary.json ranking: {} ({} entries unsharded, {} merged)",
        if same_ranking { "same" } else { "DIFFERENT" },
        entries(&a),
        entries(&b)
    );
    let read = |d: &Path| {
        let p = d.join("front.csv");
        fs::read(&p).with_context(|| format!("cannot read {}", p.display()))
    };
    let (fa, fb) = (read(local)?, read(&merged)?);
    let same_front = fa == fb;
    println!(
        "slurm-test: front.csv: {} ({} and {} bytes)",
        if same_front {
            "byte for byte the same"
        } else {
            "DIFFERENT"
        },
        fa.len(),
        fb.len()
    );
    if !same_front {
        let mut err = std::io::stdout().lock();
        let _ = writeln!(err, "unsharded:\n{}", String::from_utf8_lossy(&fa));
        let _ = writeln!(err, "merged:\n{}", String::from_utf8_lossy(&fb));
    }
    // The records: each assembly evaluated in exactly one shard (a note,
    // the contract is the ranking and the front).
    if let Some(all) = line_count(&local.join("assemblies.jsonl")) {
        let sharded: Option<usize> = (1..=shards)
            .map(|i| line_count(&out.join(format!("shard-{i}/assemblies.jsonl"))))
            .sum();
        let merged_records = line_count(&merged.join("assemblies.jsonl"));
        println!(
            "slurm-test: assemblies.jsonl records: {all} unsharded, {} over the shards, {} merged",
            sharded.map_or("?".into(), |n| n.to_string()),
            merged_records.map_or("?".into(), |n| n.to_string())
        );
    }
    Ok(same_ranking && same_front)
}
