//! hgpp-slurm-test: the Slurm deployment in deploy/slurm/ (submit.sh,
//! assemble.sbatch, merge.sbatch) end to end on a throw-away single-node
//! cluster. `cargo xtask slurm-test [ARGS]` runs it
//! (`cargo run --release -p hgpp-slurm-test -- ARGS`).
//!
//! It installs slurm-wlm and munge if they are missing (apt-get, as root:
//! `install`), starts munged, slurmctld and slurmd of its own in a temporary
//! directory (own key, socket, ports, state, logs; no cgroups, no
//! accounting: `cluster`, with the configuration of ../slurm.conf.in), and
//! then
//! 1. the smoke check (`smoke`): deploy/slurm/submit.sh with a stand-in for
//!    hgpp (../fake-hgpp.sh), once with every shard succeeding (each array
//!    task records its SLURM_ARRAY_TASK_ID and its arguments, the dependent
//!    merge job concatenates them) and once with a failing shard (the merge
//!    must be cancelled and `submit.sh --wait` must fail);
//! 2. unless `--smoke`, the real thing (`assemble`): it builds the release
//!    hgpp, runs `hgpp assemble` on examples/assembly/ unsharded, runs it
//!    through submit.sh as `--shards` array tasks plus the merge, and
//!    compares the merged summary.json `ranking` and front.csv with the
//!    unsharded run.
//!
//! The daemons are stopped at the end, on failure too (a guard's Drop), and
//! any process left over that carries this cluster's SLURM_CONF is killed.
//! It depends on nothing of ours: it tests the deployment by running the
//! real `hgpp` binary, as a cluster would. It needs Linux (Slurm, /proc);
//! elsewhere it only says so, so that the workspace still builds there.

#[cfg(unix)]
mod assemble;
#[cfg(unix)]
mod cluster;
#[cfg(unix)]
mod files;
#[cfg(unix)]
mod install;
#[cfg(unix)]
mod process;
#[cfg(unix)]
mod run;
#[cfg(unix)]
mod smoke;

use std::process::ExitCode;

#[cfg(unix)]
fn main() -> ExitCode {
    use clap::Parser;
    match run::run(&run::Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(not(unix))]
fn main() -> ExitCode {
    eprintln!("error: hgpp-slurm-test runs Slurm's daemons on this machine: it needs Linux");
    ExitCode::FAILURE
}
