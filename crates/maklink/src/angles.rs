//! Directions around a point, and the free-space sectors at a point.
//!
//! Every MAKLINK decision is local to one point: does a link leave a vertex
//! into free space, does it split the vertex's reflex free angle, is the
//! vertex convex. All of them reduce to the sectors of directions around the
//! point that are blocked (inside an obstacle or outside the workspace) and
//! the sectors that are free. Angles are in radians, measured
//! counter-clockwise from +x, normalised to `[0, 2π)`, and compared with
//! [`ANGLE_EPS`].

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use geometry::tolerance::{ANGLE_EPS, EPS};
use geometry::{Point, Polygon, Vector, Workspace, predicates::point_on_segment};

/// The direction of `v`, in `[0, 2π)`.
pub(crate) fn angle_of(v: Vector) -> f64 {
    normalize(v.y.atan2(v.x))
}

/// `a` brought into `[0, 2π)`.
pub(crate) fn normalize(a: f64) -> f64 {
    let r = a.rem_euclid(TAU);
    // rem_euclid may round up to TAU itself for tiny negative inputs.
    if r >= TAU { 0.0 } else { r }
}

/// The counter-clockwise turn from direction `from` to direction `to`, in
/// `[0, 2π)`.
pub(crate) fn ccw_diff(from: f64, to: f64) -> f64 {
    normalize(to - from)
}

/// The directions swept counter-clockwise from `start` through `width`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sector {
    /// First direction, in `[0, 2π)`.
    pub start: f64,
    /// Counter-clockwise extent, in `(0, 2π]`.
    pub width: f64,
}

impl Sector {
    /// The whole circle of directions.
    pub const FULL: Sector = Sector {
        start: 0.0,
        width: TAU,
    };

    /// The sector from `start` through `width`.
    pub fn new(start: f64, width: f64) -> Self {
        Sector {
            start: normalize(start),
            width,
        }
    }

    /// The last direction of the sector.
    pub fn end(&self) -> f64 {
        normalize(self.start + self.width)
    }

    /// The counter-clockwise offset of `angle` from the sector's start.
    pub fn offset(&self, angle: f64) -> f64 {
        ccw_diff(self.start, angle)
    }

    /// Whether `angle` lies inside the sector, more than `margin` away from
    /// both of its bounding directions.
    pub fn contains_strictly(&self, angle: f64, margin: f64) -> bool {
        if self.width >= TAU {
            return true;
        }
        let o = self.offset(angle);
        o > margin && o < self.width - margin
    }

    /// Whether `angle` lies in the closed sector grown by `margin` on both
    /// sides.
    pub fn contains_closed(&self, angle: f64, margin: f64) -> bool {
        if self.width >= TAU {
            return true;
        }
        let o = self.offset(angle);
        o <= self.width + margin || o >= TAU - margin
    }
}

/// The sectors of directions at `p` that lead straight into an obstacle's
/// interior or out of the workspace.
///
/// At a vertex of an obstacle the obstacle blocks its interior angle; on the
/// inside of one of its edges it blocks a half-plane. On a wall the outside
/// half-plane is blocked; at a corner, three quadrants. Scans every vertex
/// of every obstacle round `p`: the reference that tests hold
/// [`blocked_sectors_near`] to.
#[cfg(test)]
pub(crate) fn blocked_sectors_at<'a>(
    p: Point,
    workspace: &Workspace,
    obstacles: impl IntoIterator<Item = &'a Polygon>,
) -> Vec<Sector> {
    let mut blocked = Vec::new();
    if let Some(free) = workspace_free_sector(p, workspace) {
        blocked.push(Sector::new(free.end(), TAU - free.width));
    }
    for poly in obstacles {
        if !poly.aabb().inflated(EPS).contains(p) {
            continue;
        }
        if let Some(i) = (0..poly.len()).find(|&i| (poly.vertex(i) - p).norm() <= EPS) {
            let v = poly.vertex(i);
            // The interior lies counter-clockwise from the outgoing edge.
            let start = angle_of(poly.vertex(i + 1) - v);
            blocked.push(Sector::new(start, poly.interior_angle(i)));
        } else if let Some(e) = poly.edges().find(|e| point_on_segment(p, e)) {
            // Interior on the left of a counter-clockwise edge.
            blocked.push(Sector::new(angle_of(e.direction()), PI));
        }
    }
    blocked
}

