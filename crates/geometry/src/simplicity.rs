//! Whether a closed polyline is simple: a sweep line (Shamos–Hoey) for
//! speed, the quadratic scan of every pair of edges for the last word.
//!
//! Which pairs of edges are bad is decided by one function,
//! [`pair_is_bad`], on [`Segment::intersect`], for the sweep and the scan
//! alike. The sweep only chooses which pairs to test: the pairs of edges
//! that are neighbours in its status at some position. Its verdict is
//! trusted in two cases only:
//!
//! - it tested a bad pair: the polyline is not simple (the scan would find
//!   a bad pair too, whatever order it tests them in);
//! - it tested no bad pair, and every non-adjacent pair it tested lies
//!   farther apart than three margins (the margin is `4 EPS` plus the
//!   rounding noise of the coordinates; every bad pair is within one).
//!   Then the order of the status was never in doubt, and the classic
//!   argument applies: two edges that met would have been neighbours.
//!   This is an argument, not a proof for floating point; the unit tests
//!   hold the sweep to the quadratic scan on random, star, touching and
//!   integer-grid polygons, in both modes.
//!
//! Otherwise (two edges closer than the margin that the tolerance does not
//! call touching, or a status the floating-point order left inconsistent)
//! the sweep says [`Sweep::Unsure`] and the caller runs the quadratic scan.
//! That is rare for a valid polygon (its edges would have to pass within a
//! few `EPS` of each other), and for a polygon that touches itself without
//! crossing when only proper crossings are asked for.
//!
//! The sweep runs in a frame rotated by a fixed angle of no special
//! slope, so that the axis-parallel edges of ordinary scenes are not
//! vertical in it, and every edge is present over its x-range widened by
//! the margin at both ends (held at its end points' heights there), so
//! that two edges within the margin of each other are in the status at a
//! common position even when their own x-ranges do not overlap.

use crate::tolerance::EPS;
use crate::{Point, Segment, SegmentIntersection, segment_distance};

/// What the sweep concluded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Sweep {
    /// No pair of edges is bad.
    Clean,
    /// The edges from vertices `.0 < .1` are a bad pair.
    Found(usize, usize),
    /// Undecided: ask the quadratic scan.
    Unsure,
}

/// Whether edges that meet as `hit` are a bad pair. Adjacent edges share a
/// vertex; anything more (an overlap, a crossing) is a fold. Non-adjacent
/// edges must not meet at all, or with `proper_only` must not cross
/// properly.
pub(crate) fn pair_is_bad(hit: SegmentIntersection, adjacent: bool, proper_only: bool) -> bool {
    if proper_only {
        matches!(hit, SegmentIntersection::Proper(_))
    } else if adjacent {
        matches!(
            hit,
            SegmentIntersection::Overlap(_) | SegmentIntersection::Proper(_)
        )
    } else {
        hit.is_some()
    }
}

/// The first bad pair `(i, j)`, `i < j`, lowest `i` then lowest `j`: every
/// pair of edges tested, O(n²).
pub(crate) fn first_bad_pair(vs: &[Point], proper_only: bool) -> Option<(usize, usize)> {
    let n = vs.len();
    let edge = |i: usize| Segment::new(vs[i], vs[(i + 1) % n]);
    for i in 0..n {
        for j in (i + 1)..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if pair_is_bad(edge(i).intersect(&edge(j)), adjacent, proper_only) {
                return Some((i, j));
            }
        }
    }
    None
}

/// The sweep's angle (radians): tan of it is far from every small rational.
const ROTATION: f64 = 0.618_033_988_749_894_9;

/// Elements per block of the status, at most twice this.
const BLOCK: usize = 128;

/// An edge in the rotated frame, from its left end to its right end.
#[derive(Clone, Copy, Debug)]
struct Span {
    lx: f64,
    ly: f64,
    rx: f64,
    ry: f64,
    slope: f64,
}

impl Span {
    /// The height at `x`, held at the end points' heights beyond them.
    #[inline]
    fn y_at(&self, x: f64) -> f64 {
        if x <= self.lx {
            self.ly
        } else if x >= self.rx {
            self.ry
        } else {
            self.ly + (x - self.lx) * self.slope
        }
    }
}

