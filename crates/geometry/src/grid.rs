//! A uniform grid of boxes, for segment and box queries over many obstacles
//! or links: a query visits only the items whose boxes share a cell with it,
//! instead of every item.
//!
//! Items are boxes (with an index); each is listed in every cell its box,
//! grown by [`GRID_MARGIN`], overlaps. A segment query walks the cells the
//! segment passes through, in order from its first end (Amanatides and Woo's
//! traversal), so a caller that stops at the first hit pays only for the
//! cells up to it. The margin makes the walk safe where a segment passes
//! exactly through a cell corner or along a cell side: every box within
//! [`EPS`](crate::tolerance::EPS) of the segment is listed in a cell the walk
//! visits.

use std::ops::ControlFlow;

use crate::{Aabb, Point, Segment};

/// How much each box is grown before it is listed in cells: well above the
/// geometric tolerance, well below any scene feature.
pub const GRID_MARGIN: f64 = 1e-6;

/// A uniform grid over a bounding box, each cell listing items.
#[derive(Clone, Debug)]
pub struct AabbGrid {
    origin: Point,
    cell: f64,
    nx: usize,
    ny: usize,
    /// The items of cell (i, j) are `items[starts[j * nx + i]..starts[.. + 1]]`.
    starts: Vec<u32>,
    items: Vec<u32>,
    /// Items whose boxes fall outside the bounds (or are not finite): they
    /// are visited by every query.
    everywhere: Vec<u32>,
}

impl AabbGrid {
    /// A grid over `bounds` with about `per_cell` boxes per cell (at most
    /// 2²⁰ cells), listing box `k` of `boxes` as item `k`.
    pub fn new(bounds: Aabb, boxes: &[Aabb], per_cell: f64) -> Self {
        let (w, h) = (bounds.max.x - bounds.min.x, bounds.max.y - bounds.min.y);
        let n = boxes.len().max(1) as f64;
        let area = (w * h).max(f64::MIN_POSITIVE);
        // Square cells, so that `n / per_cell` of them cover the bounds.
        let mut cell = (area * per_cell.max(0.1) / n).sqrt();
        if !(cell.is_finite() && cell > 0.0) {
            cell = w.max(h).max(1.0);
        }
        let dims = |cell: f64| {
            (
                ((w / cell).ceil() as usize).max(1),
                ((h / cell).ceil() as usize).max(1),
            )
        };
        let (mut nx, mut ny) = dims(cell);
        while nx.saturating_mul(ny) > 1 << 20 {
            cell *= 2.0;
            (nx, ny) = dims(cell);
        }
        let mut grid = AabbGrid {
            origin: bounds.min,
            cell,
            nx,
            ny,
            starts: Vec::new(),
            items: Vec::new(),
            everywhere: Vec::new(),
        };
        // Two passes (count, then fill): compressed rows, one allocation.
        let mut counts = vec![0u32; nx * ny + 1];
        let mut ranges = Vec::with_capacity(boxes.len());
        for (k, b) in boxes.iter().enumerate() {
            let r = grid.cell_range(&b.inflated(GRID_MARGIN));
            match r {
                Some((i0, i1, j0, j1)) => {
                    for j in j0..=j1 {
                        for i in i0..=i1 {
                            counts[j * nx + i] += 1;
                        }
                    }
                }
                None => grid.everywhere.push(k as u32),
            }
            ranges.push(r);
        }
        let mut starts = vec![0u32; nx * ny + 1];
        for c in 0..nx * ny {
            starts[c + 1] = starts[c] + counts[c];
        }
        let mut fill = starts.clone();
        let mut items = vec![0u32; starts[nx * ny] as usize];
        for (k, r) in ranges.into_iter().enumerate() {
            if let Some((i0, i1, j0, j1)) = r {
                for j in j0..=j1 {
                    for i in i0..=i1 {
                        let c = j * nx + i;
                        items[fill[c] as usize] = k as u32;
                        fill[c] += 1;
                    }
                }
            }
        }
        grid.starts = starts;
        grid.items = items;
        grid
    }

