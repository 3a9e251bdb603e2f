//! The assembly search, the paper's purpose: which arm, assembled from a
//! catalogue's standard modules, does a task best?
//!
//! - [`inputs`]: the module catalogue and the task (RON, validated with
//!   line:col errors like scenes).
//! - [`search`]: every assembly (ordered module sequences within the
//!   limits), the cheap reach bounds that skip some at once, evaluation on
//!   the task's queries with hgpp's certified planner and early rejection
//!   (below the required success, or beaten by a cheaper assembly), and the
//!   ranking: the Pareto front of (success, cost), ties by fewer modules,
//!   then by joint travel (the motions' duration at unit joint speed; wall
//!   time is not reproducible), then by id.
//! - [`output`]: the output folder: records appended as they come (resume),
//!   the summary, `front.csv`, `front.svg`, the best assembly's motions,
//!   and the merge of shard folders.
//! - [`folder`]: the output folder's safety: its lock, writes that never
//!   follow a planted link, outputs never over inputs.
//! - `readback`: the run file and the records read back from a folder,
//!   checked against the catalogue and the task before they are trusted.
//!
//! The global planner is built once per task and its class searches are
//! shared by every assembly ([`planner::PlanningContext::share_classes`]). The same
//! seed gives the same ranking on any number of threads and shards: each
//! (assembly, query) plans with its own seed, assemblies are evaluated in
//! fixed batches, and early rejection only ever removes assemblies that
//! cannot be on the front. (A query that reaches the task's `time_limit`
//! makes its outcome depend on the machine; records say `time-limit` then.)

mod error;
pub mod files;
pub mod folder;
pub mod inputs;
pub mod output;
mod readback;
pub mod search;

pub use error::AssemblyError;
pub use inputs::{Catalogue, InputError, Module, RandomQueries, Task};
pub use output::{AssembleOutcome, RunSpec, assemble, assemble_with, merge};
pub use search::{
    Assembly, AssemblyRecord, DEFAULT_PREPARE_TIME_LIMIT, PrepareError, PrepareStep, PreparedTask,
    Progress, Shard, Stop, rank,
};
