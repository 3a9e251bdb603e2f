//! The free space of a scene: which points and straight moves are free.

use std::ops::ControlFlow;
use std::sync::Arc;

use geometry::predicates::{cross, point_on_segment};
use geometry::tolerance::{ANGLE_EPS, EPS};
use geometry::{Aabb, AabbGrid, Point, Polygon, Segment, SegmentIntersection, Workspace};

use crate::angles::{Sector, angle_of};
use crate::index::{EdgeIndex, workspace_box};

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
    /// Every obstacle edge on a grid: segments and points are tested
    /// against the edges near them, not every edge of a large obstacle.
    /// Shared, since the visibility graph keeps a copy of the free space.
    edges: Arc<EdgeIndex>,
    /// The largest absolute coordinate of the workspace and obstacles.
    extent: f64,
    /// Points where free space is pinched to nothing: obstacle vertices whose
    /// free directions do not form a single sector (two obstacles touching at
    /// a point, an obstacle touching a wall at a vertex), with their free
    /// sectors.
    pinches: Vec<(Point, Vec<Sector>)>,
}

impl FreeSpace {
    /// The free space of `obstacles` in `workspace`; `edges` must index
    /// exactly these obstacles' edges.
    pub fn new(workspace: Workspace, obstacles: Vec<Polygon>, edges: EdgeIndex) -> Self {
        let aabbs: Vec<Aabb> = obstacles.iter().map(|p| p.aabb().inflated(EPS)).collect();
        let grid = AabbGrid::new(workspace_box(&workspace), &aabbs, 0.5);
        let extent = obstacles
            .iter()
            .map(|p| p.aabb())
            .chain([workspace_box(&workspace)])
            .flat_map(|b| [b.min.x, b.min.y, b.max.x, b.max.y])
            .fold(0.0_f64, |m, c| m.max(c.abs()));
        FreeSpace {
            workspace,
            obstacles,
            aabbs,
            grid,
            edges: Arc::new(edges),
            extent,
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
            && self
                .grid
                .visit_box(&Aabb { min: p, max: p }, |k| {
                    if self.aabbs[k].contains(p) && self.strictly_inside(k, p) {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                })
                .is_continue()
    }

    /// Whether the straight move along `s` stays in free space.
    ///
    /// The segment must stay in the workspace and must not pass through the
    /// interior of any obstacle; touching an obstacle, running along an edge
    /// or passing an isolated vertex is allowed. It must not squeeze through a
    /// pinch point either (between two obstacles touching at a point, or
    /// between an obstacle and a wall it touches), since no open neighbourhood
    /// of the segment is free there.
    ///
    /// Only the obstacle edges near `s` are looked at (and, for containment,
    /// the edges along a ray from a point to its obstacle's box side), so a
    /// polygon of many vertices costs what its edges near the segment cost.
    /// The answer is the one a scan of every edge gives: the same edges meet
    /// `s`, the same points are located, each by the same arithmetic.
    pub fn segment_is_free(&self, s: &Segment) -> bool {
        if !self.workspace.contains_segment(s) {
            return false;
        }
        let bb = s.aabb();
        let along = |k: usize| {
            let pbb = &self.aabbs[k];
            pbb.intersects(&bb) && pbb.meets_segment(s.a, s.b)
        };
        // Every edge that meets `s`, nearest cells first: a blocked segment
        // usually stops at its first cells.
        let mut contacts: Vec<(usize, usize, SegmentIntersection)> = Vec::new();
        let far = self.far_from_line(s);
        // The obstacle of the last edge, and whether it is along `s`: the
        // edges of one obstacle come in runs.
        let mut last = (usize::MAX, false);
        let crossed = self.edges.walk_segment(s, |k, i| {
            if last.0 != k {
                last = (k, along(k));
            }
            if !last.1 {
                return ControlFlow::Continue(());
            }
            let e = self.obstacles[k].edge(i);
            // Both ends on one side of `s`'s line, farther than `far`: the
            // edge keeps more than 4 EPS from the line, so it neither
            // touches nor overlaps `s` (both within EPS, or √2 EPS, of it),
            // and the same signs rule out a proper crossing: `intersect`
            // would say `None`, at a fraction of its cost.
            let (d1, d2) = (cross(s.a, s.b, e.a), cross(s.a, s.b, e.b));
            if (d1 > far && d2 > far) || (d1 < -far && d2 < -far) {
                return ControlFlow::Continue(());
            }
            match s.intersect(&e) {
                SegmentIntersection::None => ControlFlow::Continue(()),
                // Crossing the inside of an edge means entering the
                // obstacle on one side of it.
                SegmentIntersection::Proper(_) => ControlFlow::Break(()),
                touch => {
                    contacts.push((k, i, touch));
                    ControlFlow::Continue(())
                }
            }
        });
        if crossed.is_break() {
            return false;
        }
        // The walk may meet an edge in several cells.
        contacts.sort_unstable_by_key(|&(k, i, _)| (k, i));
        contacts.dedup_by_key(|&mut (k, i, _)| (k, i));
        if contacts
            .chunk_by(|x, y| x.0 == y.0)
            .any(|touches| self.touches_enter(touches[0].0, s, touches))
        {
            return false;
        }
        // An obstacle along `s` without contact with its boundary holds all
        // of `s` or none of it. Each is located once, however many cells of
        // the walk list it.
        let mut located: Vec<usize> = Vec::new();
        let inside = self.grid.walk_segment(s, |k| {
            if !along(k)
                || located.contains(&k)
                || contacts.binary_search_by_key(&k, |c| c.0).is_ok()
            {
                return ControlFlow::Continue(());
            }
            located.push(k);
            if self.strictly_inside(k, s.a) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        if inside.is_break() {
            return false;
        }
        !self.squeezes_through_pinch(s)
    }

    /// The height of a triangle over `s` (as [`cross`] gives it, twice its
    /// area) above which a point is farther than 4 `EPS` from `s`'s line,
    /// with room for the rounding of `cross` at the scene's coordinates.
    fn far_from_line(&self, s: &Segment) -> f64 {
        s.length() * (4.0 * EPS + 64.0 * f64::EPSILON * self.extent)
    }

    /// Whether `s` enters the interior of obstacle `k`, given every edge of
    /// it that `s` meets (none properly) and how:
    /// [`Polygon::segment_enters_interior`] with the edges near `s` only.
    /// The segment is split where it meets the boundary and the middle of
    /// each piece is located.
    fn touches_enter(
        &self,
        k: usize,
        s: &Segment,
        touches: &[(usize, usize, SegmentIntersection)],
    ) -> bool {
        // The split points are sorted by the total order, so they come out
        // bit for bit as the polygon's scan of its edges gives them,
        // whatever the walk's order.
        let meets = touches.iter().map(|&(_, _, touch)| touch);
        geometry::polygon::pieces_enter(s, meets, |p| self.strictly_inside(k, p))
    }

    /// [`Polygon::contains_strictly`] for obstacle `k`, from the edges near
    /// `p` and along the ray from `p` towards +x.
    ///
    /// `p` is on the boundary when an edge is within `EPS`; every such edge's
    /// box, grown by `EPS`, holds `p`. Otherwise the crossings of the ray are
    /// counted by the polygon's own rule and arithmetic
    /// ([`geometry::Polygon::locate`]): an edge counts when exactly one end
    /// is strictly above `p.y` and it meets that height right of `p`, i.e.
    /// on the ray between `p` and the side of the obstacle's box, so it is
    /// among the edges walked along that piece.
    fn strictly_inside(&self, k: usize, p: Point) -> bool {
        let poly = &self.obstacles[k];
        let bb = poly.aabb();
        if !bb.inflated(EPS).contains(p) {
            return false;
        }
        let near = Aabb { min: p, max: p }.inflated(EPS);
        let on_boundary = self.edges.visit_box(&near, |o, i| {
            if o == k && point_on_segment(p, &poly.edge(i)) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        if on_boundary.is_break() {
            return false;
        }
        // Past the box's side by far more than the rounding of a crossing's
        // abscissa, which lies between its edge's ends.
        let ray = Segment::new(p, Point::new(bb.max.x + 1.0, p.y));
        let mut crossing: Vec<usize> = Vec::new();
        let _ = self.edges.walk_segment(&ray, |o, i| {
            if o == k {
                let (a, b) = (poly.vertex(i), poly.vertex(i + 1));
                if (a.y > p.y) != (b.y > p.y) {
                    let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                    if x > p.x {
                        crossing.push(i);
                    }
                }
            }
            ControlFlow::<()>::Continue(())
        });
        crossing.sort_unstable();
        crossing.dedup();
        crossing.len() % 2 == 1
    }

    /// The former [`contains`](Self::contains), scanning every edge of each
    /// obstacle whose box holds `p`: the reference the indexed one is held
    /// to.
    #[cfg(test)]
    pub(crate) fn contains_by_scan(&self, p: Point) -> bool {
        p.x.is_finite()
            && p.y.is_finite()
            && self.workspace.contains(p)
            && !self
                .obstacles
                .iter()
                .zip(&self.aabbs)
                .any(|(poly, bb)| bb.contains(p) && poly.contains_strictly(p))
    }

    /// The former [`segment_is_free`](Self::segment_is_free), scanning every
    /// edge of each obstacle along `s`: the reference the indexed one is
    /// held to.
    #[cfg(test)]
    pub(crate) fn segment_is_free_by_scan(&self, s: &Segment) -> bool {
        if !self.workspace.contains_segment(s) {
            return false;
        }
        let bb = s.aabb();
        let blocked = self.grid.walk_segment(s, |k| {
            let (poly, pbb) = (&self.obstacles[k], &self.aabbs[k]);
            if !pbb.intersects(&bb) || !pbb.meets_segment(s.a, s.b) {
                return ControlFlow::Continue(());
            }
            let mut touches = false;
            for e in poly.edges() {
                match s.intersect(&e) {
                    SegmentIntersection::None => {}
                    SegmentIntersection::Proper(_) => return ControlFlow::Break(()),
                    _ => touches = true,
                }
            }
            let enters = if touches {
                poly.segment_enters_interior(s)
            } else {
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

#[cfg(test)]
mod tests {
    use geometry::tolerance::EPS;
    use geometry::{Point, Polygon, Segment, Vector, Workspace};
    use rand::{RngExt, SeedableRng};

    use crate::Decomposition;

    /// The paper's scenes, clutter, touching rectangles (sharing edges, a
    /// corner, a wall) and stars of 300 vertices (alone, a spike on a wall,
    /// a spike on a box's corner).
    fn scenes() -> Vec<(&'static str, Workspace, Vec<Polygon>)> {
        let paper = |s: fixtures::PaperScene| (s.workspace, s.obstacles);
        let (ws_np, np) = paper(fixtures::narrow_passage());
        let (ws_lo, lo) = paper(fixtures::large_obstacle());
        let (ws_jg, jg) = fixtures::jittered_grid(60, 3);
        let rect = |x0, y0, x1, y1| Polygon::rectangle(x0, y0, x1, y1).unwrap();
        let ws = Workspace::new(67.0, 53.0);
        vec![
            ("narrow passage", ws_np, np),
            ("large obstacle", ws_lo, lo),
            ("jittered grid", ws_jg, jg),
            (
                "touching rectangles",
                Workspace::new(40.0, 30.0),
                vec![
                    rect(0.0, 5.0, 10.0, 15.0),
                    rect(10.0, 5.0, 20.0, 10.0),
                    rect(20.0, 10.0, 30.0, 20.0),
                    rect(30.0, 20.0, 35.0, 30.0),
                ],
            ),
            (
                "star",
                ws,
                vec![fixtures::star(300, Point::new(33.5, 26.5), 20.0)],
            ),
            // The spike at angle 0 reaches the right wall.
            (
                "star on a wall",
                ws,
                vec![fixtures::star(300, Point::new(45.0, 26.5), 22.0)],
            ),
            // The spike at angle 0 rests on the box's corner (52, 26.5).
            (
                "star on a box",
                ws,
                vec![
                    fixtures::star(300, Point::new(30.0, 26.5), 22.0),
                    Polygon::new(vec![
                        Point::new(52.0, 26.5),
                        Point::new(60.0, 20.0),
                        Point::new(64.0, 33.0),
                    ])
                    .unwrap(),
                ],
            ),
        ]
    }

    /// Points a segment may start or end at: random, vertices, points on
    /// and beside edges (within and just beyond `EPS`), on walls, link
    /// midpoints and ends.
    fn points(
        rng: &mut rand_chacha::ChaCha8Rng,
        ws: &Workspace,
        obstacles: &[Polygon],
        d: &Decomposition,
    ) -> Vec<Point> {
        let mut pts: Vec<Point> = ws.corners().to_vec();
        for _ in 0..300 {
            pts.push(Point::new(
                rng.random_range(0.0..=ws.width),
                rng.random_range(0.0..=ws.height),
            ));
            pts.push(Point::new(rng.random_range(0.0..=ws.width), ws.height));
            pts.push(Point::new(0.0, rng.random_range(0.0..=ws.height)));
        }
        for poly in obstacles {
            for i in 0..poly.len() {
                let e = poly.edge(i);
                let normal = Vector::new(-e.direction().y, e.direction().x) / e.length();
                pts.push(e.a);
                let on = e.at(rng.random_range(0.0..1.0));
                pts.push(on);
                let off = [0.5, 1.0, 1.5, 3.0][rng.random_range(0..4)] * EPS;
                pts.push(on + normal * off);
                pts.push(on - normal * off);
                pts.push(e.a + (e.a - e.b) / e.length() * off);
            }
        }
        for link in d.free_links() {
            pts.extend([link.midpoint(), link.segment.a, link.segment.b]);
        }
        pts
    }

    /// The indexed `segment_is_free` and `contains` answer as the former
    /// scans of every edge do, on random pairs of those points, on segments
    /// through vertices and pinch points, along edges and past their ends,
    /// and between link midpoints (the visibility graph's pairs).
    #[test]
    fn indexed_free_space_answers_as_a_scan_of_every_edge() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20);
        for (name, ws, obstacles) in scenes() {
            let d = Decomposition::build(&ws, &obstacles).unwrap();
            let fs = d.free_space();
            let pts = points(&mut rng, &ws, &obstacles, &d);
            let mut contained = [0usize; 2];
            for &p in &pts {
                let c = fs.contains(p);
                assert_eq!(c, fs.contains_by_scan(p), "{name}: point {p:?}");
                contained[usize::from(c)] += 1;
            }
            let mut segments: Vec<Segment> = Vec::new();
            for _ in 0..4000 {
                let a = pts[rng.random_range(0..pts.len())];
                let b = pts[rng.random_range(0..pts.len())];
                segments.push(Segment::new(a, b));
            }
            let mids: Vec<Point> = d.free_links().iter().map(|l| l.midpoint()).collect();
            for _ in 0..2000 {
                let a = mids[rng.random_range(0..mids.len())];
                let b = mids[rng.random_range(0..mids.len())];
                segments.push(Segment::new(a, b));
            }
            let pinches: Vec<Point> = fs.pinches.iter().map(|(p, _)| *p).collect();
            for poly in &obstacles {
                for i in 0..poly.len() {
                    let (v, e) = (poly.vertex(i), poly.edge(i));
                    // Through the vertex, from one side to the other.
                    let dir = Vector::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                    let len = rng.random_range(0.1..5.0);
                    segments.push(Segment::new(v - dir * len, v + dir * len));
                    // Along the edge, past both ends and short of them.
                    let u = e.direction() / e.length();
                    segments.push(Segment::new(e.a - u * 0.5, e.b + u * 0.5));
                    segments.push(Segment::new(e.at(0.25), e.at(0.75)));
                    segments.push(e);
                    // Beside the edge, either side, about the distances at
                    // which it starts and stops touching (the cheap test
                    // of an edge far from the line).
                    let normal = Vector::new(-u.y, u.x);
                    for off in [0.5, 1.0, 1.5, 3.5, 4.0, 4.5, 8.0] {
                        for side in [-1.0, 1.0] {
                            let shift = normal * (side * off * EPS);
                            segments.push(Segment::new(e.a + shift, e.b + shift));
                            segments
                                .push(Segment::new(e.a - u * 0.5 + shift, e.b + u * 0.5 + shift));
                        }
                    }
                    // From the vertex to a random point, and to the next
                    // vertex but one.
                    segments.push(Segment::new(v, pts[rng.random_range(0..pts.len())]));
                    segments.push(Segment::new(v, poly.vertex(i + 2)));
                }
            }
            for &p in &pinches {
                for _ in 0..50 {
                    let dir = Vector::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                    segments.push(Segment::new(p - dir * 3.0, p + dir * 3.0));
                    segments.push(Segment::new(p, p + dir * 3.0));
                }
            }
            let mut free = [0usize; 2];
            for s in &segments {
                let f = fs.segment_is_free(s);
                assert_eq!(f, fs.segment_is_free_by_scan(s), "{name}: segment {s:?}");
                free[usize::from(f)] += 1;
            }
            // Both answers are well represented, so the comparison tests
            // something.
            assert!(
                free.iter().all(|&n| n > 500),
                "{name}: {free:?} blocked/free"
            );
            assert!(contained.iter().all(|&n| n > 50), "{name}: {contained:?}");
        }
    }
}
