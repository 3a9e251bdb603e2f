//! Lower bounds on how far apart two points are for anything that must go
//! round the obstacles: the shortest-path (geodesic) distance among convex
//! polygonal obstacles, from below, for a whole disk of start points.
//!
//! An arm's links lie in free space, so the links beyond a joint form a free
//! polyline from that joint to the end effector: if even the shortest way
//! round the obstacles is longer than those links, no configuration with the
//! joint there reaches the target. This module gives the distance side of
//! that argument; `planner::infeasibility` the configuration side.
//!
//! A shortest path in the closure of the free space is straight, or bends
//! only at obstacle corners, so it is a straight leg from the start to the
//! target or to a corner it sees, then a shortest corner path
//! ([`GeodesicField`] finds those by Dijkstra on the corners' visibility
//! graph). Every test here errs toward *shorter*: a segment counts as blocked
//! only when it passes through an obstacle's interior by more than a margin,
//! and the workspace's walls are ignored, so the bounds are never above the
//! true distance.

use crate::{Point, Polygon, Vector};

/// One convex obstacle as inward half-planes: `n · p ≥ c` for each edge,
/// `n` the unit inward normal.
#[derive(Clone, Debug)]
struct HalfPlanes {
    planes: Vec<(Vector, f64)>,
}

impl HalfPlanes {
    fn new(polygon: &Polygon) -> Self {
        // Polygons are stored counter-clockwise: the inside is to the left.
        let planes = polygon
            .edges()
            .filter_map(|e| {
                let d = e.b - e.a;
                let len = d.norm();
                (len > 0.0).then(|| {
                    let n = Vector::new(-d.y, d.x) / len;
                    (n, n.dot(&e.a.coords))
                })
            })
            .collect();
        HalfPlanes { planes }
    }

    /// Whether the closed segment `a`–`b` meets the obstacle shrunk by
    /// `margin` (the points at least `margin` inside every edge's line),
    /// by clipping the segment against each half-plane (Cyrus–Beck).
    fn meets_shrunk(&self, a: Point, b: Point, margin: f64) -> bool {
        let d = b - a;
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for &(n, c) in &self.planes {
            // n·(a + t d) ≥ c + margin.
            let at = n.dot(&a.coords) - c - margin;
            let rate = n.dot(&d);
            if rate == 0.0 {
                if at < 0.0 {
                    return false;
                }
            } else {
                let t = -at / rate;
                if rate > 0.0 {
                    lo = lo.max(t);
                } else {
                    hi = hi.min(t);
                }
                if lo > hi {
                    return false;
                }
            }
        }
        true
    }
}

/// Shortest-path distances to one target among convex obstacles, from
/// below: [`GeodesicField::lower_bound`] never exceeds the length of any
/// path from a point of its disk to the target that avoids the obstacles'
/// interiors.
#[derive(Clone, Debug)]
pub struct GeodesicField {
    target: Point,
    /// The target is any point within this distance of `target` (a goal
    /// reached within a tolerance).
    target_radius: f64,
    obstacles: Vec<HalfPlanes>,
    corners: Vec<Point>,
    /// Per corner, its shortest corner-path distance to the target
    /// (infinite when no path was found).
    distance: Vec<f64>,
    /// The margin by which a segment must enter an interior to count as
    /// blocked: rounding must not block a path that grazes a corner.
    slack: f64,
}

impl GeodesicField {
    /// The field of `target` among `obstacles`; `None` if one of them is not
    /// convex (the half-plane tests would be wrong for it).
    pub fn new(obstacles: &[Polygon], target: Point) -> Option<Self> {
        Self::around(obstacles, target, 0.0)
    }

    /// The field of every point within `radius` of `target`: the bound is
    /// below the distance to the nearest of them. For a target reached
    /// within a tolerance: a point a tolerance away may lie behind an
    /// obstacle thinner than that, or round a sharp corner, so the target
    /// cannot be taken as a point and the tolerance added on after.
    pub fn around(obstacles: &[Polygon], target: Point, radius: f64) -> Option<Self> {
        Some(Self::unsolved(obstacles, target, radius)?.solve(obstacles))
    }

    /// `GeodesicField::around(obstacles, target, radius)?.lower_bound(p, 0.0)`
    /// without the field where it can: when no obstacle blocks the straight
    /// leg from `p` to the target's disk, that leg is the bound, and the
    /// Dijkstra over the corners is skipped. (The straight leg is a
    /// Euclidean distance, so a lower bound whatever blocks it; the test
    /// only decides whether the field could be tighter, and unblocked it is
    /// the field's own bound, a way round a corner being no shorter.) `None`
    /// if an obstacle is not convex.
    pub fn bound_between(
        obstacles: &[Polygon],
        target: Point,
        radius: f64,
        p: Point,
    ) -> Option<f64> {
        let field = Self::unsolved(obstacles, target, radius)?;
        if !field.blocked(p, target, field.target_radius) {
            return Some((target - p).norm() - field.target_radius);
        }
        Some(field.solve(obstacles).lower_bound(p, 0.0))
    }

