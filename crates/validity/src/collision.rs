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

use scene::{Robot, Scene};

use crate::chain_tree::ChainTree;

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

/// What a configuration collides with ([`CollisionChecker::explain`]).
/// Links and obstacles are numbered from 0, links from the base out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Collision {
    /// A link reaches a workspace wall.
    #[error("link {link} reaches a workspace wall")]
    Wall {
        /// The link.
        link: usize,
    },
    /// A link touches an obstacle.
    #[error("link {link} touches obstacle {obstacle}")]
    Obstacle {
        /// The link.
        link: usize,
        /// The obstacle's index in the scene.
        obstacle: usize,
    },
    /// Two non-adjacent links touch (self-collision).
    #[error("link {first} touches link {second}")]
    Links {
        /// The lower link.
        first: usize,
        /// The upper link.
        second: usize,
    },
    /// A collision at the tolerance's edge that the per-obstacle account
    /// does not find again.
    #[error("the arm touches an obstacle or a wall at the tolerance's edge")]
    Unexplained,
}

/// The collision model of one scene, for one arm.
#[derive(Clone, Copy, Debug)]
pub struct CollisionChecker<'a> {
    workspace: Workspace,
    obstacles: &'a ObstacleSet,
    options: CollisionOptions,
    /// The arm's link widths (empty: thin links), on top of `options.link_radius`.
    widths: &'a [f64],
    /// Whether every link is thin: the allocation-free chain test applies.
    thin: bool,
}

impl<'a> CollisionChecker<'a> {
    /// The checker for `scene` with `options`, for arms of thin links (or of
    /// the one radius `options.link_radius`).
    pub fn new(scene: &'a Scene, options: CollisionOptions) -> Self {
        CollisionChecker {
            workspace: scene.workspace(),
            obstacles: scene.obstacles(),
            options,
            widths: &[],
            thin: options.link_radius == 0.0,
        }
    }

    /// The checker for `robot` in `scene`: each link's radius is half its
    /// width ([`Robot::thickness`]) plus `options.link_radius`, and
    /// self-collision is checked when either the robot or `options` asks.
    pub fn for_robot(scene: &'a Scene, robot: &'a Robot, options: CollisionOptions) -> Self {
        CollisionChecker {
            workspace: scene.workspace(),
            obstacles: scene.obstacles(),
            options: CollisionOptions {
                self_collision: options.self_collision || robot.self_collision(),
                ..options
            },
            widths: robot.thickness(),
            thin: options.link_radius == 0.0 && !robot.has_thickness(),
        }
    }

    /// The options in force.
    pub fn options(&self) -> CollisionOptions {
        self.options
    }

    /// The radius of link `k`: half its width plus the options' radius.
    #[inline]
    pub fn link_radius(&self, k: usize) -> f64 {
        self.options.link_radius + self.widths.get(k).map_or(0.0, |w| 0.5 * w)
    }

    /// The workspace whose walls the arm must not reach.
    pub fn workspace(&self) -> Workspace {
        self.workspace
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &'a ObstacleSet {
        self.obstacles
    }

    /// Whether the arm through `points` (base first, as from forward
    /// kinematics) collides with an obstacle, a wall, or (optionally) itself.
    #[inline]
    pub fn collides(&self, points: &[Point]) -> bool {
        let near_wall = |p: &Point, r: f64| self.near_wall(*p, r);
        if self.thin {
            // Walls: the workspace is convex, so joints inside keep links
            // inside (the base is free).
            if points[1..].iter().any(|p| near_wall(p, 0.0)) {
                return true;
            }
            return self.obstacles.chain_hits_from_free_base(points)
                || (self.options.self_collision && self.self_intersects(points));
        }
        // Capsules: a link is inside the convex workspace iff both its end
        // points are at least its radius from every wall.
        let hits = points.windows(2).enumerate().any(|(k, w)| {
            let r = self.link_radius(k);
            near_wall(&w[0], r)
                || near_wall(&w[1], r)
                || self.obstacles.capsule_hits(&Segment::new(w[0], w[1]), r)
        });
        hits || (self.options.self_collision && self.self_intersects(points))
    }

    /// Whether the one link `k`, from `a` to `b`, collides with an obstacle
    /// or a wall: the test [`Self::collides`] makes of each link, for
    /// building an arm link by link (self-collision aside).
    #[inline]
    pub fn link_collides(&self, k: usize, a: Point, b: Point) -> bool {
        let r = self.link_radius(k);
        if self.near_wall(b, r) || (!self.thin && self.near_wall(a, r)) {
            return true;
        }
        let link = Segment::new(a, b);
        if self.thin {
            self.obstacles.segment_hits(&link)
        } else {
            self.obstacles.capsule_hits(&link, r)
        }
    }

