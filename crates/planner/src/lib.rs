//! The hierarchical planner of hgpp, and the scene it plans in.
//!
//! A [`Scene`] (workspace, obstacles, robot, optional query) is loaded from
//! RON or built with [`Scene::new`], and is valid by construction. The
//! planner proper is layered as in the paper: a global path planner finds
//! end-effector paths in the workspace, one per homotopy class, and a local
//! motion planner follows them with a genetic inverse kinematics solver.
//! This crate is the only one that knows about all of them; the evaluation
//! library, the `hgpp` binary and the `xtask` experiments sit on top of it
//! and use only the surface listed below.
//!
//! This crate depends on `geometry`, `maklink`, `homotopy` and `ga`; nothing of
//! ours depends on it except the drawing crate, the evaluation library, the
//! binary, the xtask and the tests. It draws nothing: its pictures are the
//! `drawing` crate's.
//!
//! ```
//! use planner::{Planner, PlannerConfig, Policy, Scene};
//!
//! let scene = Scene::load("../../scenes/large-obstacle.ron")?;
//! let planner = Planner::new(&scene, PlannerConfig::paper(&scene, Policy::AllClasses))?;
//! let plan = planner.plan(scene.robot(), &scene.query().unwrap(), 1)?;
//! assert!(plan.solved);
//! // The first configuration puts the end effector at the start.
//! let tip = scene.robot().end_effector(&plan.configurations[0]);
//! assert!((tip - scene.query().unwrap().start).norm() < 0.1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # The public surface
//!
//! Scenes
//! - [`Scene`], [`Robot`], [`Query`]: the validated scene, the arm (with its
//!   forward kinematics), an end-effector query.
//! - [`SceneError`], [`SceneProblem`], [`Position`]: every problem of a scene
//!   file, with its line and column; [`SourceMap`], the positions of a RON
//!   text's values, for other RON files validated the same way.
//! - [`MAX_COORDINATE`]: the largest workspace side accepted.
//! - [`Point`], [`Polygon`], [`Workspace`]: the geometry types scenes are made of.
//!
//! Planning
//! - [`Planner`], [`PlannerConfig`], [`Policy`]: the hierarchical planner of
//!   one scene and its parameters; [`Planner::with_config`] and
//!   [`Planner::share_classes`] let many arms share one global planner and
//!   one class search per query.
//! - [`Plan`], [`ClassAttempt`], [`PlanFailure`], [`QueryError`]: what a query
//!   gave, what it tried, why it failed or was refused.
//! - [`StartIk`], [`PreparedQuery`]: the start's inverse kinematics (the one
//!   entry point, [`Planner::solve_start`]) and a query made ready for the
//!   local planner ([`Planner::prepare`], [`Planner::follow_class`]).
//!
//! Proofs that no motion exists
//! - [`prove_infeasible`], [`InfeasibilityProof`], [`DEFAULT_GRID`]: a cell
//!   decomposition of the first two joints that finds no connected way from
//!   the start to the goal; [`cell_map`], [`CellMap`], [`Cell`] for the
//!   cells themselves.
//!
//! The two levels
//! - [`GlobalPlanner`], [`GppConfig`], [`Search`], [`ClassSearch`],
//!   [`PathClass`], [`GppError`]: MAKLINK graph and homotopy classes.
//! - [`LmpConfig`], [`MutationKind`], [`LmpRun`], [`LmpFailure`] and the
//!   default constants: the local planner.
//! - [`IkProblem`], [`CollisionChecker`], [`CollisionOptions`]: the GA's
//!   objective and the collision model (public for benchmarks and tests of
//!   the hot loop).
//!
//! Angles
//! - [`wrap`]: an angle wrapped into `[-π, π)`. Callers that take angles
//!   from outside (a drawing of the arm in a given configuration) wrap them
//!   before the forward kinematics, whose fast sine holds for moderate
//!   angles only.

mod certified_frame;
mod context;
mod cspace;
mod engine;
mod gpp;
mod hgpp;
mod infeasibility;
mod lmp;
mod paper;
mod plan;
mod planners;
mod rrt_connect;

pub use geometry::{Point, Polygon, PolygonError, Workspace};

pub use context::PlanningContext;
pub use cspace::ik::CcdConfig;
pub use cspace::rrt::RrtConfig;
pub use engine::{PreparedQuery, StartIk};
pub use gpp::{
    ClassSearch, ClassStream, GlobalPlanner, GppConfig, GppError, PathClass, Search, SearchStop,
};
pub use hgpp::{Hgpp, HgppConfig};
pub use infeasibility::{
    Cell, CellMap, DEFAULT_GRID, InfeasibilityProof, cell_map, prove_infeasible,
};
pub use lmp::{
    DEFAULT_BASE_MUTATION, DEFAULT_DISTAL_MUTATION, DEFAULT_MUTATION_SIGMA, IkProblem, LmpConfig,
    LmpFailure, LmpRun, MutationKind, PAPER_GOAL_TOLERANCE, PAPER_V_MAX,
};
pub use paper::{Paper, PaperConfig, Policy};
pub use plan::{ClassAttempt, Motion, Outcome, Plan, PlanFailure, Stage};
pub use planners::{
    Planner, PlannerEntry, PlannerOptions, PlannerSpecs, Problem, QueryError, REGISTRY, Start,
    Stop, UnknownPlanner, parse_planner_name, planner_entry, registry,
};
pub use rrt_connect::{RrtConnect, RrtConnectConfig};
pub use scene::{
    self, MAX_COORDINATE, MAX_SCENE_BYTES, PointProblem, Position, Query, Robot, RobotError, Scene,
    SceneError, SceneProblem, SourceMap, read_input_text,
};
pub use validity::{
    self, Collision, CollisionChecker, CollisionOptions, MotionCertificate, MotionValidator,
    certify_motion,
};