    /// The field's obstacles and rounding slack, without its corners'
    /// distances yet; `None` if an obstacle is not convex.
    fn unsolved(obstacles: &[Polygon], target: Point, radius: f64) -> Option<Self> {
        if !obstacles.iter().all(Polygon::is_convex) {
            return None;
        }
        Some(GeodesicField {
            target,
            target_radius: radius.max(0.0),
            obstacles: obstacles.iter().map(HalfPlanes::new).collect(),
            corners: Vec::new(),
            distance: Vec::new(),
            slack: 1e-9 * Self::scale(obstacles, target),
        })
    }

    /// The field with its corners (those of `obstacles`, the polygons it
    /// was made from) and their distances to the target.
    fn solve(mut self, obstacles: &[Polygon]) -> Self {
        self.corners = obstacles
            .iter()
            .flat_map(|p| p.vertices())
            .copied()
            .collect();
        self.distance = self.dijkstra();
        self
    }

    /// The largest coordinate of the obstacles and the target (at least 1):
    /// the scale of the rounding slack.
    fn scale(obstacles: &[Polygon], target: Point) -> f64 {
        obstacles
            .iter()
            .flat_map(|p| p.vertices())
            .chain(std::iter::once(&target))
            .fold(1.0_f64, |m, v| m.max(v.x.abs()).max(v.y.abs()))
    }

    /// Whether some obstacle's interior, shrunk by `margin` beyond the
    /// slack, lies across the segment.
    fn blocked(&self, a: Point, b: Point, margin: f64) -> bool {
        self.obstacles
            .iter()
            .any(|o| o.meets_shrunk(a, b, margin + self.slack))
    }

    /// Dijkstra from the target over the corners (dense: a few hundred
    /// corners at most in the scenes this is for).
    fn dijkstra(&self) -> Vec<f64> {
        let n = self.corners.len();
        let mut distance: Vec<f64> = self
            .corners
            .iter()
            .map(|&c| {
                // The last leg, from a corner to some point of the target's
                // disk: skipped only if blocked for all of them.
                if self.blocked(self.target, c, self.target_radius) {
                    f64::INFINITY
                } else {
                    (c - self.target).norm() - self.target_radius
                }
            })
            .collect();
        let mut done = vec![false; n];
        for _ in 0..n {
            let Some(u) = (0..n)
                .filter(|&i| !done[i] && distance[i].is_finite())
                .min_by(|&a, &b| distance[a].total_cmp(&distance[b]))
            else {
                break;
            };
            done[u] = true;
            for v in 0..n {
                if done[v] {
                    continue;
                }
                let via = distance[u] + (self.corners[v] - self.corners[u]).norm();
                if via < distance[v] && !self.blocked(self.corners[u], self.corners[v], 0.0) {
                    distance[v] = via;
                }
            }
        }
        distance
    }

    /// A lower bound on the obstacle-avoiding distance to the target (its
    /// disk) from every point within `radius` of `p`: the least, over the straight leg
    /// to the target and over the legs to each corner, of the leg's length
    /// less `radius` plus the corner's distance, skipping the legs that an
    /// obstacle blocks for the whole disk (it lies across them more than
    /// `radius` deep, so every segment from the disk passes through its
    /// interior). Infinite if every leg is blocked.
    pub fn lower_bound(&self, p: Point, radius: f64) -> f64 {
        // A leg is tested for blocking only when it would lower the bound.
        self.legs(p, radius)
            .fold(f64::INFINITY, |best, (via, to, margin)| {
                if via < best && !self.blocked(p, to, margin) {
                    via
                } else {
                    best
                }
            })
    }

    /// Whether [`lower_bound`](Self::lower_bound)`(p, radius)` is at most
    /// `limit`, found without the whole bound: only legs short enough are
    /// tested for blocking, and the first free one answers (the cell-map
    /// proof asks this of every cell, and most legs are too long).
    pub fn within(&self, p: Point, radius: f64, limit: f64) -> bool {
        // The bound is at most infinite, even with every leg blocked.
        limit == f64::INFINITY
            || self
                .legs(p, radius)
                .any(|(via, to, margin)| via <= limit && !self.blocked(p, to, margin))
    }