    /// The cells (i0, i1, j0, j1), inclusive, that box `b` overlaps; `None`
    /// if it is not finite or reaches outside the grid.
    fn cell_range(&self, b: &Aabb) -> Option<(usize, usize, usize, usize)> {
        let fx = |x: f64| (x - self.origin.x) / self.cell;
        let fy = |y: f64| (y - self.origin.y) / self.cell;
        let (x0, x1, y0, y1) = (fx(b.min.x), fx(b.max.x), fy(b.min.y), fy(b.max.y));
        if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) {
            return None;
        }
        let clamp = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n - 1);
        // Boxes reaching past the bounds are listed everywhere they might be
        // met: in the border cells (a segment outside the bounds is not walked).
        Some((
            clamp(x0, self.nx),
            clamp(x1, self.nx),
            clamp(y0, self.ny),
            clamp(y1, self.ny),
        ))
    }

    fn cell_items(&self, i: usize, j: usize) -> &[u32] {
        let c = j * self.nx + i;
        &self.items[self.starts[c] as usize..self.starts[c + 1] as usize]
    }

    /// Calls `visit` with every item whose box may come within
    /// [`EPS`](crate::tolerance::EPS) of segment `s`, cell by cell from `s.a`
    /// towards `s.b` (an item may be visited more than once); stops when
    /// `visit` breaks, and returns what it broke with.
    pub fn walk_segment<B>(
        &self,
        s: &Segment,
        mut visit: impl FnMut(usize) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        for &k in &self.everywhere {
            visit(k as usize)?;
        }
        let walked = walk_cells(
            (self.origin, self.cell, self.nx, self.ny),
            s.a,
            s.b,
            |i, j| {
                for &k in self.cell_items(i, j) {
                    visit(k as usize)?;
                }
                ControlFlow::Continue(())
            },
        );
        match walked {
            Some(flow) => flow,
            None => {
                // Not a segment to walk: visit every cell.
                for j in 0..self.ny {
                    for i in 0..self.nx {
                        for &k in self.cell_items(i, j) {
                            visit(k as usize)?;
                        }
                    }
                }
                ControlFlow::Continue(())
            }
        }
    }

    /// Calls `visit` with every item whose box may overlap `b` (an item may
    /// be visited more than once); stops when `visit` breaks.
    pub fn visit_box<B>(
        &self,
        b: &Aabb,
        mut visit: impl FnMut(usize) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        for &k in &self.everywhere {
            visit(k as usize)?;
        }
        let Some((i0, i1, j0, j1)) = self.cell_range(&b.inflated(GRID_MARGIN)) else {
            for &k in &self.items {
                visit(k as usize)?;
            }
            return ControlFlow::Continue(());
        };
        for j in j0..=j1 {
            for i in i0..=i1 {
                for &k in self.cell_items(i, j) {
                    visit(k as usize)?;
                }
            }
        }
        ControlFlow::Continue(())
    }
}

