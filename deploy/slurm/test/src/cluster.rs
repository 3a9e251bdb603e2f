//! The throw-away cluster: munged, slurmctld and slurmd of its own in the
//! run's directory, started and waited for; dropping it cancels its jobs,
//! stops its daemons and kills anything left over that carries its
//! SLURM_CONF.

mod config;
mod submit;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};

use crate::files::{mkdir, tail, write_mode};
use crate::process::{capture, processes_with_env, program};

pub use submit::Submission;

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
pub struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
    node: String,
    daemons: Vec<Daemon>,
    /// Daemon logs of their own (not standard output).
    logs: Vec<PathBuf>,
}

impl Cluster {
    /// Starts the cluster in `dir` and waits for its node to be idle.
    pub fn start(dir: &Path) -> Result<Self> {
        let node = config::short_hostname()?;
        let user = capture(Command::new("id").arg("-un"))?.trim().to_string();
        make_dirs(dir)?;
        let key = dir.join("munge-key/munge.key");
        config::munge_key(&key)?;
        let socket = dir.join("munge-socket/munge.socket");
        let munge_dir = dir.join("munge");
        let log_dir = dir.join("log");

        // From here on the guard stops whatever has been started.
        let mut cluster = Self {
            dir: dir.to_path_buf(),
            conf: dir.join("slurm.conf"),
            node,
            daemons: Vec::new(),
            logs: vec![
                munge_dir.join("munged.log"),
                log_dir.join("slurmctld.log"),
                log_dir.join("slurmd.log"),
            ],
        };
        cluster.start_munged(&key, &socket)?;
        let hardware = cluster.start_slurm(&user, &socket)?;
        cluster.wait_idle()?;
        println!("slurm-test: node {} idle ({hardware})", cluster.node);
        Ok(cluster)
    }

    /// The run's directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// munged on its own key and socket, and its wait for the socket.
    fn start_munged(&mut self, key: &Path, socket: &Path) -> Result<()> {
        let munge_dir = self.dir.join("munge");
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
        self.spawn("munged", munged)?;
        self.wait_for("munged's socket", Duration::from_secs(15), |_| {
            Ok(socket.exists())
        })
    }

    /// Writes slurm.conf and starts slurmctld and slurmd; the node's
    /// hardware as slurm.conf gives it.
    fn start_slurm(&mut self, user: &str, socket: &Path) -> Result<String> {
        let (ctld_port, slurmd_port) = config::free_ports()?;
        let (hardware, memory) = config::node_hardware();
        let text = config::slurm_conf(&[
            ("NODE", self.node.clone()),
            ("CTLD_PORT", ctld_port.to_string()),
            ("SLURMD_PORT", slurmd_port.to_string()),
            ("USER", user.to_string()),
            ("SOCKET", socket.display().to_string()),
            ("DIR", self.dir.display().to_string()),
            ("HARDWARE", hardware.clone()),
            ("MEMORY", memory.to_string()),
        ])?;
        write_mode(&self.conf, text.as_bytes(), 0o644)?;

        let mut slurmctld = Command::new(program("slurmctld").expect("checked"));
        slurmctld.arg("-D").arg("-f").arg(&self.conf);
        self.spawn("slurmctld", slurmctld)?;
        let mut slurmd = Command::new(program("slurmd").expect("checked"));
        slurmd
            .arg("-D")
            .arg("-f")
            .arg(&self.conf)
            .arg("-N")
            .arg(&self.node);
        self.spawn("slurmd", slurmd)?;
        Ok(format!("{hardware}, RealMemory={memory}"))
    }

    /// Waits for sinfo to show the node idle.
    fn wait_idle(&mut self) -> Result<()> {
        let mut last = String::new();
        self.wait_for(
            &format!("node {} idle in sinfo", self.node),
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
        .with_context(|| format!("the last sinfo said: {last}"))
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

    /// Starts a daemon with its output into log/NAME.out.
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
            if let Some((name, status)) = self.exited()? {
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

    /// The first daemon that has exited, and how.
    fn exited(&mut self) -> Result<Option<(&'static str, std::process::ExitStatus)>> {
        for d in &mut self.daemons {
            if let Some(status) = d.child.try_wait()? {
                return Ok(Some((d.name, status)));
            }
        }
        Ok(None)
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

    /// Kills any process left over that carries this cluster's SLURM_CONF.
    fn kill_strays(&self) {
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
        while let Some(d) = self.daemons.pop() {
            stop(d);
        }
        self.kill_strays();
    }
}

/// The directories of a cluster in `dir`, with their permissions.
fn make_dirs(dir: &Path) -> Result<()> {
    for (sub, mode) in [
        ("munge-key", 0o700),
        ("munge", 0o700),
        ("munge-socket", 0o711),
        ("log", 0o755),
        ("state", 0o700),
        ("spool", 0o755),
    ] {
        mkdir(&dir.join(sub), mode)?;
    }
    Ok(())
}

/// Stops a daemon that is still running: SIGTERM, and after 10 s SIGKILL.
fn stop(mut d: Daemon) {
    if let Ok(Some(_)) = d.child.try_wait() {
        return;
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
