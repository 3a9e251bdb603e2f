//! Exact nearest neighbours of an RRT tree in the joint-space metric: the
//! node a scan of every node would pick (the first of equals), found
//! without scanning them all.
//!
//! A tree grows one node at a time and is asked for the nearest node between
//! insertions, so the index is log-structured: the newest nodes sit in a
//! short buffer that is scanned, and older ones in static k-d trees over
//! contiguous runs of node indices, whose sizes double as runs are merged
//! (rebuilding costs O(n log² n) over a search). Each k-d tree is a balanced
//! implicit tree over a permutation of its run, split at the median of its
//! widest coordinate.
//!
//! Coordinates are wrapped into `[-π, π)`. A free joint's difference is
//! the shorter way round, a limited joint's the direct one, summed over the
//! joints (OMPL's compound SO(2) metric). A subtree is skipped only when a
//! lower bound on its distance (the distance to the box of
//! its nodes, coordinate by coordinate, minus a slack far above rounding)
//! exceeds the best distance so far, so
//! nodes at an equal distance are always compared and the smaller index
//! wins, as in the scan.
//!
//! A scan is faster for small trees (a few thousand nodes of a 6-joint
//! arm: most queries are random samples far from every node, and a k-d tree
//! prunes little for them) and for arms of many joints, so the index takes
//! over only beyond [`INDEX_FROM`] nodes and up to [`MAX_INDEXED_JOINTS`]
//! joints: long time-bounded searches, whose trees grow to tens of
//! thousands of nodes.

use std::f64::consts::TAU;

/// Nodes kept unindexed before they form a k-d tree of their own.
const BUFFER: usize = 32;
/// Trees smaller than this are scanned whole, and so are arms of more
/// joints than [`MAX_INDEXED_JOINTS`]. Measured on RRT-like trees of a
/// 6-joint arm with random targets, a query of the index against a scan:
/// 300 nodes 2.6 against 1.6 µs, 2,000 nodes 11.7 against 13.3 µs, 10,000
/// nodes 24.7 against 63.8 µs.
const INDEX_FROM: usize = 2048;
/// Beyond this many joints a k-d tree prunes too little to pay.
const MAX_INDEXED_JOINTS: usize = 16;
/// A subtree of at most this many nodes is scanned.
const LEAF: usize = 8;
/// The slack subtracted from a subtree's lower bound: far above the
/// rounding of one coordinate difference, far below any distance that
/// matters.
const SLACK: f64 = 1e-9;

/// The distance of two wrapped configurations: per joint the absolute
/// difference, the shorter way round unless the joint is limited.
#[inline]
pub(crate) fn wrapped_distance(a: &[f64], b: &[f64], limited: &[bool]) -> f64 {
    a.iter()
        .zip(b)
        .zip(limited)
        .map(|((&a, &b), &limited)| {
            let ad = (b - a).abs();
            if limited { ad } else { ad.min(TAU - ad) }
        })
        .sum()
}

/// One static k-d tree over the nodes `first..first + perm.len()`.
#[derive(Clone, Debug)]
struct KdTree {
    /// Node indices, in tree order: the node of subtree `lo..hi` is at
    /// `(lo + hi) / 2`, its left subtree at `lo..mid`, its right one at
    /// `mid + 1..hi`.
    perm: Vec<u32>,
    /// The split coordinate of the subtree whose node is at each position.
    dims: Vec<u16>,
    /// The box of the subtree whose node is at each position (subtrees
    /// larger than a leaf): its nodes' least coordinates, then their
    /// greatest, `2 · dof` numbers per position.
    boxes: Vec<f64>,
}

/// The nearest-neighbour index of one tree's wrapped configurations.
#[derive(Clone, Debug)]
pub(crate) struct NearestIndex {
    dof: usize,
    limited: Vec<bool>,
    /// The k-d trees, oldest (largest) first, over contiguous runs of
    /// nodes; the nodes after the last run are the buffer.
    trees: Vec<KdTree>,
    /// Nodes covered by the trees.
    indexed: usize,
}

impl NearestIndex {
    /// An empty index of configurations of `limited.len()` joints.
    pub(crate) fn new(limited: Vec<bool>) -> Self {
        NearestIndex {
            dof: limited.len(),
            limited,
            trees: Vec::new(),
            indexed: 0,
        }
    }

