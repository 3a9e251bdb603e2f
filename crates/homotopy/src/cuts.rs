//! Placement of the cuts and their free pieces.

use geometry::tolerance::EPS;
use geometry::{Polygon, Workspace};

/// Whether `poly` stays farther than `EPS` from every wall. Only such an
/// obstacle is a hole of the free space; one that touches or crosses a wall
/// belongs to the outer boundary and needs no cut.
pub(crate) fn clear_of_walls(workspace: &Workspace, poly: &Polygon) -> bool {
    let b = poly.aabb();
    b.min.x > EPS
        && b.min.y > EPS
        && b.max.x < workspace.width - EPS
        && b.max.y < workspace.height - EPS
}

/// The cut x of every obstacle that needs a cut, `None` for the others.
///
/// Obstacles are taken in index order. For each, the candidate values are
/// its open x-span; the forbidden values are the x of every vertex of every
/// obstacle, the two side walls and the cuts already chosen. The cut goes to
/// the middle of the widest gap between consecutive forbidden values inside
/// the span, which maximises its distance to all of them. The span's ends
/// are the obstacle's own extreme vertex x, so the cut is strictly inside the
/// span and the vertical line there meets the obstacle's interior.
pub(crate) fn choose_cut_xs(workspace: &Workspace, obstacles: &[Polygon]) -> Vec<Option<f64>> {
    let mut forbidden: Vec<f64> = obstacles
        .iter()
        .flat_map(|p| p.vertices().iter().map(|v| v.x))
        .chain([0.0, workspace.width])
        .collect();
    forbidden.sort_by(f64::total_cmp);
    forbidden.dedup();
    obstacles
        .iter()
        .map(|poly| {
            if !clear_of_walls(workspace, poly) {
                return None;
            }
            let (lo, hi) = (poly.aabb().min.x, poly.aabb().max.x);
            let first = forbidden.partition_point(|&x| x < lo);
            let last = forbidden.partition_point(|&x| x <= hi);
            let inside = &forbidden[first..last.max(first)];
            let (a, b) = inside
                .windows(2)
                .map(|w| (w[0], w[1]))
                .max_by(|p, q| (p.1 - p.0).total_cmp(&(q.1 - q.0)))?;
            let x = 0.5 * (a + b);
            // Only when a and b are adjacent floats is there no value between.
            if !(x > a && x < b) {
                return None;
            }
            let at = forbidden.partition_point(|&f| f < x);
            forbidden.insert(at, x);
            Some(x)
        })
        .collect()
}

/// Appends to `out` the open y-intervals where the vertical line at `x`
/// runs through the interior of `poly`, bottom to top. `x` must not be the x
/// of a vertex of `poly`, so every edge it meets it crosses properly.
pub(crate) fn interior_intervals(
    poly: &Polygon,
    x: f64,
    ys: &mut Vec<f64>,
    out: &mut Vec<(f64, f64)>,
) {
    let b = poly.aabb();
    if !(x > b.min.x && x < b.max.x) {
        return;
    }
    ys.clear();
    for e in poly.edges() {
        // Half-open in x, so a crossing at a vertex would be counted once;
        // the cut x is never a vertex x anyway.
        if (e.a.x < x) != (e.b.x < x) {
            let t = (x - e.a.x) / (e.b.x - e.a.x);
            ys.push(e.a.y + t * (e.b.y - e.a.y));
        }
    }
    ys.sort_by(f64::total_cmp);
    out.extend(ys.chunks_exact(2).map(|w| (w[0], w[1])));
}

/// The cut of one obstacle at `x`: its base point's y and its free pieces.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct CutGeometry {
    /// The y of the representative point: the middle of the topmost interval
    /// where the line at `x` is inside the obstacle.
    pub(crate) base_y: f64,
    /// The maximal pieces of the ray up from the base point that lie outside
    /// every obstacle interior and below the top wall, bottom to top, as
    /// `(y_low, y_high)`. Gaps of at most `EPS` between obstacles are
    /// contacts, not pieces.
    pub(crate) pieces: Vec<(f64, f64)>,
}

/// The cut of obstacle `index` at `x`, or `None` when the line at `x` does
/// not enter that obstacle's interior.
pub(crate) fn cut_geometry(
    workspace: &Workspace,
    obstacles: &[Polygon],
    index: usize,
    x: f64,
) -> Option<CutGeometry> {
    let mut ys = Vec::new();
    let mut own = Vec::new();
    interior_intervals(&obstacles[index], x, &mut ys, &mut own);
    let &(own_lo, own_hi) = own.last()?;
    let base_y = 0.5 * (own_lo + own_hi);

    let mut blocked = Vec::new();
    for poly in obstacles {
        interior_intervals(poly, x, &mut ys, &mut blocked);
    }
    blocked.retain(|&(_, hi)| hi > base_y);
    blocked.sort_by(|p, q| p.0.total_cmp(&q.0));

    let top = workspace.height;
    let mut pieces = Vec::new();
    let mut cursor = base_y;
    for (lo, hi) in blocked {
        if cursor >= top {
            break;
        }
        let lo = lo.min(top);
        if lo - cursor > EPS {
            pieces.push((cursor, lo));
        }
        cursor = cursor.max(hi);
    }
    if top - cursor > EPS {
        pieces.push((cursor, top));
    }
    Some(CutGeometry { base_y, pieces })
}

