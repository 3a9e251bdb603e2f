//! The axis-aligned workspace rectangle.

use crate::tolerance::EPS;
use crate::{Point, Segment};

/// The rectangle `[0, width] × [0, height]`, origin at the bottom-left corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Workspace {
    /// Extent along x.
    pub width: f64,
    /// Extent along y.
    pub height: f64,
}

/// One of the four walls of the workspace.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wall {
    /// `y = 0`.
    Bottom,
    /// `x = width`.
    Right,
    /// `y = height`.
    Top,
    /// `x = 0`.
    Left,
}

impl Workspace {
    /// The workspace `[0, width] × [0, height]`.
    pub const fn new(width: f64, height: f64) -> Self {
        Workspace { width, height }
    }

    /// The four corners, counter-clockwise from the origin.
    pub fn corners(&self) -> [Point; 4] {
        [
            Point::new(0.0, 0.0),
            Point::new(self.width, 0.0),
            Point::new(self.width, self.height),
            Point::new(0.0, self.height),
        ]
    }

    /// The walls as segments, counter-clockwise from the bottom one.
    pub fn walls(&self) -> [(Wall, Segment); 4] {
        let c = self.corners();
        [
            (Wall::Bottom, Segment::new(c[0], c[1])),
            (Wall::Right, Segment::new(c[1], c[2])),
            (Wall::Top, Segment::new(c[2], c[3])),
            (Wall::Left, Segment::new(c[3], c[0])),
        ]
    }

    /// The foot of the perpendicular from `p` on `wall`.
    pub fn perpendicular_foot(&self, p: Point, wall: Wall) -> Point {
        match wall {
            Wall::Bottom => Point::new(p.x, 0.0),
            Wall::Right => Point::new(self.width, p.y),
            Wall::Top => Point::new(p.x, self.height),
            Wall::Left => Point::new(0.0, p.y),
        }
    }

    /// Whether `p` is in the closed rectangle (within `EPS`).
    #[inline]
    pub fn contains(&self, p: Point) -> bool {
        p.x >= -EPS && p.y >= -EPS && p.x <= self.width + EPS && p.y <= self.height + EPS
    }

    /// Whether `p` is farther than `EPS` from every wall and inside.
    #[inline]
    pub fn contains_strictly(&self, p: Point) -> bool {
        p.x > EPS && p.y > EPS && p.x < self.width - EPS && p.y < self.height - EPS
    }

    /// Whether `p` lies on a wall (within `EPS`).
    #[inline]
    pub fn on_boundary(&self, p: Point) -> bool {
        self.contains(p) && !self.contains_strictly(p)
    }

    /// Whether the closed segment lies in the closed rectangle. The rectangle
    /// is convex, so its end points decide.
    #[inline]
    pub fn contains_segment(&self, s: &Segment) -> bool {
        self.contains(s.a) && self.contains(s.b)
    }

    /// Whether the segment lies inside without touching a wall.
    #[inline]
    pub fn contains_segment_strictly(&self, s: &Segment) -> bool {
        self.contains_strictly(s.a) && self.contains_strictly(s.b)
    }
}
