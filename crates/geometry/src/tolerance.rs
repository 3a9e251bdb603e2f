//! The tolerance policy shared by every predicate of this crate.
//!
//! Scenes are given in workspace units with coordinates up to about 1e4. At
//! that magnitude adjacent `f64` values are 1.8e-12 apart, and the few
//! floating-point operations inside a predicate add errors of the same order.
//! A single absolute length, [`EPS`], separates "equal" from "different":
//!
//! * two points are the same point when they are at most `EPS` apart;
//! * three points are collinear when the height of their triangle over its
//!   longest side is at most `EPS` (see [`crate::orientation`]). Measuring
//!   against the longest side makes the test symmetric in its arguments;
//! * a point is on a segment or on a polygon boundary when its distance to it
//!   is at most `EPS`.
//!
//! `EPS` is 1e-9: three orders of magnitude above the rounding noise at 1e4,
//! and many orders below any feature a scene would describe. Angles are
//! compared with [`ANGLE_EPS`], which is `EPS` over a unit length.

/// Absolute length below which two points, or a point and a curve, coincide.
pub const EPS: f64 = 1e-9;

/// Angle (radians) below which two directions are taken to be the same.
pub const ANGLE_EPS: f64 = 1e-9;