#[cfg(test)]
mod tests {
    use super::*;
    use fixtures::rect;
    use geometry::pt;

    #[test]
    fn cut_x_avoids_every_vertex_x_and_other_cuts() {
        let ws = Workspace::new(20.0, 10.0);
        // Two copies of the same rectangle, and one whose span holds the
        // others' vertex x values.
        let obstacles = vec![
            rect(2.0, 2.0, 6.0, 4.0),
            rect(2.0, 5.0, 6.0, 7.0),
            rect(1.0, 8.0, 9.0, 9.0),
        ];
        let xs = choose_cut_xs(&ws, &obstacles);
        let xs: Vec<f64> = xs
            .into_iter()
            .map(|x| x.expect("all clear of walls"))
            .collect();
        let mut vertex_xs: Vec<f64> = obstacles
            .iter()
            .flat_map(|p| p.vertices().iter().map(|v| v.x))
            .collect();
        vertex_xs.extend(xs.iter().copied());
        for (i, &x) in xs.iter().enumerate() {
            let span = obstacles[i].aabb();
            assert!(
                x > span.min.x && x < span.max.x,
                "cut {i} at {x} outside its span"
            );
            let others = vertex_xs.iter().filter(|&&v| v != x);
            let gap = others.map(|v| (v - x).abs()).fold(f64::INFINITY, f64::min);
            // Every forbidden gap here is at least 1 wide, so the midpoint
            // rule keeps every cut at least 0.5 from the rest.
            assert!(
                gap >= 0.5 - 1e-12,
                "cut {i} at {x} only {gap} from a forbidden x"
            );
        }
    }

    #[test]
    fn obstacles_touching_a_wall_get_no_cut() {
        let ws = Workspace::new(10.0, 10.0);
        let obstacles = vec![
            rect(0.0, 2.0, 1.0, 3.0),  // left wall
            rect(4.0, 9.0, 5.0, 10.0), // top wall
            rect(4.0, 0.0, 5.0, 1.0),  // bottom wall
            rect(9.0, 4.0, 10.0, 5.0), // right wall
            rect(8.0, 8.0, 11.0, 9.0), // beyond the right wall
            rect(4.0, 4.0, 5.0, 5.0),  // free
        ];
        let xs = choose_cut_xs(&ws, &obstacles);
        assert_eq!(&xs[..5], &[None; 5]);
        assert!(xs[5].is_some());
    }

    #[test]
    fn cut_through_another_obstacle_has_two_pieces() {
        let ws = Workspace::new(10.0, 10.0);
        let obstacles = vec![rect(2.0, 2.0, 8.0, 3.0), rect(4.0, 5.0, 6.0, 6.0)];
        let cut = cut_geometry(&ws, &obstacles, 0, 5.0).unwrap();
        assert_eq!(cut.base_y, 2.5);
        assert_eq!(cut.pieces, vec![(3.0, 5.0), (6.0, 10.0)]);
    }

    #[test]
    fn cut_blocked_by_a_wall_obstacle_stops_there() {
        let ws = Workspace::new(10.0, 10.0);
        let obstacles = vec![rect(2.0, 2.0, 8.0, 3.0), rect(4.0, 5.0, 6.0, 10.0)];
        let cut = cut_geometry(&ws, &obstacles, 0, 5.0).unwrap();
        assert_eq!(cut.pieces, vec![(3.0, 5.0)]);
    }

    #[test]
    fn touching_obstacles_leave_no_zero_length_piece() {
        let ws = Workspace::new(10.0, 10.0);
        let obstacles = vec![rect(2.0, 2.0, 8.0, 3.0), rect(4.0, 3.0, 6.0, 6.0)];
        let cut = cut_geometry(&ws, &obstacles, 0, 5.0).unwrap();
        assert_eq!(cut.pieces, vec![(6.0, 10.0)]);
    }

    #[test]
    fn non_convex_obstacle_cut_starts_in_its_topmost_interval() {
        // A C-shape open to the right: the line x = 5 runs through the lower
        // arm, the pocket and the upper arm.
        let ws = Workspace::new(10.0, 10.0);
        let c = Polygon::new(vec![
            pt(2.0, 2.0),
            pt(8.0, 2.0),
            pt(8.0, 3.0),
            pt(3.0, 3.0),
            pt(3.0, 6.0),
            pt(8.0, 6.0),
            pt(8.0, 7.0),
            pt(2.0, 7.0),
        ])
        .unwrap();
        let cut = cut_geometry(&ws, &[c], 0, 5.0).unwrap();
        assert_eq!(cut.base_y, 6.5);
        assert_eq!(cut.pieces, vec![(7.0, 10.0)]);
    }
}
