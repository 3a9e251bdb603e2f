//! The planners of hgpp behind one interface (OMPL's `Planner::solve`).
//!
//! A [`PlanningContext`] owns a [`Scene`] and its global planner (MAKLINK
//! free links, the midpoint graph, homotopy cuts: built once), and is shared
//! by every planner of that scene, like OMPL's SpaceInformation. A
//! [`Planner`] owns a context and its own configuration, so it is `'static`
//! and `Send + Sync`: a service or a Python object can hold one. It plans a
//! [`Problem`] (an arm, a start point or configuration, a goal) under a
//! [`Stop`] condition (deadline, cancellation) with a seed, and returns a
//! [`Plan`] whose [`Outcome`] is one value, or a [`QueryError`] for a
//! problem it refuses. The [`registry`] lists the planners by name (`hgpp`,
//! the default; `paper`, the reproduction; `rrt-connect`, the baseline),
//! and feeds the command line, the xtask and the evaluation runners; adding
//! a planner is one file and one registry line (docs/ARCHITECTURE.md).
//!
//! Depends on `geometry`, `scene`, `validity`, `maklink`, `homotopy` and
//! `ga`; above it sit `drawing`, `evaluate`, the binary, the xtask and the
//! tests. It reads no files, draws nothing, and prints nothing.
//!
//! ```
//! use planner::{Hgpp, Planner, Problem, Scene, Stop};
//!
//! let scene = Scene::load("../../scenes/large-obstacle.ron")?;
//! let hgpp = Hgpp::for_scene(&scene)?;
//! // From the arm stretched along +x to the scene's goal, within a second.
//! let start = vec![0.0; scene.robot().dof()];
//! let goal = scene.query().unwrap().goal;
//! let problem = Problem::from_configuration(scene.robot().clone(), start, goal);
//! let plan = hgpp.plan(&problem, &Stop::after(std::time::Duration::from_secs(1)), 1)?;
//! assert!(plan.certified());
//! let tip = scene.robot().end_effector(plan.configurations.last().unwrap());
//! assert!((tip - goal).norm() < 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # The public surface
//!
//! Planning
//! - [`Planner`], [`PlannerSpecs`], [`registry`], [`PlannerEntry`],
//!   [`planner_entry`], [`parse_planner_name`], [`UnknownPlanner`],
//!   [`PlannerOptions`]: the interface and the planners by name.
//! - [`Hgpp`] and [`HgppConfig`], [`Paper`] and [`PaperConfig`] (with
//!   [`Policy`]), [`RrtConnect`] and [`RrtConnectConfig`]: the planners.
//! - [`PlanningContext`]: the scene and its global planner, shared;
//!   [`PlanningContext::share_classes`] lets many arms share one class
//!   search per query (the assembly search).
//! - [`Problem`], [`Start`], [`Stop`], [`QueryError`]: what to plan, when to
//!   stop, why a problem is refused.
//! - [`Plan`], [`Outcome`], [`Stage`], [`Motion`], [`ClassAttempt`],
//!   [`PlanFailure`]: what a query gave; [`Plan::json`] ([`PlanJson`]) is
//!   the command line's JSON, its angles unwrapped ([`INTERPOLATION`]).
//! - [`StartIk`], [`PreparedQuery`]: the paper's start IK
//!   ([`Paper::solve_start`], the trial protocol's reachability test) and a
//!   query made ready for the local planner ([`Paper::prepare`],
//!   [`Paper::follow_class`]).
//!
//! Proofs that no motion exists
//! - [`prove_infeasible`], [`InfeasibilityProof`], [`DEFAULT_GRID`]: a cell
//!   decomposition of the first two joints that finds no connected way from
//!   the start to the goal; [`cell_map`], [`CellMap`], [`Cell`] for the
//!   cells themselves; [`geodesic_from_base`], the cheaper bound that an
//!   end point beyond the reach round the obstacles gives
//!   ([`PlanFailure::BeyondReach`]).
//!
//! The two levels
//! - [`GlobalPlanner`], [`GppConfig`], [`Search`], [`ClassSearch`],
//!   [`PathClass`], [`GppError`]: MAKLINK graph and homotopy classes.
//! - [`LmpConfig`], [`MutationKind`], [`LmpRun`], [`LmpFailure`] and the
//!   default constants: the local planner; [`CcdConfig`], [`RrtConfig`]:
//!   the certified planners' inverse kinematics and c-space search.
//! - [`IkProblem`]: the GA's objective (public for benchmarks of the hot loop).
//!
//! Re-exported from below: [`scene`] (and [`Scene`], [`Robot`], [`Query`],
//! [`SceneError`], ...), [`validity`] ([`CollisionChecker`],
//! [`certify_motion`], [`MotionValidator`], [`Collision`]), and the
//! geometry types [`Point`], [`Polygon`], [`Workspace`].

mod backbone;
mod certified_frame;
mod chain;
mod context;
mod cspace;
mod engine;
mod goal_configuration;
mod gpp;
mod hgpp;
mod lmp;
mod paper;
mod plan;
mod planners;
mod problem;
mod registry;
mod report;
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
pub use lmp::{
    DEFAULT_BASE_MUTATION, DEFAULT_DISTAL_MUTATION, DEFAULT_MUTATION_SIGMA, IkProblem, LmpConfig,
    LmpFailure, LmpRun, MutationKind, PAPER_GOAL_TOLERANCE, PAPER_V_MAX,
};
pub use paper::{Paper, PaperConfig};
pub use plan::{ClassAttempt, Motion, Outcome, Plan, PlanFailure, Policy, Stage};
pub use planners::{Planner, PlannerEntry, PlannerOptions, PlannerSpecs};
pub use problem::{Problem, QueryError, Start, Stop};
pub use registry::{REGISTRY, UnknownPlanner, parse_planner_name, planner_entry, registry};
pub use report::{INTERPOLATION, PlanJson};
pub use rrt_connect::{RrtConnect, RrtConnectConfig};
pub use scene::{
    self, MAX_COORDINATE, MAX_SCENE_BYTES, PointProblem, Position, Query, Robot, RobotError, Scene,
    SceneError, SceneFormat, SceneProblem, SourceMap, read_input_text,
};
pub use validity::{
    self, Cell, CellMap, Collision, CollisionChecker, CollisionOptions, DEFAULT_GRID,
    InfeasibilityProof, MotionCertificate, MotionValidator, cell_map, certify_motion,
    geodesic_from_base, proof_ruled_out, prove_infeasible,
};
