//! The scene model: a validated [`Scene`] and its end-effector [`Query`],
//! and why a point is not free ([`PointProblem`]).

use geometry::{Location, ObstacleSet, Point, Polygon, Workspace};

use crate::format::{fmt_num, fmt_point};
use crate::robot::Robot;

/// A validated scene: valid by construction. The only ways to make one are
/// [`Scene::new`] and the loaders, which share one validation: the workspace
/// is a positive rectangle no larger than [`crate::MAX_COORDINATE`]; obstacles are
/// simple, counter-clockwise, inside the workspace and pairwise
/// interior-disjoint; the robot has at least one link, each of positive
/// finite length; the base and the query points lie in free space. The
/// planner relies on these facts (the collision check, for one, assumes the
/// base is free).
#[derive(Clone, Debug)]
pub struct Scene {
    pub(crate) name: String,
    pub(crate) workspace: Workspace,
    pub(crate) obstacles: ObstacleSet,
    pub(crate) robot: Robot,
    pub(crate) query: Option<Query>,
    pub(crate) start_config: Option<Vec<f64>>,
    pub(crate) goal_config: Option<Vec<f64>>,
}

impl Scene {
    /// Human-readable name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The workspace rectangle.
    pub fn workspace(&self) -> Workspace {
        self.workspace
    }

    /// The obstacles: counter-clockwise, pairwise interior-disjoint, inside the workspace.
    pub fn obstacles(&self) -> &ObstacleSet {
        &self.obstacles
    }

    /// The manipulator, its base in free space.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The default query, if the scene has one.
    pub fn query(&self) -> Option<Query> {
        self.query
    }

    /// The joint configuration the default query starts from, when the file
    /// gives one (`start_config`); the query's start is then its end
    /// effector.
    pub fn start_config(&self) -> Option<&[f64]> {
        self.start_config.as_deref()
    }

    /// The joint configuration the default query must end in, when the file
    /// gives one (`goal_config`); the query's goal is then its end effector.
    pub fn goal_config(&self) -> Option<&[f64]> {
        self.goal_config.as_deref()
    }
}
impl Scene {
    /// Checks that `p` is a valid end-effector point for this scene: inside
    /// the workspace and outside every obstacle.
    pub fn check_free_point(&self, p: Point) -> Result<(), PointProblem> {
        free_point_problem(
            &self.workspace,
            self.obstacles.polygons().iter().enumerate(),
            p,
        )
        .map_or(Ok(()), Err)
    }
}

/// An end-effector motion from `start` to `goal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Query {
    /// Where the end effector starts.
    pub start: Point,
    /// Where it must end, within the planner's tolerance.
    pub goal: Point,
}
/// Why a point cannot host the base or a query point. Its message reads
/// after the point's name: "the start (3, 4) is inside obstacle 2".
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum PointProblem {
    /// A coordinate is NaN or infinite.
    #[error("{} is not a finite point", fmt_point(*point))]
    NotFinite {
        /// The point.
        point: Point,
    },
    /// Outside the workspace rectangle.
    #[error("{} is outside the workspace [0, {}] × [0, {}]", fmt_point(*point), fmt_num(workspace.width), fmt_num(workspace.height))]
    OutsideWorkspace {
        /// The point.
        point: Point,
        /// The workspace.
        workspace: Workspace,
    },
    /// On the workspace's boundary.
    #[error("{} lies on the workspace wall", fmt_point(*point))]
    OnWall {
        /// The point.
        point: Point,
    },
    /// Inside an obstacle.
    #[error("{} is inside obstacle {obstacle}", fmt_point(*point))]
    InsideObstacle {
        /// The point.
        point: Point,
        /// The obstacle's index in the scene.
        obstacle: usize,
    },
    /// On an obstacle's boundary.
    #[error("{} lies on the boundary of obstacle {obstacle}", fmt_point(*point))]
    OnObstacle {
        /// The point.
        point: Point,
        /// The obstacle's index in the scene.
        obstacle: usize,
    },
}

/// Why `p` cannot host the base or a query point, if it cannot. Obstacles
/// come with their index in the file (invalid ones are left out).
pub(crate) fn free_point_problem<'p>(
    ws: &Workspace,
    obstacles: impl IntoIterator<Item = (usize, &'p Polygon)>,
    point: Point,
) -> Option<PointProblem> {
    if !point.x.is_finite() || !point.y.is_finite() {
        return Some(PointProblem::NotFinite { point });
    }
    if !ws.contains(point) {
        return Some(PointProblem::OutsideWorkspace {
            point,
            workspace: *ws,
        });
    }
    if ws.on_boundary(point) {
        return Some(PointProblem::OnWall { point });
    }
    obstacles
        .into_iter()
        .find_map(|(obstacle, o)| match o.locate(point) {
            Location::Inside => Some(PointProblem::InsideObstacle { point, obstacle }),
            Location::Boundary => Some(PointProblem::OnObstacle { point, obstacle }),
            Location::Outside => None,
        })
}
