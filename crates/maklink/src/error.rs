//! Why a scene or a query is rejected.

use geometry::Point;

/// Why [`Decomposition::build`](crate::Decomposition::build) rejected a scene.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MaklinkError {
    /// The workspace is not a finite rectangle wider and taller than a few `EPS`.
    #[error("the workspace must be a finite rectangle of positive size, got {width} × {height}")]
    InvalidWorkspace {
        /// The width given.
        width: f64,
        /// The height given.
        height: f64,
    },
    /// A vertex of obstacle `obstacle` lies outside the workspace.
    #[error("obstacle {obstacle} has a vertex outside the workspace")]
    ObstacleOutsideWorkspace {
        /// Index of the obstacle in the input slice.
        obstacle: usize,
    },
    /// The caller's deadline passed before the decomposition or the graph
    /// was built.
    #[error("the time limit ran out while building the decomposition and its graph")]
    TimeLimit,
    /// The visibility graph would hold more than
    /// [`MAX_GRAPH_EDGES`](crate::MAX_GRAPH_EDGES) edges, its memory cap.
    #[error(
        "the visibility graph would have more than {cap} edges, its memory cap (the midpoints of so many free links see too many others)"
    )]
    GraphTooLarge {
        /// The cap.
        cap: usize,
    },
    /// The interiors of two obstacles intersect (touching is allowed).
    #[error("the interiors of obstacles {first} and {second} overlap")]
    ObstaclesOverlap {
        /// The smaller index.
        first: usize,
        /// The larger index.
        second: usize,
    },
}

/// Which end of a query.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum QueryEndpoint {
    /// The start point.
    Start,
    /// The goal point.
    Goal,
}

impl QueryEndpoint {
    /// The word used in messages: `"start"` or `"goal"`.
    fn word(self) -> &'static str {
        match self {
            QueryEndpoint::Start => "start",
            QueryEndpoint::Goal => "goal",
        }
    }
}

/// Why a start or goal point cannot be added to the visibility graph by
/// [`VisibilityGraph::with_query`](crate::VisibilityGraph::with_query).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum QueryPointError {
    /// The point is outside the workspace, strictly inside an obstacle, or
    /// not finite.
    #[error(
        "the {} point ({}, {}) is not in free space",
        .endpoint.word(),
        .point.x,
        .point.y
    )]
    NotInFreeSpace {
        /// Which end of the query.
        endpoint: QueryEndpoint,
        /// The point given.
        point: Point,
    },
}