/// [`blocked_sectors_at`] from the edges `near` (as (obstacle, edge),
/// sorted) alone: the same sectors, in the same order, when `near` holds
/// every edge within `EPS` of `p` (what [`crate::index::EdgeIndex`] gives).
/// A scan of every vertex of every obstacle round `p` made the
/// decomposition quadratic in a single large polygon's vertices.
pub(crate) fn blocked_sectors_near(
    p: Point,
    workspace: &Workspace,
    obstacles: &[Polygon],
    near: &[(usize, usize)],
) -> Vec<Sector> {
    let mut blocked = Vec::new();
    if let Some(free) = workspace_free_sector(p, workspace) {
        blocked.push(Sector::new(free.end(), TAU - free.width));
    }
    for group in near.chunk_by(|a, b| a.0 == b.0) {
        let poly = &obstacles[group[0].0];
        let n = poly.len();
        // A vertex within EPS of p ends an edge within EPS of p: the lowest
        // such vertex is the one a scan of all would find first.
        let vertex = group
            .iter()
            .flat_map(|&(_, i)| [i, (i + 1) % n])
            .filter(|&i| (poly.vertex(i) - p).norm() <= EPS)
            .min();
        if let Some(i) = vertex {
            let v = poly.vertex(i);
            let start = angle_of(poly.vertex(i + 1) - v);
            blocked.push(Sector::new(start, poly.interior_angle(i)));
        } else if let Some(&(_, i)) = group
            .iter()
            .find(|&&(_, i)| point_on_segment(p, &poly.edge(i)))
        {
            blocked.push(Sector::new(angle_of(poly.edge(i).direction()), PI));
        }
    }
    blocked
}

/// The directions at `p` that stay in the workspace, when `p` is on a wall;
/// `None` in the open workspace.
fn workspace_free_sector(p: Point, workspace: &Workspace) -> Option<Sector> {
    let bottom = p.y <= EPS;
    let top = p.y >= workspace.height - EPS;
    let left = p.x <= EPS;
    let right = p.x >= workspace.width - EPS;
    let quarter = |k: f64| Some(Sector::new(k * FRAC_PI_2, FRAC_PI_2));
    let half = |k: f64| Some(Sector::new(k * FRAC_PI_2, PI));
    match (bottom, right, top, left) {
        (true, false, false, true) => quarter(0.0),
        (true, true, false, false) => quarter(1.0),
        (false, true, true, false) => quarter(2.0),
        (false, false, true, true) => quarter(3.0),
        (true, false, false, false) => half(0.0),
        (false, true, false, false) => half(1.0),
        (false, false, true, false) => half(2.0),
        (false, false, false, true) => half(3.0),
        (false, false, false, false) => None,
        // A degenerate workspace (thinner than 2·EPS); the builder rejects it.
        _ => Some(Sector::new(0.0, 0.0)),
    }
}