    /// The legs of the bound from the disk of `radius` round `p`: each
    /// one's length less the radii plus the rest of the way, its far end,
    /// and the margin at which an obstacle blocks it. The straight leg to
    /// the target first (a point of a segment from one disk to the other
    /// lies within the larger radius of the segment between the centres),
    /// then the legs to each corner.
    fn legs(&self, p: Point, radius: f64) -> impl Iterator<Item = (f64, Point, f64)> + '_ {
        let direct = (
            (self.target - p).norm() - radius - self.target_radius,
            self.target,
            radius.max(self.target_radius),
        );
        std::iter::once(direct).chain(
            self.corners
                .iter()
                .zip(&self.distance)
                .map(move |(&c, &d)| ((c - p).norm() - radius + d, c, radius)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pt;

    fn wall() -> Polygon {
        Polygon::rectangle(4.0, -10.0, 6.0, 10.0).unwrap()
    }

    #[test]
    fn straight_when_nothing_is_in_the_way() {
        let f = GeodesicField::new(&[wall()], pt(0.0, 20.0)).unwrap();
        assert!((f.lower_bound(pt(0.0, 0.0), 0.0) - 20.0).abs() < 1e-9);
        assert!((f.lower_bound(pt(0.0, 0.0), 1.0) - 19.0).abs() < 1e-9);
    }

    #[test]
    fn round_the_wall_by_its_corners() {
        // From (0, 0) to (10, 0) round the wall x ∈ [4, 6], |y| ≤ 10:
        // up to (4, 10), across to (6, 10), down: 2·√(16 + 100) + 2.
        let f = GeodesicField::new(&[wall()], pt(10.0, 0.0)).unwrap();
        let exact = 2.0 * (16.0_f64 + 100.0).sqrt() + 2.0;
        assert!((f.lower_bound(pt(0.0, 0.0), 0.0) - exact).abs() < 1e-9);
        // A disk of radius 0.5 gets at most 0.5 nearer.
        let disk = f.lower_bound(pt(0.0, 0.0), 0.5);
        assert!(disk <= exact - 0.5 + 1e-9 && disk > exact - 1.0);
    }

    #[test]
    fn a_path_along_an_edge_is_not_blocked() {
        // Along the wall's face from corner to corner: the corner path may
        // graze the obstacle, so the bound must allow it.
        let f = GeodesicField::new(&[wall()], pt(4.0, 10.0)).unwrap();
        assert!((f.lower_bound(pt(4.0, -10.0), 0.0) - 20.0).abs() < 1e-9);
    }

    #[test]
    fn regression_a_target_disk_reaches_behind_a_wall_thinner_than_its_radius() {
        // The wall is 5e-5 thick; the target's disk of radius 1.5e-4 lies
        // on both sides of it, so from the near side the bound is about 0,
        // not the way round the wall (it was, when the radius was added
        // after the fact).
        let wall = Polygon::rectangle(50.0, 1.0, 50.00005, 90.0).unwrap();
        let f = GeodesicField::around(std::slice::from_ref(&wall), pt(50.000075, 50.0), 1.5e-4)
            .unwrap();
        assert!(f.lower_bound(pt(49.99995, 50.0), 0.0) <= 0.0);
        // As a point, the target is round the wall's top end, 80 away.
        let point = GeodesicField::new(&[wall], pt(50.000075, 50.0)).unwrap();
        assert!(point.lower_bound(pt(49.99995, 50.0), 0.0) > 70.0);
    }

    #[test]
    fn the_bound_between_two_points_is_the_fields_with_or_without_the_field() {
        // Two walls; pairs of points on a grid, some seeing each other and
        // some not, targets as points and as disks.
        let walls = [wall(), Polygon::rectangle(12.0, 2.0, 14.0, 30.0).unwrap()];
        let mut straight = 0;
        for i in 0..12 {
            for j in 0..12 {
                let target = pt(-3.0 + 2.0 * i as f64, -12.0 + 3.5 * j as f64);
                let p = pt(20.0 - 1.7 * j as f64, 15.0 - 2.3 * i as f64);
                for radius in [0.0, 0.5] {
                    let field = GeodesicField::around(&walls, target, radius)
                        .unwrap()
                        .lower_bound(p, 0.0);
                    let bound = GeodesicField::bound_between(&walls, target, radius, p).unwrap();
                    assert!(
                        bound == field || (bound - field).abs() <= 1e-9 * (1.0 + field.abs()),
                        "{target:?} {p:?} {radius}: {bound} against the field's {field}"
                    );
                    straight += usize::from(bound <= (target - p).norm() - radius + 1e-12);
                }
            }
        }
        // Both cases were met: straight legs, and legs round a wall.
        assert!(
            straight > 20 && straight < 268,
            "{straight} straight of 288"
        );
    }

    #[test]
    fn refuses_a_non_convex_obstacle() {
        let l = Polygon::new(vec![
            pt(0.0, 0.0),
            pt(4.0, 0.0),
            pt(4.0, 1.0),
            pt(1.0, 1.0),
            pt(1.0, 4.0),
            pt(0.0, 4.0),
        ])
        .unwrap();
        assert!(GeodesicField::new(&[l], pt(9.0, 9.0)).is_none());
    }

    #[test]
    fn within_answers_as_the_lower_bound_does() {
        // Two walls and a target disk; points on a grid, radii and limits
        // on either side of each bound.
        let walls = [wall(), Polygon::rectangle(-3.0, 4.0, 2.0, 5.0).unwrap()];
        let f = GeodesicField::around(&walls, pt(10.0, 0.5), 0.3).unwrap();
        let mut checked = 0;
        for i in -8..=16 {
            for j in -12..=12 {
                let p = pt(f64::from(i), f64::from(j));
                for radius in [0.0, 0.4, 1.5] {
                    let bound = f.lower_bound(p, radius);
                    for limit in [bound - 1e-6, bound, bound + 1e-6, 5.0, 20.0] {
                        assert_eq!(
                            f.within(p, radius, limit),
                            bound <= limit,
                            "at {p:?}, radius {radius}, limit {limit}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 25 * 25 * 3 * 5);
    }
}
