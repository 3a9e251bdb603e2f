//! The arguments and the order of a test run: install, the unsharded
//! reference, the cluster, the smoke check, the cluster run and its
//! comparison, the figures and the verdict.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Result, bail};

use crate::assemble;
use crate::cluster::Cluster;
use crate::files::TempDir;
use crate::install::ensure_installed;
use crate::smoke::smoke;

/// Arguments of hgpp-slurm-test (`cargo xtask slurm-test`).
#[derive(clap::Parser, Debug)]
#[command(
    name = "hgpp-slurm-test",
    about = "deploy/slurm/ end to end on a throw-away single-node Slurm cluster (installs slurm-wlm, munge if missing)"
)]
pub struct Args {
    /// Shards (array tasks) of the cluster runs.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub shards: u32,
    /// Keep the temporary directory (configuration, logs, outputs) and say where it is.
    #[arg(long)]
    pub keep: bool,
    /// Never install slurm-wlm and munge; fail if they are missing.
    #[arg(long)]
    pub skip_install: bool,
    /// Only the cluster plumbing (submit.sh, the job array, the dependent merge) with a stand-in hgpp.
    #[arg(long)]
    pub smoke: bool,
    /// The hgpp binary to test (default: build the workspace's release hgpp).
    #[arg(long)]
    pub hgpp: Option<PathBuf>,
    /// The task of the assemble runs (default: examples/assembly/task.ron).
    #[arg(long)]
    pub task: Option<PathBuf>,
    /// The catalogue of the assemble runs (default: examples/assembly/catalogue.ron).
    #[arg(long)]
    pub catalogue: Option<PathBuf>,
    /// Seconds to wait for the jobs of one cluster run.
    #[arg(long, default_value_t = 600, value_parser = clap::value_parser!(u64).range(1..))]
    pub timeout: u64,
}

/// How long the steps took.
#[derive(Debug)]
struct Figures {
    /// The install, if there was one.
    install: Option<Duration>,
    startup: Duration,
    smoke: Duration,
    /// The unsharded run and the cluster run (not with `--smoke`).
    assemble: Option<(Duration, Duration)>,
}

pub fn run(args: &Args) -> Result<()> {
    let timeout = Duration::from_secs(args.timeout);
    let install = ensure_installed(args.skip_install)?;
    let dir = TempDir::new(args.keep)?;
    println!("slurm-test: working in {}", dir.path.display());

    // Before the cluster: build hgpp and run the unsharded reference.
    let reference = if args.smoke {
        None
    } else {
        Some(assemble::reference(args, &dir.path)?)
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

    let compared = match &reference {
        Some(r) => Some(assemble::on_cluster(&cluster, r, args.shards, timeout)?),
        None => None,
    };
    drop(cluster);

    print_figures(
        args.shards,
        &Figures {
            install,
            startup,
            smoke: smoke_time,
            assemble: reference
                .as_ref()
                .zip(compared)
                .map(|(r, c)| (r.wall, c.wall)),
        },
    );
    verdict(args.smoke, compared.is_none_or(|c| c.same))
}

fn print_figures(shards: u32, figures: &Figures) {
    println!("slurm-test figures:");
    match figures.install {
        Some(d) => println!(
            "  install (apt-get update + install): {:.1} s",
            d.as_secs_f64()
        ),
        None => println!("  install: already installed"),
    }
    println!("  cluster start: {:.1} s", figures.startup.as_secs_f64());
    println!(
        "  smoke check ({shards} shards, twice): {:.1} s",
        figures.smoke.as_secs_f64()
    );
    if let Some((local_wall, cluster_wall)) = figures.assemble {
        println!(
            "  hgpp assemble unsharded: {:.2} s",
            local_wall.as_secs_f64()
        );
        println!(
            "  hgpp assemble on the cluster ({shards} shards + merge, submission to merged): {:.2} s",
            cluster_wall.as_secs_f64()
        );
    }
}

/// PASS or FAIL.
fn verdict(smoke_only: bool, passed: bool) -> Result<()> {
    if smoke_only {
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
