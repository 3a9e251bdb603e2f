//! The files of an assembly run's output folder: their names, and how a
//! cost is written in them (so that reading them back agrees with what was
//! written).

/// The records file of an output folder.
pub const RECORDS: &str = "assemblies.jsonl";
/// What the run was (task, catalogue, seed, shard), for resuming and merging.
pub const RUN: &str = "run.json";
/// The lock file of an output folder. It is locked with the operating
/// system's advisory lock (`flock`), which the kernel releases when the
/// process ends however it ends (kill -9 included), so a crashed run
/// never leaves the folder locked; it holds the locking process's id, for
/// the message.
pub const LOCK: &str = "run.lock";

/// A cost as written: 12 significant digits, so that a sum of decimal
/// module costs prints as the decimal it is (3.6, not 3.5999999999999996).
pub(crate) fn written_cost(cost: f64) -> f64 {
    format!("{cost:.11e}").parse().unwrap_or(cost)
}