    /// What the arm through `points` collides with first, naming the link and
    /// the obstacle or wall: links from the base out, walls before
    /// obstacles, then other links. `None` when [`Self::collides`] is false.
    /// For messages, not the hot loop: it tests obstacles one at a time.
    pub fn explain(&self, points: &[Point]) -> Option<Collision> {
        if !self.collides(points) {
            return None;
        }
        // The collision test and this account of it disagree only where the
        // thin-link chain test and the per-obstacle one round differently.
        Some(
            self.each_collision(points)
                .first()
                .copied()
                .unwrap_or(Collision::Unexplained),
        )
    }

    /// Every collision of the arm through `points`, in the order of
    /// [`Self::explain`]: for each link from the base out, the wall it
    /// reaches or else the first obstacle it touches, then every pair of
    /// non-adjacent links that touch (when self-collision is checked). The
    /// links to mark in a picture. Empty when the arm is free (and, rarely,
    /// when only the tolerance's edge collides: see [`Collision::Unexplained`]).
    pub fn explain_all(&self, points: &[Point]) -> Vec<Collision> {
        if !self.collides(points) {
            return Vec::new();
        }
        self.each_collision(points)
    }

    /// [`Self::explain_all`] without the collision test first.
    fn each_collision(&self, points: &[Point]) -> Vec<Collision> {
        let mut found = Vec::new();
        for (link, w) in points.windows(2).enumerate() {
            let r = if self.thin {
                0.0
            } else {
                self.link_radius(link)
            };
            let ends = if self.thin { &w[1..] } else { w };
            if ends.iter().any(|p| self.near_wall(*p, r)) {
                found.push(Collision::Wall { link });
                continue;
            }
            let segment = Segment::new(w[0], w[1]);
            let hit = self.obstacles.polygons().iter().position(|o| {
                let one = ObstacleSet::new(vec![o.clone()]);
                if r == 0.0 {
                    one.segment_hits(&segment) || one.contains(w[0])
                } else {
                    one.capsule_hits(&segment, r)
                }
            });
            if let Some(obstacle) = hit {
                found.push(Collision::Obstacle { link, obstacle });
            }
        }
        if !self.options.self_collision {
            return found;
        }
        let n = points.len().saturating_sub(1);
        for i in 0..n {
            let a = Segment::new(points[i], points[i + 1]);
            for j in i + 2..n {
                let b = Segment::new(points[j], points[j + 1]);
                let touch = if self.thin {
                    a.intersects(&b)
                } else {
                    geometry::segment_distance(&a, &b) <= self.link_radius(i) + self.link_radius(j)
                };
                if touch {
                    found.push(Collision::Links {
                        first: i,
                        second: j,
                    });
                }
            }
        }
        found
    }

    /// Whether `p` lies within `r` (and EPS) of a workspace wall.
    #[inline]
    fn near_wall(&self, p: Point, r: f64) -> bool {
        let (ws, m) = (&self.workspace, r + geometry::tolerance::EPS);
        p.x <= m || p.y <= m || p.x >= ws.width - m || p.y >= ws.height - m
    }

    /// Whether two non-adjacent links of the chain come within the sum of
    /// their radii of each other (thin links: whether they intersect).
    /// Arms longer than [`PAIRWISE_LINKS`] go through a tree of the links'
    /// boxes ([`ChainTree`]): about O(n log n) instead of every pair.
    fn self_intersects(&self, points: &[Point]) -> bool {
        let n = points.len().saturating_sub(1);
        if n > PAIRWISE_LINKS {
            return SELF_TREE.with(|tree| {
                let mut tree = tree.borrow_mut();
                self.self_intersects_tree(points, &mut tree)
            });
        }
        (0..n).any(|i| {
            let a = Segment::new(points[i], points[i + 1]);
            (i + 2..n).any(|j| {
                let b = Segment::new(points[j], points[j + 1]);
                if self.thin {
                    a.intersects(&b)
                } else {
                    geometry::segment_distance(&a, &b) <= self.link_radius(i) + self.link_radius(j)
                }
            })
        })
    }
}

impl CollisionChecker<'_> {
    /// The widest link's radius.
    pub(crate) fn max_link_radius(&self) -> f64 {
        self.options.link_radius + self.widths.iter().fold(0.0_f64, |m, &w| m.max(0.5 * w))
    }

    /// [`Self::self_intersects`] through the tree of the links' boxes: the
    /// same pairs tested by the same predicate, only those whose boxes
    /// (grown by both radii and the segment test's own tolerance) meet.
    fn self_intersects_tree(&self, points: &[Point], tree: &mut ChainTree) -> bool {
        let n = points.len() - 1;
        tree.build(points, n);
        let grow = self.max_link_radius() + 4.0 * geometry::tolerance::EPS;
        (2..n).any(|k| {
            let b = Segment::new(points[k], points[k + 1]);
            let query = tree.link_box(k).inflated(grow + self.link_radius(k));
            tree.any_below(k, &query, &mut |j| {
                let a = Segment::new(points[j], points[j + 1]);
                if self.thin {
                    a.intersects(&b)
                } else {
                    geometry::segment_distance(&a, &b) <= self.link_radius(j) + self.link_radius(k)
                }
            })
        })
    }
}

