//! A bounding-volume hierarchy over one arm's chain of links, for
//! self-collision and self-clearance in about O(n log n) instead of the
//! O(n²) of testing every pair of links.
//!
//! The links of a chain are contiguous, so the tree needs no construction
//! heuristic: a complete binary tree over the link indices (heap layout,
//! leaves padded to a power of two), each node the box of its links, built
//! bottom-up in O(n) from the joint points. Queries ask about the links
//! below some index (`j ≤ k − 2`: the pairs of non-adjacent links, each
//! once) and prune every node whose box is too far from the query's.

use geometry::{Aabb, Point};

/// The chain's tree (reused between builds: no allocation once it has
/// grown to the arm's size).
#[derive(Clone, Debug, Default)]
pub(crate) struct ChainTree {
    /// Leaves (a power of two, at least the number of links).
    width: usize,
    /// Links in the tree (the rest of the leaves are empty).
    links: usize,
    /// Node `i`'s box; the root is 1, the children of `i` are `2i` and
    /// `2i + 1`, link `k`'s leaf is `width + k`. Empty leaves hold an
    /// inverted box that meets nothing and is infinitely far.
    boxes: Vec<Aabb>,
}

/// A box that meets nothing and is infinitely far from everything.
const EMPTY: Aabb = Aabb {
    min: Point::new(f64::INFINITY, f64::INFINITY),
    max: Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
};

impl ChainTree {
    /// Rebuilds the tree over the first `links` links of the chain through
    /// `points` (base first; at least `links + 1` points).
    pub(crate) fn build(&mut self, points: &[Point], links: usize) {
        debug_assert!(points.len() > links);
        let width = links.next_power_of_two().max(1);
        if self.width != width {
            self.width = width;
            self.boxes = vec![EMPTY; 2 * width];
        }
        self.links = links;
        for k in 0..width {
            self.boxes[width + k] = if k < links {
                segment_box(points[k], points[k + 1])
            } else {
                EMPTY
            };
        }
        for i in (1..width).rev() {
            self.boxes[i] = union(&self.boxes[2 * i], &self.boxes[2 * i + 1]);
        }
    }

    /// The box of link `k`.
    #[inline]
    pub(crate) fn link_box(&self, k: usize) -> Aabb {
        self.boxes[self.width + k]
    }

    /// Whether `test(j)` holds for some link `j ≤ k − 2` whose box meets
    /// `query` (visited in increasing order of j within each pruned subtree).
    pub(crate) fn any_below(
        &self,
        k: usize,
        query: &Aabb,
        test: &mut impl FnMut(usize) -> bool,
    ) -> bool {
        if k < 2 || self.links == 0 {
            return false;
        }
        self.any_in(1, 0, self.width, k - 1, query, test)
    }

    fn any_in(
        &self,
        node: usize,
        lo: usize,
        hi: usize,
        end: usize,
        query: &Aabb,
        test: &mut impl FnMut(usize) -> bool,
    ) -> bool {
        if lo >= end || !self.boxes[node].intersects(query) {
            return false;
        }
        if hi - lo == 1 {
            return test(lo);
        }
        let mid = (lo + hi) / 2;
        self.any_in(2 * node, lo, mid, end, query, test)
            || self.any_in(2 * node + 1, mid, hi, end, query, test)
    }

    /// The smallest `value(j)` over links `j ≤ k − 2`, or `cap` if none is
    /// below it. A node of links `lo..` whose box is `d` from `query` is
    /// skipped when `floor(lo, d)` is `cap` (or the best so far) or more:
    /// `floor(lo, d)` must be at most `value(j)` for every link j of the
    /// node (j ≥ lo) whose box is `d` or farther from `query`.
    pub(crate) fn min_below(
        &self,
        k: usize,
        query: &Aabb,
        cap: f64,
        floor: &mut impl FnMut(usize, f64) -> f64,
        value: &mut impl FnMut(usize) -> f64,
    ) -> f64 {
        let mut best = cap;
        if k >= 2 && self.links > 0 {
            let mut walk = Walk {
                tree: self,
                end: k - 1,
                query,
                best: &mut best,
                floor,
                value,
            };
            walk.visit(1, 0, self.width);
        }
        best
    }
}