/// The status: edge indices ordered by height at the sweep position, in
/// blocks of at most `2 BLOCK` (no block is empty), so that inserting and
/// removing cost O(log n + BLOCK + n / BLOCK). Each edge knows its block,
/// so removal needs no comparison.
#[derive(Debug)]
struct Status {
    /// Blocks by identity; `order` lists the live ones in height order.
    store: Vec<Vec<u32>>,
    order: Vec<u32>,
    /// The block of each edge in the status.
    owner: Vec<u32>,
}

/// A position in the status: index in `order`, index in that block.
type Slot = (usize, usize);

impl Status {
    fn new(edges: usize) -> Self {
        Status {
            store: Vec::new(),
            order: Vec::new(),
            owner: vec![u32::MAX; edges],
        }
    }

    fn block(&self, b: usize) -> &Vec<u32> {
        &self.store[self.order[b] as usize]
    }

    /// The slot before the first element for which `before` is false
    /// (`before` must hold on a prefix).
    fn lower_bound(&self, mut before: impl FnMut(u32) -> bool) -> Slot {
        let b = self
            .order
            .partition_point(|&id| self.store[id as usize].last().is_some_and(|&t| before(t)));
        if b == self.order.len() {
            return match self.order.len() {
                0 => (0, 0),
                k => (k - 1, self.block(k - 1).len()),
            };
        }
        (b, self.block(b).partition_point(|&t| before(t)))
    }

    /// Inserts `s` at `slot`; returns where it went.
    fn insert(&mut self, (b, i): Slot, s: u32) -> Slot {
        if self.order.is_empty() {
            self.store.push(vec![s]);
            self.order.push((self.store.len() - 1) as u32);
            self.owner[s as usize] = self.order[0];
            return (0, 0);
        }
        let id = self.order[b] as usize;
        self.store[id].insert(i, s);
        self.owner[s as usize] = id as u32;
        if self.store[id].len() > 2 * BLOCK {
            let tail = self.store[id].split_off(BLOCK);
            let new_id = self.store.len() as u32;
            for &t in &tail {
                self.owner[t as usize] = new_id;
            }
            self.store.push(tail);
            self.order.insert(b + 1, new_id);
            if i >= BLOCK {
                return (b + 1, i - BLOCK);
            }
        }
        (b, i)
    }

    /// Removes `s`; returns the slot where it was (now before the element
    /// that followed it). `None` if `s` is not in the status.
    fn remove(&mut self, s: u32) -> Option<Slot> {
        let id = *self.owner.get(s as usize)?;
        let b = self.order.iter().position(|&o| o == id)?;
        let blk = &mut self.store[id as usize];
        let i = blk.iter().position(|&t| t == s)?;
        blk.remove(i);
        self.owner[s as usize] = u32::MAX;
        if blk.is_empty() {
            self.order.remove(b);
            Some((b, 0))
        } else {
            Some((b, i))
        }
    }

    /// The element just after `slot`.
    fn after(&self, (b, i): Slot) -> Option<Slot> {
        if b >= self.order.len() {
            None
        } else if i < self.block(b).len() {
            Some((b, i))
        } else if b + 1 < self.order.len() {
            Some((b + 1, 0))
        } else {
            None
        }
    }

    /// The element just before `slot`.
    fn before(&self, (b, i): Slot) -> Option<Slot> {
        if i > 0 {
            Some((b, i - 1))
        } else if b > 0 {
            Some((b - 1, self.block(b - 1).len() - 1))
        } else {
            None
        }
    }

    fn get(&self, (b, i): Slot) -> u32 {
        self.block(b)[i]
    }
}

/// How a tested pair of edges came out.
enum Verdict {
    Bad,
    /// Not bad, but non-adjacent and within three margins (the widened
    /// edges of the sweep, each a margin longer at both ends, may meet).
    Close,
    Fine,
}

