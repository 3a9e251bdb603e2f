//! Validity of arm configurations and joint-space motions: the one collision
//! model of hgpp, and the motion validators every planner checks its
//! motions with (OMPL's StateValidityChecker and MotionValidator).
//!
//! A configuration is valid when no link touches an obstacle, no joint
//! reaches a wall and, where the arm asks, no two non-adjacent links touch
//! ([`CollisionChecker`]; [`CollisionChecker::explain`] names the link and
//! what it touches). A motion is the straight joint-space interpolation
//! between two configurations, each free joint the shorter way round and
//! each limited one the direct way ([`scene::Robot::joint_step`]). Three
//! [`MotionValidator`]s judge one: [`Certificate`], a proof by conservative
//! advancement that it is free for every t; [`Sampled`], a check at fixed
//! joint steps; and [`SweptRegion`], the paper's criterion, no obstacle
//! vertex inside the region the links sweep. And the converse proof: that a
//! query has no collision-free motion at all ([`prove_infeasible`]).
//!
//! Depends on `geometry` and `scene` only, of our crates.
//!
//! # The public surface
//! - [`CollisionChecker`], [`CollisionOptions`], [`Collision`].
//! - [`MotionValidator`], [`MotionCheck`], [`Certificate`], [`Sampled`],
//!   [`SweptRegion`].
//! - [`certify_motion`], [`MotionCertificate`], [`MIN_STEP`], [`MAX_STEPS`]:
//!   the certificate as a function.
//! - [`prove_infeasible`], [`InfeasibilityProof`], [`DEFAULT_GRID`],
//!   [`cell_map`], [`CellMap`], [`Cell`]: proofs that no motion exists at
//!   all (a cell decomposition of the first two joints).
//! - [`motion_is_free`], [`continuous_valid`], [`mean_joint_variation`]:
//!   the sampled check of one motion and of a path, and the paper's joint
//!   variation.
//! - [`check_path`], [`PathCheck`], [`PathFailure`], [`PathEnds`],
//!   [`configuration_problem`], [`ConfigurationProblem`], [`certify_linear`],
//!   [`MAX_ANGLE`]: the independent re-check of a whole path, interpolated
//!   linearly, whoever planned it (`hgpp verify`).

mod certify;
mod chain_tree;
mod collision;
mod infeasibility;
mod motion;
mod validator;
mod verify;

pub use certify::{
    MAX_STEPS, MIN_STEP, MotionCertificate, certify_motion, certify_motion_between_free,
};
pub use collision::{Collision, CollisionChecker, CollisionOptions};
pub use infeasibility::{
    Cell, CellMap, DEFAULT_GRID, GEODESIC_MAX_CORNERS, InfeasibilityProof, cell_map,
    geodesic_from_base, proof_ruled_out, prove_infeasible,
};
pub use motion::{continuous_valid, mean_joint_variation, motion_is_free};
pub use validator::{
    Certificate, MotionCheck, MotionValidator, Sampled, SweptRegion, swept_vertex,
};
pub use verify::{
    ConfigurationProblem, MAX_ANGLE, PathCheck, PathEnds, PathFailure, certify_linear, check_path,
    configuration_problem,
};
