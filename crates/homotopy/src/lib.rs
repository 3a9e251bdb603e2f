//! Exact homotopy classes of polylines among polygonal obstacles.
//!
//! The global path planner keeps only the shortest path of each homotopy
//! class (paper §II.A): two paths with the same end points are in one class
//! when one can be deformed into the other without crossing an obstacle.
//! This crate gives every polyline a [`HomotopySignature`] such that two
//! polylines with the same start and the same end are homotopic exactly when
//! their signatures are equal. The signature is hashable, so the planner can
//! key a map by it.
//!
//! # Why not winding numbers
//!
//! Winding angles about each obstacle, or the H-signature, are homology
//! invariants. They miss classes: a loop that goes around obstacle A, then
//! B, then A backwards, then B backwards (the commutator `a b a⁻¹ b⁻¹`) winds
//! zero times about each, yet cannot be shrunk to a point. The signature
//! here is the free-group word, which tells such loops apart.
//!
//! # The method: reduced crossing words
//!
//! Every obstacle that stays clear of the walls gets a *cut*: the vertical
//! ray from a representative point inside it up to the top wall. The rays
//! have pairwise distinct x, so they are disjoint. Where a ray runs through
//! an obstacle (another one, or its own again) it is not part of the free
//! space, so each maximal free stretch of a ray is a separate *cut piece*,
//! and a letter of its own ([`Letter`]: obstacle, piece counted from the
//! bottom, direction). A path's word is the sequence of pieces it crosses,
//! each signed `+` when crossed left to right (growing x) and `⁻¹` when
//! crossed right to left, freely reduced with a stack: a letter that
//! immediately follows its inverse cancels with it, and nothing else does
//! (`a b a⁻¹` stays as it is). Which piece a segment crosses is decided by
//! the y of the crossing point on the cut's x, never by the y of the
//! segment's ends.
//!
//! Why this is exact: the obstacles, the full rays and the outside of the
//! workspace form one connected set (each ray joins its obstacle to the top
//! wall), so every connected region of the free space minus the cut pieces
//! is simply connected (a complementary component of a connected compact
//! set of the sphere). Take the graph with one vertex per region and one
//! edge per cut piece, joining the regions on its two sides. By van Kampen's
//! theorem for groupoids the fundamental groupoid of the free space is the
//! free groupoid of that graph, whose elements are exactly the reduced edge
//! paths: two paths with the same ends are homotopic if and only if their
//! reduced crossing words are equal. Cutting a region that was already
//! simply connected (a superfluous cut) only adds a graph edge and keeps the
//! statement true.
//!
//! # Conventions
//!
//! * **The free space** is the workspace minus the closed obstacles. Inputs
//!   must be free polylines: they may touch an obstacle boundary, but no
//!   segment may pass through an obstacle's interior. Obstacles that touch
//!   one another, or a wall, form one barrier: a gap of at most
//!   [`EPS`] is not a passage, and a path that
//!   squeezes through such a contact point is outside the model just like
//!   one through an obstacle. Paths outside the model get a deterministic
//!   signature that means nothing; nothing panics.
//! * **Obstacles touching a wall** (within `EPS`), or reaching outside the
//!   workspace, are part of the outer boundary and get no cut; they still
//!   block the cuts of other obstacles.
//! * **The half-open rule.** The cut at `x = c` is treated as lying on the
//!   line `x = c` with points where `x == c` counted on its *right* side. A
//!   segment crosses the cut exactly when one of its end points has `x < c`
//!   and the other has `x >= c`; a segment lying along the line (both ends
//!   at `x == c`) crosses nothing. This is the same as moving the cut an
//!   infinitesimal distance to the left, which changes no piece because cuts
//!   stay away from vertex x values. A path vertex, or a path end point, may
//!   therefore lie exactly on a cut and is classified as if it were just to
//!   the right of it.
//! * **The cut x** of each obstacle is the middle of the widest gap, inside
//!   the obstacle's open x-span, between the x of every vertex of every
//!   obstacle, the side walls and the cuts already placed (obstacles in
//!   index order). So a cut never runs along a vertical edge or through a
//!   vertex, cuts have distinct x, and each is as far from all of those as
//!   the span allows. The representative point is the middle of the topmost
//!   stretch of that vertical line inside the obstacle, so a cut never
//!   re-enters its own obstacle (the construction would handle it anyway:
//!   every obstacle interior along the ray, its own included, splits it).
//! * A crossing below the representative point is no crossing. A crossing y
//!   that falls in no piece (only possible for paths outside the model) is
//!   given the nearest piece.
//!
//! # Cost
//!
//! [`HomotopyContext::signature`] on a path of `n` segments costs
//! O(n log K + X log P) with `K` cut lines, `X` cut crossings and `P` pieces
//! per line: the cut lines are sorted by x, and each segment finds those in
//! its x-range by binary search. It allocates only the returned word;
//! [`HomotopyContext::signature_into`] reuses a caller's buffer and
//! allocates nothing once it is large enough. For depth-first enumeration,
//! [`PathWord`] with [`HomotopyContext::push_segment`] and
//! [`PathWord::pop_segment`] maintains the word incrementally: each push or
//! pop costs O(crossings of that segment).

