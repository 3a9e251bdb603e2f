//! Planar geometry for hgpp: the bottom layer of the workspace.
//!
//! Everything the planner knows about space lives here: [`Segment`]s, simple
//! [`Polygon`]s, the axis-aligned [`Workspace`] rectangle, the predicates that
//! relate them (orientation, segment intersection, point location, vertex
//! angles, polygon overlap), the [`SweptRegion`] of an arm motion (the paper's
//! Fig. 7–8 check), an [`ObstacleSet`] tuned for the planner's hot loop, and
//! a [`GeodesicField`] that bounds shortest paths round the obstacles.
//!
//! All coordinates are `f64`; the public point and vector types are
//! nalgebra's [`Point2`] and [`Vector2`]. Every predicate follows the single
//! tolerance policy documented in [`tolerance`], chosen so that results are
//! stable for coordinates up to 1e4 in magnitude.
//!
//! This crate depends on no other crate of hgpp.

pub mod aabb;
pub mod geodesic;
pub mod grid;
pub mod obstacles;
pub mod polygon;
pub mod predicates;
pub mod segment;
mod simplicity;
pub mod swept;
pub mod tolerance;
pub mod workspace;

pub use aabb::Aabb;
pub use geodesic::GeodesicField;
pub use grid::AabbGrid;
pub use nalgebra::{Point2, Vector2};
pub use obstacles::ObstacleSet;
pub use polygon::{Location, Polygon, PolygonError, VertexKind, polygons_overlap};
pub use predicates::{Orientation, orientation, point_segment_distance, segment_distance};
pub use segment::{Segment, SegmentIntersection};
pub use swept::SweptRegion;
pub use workspace::Workspace;

/// A point of the plane. nalgebra's type, so that callers can use its algebra.
pub type Point = Point2<f64>;
/// A displacement in the plane.
pub type Vector = Vector2<f64>;

/// Shorthand for `Point::new(x, y)`.
#[inline]
pub fn pt(x: f64, y: f64) -> Point {
    Point::new(x, y)
}
