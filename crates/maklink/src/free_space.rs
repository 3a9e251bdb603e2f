//! The free space of a scene: which points and straight moves are free.

use std::ops::ControlFlow;

use geometry::tolerance::{ANGLE_EPS, EPS};
use geometry::{Aabb, AabbGrid, Point, Polygon, Segment, SegmentIntersection, Workspace};

use crate::angles::{Sector, angle_of};

/// The workspace minus the obstacles' interiors, prepared for segment
/// queries.
#[derive(Clone, Debug)]
pub(crate) struct FreeSpace {
    pub workspace: Workspace,
    pub obstacles: Vec<Polygon>,
    /// Bounding boxes grown by `EPS`.
    aabbs: Vec<Aabb>,
    /// The boxes on a uniform grid: a segment query visits only the
    /// obstacles along it.
    grid: AabbGrid,
    /// Points where free space is pinched to nothing: obstacle vertices whose
    /// free directions do not form a single sector (two obstacles touching at
    /// a point, an obstacle touching a wall at a vertex), with their free
    /// sectors.
    pinches: Vec<(Point, Vec<Sector>)>,
}

/// The workspace as a box.
pub(crate) fn workspace_box(ws: &Workspace) -> Aabb {
    Aabb {
        min: Point::new(0.0, 0.0),
        max: Point::new(ws.width, ws.height),
    }
}

impl FreeSpace {
    pub fn new(workspace: Workspace, obstacles: Vec<Polygon>) -> Self {
        let aabbs: Vec<Aabb> = obstacles.iter().map(|p| p.aabb().inflated(EPS)).collect();
        let grid = AabbGrid::new(workspace_box(&workspace), &aabbs, 0.5);
        FreeSpace {
            workspace,
            obstacles,
            aabbs,
            grid,
            pinches: Vec::new(),
        }
    }

    /// Records a pinch point (see the field's documentation).
    pub fn add_pinch(&mut self, point: Point, free: Vec<Sector>) {
        self.pinches.push((point, free));
    }

    /// Whether `p` is in the closed free space: in the workspace and not
    /// strictly inside an obstacle.
    pub fn contains(&self, p: Point) -> bool {
        p.x.is_finite()
            && p.y.is_finite()
            && self.workspace.contains(p)
            && !self
                .obstacles
                .iter()
                .zip(&self.aabbs)
                .any(|(poly, bb)| bb.contains(p) && poly.contains_strictly(p))
    }

    /// Whether the straight move along `s` stays in free space.
    ///
    /// The segment must stay in the workspace and must not pass through the
    /// interior of any obstacle; touching an obstacle, running along an edge
    /// or passing an isolated vertex is allowed. It must not squeeze through a
    /// pinch point either (between two obstacles touching at a point, or
    /// between an obstacle and a wall it touches), since no open neighbourhood
    /// of the segment is free there.
    pub fn segment_is_free(&self, s: &Segment) -> bool {
        if !self.workspace.contains_segment(s) {
            return false;
        }
        let bb = s.aabb();
        // Obstacles along the segment only, nearest cells first: a blocked
        // segment usually stops at its first cells.
        let blocked = self.grid.walk_segment(s, |k| {
            let (poly, pbb) = (&self.obstacles[k], &self.aabbs[k]);
            if !pbb.intersects(&bb) || !pbb.meets_segment(s.a, s.b) {
                return ControlFlow::Continue(());
            }
            let mut touches = false;
            for e in poly.edges() {
                match s.intersect(&e) {
                    SegmentIntersection::None => {}
                    // Crossing the inside of an edge means entering the
                    // obstacle on one side of it.
                    SegmentIntersection::Proper(_) => return ControlFlow::Break(()),
                    _ => touches = true,
                }
            }
            let enters = if touches {
                poly.segment_enters_interior(s)
            } else {
                // No contact with the boundary: the segment is wholly inside
                // or wholly outside.
                poly.contains_strictly(s.a)
            };
            if enters {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        if blocked.is_break() {
            return false;
        }
        !self.squeezes_through_pinch(s)
    }

    /// Whether `s` passes through a pinch point (not at one of its own end
    /// points) from one free sector into another.
    fn squeezes_through_pinch(&self, s: &Segment) -> bool {
        if self.pinches.is_empty() {
            return false;
        }
        let len = s.length();
        if len <= EPS {
            return false;
        }
        let bb = s.aabb().inflated(EPS);
        let forward = angle_of(s.direction());
        let backward = angle_of(-s.direction());
        self.pinches.iter().any(|(p, free)| {
            if !bb.contains(*p)
                || (p - s.a).norm() <= EPS
                || (p - s.b).norm() <= EPS
                || !geometry::predicates::point_on_segment(*p, s)
            {
                return false;
            }
            !free.iter().any(|sector| {
                sector.contains_closed(forward, ANGLE_EPS)
                    && sector.contains_closed(backward, ANGLE_EPS)
            })
        })
    }
}
