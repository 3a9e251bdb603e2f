//! Whether an arm configuration collides: the planner's hot loop.
//!
//! Links are segments (or capsules, with a thickness). A configuration is free
//! when no link touches an obstacle (obstacles are closed sets) and no joint
//! reaches a workspace wall; optionally, non-adjacent links must not touch
//! each other. The defaults reproduce the paper: thin links, no self-collision.
//!
//! The genetic algorithm calls this for every candidate, millions of times per
//! second, so the thin-link path allocates nothing and relies on the base
//! being free (a `Scene` is valid by construction, and the planner checks
//! any other base before it plans): a chain that starts in
//! free space can only reach an obstacle by meeting its boundary.

use geometry::{ObstacleSet, Point, Segment, Workspace};

use crate::scene::Scene;

/// Options of the collision model. `Default` is the paper's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionOptions {
    /// Half the link width: links are capsules of this radius. 0 = thin links.
    pub link_radius: f64,
    /// Whether non-adjacent links must not touch each other.
    pub self_collision: bool,
}

impl Default for CollisionOptions {
    fn default() -> Self {
        CollisionOptions {
            link_radius: 0.0,
            self_collision: false,
        }
    }
}

/// The collision model of one scene.
#[derive(Clone, Copy, Debug)]
pub struct CollisionChecker<'a> {
    workspace: Workspace,
    obstacles: &'a ObstacleSet,
    options: CollisionOptions,
}

impl<'a> CollisionChecker<'a> {
    /// The checker for `scene` with `options`.
    pub fn new(scene: &'a Scene, options: CollisionOptions) -> Self {
        CollisionChecker {
            workspace: scene.workspace(),
            obstacles: scene.obstacles(),
            options,
        }
    }

    /// The options in force.
    pub fn options(&self) -> CollisionOptions {
        self.options
    }

    /// The workspace whose walls the arm must not reach.
    pub(crate) fn workspace(&self) -> Workspace {
        self.workspace
    }

    /// The obstacles.
    pub(crate) fn obstacles(&self) -> &'a ObstacleSet {
        self.obstacles
    }

    /// Whether the arm through `points` (base first, as from forward
    /// kinematics) collides with an obstacle, a wall, or (optionally) itself.
    #[inline]
    pub fn collides(&self, points: &[Point]) -> bool {
        let r = self.options.link_radius;
        // Walls: the workspace is convex, so joints inside keep links inside.
        let ws = &self.workspace;
        let m = r + geometry::tolerance::EPS;
        if points[1..]
            .iter()
            .any(|p| p.x <= m || p.y <= m || p.x >= ws.width - m || p.y >= ws.height - m)
        {
            return true;
        }
        let hits_obstacle = if r > 0.0 {
            points
                .windows(2)
                .any(|w| self.obstacles.capsule_hits(&Segment::new(w[0], w[1]), r))
        } else {
            self.obstacles.chain_hits_from_free_base(points)
        };
        hits_obstacle || (self.options.self_collision && self_intersects(points, r))
    }
}

impl CollisionChecker<'_> {
    /// Whether the one link from `a` to `b` collides with an obstacle, or
    /// its far joint `b` with a wall: the test [`Self::collides`] makes of
    /// each link, for building an arm link by link (self-collision aside).
    #[inline]
    pub(crate) fn link_collides(&self, a: Point, b: Point) -> bool {
        let r = self.options.link_radius;
        let ws = &self.workspace;
        let m = r + geometry::tolerance::EPS;
        if b.x <= m || b.y <= m || b.x >= ws.width - m || b.y >= ws.height - m {
            return true;
        }
        let link = Segment::new(a, b);
        if r > 0.0 {
            self.obstacles.capsule_hits(&link, r)
        } else {
            self.obstacles.segment_hits(&link)
        }
    }
}

/// Whether two non-adjacent links of the chain come within `2 r` of each other.
fn self_intersects(points: &[Point], r: f64) -> bool {
    let n = points.len().saturating_sub(1);
    (0..n).any(|i| {
        let a = Segment::new(points[i], points[i + 1]);
        (i + 2..n).any(|j| {
            let b = Segment::new(points[j], points[j + 1]);
            if r > 0.0 {
                geometry::segment_distance(&a, &b) <= 2.0 * r
            } else {
                a.intersects(&b)
            }
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Robot;
    use geometry::{Polygon, pt};

    fn scene() -> Scene {
        Scene::new(
            "box",
            Workspace::new(30.0, 30.0),
            vec![Polygon::rectangle(10.0, 10.0, 12.0, 12.0).unwrap()],
            Robot {
                base: pt(5.0, 11.0),
                links: vec![4.0, 4.0, 4.0],
            },
            None,
        )
        .unwrap()
    }

    #[test]
    fn a_link_touching_an_obstacle_or_a_joint_on_a_wall_collides() {
        let s = scene();
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        // Straight along +x from (5, 11): the second link enters the box.
        assert!(c.collides(&[pt(5.0, 11.0), pt(9.0, 11.0), pt(13.0, 11.0)]));
        // Ending exactly on the box's left side: touching counts.
        assert!(c.collides(&[pt(5.0, 11.0), pt(10.0, 11.0)]));
        // Up to y = 30: the tip on the top wall.
        assert!(c.collides(&[pt(5.0, 11.0), pt(5.0, 30.0)]));
        // Short of the box: free.
        assert!(!c.collides(&[pt(5.0, 11.0), pt(9.0, 11.0)]));
    }

    #[test]
    fn thick_links_collide_where_thin_ones_pass() {
        let s = scene();
        // Passing 0.5 below the box's bottom edge (y = 10).
        let arm = [pt(5.0, 9.5), pt(15.0, 9.5)];
        let thin = CollisionChecker::new(&s, CollisionOptions::default());
        assert!(!thin.collides(&arm));
        let thick = CollisionChecker::new(
            &s,
            CollisionOptions {
                link_radius: 0.6,
                self_collision: false,
            },
        );
        assert!(thick.collides(&arm));
        let slim = CollisionChecker::new(
            &s,
            CollisionOptions {
                link_radius: 0.4,
                self_collision: false,
            },
        );
        assert!(!slim.collides(&arm));
    }

    #[test]
    fn self_collision_is_detected_only_when_asked_for() {
        let s = scene();
        // A folded arm whose third link crosses its first.
        let arm = [pt(5.0, 2.0), pt(9.0, 2.0), pt(7.0, 5.0), pt(7.0, 1.0)];
        let off = CollisionChecker::new(&s, CollisionOptions::default());
        assert!(!off.collides(&arm));
        let on = CollisionChecker::new(
            &s,
            CollisionOptions {
                link_radius: 0.0,
                self_collision: true,
            },
        );
        assert!(on.collides(&arm));
        // Adjacent links share a joint without colliding.
        assert!(!on.collides(&[pt(5.0, 2.0), pt(9.0, 2.0), pt(9.0, 6.0)]));
    }
}
