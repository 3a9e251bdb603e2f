//! Why a scene or a query is rejected.

use std::fmt;

use geometry::Point;

/// Why [`Decomposition::build`](crate::Decomposition::build) rejected a scene.
#[derive(Clone, Debug, PartialEq)]
pub enum MaklinkError {
    /// The workspace is not a finite rectangle wider and taller than a few `EPS`.
    InvalidWorkspace {
        /// The width given.
        width: f64,
        /// The height given.
        height: f64,
    },
    /// A vertex of obstacle `obstacle` lies outside the workspace.
    ObstacleOutsideWorkspace {
        /// Index of the obstacle in the input slice.
        obstacle: usize,
    },
    /// The interiors of two obstacles intersect (touching is allowed).
    ObstaclesOverlap {
        /// The smaller index.
        first: usize,
        /// The larger index.
        second: usize,
    },
}

impl fmt::Display for MaklinkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MaklinkError::InvalidWorkspace { width, height } => write!(
                f,
                "the workspace must be a finite rectangle of positive size, got {width} × {height}"
            ),
            MaklinkError::ObstacleOutsideWorkspace { obstacle } => {
                write!(f, "obstacle {obstacle} has a vertex outside the workspace")
            }
            MaklinkError::ObstaclesOverlap { first, second } => {
                write!(f, "the interiors of obstacles {first} and {second} overlap")
            }
        }
    }
}

impl std::error::Error for MaklinkError {}

/// Which end of a query.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum QueryEndpoint {
    /// The start point.
    Start,
    /// The goal point.
    Goal,
}

/// Why [`VisibilityGraph::with_query`](crate::VisibilityGraph::with_query)
/// rejected a query.
#[derive(Clone, Debug, PartialEq)]
pub enum QueryError {
    /// The point is outside the workspace, strictly inside an obstacle, or
    /// not finite.
    NotInFreeSpace {
        /// Which end of the query.
        endpoint: QueryEndpoint,
        /// The point given.
        point: Point,
    },
}

impl fmt::Display for QueryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            QueryError::NotInFreeSpace { endpoint, point } => write!(
                f,
                "the {} point ({}, {}) is not in free space",
                match endpoint {
                    QueryEndpoint::Start => "start",
                    QueryEndpoint::Goal => "goal",
                },
                point.x,
                point.y
            ),
        }
    }
}

impl std::error::Error for QueryError {}
