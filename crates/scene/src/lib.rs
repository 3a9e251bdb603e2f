//! The scene model of hgpp: what a planning problem is made of, valid by
//! construction.
//!
//! A [`Scene`] is a rectangular workspace, polygonal obstacles, a planar
//! [`Robot`] with a fixed base, and optionally a default [`Query`]. Scenes
//! are read from RON files ([`Scene::load`], [`Scene::parse`]) or built in
//! code ([`Scene::new`]); both run one validation, and every problem is
//! reported with the file, its line and column ([`SceneError`]). The robot
//! carries its forward kinematics (relative joint angles: θ1 from the +x
//! axis, θk from link k−1) and its joint space (limits, the interpolation
//! each joint takes). Serde and RON live here and nowhere else of the
//! planner: everything above works on validated values.
//!
//! Depends on `geometry` only, of our crates.
//!
//! # The public surface
//! - [`Scene`], [`Query`], [`PointProblem`]: the validated scene, an
//!   end-effector query, why a point is not free; [`SceneData`], a scene as
//!   plain values ([`Scene::from_data`], validated as files are).
//! - [`Robot`], [`RobotBuilder`], [`RobotError`], [`RobotProblem`],
//!   [`MAX_LINKS`]: the arm, checked when built; its kinematics
//!   ([`Robot::joint_points`], [`Robot::end_effector`], [`Robot::joint_step`]);
//!   its speed and acceleration limits ([`Robot::max_velocity`],
//!   [`Robot::max_acceleration`], [`DEFAULT_MAX_JOINT_VELOCITY`],
//!   [`DEFAULT_MAX_JOINT_ACCELERATION`]) for trajectories.
//! - [`angle_difference`], [`wrap`], [`sin_cos_fast`]: angles on the circle
//!   and the one sine/cosine of the forward kinematics.
//! - [`SceneError`], [`SceneProblem`], [`Position`], [`SourceMap`],
//!   [`read_input_text`], [`without_bom`], [`InputError`], [`ron_message`]: scene files and
//!   other RON files validated the same way.
//! - [`MAX_COORDINATE`], [`MAX_SCENE_BYTES`], [`MAX_NAME_CHARS`],
//!   [`MAX_START_ANGLE`]: the limits.
//!
//! ```
//! use scene::{Robot, Scene};
//!
//! let scene = Scene::load("../../scenes/large-obstacle.ron")?;
//! let arm: &Robot = scene.robot();
//! let tip = arm.end_effector(&vec![0.0; arm.dof()]);
//! assert!((tip - arm.base()).norm() - arm.reach() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod angles;
mod data;
mod file;
mod format;
mod kinematics;
mod limits;
mod model;
mod robot;
mod source_map;

pub use angles::{angle_difference, wrap};
pub use data::SceneData;
pub use file::{
    InputError, SceneError, SceneFormat, SceneProblem, read_input_text, ron_message, without_bom,
};
pub use format::fmt_num;
pub use kinematics::sin_cos_fast;
pub use limits::{MAX_COORDINATE, MAX_LINKS, MAX_NAME_CHARS, MAX_SCENE_BYTES, MAX_START_ANGLE};
pub use model::{PointProblem, Query, Scene};
pub use robot::{
    DEFAULT_MAX_JOINT_ACCELERATION, DEFAULT_MAX_JOINT_VELOCITY, Robot, RobotBuilder, RobotError,
    RobotProblem,
};
pub use source_map::{Position, SourceMap};