    /// Takes note that `points` (all nodes so far, flat, wrapped) has grown;
    /// indexes the buffer once it is full.
    pub(crate) fn grew(&mut self, points: &[f64]) {
        let len = points.len() / self.dof;
        if len < INDEX_FROM || self.dof > MAX_INDEXED_JOINTS || len - self.indexed < BUFFER {
            return;
        }
        // A new run of the buffer, then merge runs of equal size (a binary
        // counter): their nodes are contiguous, so the merged run is too.
        let mut first = self.indexed;
        let mut size = len - first;
        while let Some(last) = self.trees.last() {
            if last.perm.len() > size {
                break;
            }
            size += last.perm.len();
            first -= last.perm.len();
            self.trees.pop();
        }
        self.trees.push(self.build(points, first, first + size));
        self.indexed = len;
    }

    /// The node of `points` nearest `target` (wrapped), the first of equals;
    /// `None` for no nodes.
    pub(crate) fn nearest(&self, points: &[f64], target: &[f64]) -> Option<usize> {
        let mut best = (f64::INFINITY, usize::MAX);
        for tree in &self.trees {
            self.search(tree, points, target, (0, tree.perm.len()), &mut best);
        }
        for (k, node) in points[self.indexed * self.dof..]
            .chunks_exact(self.dof)
            .enumerate()
        {
            let i = self.indexed + k;
            consider(&mut best, wrapped_distance(node, target, &self.limited), i);
        }
        (best.1 != usize::MAX).then_some(best.1)
    }

    fn build(&self, points: &[f64], first: usize, end: usize) -> KdTree {
        let mut perm: Vec<u32> = (first as u32..end as u32).collect();
        let mut dims = vec![0u16; perm.len()];
        let mut boxes = vec![0.0; perm.len() * 2 * self.dof];
        self.split(points, &mut perm, &mut dims, &mut boxes);
        KdTree { perm, dims, boxes }
    }

    /// Orders `perm` (a subtree) about the median of its widest coordinate,
    /// recursively.
    /// (`dims` and `boxes` are the subtree's slices of the tree's.)
    fn split(&self, points: &[f64], perm: &mut [u32], dims: &mut [u16], boxes: &mut [f64]) {
        if perm.len() <= LEAF {
            return;
        }
        let dof = self.dof;
        let coord = |i: u32, d: usize| points[i as usize * dof + d];
        let mid = perm.len() / 2;
        let (low, high) = boxes[mid * 2 * dof..][..2 * dof].split_at_mut(dof);
        low.fill(f64::INFINITY);
        high.fill(f64::NEG_INFINITY);
        for &i in perm.iter() {
            for d in 0..dof {
                low[d] = low[d].min(coord(i, d));
                high[d] = high[d].max(coord(i, d));
            }
        }
        let d = (0..dof)
            .max_by(|&a, &b| (high[a] - low[a]).total_cmp(&(high[b] - low[b])))
            .unwrap_or(0);
        perm.select_nth_unstable_by(mid, |&a, &b| coord(a, d).total_cmp(&coord(b, d)));
        dims[mid] = d as u16;
        let (left, right) = perm.split_at_mut(mid);
        let (left_dims, right_dims) = dims.split_at_mut(mid);
        let (left_boxes, right_boxes) = boxes.split_at_mut(mid * 2 * dof);
        self.split(points, left, left_dims, left_boxes);
        self.split(
            points,
            &mut right[1..],
            &mut right_dims[1..],
            &mut right_boxes[2 * dof..],
        );
    }

    /// The least distance from `target` to the box of subtree `lo..hi`
    /// (its nodes' least and greatest coordinates), coordinate by
    /// coordinate: the metric is a sum over coordinates, so their bounds add
    /// up.
    fn box_bound(&self, tree: &KdTree, (lo, hi): (usize, usize), target: &[f64]) -> f64 {
        let dof = self.dof;
        let b = &tree.boxes[(lo + hi) / 2 * 2 * dof..][..2 * dof];
        let (low, high) = b.split_at(dof);
        let mut sum = 0.0;
        for d in 0..dof {
            let q = target[d];
            let (l, h) = (low[d], high[d]);
            if q < l || q > h {
                let direct = if q < l { l - q } else { q - h };
                sum += if self.limited[d] {
                    direct
                } else if q < l {
                    // Round the circle: from q down through -π to h.
                    direct.min(q + TAU - h)
                } else {
                    direct.min(l + TAU - q)
                };
            }
        }
        sum
    }