/// The free sectors left by `blocked`, counter-clockwise.
///
/// Bounding directions closer than `ANGLE_EPS` are merged, so two obstacles
/// sharing an edge leave no sliver of "free" directions between them.
pub(crate) fn free_sectors(blocked: &[Sector]) -> Vec<Sector> {
    if blocked.is_empty() {
        return vec![Sector::FULL];
    }
    let mut bounds: Vec<f64> = blocked.iter().flat_map(|s| [s.start, s.end()]).collect();
    bounds.sort_by(f64::total_cmp);
    let mut merged: Vec<f64> = Vec::with_capacity(bounds.len());
    let mut last = f64::NEG_INFINITY;
    for b in bounds {
        if b - last > ANGLE_EPS {
            merged.push(b);
        }
        last = b;
    }
    if merged.len() > 1 && merged[0] + TAU - merged[merged.len() - 1] <= ANGLE_EPS {
        merged.pop();
    }
    let n = merged.len();
    let is_blocked = |a: f64| blocked.iter().any(|s| s.contains_strictly(a, 0.0));
    let mut gaps: Vec<(Sector, bool)> = (0..n)
        .map(|i| {
            let start = merged[i];
            let width = if n == 1 {
                TAU
            } else {
                ccw_diff(start, merged[(i + 1) % n])
            };
            let gap = Sector { start, width };
            (gap, !is_blocked(normalize(start + width * 0.5)))
        })
        .collect();
    // Rotate so that the list starts with a blocked gap (if there is one),
    // then merge runs of free gaps, which meet at a direction with free space
    // on both sides.
    if let Some(first_blocked) = gaps.iter().position(|g| !g.1) {
        gaps.rotate_left(first_blocked);
    } else {
        return vec![Sector::FULL];
    }
    let mut free: Vec<Sector> = Vec::new();
    let mut previous_free = false;
    for (gap, is_free) in gaps {
        if is_free {
            match free.last_mut() {
                Some(last) if previous_free => last.width += gap.width,
                _ => free.push(gap),
            }
        }
        previous_free = is_free;
    }
    free
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::pt;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn normalize_maps_into_half_open_range() {
        assert!(close(normalize(-FRAC_PI_2), 3.0 * FRAC_PI_2));
        assert_eq!(normalize(TAU), 0.0);
        assert_eq!(normalize(-1e-300), 0.0);
        assert!(close(ccw_diff(3.0 * FRAC_PI_2, 0.0), FRAC_PI_2));
    }

    #[test]
    fn sector_containment_wraps_around_zero() {
        let s = Sector::new(3.0 * FRAC_PI_2, PI); // from -90° to +90°
        assert!(s.contains_strictly(0.0, ANGLE_EPS));
        assert!(s.contains_strictly(7.0 * PI / 4.0, ANGLE_EPS));
        assert!(!s.contains_strictly(PI, ANGLE_EPS));
        assert!(!s.contains_strictly(FRAC_PI_2, ANGLE_EPS));
        assert!(s.contains_closed(FRAC_PI_2, ANGLE_EPS));
    }

    #[test]
    fn rectangle_corner_leaves_three_quadrants_free() {
        let ws = Workspace::new(10.0, 10.0);
        let rect = Polygon::rectangle(2.0, 2.0, 4.0, 4.0).unwrap();
        let free = free_sectors(&blocked_sectors_at(pt(2.0, 2.0), &ws, &[rect]));
        assert_eq!(free.len(), 1);
        assert!(close(free[0].start, FRAC_PI_2));
        assert!(close(free[0].width, 3.0 * FRAC_PI_2));
    }

    #[test]
    fn shared_edge_end_leaves_a_half_plane() {
        let ws = Workspace::new(10.0, 10.0);
        let a = Polygon::rectangle(2.0, 2.0, 4.0, 4.0).unwrap();
        let b = Polygon::rectangle(4.0, 2.0, 6.0, 4.0).unwrap();
        let free = free_sectors(&blocked_sectors_at(pt(4.0, 2.0), &ws, &[a, b]));
        assert_eq!(free.len(), 1);
        assert!(close(free[0].start, PI));
        assert!(close(free[0].width, PI));
    }

    #[test]
    fn corner_touching_squares_make_a_pinch() {
        let ws = Workspace::new(10.0, 10.0);
        let a = Polygon::rectangle(2.0, 2.0, 4.0, 4.0).unwrap();
        let b = Polygon::rectangle(4.0, 4.0, 6.0, 6.0).unwrap();
        let free = free_sectors(&blocked_sectors_at(pt(4.0, 4.0), &ws, &[a, b]));
        assert_eq!(free.len(), 2);
        assert!(free.iter().all(|s| close(s.width, FRAC_PI_2)));
    }

    #[test]
    fn vertex_on_a_wall_is_pinched_between_wall_and_obstacle() {
        let ws = Workspace::new(10.0, 10.0);
        let tri = Polygon::new(vec![pt(5.0, 0.0), pt(6.0, 2.0), pt(4.0, 2.0)]).unwrap();
        let free = free_sectors(&blocked_sectors_at(pt(5.0, 0.0), &ws, &[tri]));
        assert_eq!(free.len(), 2);
        let total: f64 = free.iter().map(|s| s.width).sum();
        let apex = Polygon::new(vec![pt(5.0, 0.0), pt(6.0, 2.0), pt(4.0, 2.0)])
            .unwrap()
            .interior_angle(0);
        assert!(close(total, PI - apex));
    }

    #[test]
    fn workspace_corner_leaves_one_quadrant() {
        let ws = Workspace::new(10.0, 8.0);
        let free = free_sectors(&blocked_sectors_at(pt(10.0, 8.0), &ws, &[]));
        assert_eq!(free.len(), 1);
        assert!(close(free[0].start, PI));
        assert!(close(free[0].width, FRAC_PI_2));
    }

    #[test]
    fn open_point_is_free_all_round() {
        let ws = Workspace::new(10.0, 8.0);
        assert_eq!(
            free_sectors(&blocked_sectors_at(pt(5.0, 5.0), &ws, &[])),
            vec![Sector::FULL]
        );
    }
}
