//! Workspace paths as the c-space tools follow them: arc length along a
//! polyline, and the point at a given arc length.

use geometry::{Point, Vector2};

/// The arc length at each vertex of `path` (0 at the first).
pub(crate) fn cumulative_lengths(path: &[Point]) -> Vec<f64> {
    let mut cum = Vec::with_capacity(path.len().max(1));
    let mut length = 0.0;
    cum.push(length);
    for w in path.windows(2) {
        length += (w[1] - w[0]).norm();
        cum.push(length);
    }
    cum
}

/// The point of `path` at arc length `s` (clamped to the path), given its
/// [`cumulative_lengths`] `cum`.
pub(crate) fn point_at(path: &[Point], cum: &[f64], s: f64) -> Point {
    let k = cum
        .partition_point(|&c| c < s)
        .clamp(1, path.len().max(2) - 1);
    if path.len() < 2 {
        return path[0];
    }
    on_segment(path, cum, k, s)
}

/// The point at arc length `s` on the segment from vertex `k − 1` to `k`
/// (clamped to it).
#[inline]
fn on_segment(path: &[Point], cum: &[f64], k: usize, s: f64) -> Point {
    let len = cum[k] - cum[k - 1];
    let t = if len > 0.0 {
        (s - cum[k - 1]) / len
    } else {
        0.0
    };
    path[k - 1] + (path[k] - path[k - 1]) * t.clamp(0.0, 1.0)
}

/// [`point_at`] for arc lengths that never decrease: the same point, its
/// segment found by walking on from the last one instead of a search (a
/// layout asks for three points at each of its joints, in order).
pub(crate) struct ArcWalker<'a> {
    path: &'a [Point],
    cum: &'a [f64],
    k: usize,
}

impl<'a> ArcWalker<'a> {
    /// A walker at the start of `path` (at least two points), given its
    /// [`cumulative_lengths`] `cum`.
    pub(crate) fn new(path: &'a [Point], cum: &'a [f64]) -> Self {
        debug_assert!(path.len() >= 2 && cum.len() == path.len());
        ArcWalker { path, cum, k: 1 }
    }

    /// The point at arc length `s`, no less than the last asked for.
    #[inline]
    pub(crate) fn at(&mut self, s: f64) -> Point {
        self.seek(s);
        on_segment(self.path, self.cum, self.k, s)
    }

    /// Walks on to the segment of arc length `s` (no less than the last
    /// asked for) without the point: the index of its far vertex.
    #[inline]
    pub(crate) fn seek(&mut self, s: f64) -> usize {
        // The first vertex at or past `s`, as `point_at`'s search finds it
        // (clamped to the last segment).
        let last = self.path.len() - 1;
        while self.k < last && self.cum[self.k] < s {
            self.k += 1;
        }
        self.k
    }

    /// The unit direction of the segment the last point lay on; `None` for
    /// a segment of no length.
    #[inline]
    pub(crate) fn direction(&self) -> Option<Vector2<f64>> {
        let d = self.path[self.k] - self.path[self.k - 1];
        let length = d.norm();
        (length > 0.0).then(|| d / length)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::pt;
    use proptest::prelude::*;

    proptest! {
        /// The walker gives exactly `point_at`'s point for arc lengths that
        /// never decrease, from before the start to past the end, on paths
        /// with repeated vertices (segments of no length).
        #[test]
        fn the_arc_walker_is_point_at_for_growing_arc_lengths(
            vertices in prop::collection::vec((-5.0..5.0f64, -5.0..5.0f64, 0..4u8), 2..12),
            steps in prop::collection::vec(0.0..2.0f64, 1..40),
        ) {
            // A vertex drawn with a 0 is a copy of the one before it.
            let mut path: Vec<Point> = Vec::new();
            for (x, y, repeat) in vertices {
                match path.last() {
                    Some(&p) if repeat == 0 => path.push(p),
                    _ => path.push(pt(x, y)),
                }
            }
            let cum = cumulative_lengths(&path);
            let mut walker = ArcWalker::new(&path, &cum);
            let mut s = -1.0;
            for step in steps {
                prop_assert_eq!(walker.at(s), point_at(&path, &cum, s), "at {}", s);
                // Its segment is point_at's, and so is its direction.
                let k = cum.partition_point(|&c| c < s).clamp(1, path.len() - 1);
                prop_assert_eq!(walker.seek(s), k);
                let d = path[k] - path[k - 1];
                prop_assert_eq!(walker.direction(), (d.norm() > 0.0).then(|| d / d.norm()));
                s += step;
            }
            let beyond = cum[cum.len() - 1] + 1.0;
            prop_assert_eq!(walker.at(beyond), point_at(&path, &cum, beyond));
        }
    }
}