/// Arms of more links than this test self-collision (and certify it)
/// through the tree of their links' boxes rather than pair by pair.
pub(crate) const PAIRWISE_LINKS: usize = 24;

thread_local! {
    /// The self-collision test's tree, one per thread: the GA's hot loop
    /// allocates nothing once it has grown to the arm's size.
    static SELF_TREE: std::cell::RefCell<ChainTree> = std::cell::RefCell::default();
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::{Polygon, pt};
    use scene::Robot;

    fn scene() -> Scene {
        Scene::new(
            "box",
            Workspace::new(30.0, 30.0),
            vec![Polygon::rectangle(10.0, 10.0, 12.0, 12.0).unwrap()],
            Robot::new(pt(5.0, 11.0), vec![4.0, 4.0, 4.0]).unwrap(),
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
    fn each_link_collides_by_its_own_width() {
        let s = scene();
        // Link 0 from (5, 9.5) to (9, 9.5), 1.12 from the box's corner;
        // link 1 on to (15, 9.5), passing 0.5 below the box.
        let robot = Robot::new(pt(5.0, 9.5), vec![4.0, 6.0]).unwrap();
        let arm = robot.joint_points(&[0.0, 0.0]);
        let options = CollisionOptions::default();
        let wide_first = Robot::builder(robot.base(), robot.links().to_vec())
            .thickness(vec![2.0, 0.0])
            .build()
            .unwrap();
        assert!(!CollisionChecker::for_robot(&s, &wide_first, options).collides(&arm));
        let wide_second = Robot::builder(robot.base(), robot.links().to_vec())
            .thickness(vec![0.0, 1.2])
            .build()
            .unwrap();
        assert!(CollisionChecker::for_robot(&s, &wide_second, options).collides(&arm));
        let slim_second = Robot::builder(robot.base(), robot.links().to_vec())
            .thickness(vec![0.0, 0.8])
            .build()
            .unwrap();
        assert!(!CollisionChecker::for_robot(&s, &slim_second, options).collides(&arm));
        // The robot's own self-collision flag is honoured.
        let folded = [pt(5.0, 2.0), pt(9.0, 2.0), pt(7.0, 5.0), pt(7.0, 1.0)];
        let arm3 = Robot::builder(pt(5.0, 2.0), vec![4.0, 3.6, 4.0])
            .self_collision(true)
            .build()
            .unwrap();
        assert!(CollisionChecker::for_robot(&s, &arm3, options).collides(&folded));
    }

    /// The tree's self-collision test on long chains against every pair:
    /// the same verdict on random chains, folded and loose, thin and thick.
    #[test]
    fn self_collision_of_long_arms_agrees_with_every_pair() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let s = Scene::new(
            "open",
            Workspace::new(100.0, 100.0),
            vec![],
            Robot::new(pt(50.0, 50.0), vec![1.0]).unwrap(),
            None,
        )
        .unwrap();
        let (mut hits, mut misses) = (0, 0);
        for round in 0..300 {
            let n = rng.random_range(PAIRWISE_LINKS + 1..120);
            let radius = if round % 2 == 0 { 0.0 } else { 0.05 };
            let c = CollisionChecker::new(
                &s,
                CollisionOptions {
                    link_radius: radius,
                    self_collision: true,
                },
            );
            let bend = rng.random_range(0.0..2.0);
            let mut p = vec![pt(50.0, 50.0)];
            let mut heading = 0.0_f64;
            for _ in 0..n {
                heading += rng.random_range(-bend..bend);
                let last = *p.last().unwrap();
                p.push(last + geometry::Vector2::new(heading.cos(), heading.sin()) * 0.2);
            }
            let brute = (0..n).any(|i| {
                (i + 2..n).any(|j| {
                    let (a, b) = (Segment::new(p[i], p[i + 1]), Segment::new(p[j], p[j + 1]));
                    if radius == 0.0 {
                        a.intersects(&b)
                    } else {
                        geometry::segment_distance(&a, &b) <= 2.0 * radius
                    }
                })
            });
            assert_eq!(c.self_intersects(&p), brute, "round {round}, {n} links");
            if brute { hits += 1 } else { misses += 1 }
        }
        assert!(hits > 30 && misses > 30, "{hits} hits, {misses} misses");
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