/// Calls `visit(i, j)` for every cell (i, j) of the grid `(origin, cell,
/// nx, ny)` that the segment from `a` to `b` passes through, in order from
/// `a` (Amanatides and Woo's traversal; ends outside the grid are clamped
/// to its border cells); stops when `visit` breaks. `None` if an end is not
/// finite.
pub(crate) fn walk_cells<B>(
    (origin, cell, nx, ny): (Point, f64, usize, usize),
    a: Point,
    b: Point,
    mut visit: impl FnMut(usize, usize) -> ControlFlow<B>,
) -> Option<ControlFlow<B>> {
    let to_cell = |p: Point| ((p.x - origin.x) / cell, (p.y - origin.y) / cell);
    let (ax, ay) = to_cell(a);
    let (bx, by) = to_cell(b);
    if !(ax.is_finite() && ay.is_finite() && bx.is_finite() && by.is_finite()) {
        return None;
    }
    let clampi = |v: f64, n: usize| (v.floor().max(0.0) as i64).min(n as i64 - 1);
    let (mut i, mut j) = (clampi(ax, nx), clampi(ay, ny));
    let (ie, je) = (clampi(bx, nx), clampi(by, ny));
    let (dx, dy) = (bx - ax, by - ay);
    let (si, sj) = (dx.signum() as i64, dy.signum() as i64);
    // Parameter t (0 at a, 1 at b) of the next vertical and horizontal
    // cell boundary, and the step of t between boundaries.
    let next = |p: f64, c: i64, d: f64| {
        if d > 0.0 {
            ((c + 1) as f64 - p) / d
        } else if d < 0.0 {
            (c as f64 - p) / d
        } else {
            f64::INFINITY
        }
    };
    let (mut tx, mut ty) = (next(ax, i, dx), next(ay, j, dy));
    let step = |d: f64| {
        if d != 0.0 {
            1.0 / d.abs()
        } else {
            f64::INFINITY
        }
    };
    let (step_x, step_y) = (step(dx), step(dy));
    // At most the cells between the two ends, in taxicab distance.
    let max_steps = (ie - i).abs() + (je - j).abs() + 2;
    for _ in 0..=max_steps {
        if let ControlFlow::Break(b) = visit(i as usize, j as usize) {
            return Some(ControlFlow::Break(b));
        }
        if i == ie && j == je {
            break;
        }
        if tx < ty {
            i += si;
            tx += step_x;
        } else {
            j += sj;
            ty += step_y;
        }
        if i < 0 || j < 0 || i >= nx as i64 || j >= ny as i64 {
            break;
        }
    }
    Some(ControlFlow::Continue(()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pt;

    /// The distance from `s` to box `b` (0 if they meet): the oracle.
    fn segment_box_distance(s: &Segment, b: &Aabb) -> f64 {
        let inside =
            |p: Point| p.x >= b.min.x && p.x <= b.max.x && p.y >= b.min.y && p.y <= b.max.y;
        if inside(s.a) || inside(s.b) {
            return 0.0;
        }
        let c = [b.min, pt(b.max.x, b.min.y), b.max, pt(b.min.x, b.max.y)];
        (0..4)
            .map(|k| crate::segment_distance(s, &Segment::new(c[k], c[(k + 1) % 4])))
            .fold(f64::INFINITY, f64::min)
    }

    /// Every box within EPS of `s` is visited by the walk along it.
    fn assert_walk_visits_near_boxes(grid: &AabbGrid, boxes: &[Aabb], s: &Segment) {
        let mut seen = vec![false; boxes.len()];
        let _ = grid.walk_segment::<()>(s, |k| {
            seen[k] = true;
            ControlFlow::Continue(())
        });
        for (k, b) in boxes.iter().enumerate() {
            if segment_box_distance(s, b) <= 1e-9 {
                assert!(seen[k], "box {k} {b:?} near {s:?} not visited");
            }
        }
    }

    /// Boxes on a jittered lattice, and random segments: the grid's
    /// candidates must include every box the segment's own box meets and
    /// that lies within EPS of the segment (checked by brute force).
    #[test]
    fn a_segment_walk_visits_every_box_near_the_segment() {
        let mut boxes = Vec::new();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            let (x, y) = (rnd() * 100.0, rnd() * 100.0);
            let (w, h) = (rnd() * 5.0, rnd() * 5.0);
            boxes.push(Aabb {
                min: pt(x, y),
                max: pt(x + w, y + h),
            });
        }
        let bounds = Aabb {
            min: pt(0.0, 0.0),
            max: pt(105.0, 105.0),
        };
        let grid = AabbGrid::new(bounds, &boxes, 2.0);
        for _ in 0..2000 {
            let s = Segment::new(
                pt(rnd() * 105.0, rnd() * 105.0),
                pt(rnd() * 105.0, rnd() * 105.0),
            );
            assert_walk_visits_near_boxes(&grid, &boxes, &s);
        }
        // Axis-aligned segments along cell sides and through cell corners.
        let cell = grid.cell;
        for k in 0..20 {
            let c = k as f64 * cell;
            for s in [
                Segment::new(pt(c, 0.0), pt(c, 100.0)),
                Segment::new(pt(0.0, c), pt(100.0, c)),
                Segment::new(pt(0.0, 0.0), pt(c, c)),
            ] {
                assert_walk_visits_near_boxes(&grid, &boxes, &s);
            }
        }
    }
}
