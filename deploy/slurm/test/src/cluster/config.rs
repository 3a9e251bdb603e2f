//! What the cluster is made of: this machine's name and hardware, two free
//! ports, a MUNGE key, and slurm.conf from ../slurm.conf.in.

use std::fs;
use std::net::TcpListener;
use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::{Command, Stdio};

use anyhow::{Context, Result, bail, ensure};

use crate::files::write_mode;
use crate::process::{capture, program};

/// The cluster's configuration with placeholders: `@NAME@` stands for the
/// value of NAME given to [`slurm_conf`] (so the file has no other @, in
/// comments neither).
const SLURM_CONF_IN: &str = include_str!("../../slurm.conf.in");

/// slurm.conf: slurm.conf.in with every placeholder replaced by its value.
pub fn slurm_conf(values: &[(&str, String)]) -> Result<String> {
    let pieces: Vec<&str> = SLURM_CONF_IN.split('@').collect();
    ensure!(
        pieces.len() % 2 == 1,
        "slurm.conf.in: an @ without its closing @"
    );
    let mut text = String::with_capacity(SLURM_CONF_IN.len());
    for (i, piece) in pieces.iter().enumerate() {
        if i % 2 == 0 {
            text.push_str(piece);
        } else if let Some((_, value)) = values.iter().find(|(name, _)| name == piece) {
            text.push_str(value);
        } else {
            bail!("slurm.conf.in: no value for @{piece}@");
        }
    }
    Ok(text)
}

/// `hostname -s` (Slurm's node name for this machine).
pub fn short_hostname() -> Result<String> {
    let name = capture(Command::new("hostname").arg("-s"))
        .or_else(|_| -> Result<String> { Ok(fs::read_to_string("/proc/sys/kernel/hostname")?) })?;
    let name = name.trim().split('.').next().unwrap_or("").to_string();
    ensure!(!name.is_empty(), "cannot tell this machine's host name");
    Ok(name)
}

/// Two free TCP ports for slurmctld and slurmd (not Slurm's defaults, which
/// a real cluster on this machine would hold).
pub fn free_ports() -> Result<(u16, u16)> {
    let a = TcpListener::bind("127.0.0.1:0")?;
    let b = TcpListener::bind("127.0.0.1:0")?;
    Ok((a.local_addr()?.port(), b.local_addr()?.port()))
}

/// The node's layout as `slurmd -C` sees it (CPUs, boards, sockets, cores,
/// threads) and a small RealMemory (MB) slurmd will not find too large.
pub fn node_hardware() -> (String, u64) {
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
pub fn munge_key(path: &Path) -> Result<()> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_placeholder_of_slurm_conf_in_is_filled() {
        let values: Vec<(&str, String)> = [
            "NODE",
            "CTLD_PORT",
            "SLURMD_PORT",
            "USER",
            "SOCKET",
            "DIR",
            "HARDWARE",
            "MEMORY",
        ]
        .map(|n| (n, format!("<{n}>")))
        .into();
        let conf = slurm_conf(&values).unwrap();
        assert!(!conf.contains('@'));
        assert!(conf.contains("SlurmctldHost=<NODE>(127.0.0.1)\n"));
        assert!(conf.contains("StateSaveLocation=<DIR>/state\n"));
        assert!(
            conf.contains("NodeName=<NODE> NodeAddr=127.0.0.1 <HARDWARE> RealMemory=<MEMORY> ")
        );
        assert!(slurm_conf(&values[1..]).is_err());
    }
}
