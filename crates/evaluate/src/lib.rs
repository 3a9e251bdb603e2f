//! Evaluation of planners over many queries: the layer between the planner
//! and the tools that report on it (`cargo xtask`, and later `hgpp assemble`).
//!
//! - [`trials`]: the paper's trial protocol (§III.A): a random free base, and
//!   a start and a goal that one GA inverse-kinematics run reaches from it.
//!   Trial `i` of seed `s` draws only from its own random stream.
//! - [`run`]: any planner behind the [`Contender`] trait, run over trials in
//!   parallel on the current rayon pool, giving one [`Record`] per planner
//!   and trial; [`PlannerContender`] runs any planner through the
//!   `planner::Planner` trait, [`HierarchicalContender`] the paper's
//!   planner under both policies. Records do not depend on the number of
//!   threads.
//! - [`summary`]: solved counts, times and failure kinds per planner.
//! - [`rerun`]: the trials hgpp left unsolved, proven infeasible, solved by
//!   a long rerun, or left probably infeasible.
//! - [`experiments`]: the paper's GA experiments (§III.B): the mutation-rate
//!   sweep and population reuse against random initial populations.
//! - [`long_arms`]: the long-arm benchmark: OMPL's planar-manipulator
//!   worlds (corridor, constricted) for arms of 10 to 1,000 links from a
//!   straight start, and the paper's scenes with their arm split into more
//!   links, on the paper's trials.
//! - [`scaling`]: the scaling benchmark, random scenes of 10 to 1,000
//!   obstacles: building the global planner, the first class, a plan.
//! - [`assembly`]: the assembly search: rank module assemblies for a task
//!   by success and cost, in parallel and in shards, resumable.
//! - the functions [`benchmark_log`], [`ompl_planner_name`]: records as an OMPL benchmark log (through the
//!   `ompl-log` crate), for Planner Arena.
//!
//! It uses only the public APIs of the planner and of the `drawing` crate
//! (the assembly search's pictures of its best motions; the bar charts and
//! heat maps of results are `drawing`'s), and knows nothing of command
//! lines or terminals: callers pass progress callbacks. JSON values
//! (`serde_json`) are its output format. Only the assembly search touches files: its task
//! and catalogue, and its output folder, which a resumed or merged run must
//! read back.
//!
//! ```no_run
//! use evaluate::{HierarchicalContender, TrialProtocol, run_trials, summary::Summary};
//! use planner::{Paper, Policy, Scene};
//!
//! let scene = Scene::load("scenes/narrow-passage.ron")?;
//! let planner = Paper::for_scene(&scene, Policy::AllClasses)?;
//! let protocol = TrialProtocol::new(&planner, 1);
//! let contender = HierarchicalContender::new(&planner, None);
//! let outcomes = run_trials(&protocol, &contender, 0..100, &|| {})?;
//! let records: Vec<_> = outcomes.iter().flat_map(|o| &o.records).collect();
//! let all = Summary::of("all", &records);
//! println!("{} of {} solved", all.solved, all.trials);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod assembly;
pub mod experiments;
pub mod long_arms;
mod ompl;
pub mod rerun;
pub mod run;
pub mod scaling;
pub mod summary;
pub mod trials;

pub use ompl::{benchmark_log, ompl_planner_name};
pub use run::{
    Contender, Contenders, HierarchicalContender, PlannerContender, Record, TrialOutcome,
    rerun_trials, run_trials,
};
pub use trials::{Trial, TrialError, TrialProtocol, protocol_options};

/// The OMPL benchmark-log writer, for the header type [`ompl_log::Experiment`].
pub use ompl_log;