mod cuts;
mod word;

use geometry::tolerance::EPS;
use geometry::{Point, Polygon, Segment, Workspace, pt};

pub use word::{HomotopySignature, Letter, PathWord};

/// Why a [`HomotopyContext`] could not be built.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum HomotopyError {
    /// The workspace's width or height is not a positive finite number.
    #[error("the workspace must have positive finite width and height, got {width} × {height}")]
    InvalidWorkspace {
        /// The width given.
        width: f64,
        /// The height given.
        height: f64,
    },
}

/// One free piece of one obstacle's cut, for drawing and inspection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CutPiece {
    obstacle: usize,
    piece: u32,
    segment: Segment,
}

impl CutPiece {
    /// Index of the obstacle whose cut this is.
    #[inline]
    pub fn obstacle(&self) -> usize {
        self.obstacle
    }

    /// Ordinal of the piece on its cut, 0 at the bottom; the `piece` of the
    /// [`Letter`]s that cross it.
    #[inline]
    pub fn piece(&self) -> u32 {
        self.piece
    }

    /// The piece as a vertical segment, from its lower to its upper end.
    #[inline]
    pub fn segment(&self) -> Segment {
        self.segment
    }

    /// The letter of crossing this piece left to right (`positive`) or right
    /// to left.
    #[inline]
    pub fn letter(&self, positive: bool) -> Letter {
        Letter::new(self.obstacle as u32, self.piece, positive)
    }
}

/// The cut of one obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ObstacleCut {
    x: f64,
    base_y: f64,
    /// Its pieces in [`HomotopyContext::pieces`].
    first_piece: usize,
    piece_count: usize,
}

/// A cut line that has at least one piece, in the hot layout.
#[derive(Clone, Copy, Debug, PartialEq)]
struct CutLine {
    obstacle: u32,
    base_y: f64,
    first_piece: u32,
    piece_count: u32,
}

/// The cut system of one scene; classifies paths by homotopy class.
///
/// Build it once per scene (workspace and obstacles), then call
/// [`signature`](Self::signature) for every path. See the crate
/// documentation for the method and its conventions.
#[derive(Clone, Debug)]
pub struct HomotopyContext {
    workspace: Workspace,
    /// Per obstacle, its cut if it has one.
    cuts: Vec<Option<ObstacleCut>>,
    /// Every piece, ordered by cut x and then from bottom to top.
    pieces: Vec<CutPiece>,
    /// `(y_low, y_high)` of each piece, parallel to `pieces`.
    spans: Vec<(f64, f64)>,
    /// The x of each cut line with pieces, increasing; parallel to `lines`.
    line_xs: Vec<f64>,
    lines: Vec<CutLine>,
}

