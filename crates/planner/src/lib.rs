//! The hierarchical planner of hgpp, and the scene it plans in.
//!
//! A [`Scene`] (workspace, obstacles, robot, optional query) is loaded and
//! validated from RON. The planner proper is layered as in the paper: a global
//! path planner finds end-effector paths in the workspace, one per homotopy
//! class, and a local motion planner follows them with a genetic inverse
//! kinematics solver. This crate is the only one that knows about all of them;
//! the `hgpp` binary and the `xtask` experiments sit on top of it.
//!
//! This crate depends on `geometry`, `maklink`, `homotopy` and `ga`; nothing of
//! ours depends on it except the binary, the xtask and the tests.
//!
//! ```
//! use planner::{Planner, PlannerConfig, Policy, Scene};
//!
//! let scene = Scene::load("../../scenes/large-obstacle.ron")?;
//! let planner = Planner::new(&scene, PlannerConfig::paper(&scene, Policy::AllClasses))?;
//! let plan = planner.plan(&scene.robot, &scene.query.unwrap(), 1)?;
//! assert!(plan.solved);
//! // The first configuration puts the end effector at the start.
//! let tip = scene.robot.end_effector(&plan.configurations[0]);
//! assert!((tip - scene.query.unwrap().start).norm() < 0.1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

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