/// One [`ChainTree::min_below`] query.
struct Walk<'q, F, V> {
    tree: &'q ChainTree,
    end: usize,
    query: &'q Aabb,
    best: &'q mut f64,
    floor: &'q mut F,
    value: &'q mut V,
}

impl<F: FnMut(usize, f64) -> f64, V: FnMut(usize) -> f64> Walk<'_, F, V> {
    fn visit(&mut self, node: usize, lo: usize, hi: usize) {
        if lo >= self.end || *self.best <= 0.0 {
            return;
        }
        let d = self.query.distance(&self.tree.boxes[node]);
        if (self.floor)(lo, d) >= *self.best {
            return;
        }
        if hi - lo == 1 {
            *self.best = self.best.min((self.value)(lo));
            return;
        }
        let mid = (lo + hi) / 2;
        // The nearer child first: its value prunes more of the other.
        let (a, b) = (2 * node, 2 * node + 1);
        let far_first = mid < self.end
            && self.query.distance(&self.tree.boxes[b]) < self.query.distance(&self.tree.boxes[a]);
        if far_first {
            self.visit(b, mid, hi);
            self.visit(a, lo, mid);
        } else {
            self.visit(a, lo, mid);
            self.visit(b, mid, hi);
        }
    }
}

/// The box of the segment from `a` to `b`.
#[inline]
pub(crate) fn segment_box(a: Point, b: Point) -> Aabb {
    Aabb {
        min: Point::new(a.x.min(b.x), a.y.min(b.y)),
        max: Point::new(a.x.max(b.x), a.y.max(b.y)),
    }
}

#[inline]
fn union(a: &Aabb, b: &Aabb) -> Aabb {
    Aabb {
        min: Point::new(a.min.x.min(b.min.x), a.min.y.min(b.min.y)),
        max: Point::new(a.max.x.max(b.max.x), a.max.y.max(b.max.y)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::{Segment, pt, segment_distance};
    use rand::{RngExt, SeedableRng};

    fn random_chain(n: usize, seed: u64) -> Vec<Point> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut p = vec![pt(0.0, 0.0)];
        let mut heading = 0.0_f64;
        for _ in 0..n {
            heading += rng.random_range(-2.5..2.5);
            let last = *p.last().unwrap();
            p.push(last + geometry::Vector2::new(heading.cos(), heading.sin()) * 0.3);
        }
        p
    }

    /// Against the brute force over every pair: the same pairs found, the
    /// same nearest distances, on random folded chains of many sizes.
    #[test]
    fn tree_queries_agree_with_every_pair() {
        for (seed, n) in [(1, 1), (2, 2), (3, 3), (4, 7), (5, 16), (6, 33), (7, 200)] {
            let p = random_chain(n, seed);
            let seg = |j: usize| Segment::new(p[j], p[j + 1]);
            let mut tree = ChainTree::default();
            tree.build(&p, n);
            for k in 0..n {
                let query = tree.link_box(k).inflated(0.05);
                let brute = (0..k.saturating_sub(1))
                    .filter(|&j| segment_box(p[j], p[j + 1]).intersects(&query))
                    .count();
                let mut found = 0;
                tree.any_below(k, &query, &mut |_| {
                    found += 1;
                    false
                });
                assert_eq!(found, brute, "n {n}, link {k}");
                let exact = (0..k.saturating_sub(1))
                    .map(|j| segment_distance(&seg(j), &seg(k)))
                    .fold(f64::INFINITY, f64::min)
                    .min(0.7);
                let got = tree.min_below(k, &tree.link_box(k), 0.7, &mut |_, d| d, &mut |j| {
                    segment_distance(&seg(j), &seg(k))
                });
                assert_eq!(got, exact, "n {n}, link {k}");
            }
        }
    }
}
