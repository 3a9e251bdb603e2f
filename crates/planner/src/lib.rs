//! The hierarchical planner of hgpp, and the scene it plans in.
//!
//! A [`Scene`] (workspace, obstacles, robot, optional query) is loaded and
//! validated from RON. The planner proper is layered as in the paper: a global
//! path planner finds end-effector paths in the workspace, one per homotopy
//! class, and a local motion planner follows them with a genetic inverse
//! kinematics solver. This crate is the only one that knows about all of them;
//! the `hgpp` binary and the `xtask` experiments sit on top of it.
//!
//! This crate depends on `geometry` (and later on `maklink`, `homotopy`, `ga`);
//! nothing of ours depends on it except the binary, the xtask and the tests.

pub mod collision;
pub mod figures;
pub mod gpp;
pub mod hierarchical;
pub mod kinematics;
pub mod lmp;
pub mod scene;
pub mod source_map;
pub mod svg;

pub use hierarchical::{Plan, PlanFailure, Planner, PlannerConfig, Policy, QueryError};
pub use scene::{Problem, Query, Robot, Scene, SceneError};
