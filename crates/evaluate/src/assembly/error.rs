//! Why an assembly search, or a merge of its shards, failed.

use std::path::PathBuf;

use super::files::{LOCK, RECORDS, RUN};
use super::inputs::InputError;
use super::search::PrepareError;

/// Why an assembly search or a merge of its shards failed.
#[derive(Debug, thiserror::Error)]
pub enum AssemblyError {
    /// The task or the catalogue is invalid (every problem found).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The task could not be made ready.
    #[error(transparent)]
    Prepare(#[from] PrepareError),
    /// A file could not be read.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A folder could not be created.
    #[error("cannot create {}", path.display())]
    Create {
        /// The folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("cannot write {}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The worker threads could not be started.
    #[error("cannot start the worker threads")]
    Threads(#[source] rayon::ThreadPoolBuildError),
    /// A line of a records file that is not a record (and not a last line
    /// cut short).
    #[error("{}:{line}: not an assembly record", path.display())]
    NotARecord {
        /// The records file.
        path: PathBuf,
        /// The line, from 1.
        line: usize,
    },
    /// Two records of one assembly in one records file that say different
    /// things.
    #[error("{}: assembly {id} has two records that disagree", path.display())]
    RecordsDisagree {
        /// The records file.
        path: PathBuf,
        /// The assembly.
        id: usize,
    },
    /// The output folder holds a run of other inputs, seed or shard.
    #[error(
        "{} holds a run of other inputs, seed or shard (the {field} differs from its {RUN}); give another --out, or remove {} and {} to start afresh",
        dir.display(),
        run.display(),
        dir.join(RECORDS).display()
    )]
    OtherRun {
        /// The folder.
        dir: PathBuf,
        /// Its run file.
        run: PathBuf,
        /// What differs: `task`, `scene`, `catalogue`, `seed` or `shard`.
        field: &'static str,
    },
    /// A run file that is not one (empty, not JSON, or a field missing or
    /// out of range).
    #[error(
        "{}: {problem}; give another --out, or remove it and the {RECORDS} beside it to start afresh",
        path.display()
    )]
    BadRunFile {
        /// The run file.
        path: PathBuf,
        /// What is wrong with it.
        problem: String,
    },
    /// Records without the run file that says which run they are of.
    #[error(
        "{} holds assembly records but no {RUN}: they may be of any run; give another --out, or remove {} to start afresh",
        dir.display(),
        records.display()
    )]
    RecordsWithoutRun {
        /// The folder.
        dir: PathBuf,
        /// Its records file.
        records: PathBuf,
    },
    /// A record that disagrees with the catalogue or the task.
    #[error("{}:{line}: {problem}", path.display())]
    BadRecord {
        /// The records file.
        path: PathBuf,
        /// The line, from 1.
        line: usize,
        /// What is wrong with it.
        problem: String,
    },
    /// Another run holds the output folder's lock.
    #[error(
        "{} is in use by another run{} (its lock, {}, is held); wait for it to end or give another --out",
        dir.display(),
        holder.map(|p| format!(" (process {p})")).unwrap_or_default(),
        dir.join(LOCK).display()
    )]
    Busy {
        /// The folder.
        dir: PathBuf,
        /// The process holding the lock, if its file says.
        holder: Option<u32>,
    },
    /// An output file that is a symbolic link.
    #[error("{} is a symbolic link: outputs are not written through links (remove it)", path.display())]
    Link {
        /// The link.
        path: PathBuf,
    },
    /// An output that would be written over an input (a usage error).
    #[error(
        "--out {} would overwrite the input {}: give another --out",
        dir.display(),
        input.display()
    )]
    OutputIsInput {
        /// The output folder.
        dir: PathBuf,
        /// The input.
        input: PathBuf,
    },
    /// A merge of no folder.
    #[error("no folders to merge")]
    NoFolders,
    /// A folder to merge without a run file.
    #[error("{} is not an assembly output folder (no {RUN})", dir.display())]
    NotAnOutputFolder {
        /// The folder.
        dir: PathBuf,
        /// Why its run file could not be read.
        #[source]
        source: std::io::Error,
    },
    /// A folder to merge that ran other inputs than the first.
    #[error("{} is a run of other inputs than {} (the {field} differs)", dir.display(), first.display())]
    OtherInputs {
        /// The folder.
        dir: PathBuf,
        /// The first folder.
        first: PathBuf,
        /// The field of the run file that differs.
        field: &'static str,
    },
    /// A folder to merge whose shard is not one of the first folder's split.
    #[error("{}: shard {index}/{count} does not belong to a split into {split}", dir.display())]
    ForeignShard {
        /// The folder.
        dir: PathBuf,
        /// Its shard.
        index: usize,
        /// Its shard count.
        count: usize,
        /// The first folder's shard count.
        split: usize,
    },
    /// Two folders to merge of the same shard.
    #[error("{}: shard {index}/{count} is given twice", dir.display())]
    RepeatedShard {
        /// The second folder of the shard.
        dir: PathBuf,
        /// The shard.
        index: usize,
        /// The shard count.
        count: usize,
    },
    /// A shard that no folder to merge holds.
    #[error("shard {index}/{count} is missing")]
    MissingShard {
        /// The shard.
        index: usize,
        /// The shard count.
        count: usize,
    },
    /// The inputs' files differ from those the shards ran.
    #[error("the task, scene or catalogue changed since the shards ran")]
    InputsChanged,
    /// Records of one assembly in two folders that say different things.
    #[error("assembly {id} has records in two folders that disagree")]
    ShardsDisagree {
        /// The assembly.
        id: usize,
    },
    /// Shards that together hold fewer records than there are assemblies.
    #[error(
        "the shards hold {records} of the {expected} assemblies: a shard did not finish (rerun it to resume)"
    )]
    Unfinished {
        /// Assemblies with a record.
        records: usize,
        /// Assemblies of the catalogue.
        expected: usize,
    },
}

/// The module's results.
pub(crate) type Result<T, E = AssemblyError> = std::result::Result<T, E>;