impl HomotopyContext {
    /// Places the cuts for `obstacles` in `workspace`.
    ///
    /// Obstacles may be non-convex, touch each other or the walls, or
    /// overlap; see the crate documentation for what touching means. Fails
    /// only when the workspace is not a proper rectangle.
    pub fn new(workspace: &Workspace, obstacles: &[Polygon]) -> Result<Self, HomotopyError> {
        check_workspace(workspace)?;
        let xs = cuts::choose_cut_xs(workspace, obstacles);
        Ok(Self::with_cut_xs(workspace, obstacles, &xs))
    }

    /// Builds the context from given cut positions, one per obstacle. Each
    /// `Some(x)` must lie strictly inside its obstacle's x-span, be no
    /// obstacle vertex x, and differ from the other cuts.
    fn with_cut_xs(workspace: &Workspace, obstacles: &[Polygon], xs: &[Option<f64>]) -> Self {
        let mut cut_of: Vec<Option<ObstacleCut>> = vec![None; obstacles.len()];
        // (x, obstacle, geometry), to be sorted by x.
        let mut built = Vec::new();
        for (i, x) in xs.iter().enumerate() {
            let Some(x) = *x else { continue };
            if let Some(g) = cuts::cut_geometry(workspace, obstacles, i, x) {
                built.push((x, i, g));
            }
        }
        built.sort_by(|p, q| p.0.total_cmp(&q.0));

        let mut pieces = Vec::new();
        let mut spans = Vec::new();
        let mut line_xs = Vec::new();
        let mut lines = Vec::new();
        for (x, obstacle, g) in built {
            let first_piece = pieces.len();
            for (k, &(lo, hi)) in g.pieces.iter().enumerate() {
                pieces.push(CutPiece {
                    obstacle,
                    piece: k as u32,
                    segment: Segment::new(pt(x, lo), pt(x, hi)),
                });
                spans.push((lo, hi));
            }
            cut_of[obstacle] = Some(ObstacleCut {
                x,
                base_y: g.base_y,
                first_piece,
                piece_count: g.pieces.len(),
            });
            if !g.pieces.is_empty() {
                line_xs.push(x);
                lines.push(CutLine {
                    obstacle: obstacle as u32,
                    base_y: g.base_y,
                    first_piece: first_piece as u32,
                    piece_count: g.pieces.len() as u32,
                });
            }
        }
        HomotopyContext {
            workspace: *workspace,
            cuts: cut_of,
            pieces,
            spans,
            line_xs,
            lines,
        }
    }

    /// The workspace the cuts were placed in.
    #[inline]
    pub fn workspace(&self) -> &Workspace {
        &self.workspace
    }

    /// Number of obstacles given to [`new`](Self::new).
    #[inline]
    pub fn obstacle_count(&self) -> usize {
        self.cuts.len()
    }

    /// Every cut piece, ordered by cut x and then from bottom to top.
    #[inline]
    pub fn pieces(&self) -> &[CutPiece] {
        &self.pieces
    }

    /// The pieces of one obstacle's cut, bottom to top; empty when the
    /// obstacle has no cut (it touches a wall) or its cut is blocked right
    /// away, and for an index out of range.
    pub fn pieces_of(&self, obstacle: usize) -> &[CutPiece] {
        match self.cuts.get(obstacle).copied().flatten() {
            Some(c) => &self.pieces[c.first_piece..c.first_piece + c.piece_count],
            None => &[],
        }
    }

    /// The x of an obstacle's cut; `None` when it has none.
    pub fn cut_x(&self, obstacle: usize) -> Option<f64> {
        Some(self.cuts.get(obstacle).copied().flatten()?.x)
    }

    /// The representative point inside an obstacle from which its cut rises;
    /// `None` when it has no cut.
    pub fn cut_base(&self, obstacle: usize) -> Option<Point> {
        let c = self.cuts.get(obstacle).copied().flatten()?;
        Some(pt(c.x, c.base_y))
    }

    /// The signature of the polyline through `path`. Paths of fewer than two
    /// points have the trivial signature.
    pub fn signature(&self, path: &[Point]) -> HomotopySignature {
        let mut sig = HomotopySignature::trivial();
        self.signature_into(path, &mut sig);
        sig
    }