/// The sweep over the closed polyline through `vs` (at least three
/// vertices, all finite); see the module documentation.
pub(crate) fn sweep(vs: &[Point], proper_only: bool) -> Sweep {
    let n = vs.len();
    if n < 3 || u32::try_from(n).is_err() {
        return Sweep::Unsure;
    }
    let scale = vs
        .iter()
        .fold(0.0_f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    let margin = 4.0 * EPS + 1e-13 * scale;
    let (s, c) = ROTATION.sin_cos();
    let rotate = |p: Point| (c * p.x + s * p.y, c * p.y - s * p.x);
    let mut spans = Vec::with_capacity(n);
    for i in 0..n {
        let (p, q) = (rotate(vs[i]), rotate(vs[(i + 1) % n]));
        let (l, r) = if p.0 <= q.0 { (p, q) } else { (q, p) };
        // Vertical in the rotated frame (or not finite): no height order.
        if !(r.0 > l.0 && l.0.is_finite() && r.0.is_finite() && l.1.is_finite()) {
            return Sweep::Unsure;
        }
        let slope = (r.1 - l.1) / (r.0 - l.0);
        if !slope.is_finite() {
            return Sweep::Unsure;
        }
        spans.push(Span {
            lx: l.0,
            ly: l.1,
            rx: r.0,
            ry: r.1,
            slope,
        });
    }
    // Insertions (false) before removals (true) at the same position.
    let mut events: Vec<(f64, bool, u32)> = Vec::with_capacity(2 * n);
    for (i, sp) in spans.iter().enumerate() {
        events.push((sp.lx - margin, false, i as u32));
        events.push((sp.rx + margin, true, i as u32));
    }
    events.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));

    let edge = |i: usize| Segment::new(vs[i], vs[(i + 1) % n]);
    let judge = |a: u32, b: u32| -> Verdict {
        let (i, j) = (a.min(b) as usize, a.max(b) as usize);
        let adjacent = j == i + 1 || (i == 0 && j == n - 1);
        let (ei, ej) = (edge(i), edge(j));
        let hit = ei.intersect(&ej);
        if pair_is_bad(hit, adjacent, proper_only) {
            Verdict::Bad
        } else if !adjacent && (hit.is_some() || segment_distance(&ei, &ej) <= 3.0 * margin) {
            Verdict::Close
        } else {
            Verdict::Fine
        }
    };
    // Height order at x, ties by slope, then by index.
    let below = |a: u32, b: u32, x: f64| {
        let (sa, sb) = (&spans[a as usize], &spans[b as usize]);
        sa.y_at(x)
            .total_cmp(&sb.y_at(x))
            .then(sa.slope.total_cmp(&sb.slope))
            .then(a.cmp(&b))
            .is_lt()
    };

    let mut status = Status::new(n);
    let mut unsure = false;
    for &(x, remove, e) in &events {
        if !remove {
            let slot = status.lower_bound(|t| below(t, e, x));
            let at = status.insert(slot, e);
            let y = spans[e as usize].y_at(x);
            // The neighbours, and beyond them those within the margin in
            // height: a cluster of near ties is tested whole.
            for step in [
                Status::before as fn(&Status, Slot) -> Option<Slot>,
                |st, sl| st.after((sl.0, sl.1 + 1)),
            ] {
                let mut cur = at;
                while let Some(next) = step(&status, cur) {
                    let t = status.get(next);
                    match judge(e, t) {
                        Verdict::Bad => return Sweep::Found(e.min(t) as usize, e.max(t) as usize),
                        Verdict::Close => unsure = true,
                        Verdict::Fine => {}
                    }
                    if (spans[t as usize].y_at(x) - y).abs() > margin {
                        break;
                    }
                    cur = next;
                }
            }
        } else {
            let Some(slot) = status.remove(e) else {
                return Sweep::Unsure;
            };
            if let (Some(lo), Some(hi)) = (status.before(slot), status.after(slot)) {
                let (a, b) = (status.get(lo), status.get(hi));
                match judge(a, b) {
                    Verdict::Bad => return Sweep::Found(a.min(b) as usize, a.max(b) as usize),
                    Verdict::Close => unsure = true,
                    Verdict::Fine => {}
                }
            }
        }
    }
    if unsure { Sweep::Unsure } else { Sweep::Clean }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pt;
    use proptest::prelude::*;

    /// Today's check, as it was before the sweep: every pair, O(n²). The
    /// oracle the sweep is held to.
    fn oracle(vs: &[Point], proper_only: bool) -> Option<(usize, usize)> {
        let n = vs.len();
        let edge = |i: usize| Segment::new(vs[i], vs[(i + 1) % n]);
        for i in 0..n {
            for j in (i + 1)..n {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                let hit = edge(i).intersect(&edge(j));
                let bad = if proper_only {
                    matches!(hit, SegmentIntersection::Proper(_))
                } else if adjacent {
                    matches!(
                        hit,
                        SegmentIntersection::Overlap(_) | SegmentIntersection::Proper(_)
                    )
                } else {
                    hit.is_some()
                };
                if bad {
                    return Some((i, j));
                }
            }
        }
        None
    }

    /// The sweep never contradicts the oracle: `Clean` only when no pair
    /// is bad, `Found` only for a bad pair; and the check built on it gives
    /// the oracle's pair.
    fn agrees(vs: &[Point]) -> Result<(), TestCaseError> {
        for proper_only in [false, true] {
            let truth = oracle(vs, proper_only);
            match sweep(vs, proper_only) {
                Sweep::Clean => prop_assert_eq!(truth, None, "clean, proper_only {}", proper_only),
                Sweep::Found(a, b) => {
                    prop_assert!(truth.is_some(), "found ({a}, {b}) in a simple polyline");
                    let n = vs.len();
                    let adjacent = b == a + 1 || (a == 0 && b == n - 1);
                    let hit = Segment::new(vs[a], vs[(a + 1) % n])
                        .intersect(&Segment::new(vs[b], vs[(b + 1) % n]));
                    prop_assert!(pair_is_bad(hit, adjacent, proper_only));
                }
                Sweep::Unsure => {}
            }
            prop_assert_eq!(first_bad_pair(vs, proper_only), truth);
        }
        Ok(())
    }

    fn star(n: usize, inner: f64, outer: f64, centre: (f64, f64)) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let r = if k % 2 == 0 { inner } else { outer };
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                pt(centre.0 + r * a.cos(), centre.1 + r * a.sin())
            })
            .collect()
    }

    /// A comb of `teeth` tall thin teeth on a bar; with `bent`, the top of
    /// the middle tooth is moved two teeth over, across its neighbours.
    fn comb(teeth: usize, bent: bool) -> Vec<Point> {
        let (l, r) = (100.0, 900.0);
        let p = (r - l) / (teeth as f64 + 0.5);
        let w = p / 2.0;
        let mut v = vec![pt(l, 100.0), pt(r, 100.0)];
        for k in (0..teeth).rev() {
            let x = l + p / 2.0 + k as f64 * p;
            let shift = if bent && k == teeth / 2 { 2.0 * p } else { 0.0 };
            v.extend([
                pt(x + w, 110.0),
                pt(x + w + shift, 900.0),
                pt(x + shift, 900.0),
                pt(x, 110.0),
            ]);
        }
        v
    }

    #[test]
    fn a_ten_thousand_vertex_star_is_validated_by_the_sweep() {
        let star = star(10_000, 2.0, 400.0, (500.0, 500.0));
        assert_eq!(sweep(&star, true), Sweep::Clean);
        assert_eq!(sweep(&star, false), Sweep::Clean);
        assert!(crate::Polygon::new(star).is_ok());
        let comb_ok = comb(2499, false);
        assert_eq!(comb_ok.len(), 9998);
        assert_eq!(sweep(&comb_ok, false), Sweep::Clean);
        assert!(crate::Polygon::new(comb_ok).is_ok());
        let bent = comb(2499, true);
        let Sweep::Found(a, b) = sweep(&bent, true) else {
            panic!("the bent tooth's crossing was not found");
        };
        // The bent tooth (edges 2 + 4k .. 2 + 4k + 3, k counted from the
        // right) is one of the two.
        let tooth = |e: usize| (e.saturating_sub(2)) / 4;
        let bent_tooth = 2498 - 2499 / 2;
        assert!(tooth(a) == bent_tooth || tooth(b) == bent_tooth, "{a} {b}");
        assert!(matches!(
            crate::Polygon::new(bent),
            Err(crate::PolygonError::SelfIntersection { .. })
        ));
    }

    #[test]
    fn small_polygons_keep_the_first_pair_in_their_errors() {
        // A bow-tie: the sweep finds a pair, the message names the first.
        let bow = vec![pt(0.0, 0.0), pt(2.0, 2.0), pt(2.0, 0.0), pt(0.0, 2.0)];
        assert_eq!(
            crate::Polygon::new(bow),
            Err(crate::PolygonError::SelfIntersection {
                edge_a: 0,
                edge_b: 2
            })
        );
    }

    #[test]
    fn degenerate_shapes_agree_with_the_oracle() {
        let cases: Vec<Vec<Point>> = vec![
            // A vertex on another edge.
            vec![
                pt(0.0, 0.0),
                pt(4.0, 0.0),
                pt(4.0, 4.0),
                pt(2.0, 0.0),
                pt(0.0, 4.0),
            ],
            // Collinear overlapping edges (a fold).
            vec![pt(0.0, 0.0), pt(4.0, 0.0), pt(2.0, 0.0), pt(2.0, 3.0)],
            // A repeated point away from its neighbours.
            vec![
                pt(0.0, 0.0),
                pt(2.0, 1.0),
                pt(4.0, 0.0),
                pt(4.0, 4.0),
                pt(2.0, 1.0),
                pt(0.0, 4.0),
            ],
            // Vertical edges only touching at a point.
            vec![
                pt(0.0, 0.0),
                pt(1.0, 0.0),
                pt(1.0, 1.0),
                pt(2.0, 1.0),
                pt(2.0, 2.0),
                pt(1.0, 2.0),
                pt(1.0, 1.0 + 1e-10),
                pt(0.0, 1.0),
            ],
            // A vertex within EPS of an edge, not on it.
            vec![
                pt(0.0, 0.0),
                pt(4.0, 0.0),
                pt(4.0, 4.0),
                pt(2.0, 5e-10),
                pt(0.0, 4.0),
            ],
            // Within a few EPS: not touching, but too close for the sweep.
            vec![
                pt(0.0, 0.0),
                pt(4.0, 0.0),
                pt(4.0, 4.0),
                pt(2.0, 3e-9),
                pt(0.0, 4.0),
            ],
            // Just apart along x, never in the same vertical line.
            vec![
                pt(0.0, 0.0),
                pt(1.0, 0.0),
                pt(1.0, 1.0),
                pt(1.0 + 5e-10, 1.0),
                pt(1.0 + 5e-10, 2.0),
                pt(0.0, 2.0),
            ],
        ];
        for vs in cases {
            agrees(&vs).unwrap();
        }
    }

    fn grid_polygon() -> impl Strategy<Value = Vec<Point>> {
        proptest::collection::vec((0i32..5, 0i32..5), 3..12)
            .prop_map(|v| v.into_iter().map(|(x, y)| pt(x as f64, y as f64)).collect())
    }

    fn random_polygon() -> impl Strategy<Value = Vec<Point>> {
        proptest::collection::vec((-10.0..10.0f64, -10.0..10.0f64), 3..14)
            .prop_map(|v| v.into_iter().map(|(x, y)| pt(x, y)).collect())
    }

    fn star_polygon() -> impl Strategy<Value = Vec<Point>> {
        (
            3usize..40,
            proptest::collection::vec(0.2..1.0f64, 40),
            0.0..6.3f64,
        )
            .prop_map(|(n, radii, phase)| {
                (0..n)
                    .map(|k| {
                        let a = phase + std::f64::consts::TAU * k as f64 / n as f64;
                        pt(10.0 * radii[k] * a.cos(), 10.0 * radii[k] * a.sin())
                    })
                    .collect()
            })
    }

    /// A star with some vertices pulled onto a neighbour's edge, onto
    /// another vertex, or a grid step away: touching and collinear cases.
    fn touching_polygon() -> impl Strategy<Value = Vec<Point>> {
        (
            star_polygon(),
            proptest::collection::vec((0usize..40, 0usize..40, 0u8..3), 1..4),
        )
            .prop_map(|(mut vs, moves)| {
                let n = vs.len();
                for (i, j, how) in moves {
                    let (i, j) = (i % n, j % n);
                    let (a, b) = (vs[j], vs[(j + 1) % n]);
                    vs[i] = match how {
                        0 => Point::from((a.coords + b.coords) * 0.5),
                        1 => a,
                        _ => pt(a.x.round(), b.y.round()),
                    };
                }
                vs
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(600))]

        #[test]
        fn the_sweep_agrees_with_the_quadratic_scan_on_integer_grids(vs in grid_polygon()) {
            agrees(&vs)?;
        }

        #[test]
        fn the_sweep_agrees_with_the_quadratic_scan_on_random_points(vs in random_polygon()) {
            agrees(&vs)?;
        }

        #[test]
        fn the_sweep_agrees_with_the_quadratic_scan_on_stars(vs in star_polygon()) {
            agrees(&vs)?;
            // A star polygon is simple, and the sweep says so itself.
            prop_assert_eq!(sweep(&vs, false), Sweep::Clean);
        }

        #[test]
        fn the_sweep_agrees_with_the_quadratic_scan_on_touching_stars(vs in touching_polygon()) {
            agrees(&vs)?;
        }
    }
}