    /// Searches subtree `lo..hi` unless its box is farther than the best.
    fn search(
        &self,
        tree: &KdTree,
        points: &[f64],
        target: &[f64],
        (lo, hi): (usize, usize),
        best: &mut (f64, usize),
    ) {
        let dof = self.dof;
        let node = |i: u32| &points[i as usize * dof..(i as usize + 1) * dof];
        if hi - lo <= LEAF {
            for &i in &tree.perm[lo..hi] {
                consider(
                    best,
                    wrapped_distance(node(i), target, &self.limited),
                    i as usize,
                );
            }
            return;
        }
        if self.box_bound(tree, (lo, hi), target) - SLACK > best.0 {
            return;
        }
        let mid = (lo + hi) / 2;
        let i = tree.perm[mid];
        let d = tree.dims[mid] as usize;
        consider(
            best,
            wrapped_distance(node(i), target, &self.limited),
            i as usize,
        );
        // Left holds coordinates ≤ split, right ≥ split: the target's side
        // first.
        let (near, far) = if target[d] < points[i as usize * dof + d] {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.search(tree, points, target, near, best);
        self.search(tree, points, target, far, best);
    }
}

/// Keeps node `i` at distance `d` if it is nearer than the best, or as near
/// and earlier.
#[inline]
fn consider(best: &mut (f64, usize), d: f64, i: usize) {
    if d < best.0 || (d == best.0 && i < best.1) {
        *best = (d, i);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::PI;

    /// The scan the index replaces: the first node at the least distance.
    fn scan(points: &[f64], target: &[f64], limited: &[bool]) -> Option<usize> {
        let (mut best, mut best_d) = (None, f64::INFINITY);
        for (i, node) in points.chunks_exact(limited.len()).enumerate() {
            let d = wrapped_distance(node, target, limited);
            if d < best_d {
                (best, best_d) = (Some(i), d);
            }
        }
        best
    }

    fn wrapped(x: f64) -> f64 {
        scene::wrap(x)
    }

    /// Random nodes inserted one at a time, queried between insertions:
    /// the index answers as the scan does, ties included (nodes repeated,
    /// coordinates on a coarse lattice so distances tie exactly).
    #[test]
    fn answers_as_a_scan_of_every_node_does() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for (dof, lattice) in [(2, true), (6, false), (6, true), (13, false)] {
            let limited: Vec<bool> = (0..dof).map(|k| k % 3 == 2).collect();
            let mut index = NearestIndex::new(limited.clone());
            let mut points: Vec<f64> = Vec::new();
            let draw = |rng: &mut ChaCha8Rng| -> Vec<f64> {
                (0..dof)
                    .map(|k| {
                        let x: f64 = if lattice {
                            (rng.random_range(-4i32..4) as f64) * PI / 4.0
                        } else {
                            rng.random_range(-PI..PI)
                        };
                        if limited[k] { x * 0.9 } else { wrapped(x) }
                    })
                    .collect()
            };
            for n in 0..INDEX_FROM + 1500 {
                let q = if n > 10 && rng.random_bool(0.05) {
                    // A node again, exactly.
                    let j = rng.random_range(0..n);
                    points[j * dof..(j + 1) * dof].to_vec()
                } else {
                    draw(&mut rng)
                };
                points.extend_from_slice(&q);
                index.grew(&points);
                for _ in 0..3 {
                    let target = draw(&mut rng);
                    let expected = scan(&points, &target, &limited);
                    assert_eq!(
                        index.nearest(&points, &target),
                        expected,
                        "dof {dof}, {} nodes",
                        n + 1
                    );
                }
            }
        }
    }

    #[test]
    fn an_empty_index_has_no_nearest_node() {
        let index = NearestIndex::new(vec![false; 3]);
        assert_eq!(index.nearest(&[], &[0.0, 0.0, 0.0]), None);
    }

    /// Near ±π the shorter way round crosses the cut: a node at π − 0.01 is
    /// 0.02 from −π + 0.01, nearer than any node in [−1, 2).
    #[test]
    fn free_joints_are_measured_round_the_circle() {
        let mut index = NearestIndex::new(vec![false]);
        let mut points = Vec::new();
        let n = INDEX_FROM + 200;
        for k in 0..n {
            points.push(-1.0 + 3.0 * (k as f64) / n as f64);
            index.grew(&points);
        }
        points.push(PI - 0.01);
        index.grew(&points);
        assert!(index.indexed > 0, "the index, not the scan, answers");
        assert_eq!(index.nearest(&points, &[-PI + 0.01]), Some(n));
    }
}