    /// Like [`signature`](Self::signature), writing into `out` (cleared
    /// first) to reuse its allocation.
    pub fn signature_into(&self, path: &[Point], out: &mut HomotopySignature) {
        out.clear();
        for w in path.windows(2) {
            self.extend(out, w[0], w[1]);
        }
    }

    /// Multiplies `signature` on the right by the crossings of the segment
    /// from `from` to `to`, with free reduction. Applied to consecutive
    /// segments of a path it builds the path's signature.
    pub fn extend(&self, signature: &mut HomotopySignature, from: Point, to: Point) {
        let letters = signature.letters_mut();
        self.for_each_crossing(from, to, |l| {
            word::push_reduced(letters, l);
        });
    }

    /// Pushes the segment from `from` to `to` onto `word` as one undoable
    /// step; [`PathWord::pop_segment`] takes it back off.
    pub fn push_segment(&self, word: &mut PathWord, from: Point, to: Point) {
        word.begin_segment();
        self.for_each_crossing(from, to, |l| word.push_letter(l));
    }

    /// Whether the polylines `a` and `b` have the same end points (within
    /// `EPS`) and are homotopic with those ends fixed. `false` when either
    /// is empty.
    pub fn homotopic(&self, a: &[Point], b: &[Point]) -> bool {
        let (Some(a0), Some(a1), Some(b0), Some(b1)) = (a.first(), a.last(), b.first(), b.last())
        else {
            return false;
        };
        (a0 - b0).norm() <= EPS && (a1 - b1).norm() <= EPS && self.signature(a) == self.signature(b)
    }

    /// Calls `visit` with the letter of every cut piece the segment crosses,
    /// in the order the segment meets them.
    #[inline]
    fn for_each_crossing(&self, from: Point, to: Point, mut visit: impl FnMut(Letter)) {
        // Ordered by x; a vertical or degenerate segment (or NaN) crosses
        // nothing under the half-open rule.
        let (left, right, positive) = if from.x < to.x {
            (from, to, true)
        } else if to.x < from.x {
            (to, from, false)
        } else {
            return;
        };
        // The cuts with left.x < c <= right.x: exactly one end has x < c.
        let start = self.line_xs.partition_point(|&c| c <= left.x);
        let end = self.line_xs.partition_point(|&c| c <= right.x);
        if start >= end {
            return;
        }
        let dx = right.x - left.x;
        let dy = right.y - left.y;
        // Always interpolate from the left end, so that a reversed segment
        // gets bit-identical crossing points and hence the inverse word.
        let mut cross = |k: usize| {
            let t = (self.line_xs[k] - left.x) / dx;
            let y = left.y + t * dy;
            if let Some(piece) = self.piece_at(&self.lines[k], y) {
                visit(Letter::new(self.lines[k].obstacle, piece, positive));
            }
        };
        if positive {
            (start..end).for_each(&mut cross);
        } else {
            (start..end).rev().for_each(&mut cross);
        }
    }

    /// The piece of `line` crossed at height `y`; `None` below the base.
    #[inline]
    fn piece_at(&self, line: &CutLine, y: f64) -> Option<u32> {
        // Written so that NaN is rejected too.
        if y.is_nan() || y < line.base_y {
            return None;
        }
        let first = line.first_piece as usize;
        let spans = &self.spans[first..first + line.piece_count as usize];
        let k = spans.partition_point(|s| s.1 < y);
        let k = if k == spans.len() {
            // Above the top wall: outside the model.
            k - 1
        } else if k == 0 || spans[k].0 <= y {
            k
        } else if y - spans[k - 1].1 <= spans[k].0 - y {
            // Inside an obstacle between two pieces: outside the model.
            k - 1
        } else {
            k
        };
        Some(k as u32)
    }
}

fn check_workspace(workspace: &Workspace) -> Result<(), HomotopyError> {
    let ok = |v: f64| v.is_finite() && v > 0.0;
    if ok(workspace.width) && ok(workspace.height) {
        Ok(())
    } else {
        Err(HomotopyError::InvalidWorkspace {
            width: workspace.width,
            height: workspace.height,
        })
    }
}

#[cfg(test)]
mod tests;
