//! Slurm and MUNGE: installed with apt-get (as root) if a program the test
//! drives is missing.

use std::process::Command;
use std::time::{Duration, Instant};

use anyhow::{Result, bail, ensure};

use crate::process::{capture, program, run_checked};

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

/// The install command, as the messages show it.
const HOW: &str = "apt-get install --no-install-recommends slurm-wlm munge";

/// The programs of [`PROGRAMS`] that are not there.
fn missing() -> Vec<&'static str> {
    PROGRAMS
        .iter()
        .copied()
        .filter(|p| program(p).is_none())
        .collect()
}

/// Installs slurm-wlm and munge if a program is missing; the time it took.
pub fn ensure_installed(skip: bool) -> Result<Option<Duration>> {
    let absent = missing();
    if absent.is_empty() {
        return Ok(None);
    }
    let absent = absent.join(", ");
    can_install(&absent, skip)?;
    println!(
        "slurm-test: missing {absent}: apt-get update && DEBIAN_FRONTEND=noninteractive {}",
        HOW.replacen("install", "install -y", 1)
    );
    let t = Instant::now();
    apt_get_install()?;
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

/// Fails, saying what to do, unless this may install the `absent` programs.
fn can_install(absent: &str, skip: bool) -> Result<()> {
    if skip {
        bail!("missing {absent} and --skip-install given: install them ({HOW})");
    }
    let uid = capture(Command::new("id").arg("-u"))?;
    if uid.trim() != "0" {
        bail!("missing {absent}; installing them needs root: run as root, or `sudo {HOW}` first");
    }
    ensure!(
        program("apt-get").is_some(),
        "missing {absent} and there is no apt-get to install them with: install Slurm and MUNGE"
    );
    Ok(())
}

/// `apt-get update`, then the install of slurm-wlm and munge.
fn apt_get_install() -> Result<()> {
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
    )
}
