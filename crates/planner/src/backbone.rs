//! The backbone follower: hgpp's local planner for long arms, which moves
//! the whole arm through the free space the GPP found, like a snake, at a
//! cost that grows about linearly with the number of links.
//!
//! A motion of the arm is a homotopy of its shape: the shape at any moment
//! is homotopic (end points fixed) to the start shape followed by the path
//! the end effector has taken so far. The follower keeps the shortest curve
//! of that class, the **backbone**: a taut string from the base to the end
//! effector, pulled round the obstacle corners at a margin (each corner
//! replaced by a peg outside it). As the end effector advances along the
//! class path, the string is extended by the piece travelled and pulled
//! taut again at its end (a corner the string swings off is let go, a
//! corner it swings onto is wrapped). The arm is then laid along the
//! string: joint k at its share of the string's length, alternately either
//! side, so that the length the string does not need (the arm's reach
//! minus the string's length) is taken up by a zigzag (where a zigzag is
//! not enough, the string first meanders into the free space beside it),
//! and a damped least-squares step closes the last gap to the target.
//! Consecutive layouts differ little
//! (the string and the zigzag change continuously), so each motion is
//! short and, with the heading bound of the certificate (which sees links
//! sliding along themselves barely move), cheap to certify.
//!
//! Steps along the path are adaptive: a step whose layout collides or whose
//! motion does not certify is halved, a step that certifies lets the next
//! grow. The follower fails where the string gets longer than the arm (the
//! class is out of the arm's reach), where a step falls below the smallest
//! allowed, or at the deadline. A start *point* gets the arm laid along
//! its own string (`laid_on_path`), so the follower starts without a
//! settling motion.

use geometry::{ObstacleSet, Point, Segment, Vector2};
use scene::{Robot, wrap};
use validity::{CollisionChecker, certify_motion_between_free};

use crate::chain::Chain;
use crate::cspace::ik::{CcdConfig, ccd};
use crate::cspace::path::{ArcWalker, cumulative_lengths, point_at};
use crate::plan::Stage;

/// Classes hgpp follows with the backbone before its fallback.
pub(crate) const BACKBONE_CLASSES: usize = 6;
/// The margin at which the string passes obstacle corners, in link lengths:
/// more than the zigzag's half-width (at most half a link) and the chain's
/// deviation from its targets.
const MARGIN_LINKS: f64 = 0.75;
/// The first step along the path, in link lengths.
const FIRST_STEP_LINKS: f64 = 4.0;
/// The longest step along the path, in link lengths.
const MAX_STEP_LINKS: f64 = 64.0;
/// Steps shorter than this (in link lengths) give up.
const MIN_STEP_LINKS: f64 = 1.0 / 64.0;
/// The longest step of the end effector's tracking where no layout fits
/// ([`track_rest`]), in link lengths: the least-squares move spreads a
/// longer one badly.
const TRACK_MAX_STEP_LINKS: f64 = 2.0;
/// The zigzag alone takes up slack up to this depth (σ: its links at
/// asin σ to the string); beyond, the string meanders first.
const SIGMA_MAX: f64 = 0.9;
/// The deepest meander, in links of amplitude.
const MAX_MEANDER_LINKS: f64 = 2.5;
/// The meander's shortest wavelength, in links.
const MEANDER_WAVELENGTH_LINKS: f64 = 8.0;
/// The zigzag flattens within this many links of a corner of the string.
const CORNER_LINKS: f64 = 4.0;
/// A corner of the string turning this much (radians) or more flattens the
/// zigzag fully there.
const CORNER_TURN: f64 = std::f64::consts::FRAC_PI_4;
/// The zigzag tapers to nothing over this many links at either end.
const TAPER_LINKS: f64 = 3.0;

/// Why the backbone follower stopped short of the goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BackboneFailure {
    /// The string grew longer than the arm can lay along.
    OutOfReach,
    /// Steps along the path shrank below the smallest allowed: no layout
    /// that is free and certifies was found there.
    Stuck,
    /// The query's deadline passed (or it was cancelled).
    Stopped,
}

/// The obstacle corners the string is pulled round: every obstacle vertex
/// (to test what a pull would cross) and, for each convex one, its peg,
/// the point the string passes it by (the corner pushed out along its
/// bisector so that both of its edges are `margin` away).
pub(crate) struct Corners {
    vertices: Vec<Point>,
    pegs: Vec<Option<Point>>,
}

impl Corners {
    /// The corners of `obstacles` at the follower's margin for `robot`
    /// ([`MARGIN_LINKS`] mean link lengths).
    pub(crate) fn for_arm(robot: &Robot, obstacles: &ObstacleSet) -> Self {
        Corners::new(
            obstacles,
            MARGIN_LINKS * (robot.reach() / robot.dof() as f64),
        )
    }

    /// The corners of `obstacles` at `margin`.
    pub(crate) fn new(obstacles: &ObstacleSet, margin: f64) -> Self {
        let mut vertices = Vec::new();
        let mut pegs = Vec::new();
        for poly in obstacles.polygons() {
            let v = poly.vertices();
            let m = v.len();
            for i in 0..m {
                let (u, p, w) = (v[(i + m - 1) % m], v[i], v[(i + 1) % m]);
                let (e1, e2) = (p - u, w - p);
                vertices.push(p);
                // Counter-clockwise polygons: a left turn is a convex corner.
                let convex = e1.x * e2.y - e1.y * e2.x > 0.0;
                let outward = |d: Vector2<f64>| Vector2::new(d.y, -d.x) / d.norm();
                let (n1, n2) = (outward(e1), outward(e2));
                let bisector = n1 + n2;
                let peg = (convex && bisector.norm() > 1e-12).then(|| {
                    let b = bisector / bisector.norm();
                    // The miter, capped for very sharp corners.
                    let reach = (margin / b.dot(&n1).max(1e-3)).min(3.0 * margin);
                    p + b * reach
                });
                pegs.push(peg);
            }
        }
        Corners { vertices, pegs }
    }
}

/// The taut string from the base to the end effector (base first).
#[derive(Clone, Debug)]
pub(crate) struct Backbone {
    points: Vec<Point>,
}

impl Backbone {
    /// The string of the shape through `points` (base first), pulled taut.
    pub(crate) fn of_shape(points: &[Point], corners: &Corners, obstacles: &ObstacleSet) -> Self {
        let mut string = Backbone {
            points: vec![points[0]],
        };
        for &p in &points[1..] {
            string.extend_to(p, corners, obstacles);
        }
        string
    }

    /// Its length.
    pub(crate) fn length(&self) -> f64 {
        polyline_length(&self.points)
    }

    /// The string extended to `p` (the end effector's next position, a
    /// short free move from the current end) and pulled taut again.
    pub(crate) fn extend_to(&mut self, p: Point, corners: &Corners, obstacles: &ObstacleSet) {
        if self.points.last().is_some_and(|&q| (q - p).norm() == 0.0) {
            return;
        }
        self.points.push(p);
        self.pull(corners, obstacles);
    }

    /// Pulls the string taut from its end back, vertex by vertex, until a
    /// vertex stays: each interior vertex b between a and c is dropped when
    /// the triangle a, b, c holds no obstacle corner (the straight a–c is
    /// then homotopic to a–b–c), and otherwise replaced by the convex chain
    /// of the pegs of the corners it holds (the string caught on them).
    fn pull(&mut self, corners: &Corners, obstacles: &ObstacleSet) {
        // Passes from the end back until one changes nothing; each change
        // shortens the string, and a budget bounds the work regardless.
        let mut budget = 16 * self.points.len() + 256;
        loop {
            let mut changed = false;
            let mut i = self.points.len().saturating_sub(2);
            while i >= 1 && budget > 0 {
                budget -= 1;
                let (a, b, c) = (self.points[i - 1], self.points[i], self.points[i + 1]);
                match wrap_chain(a, b, c, corners, obstacles) {
                    Pull::Drop => {
                        self.points.remove(i);
                        changed = true;
                        // Next: the vertex that followed b (its neighbour
                        // changed), or a when that was the end.
                        i = i.min(self.points.len() - 2);
                    }
                    Pull::Replace(chain) => {
                        self.points.splice(i..=i, chain);
                        changed = true;
                        i -= 1;
                    }
                    Pull::Stays => i -= 1,
                }
            }
            if !changed || budget == 0 {
                break;
            }
        }
    }
}

/// What pulling vertex b of a–b–c does.
enum Pull {
    Drop,
    Replace(Vec<Point>),
    Stays,
}

/// The way a–b–c pulls taut: see [`Backbone::pull`].
fn wrap_chain(a: Point, b: Point, c: Point, corners: &Corners, obstacles: &ObstacleSet) -> Pull {
    let side = cross(c - a, b - a);
    if side == 0.0 && (b - a).dot(&(c - b)) >= 0.0 {
        // b lies on a–c: nothing to hold.
        return Pull::Drop;
    }
    // The corners in the triangle a, b, c (closed, on b's side of a–c).
    let inside = |v: Point| {
        let (s1, s2, s3) = (
            cross(b - a, v - a),
            cross(c - b, v - b),
            cross(a - c, v - c),
        );
        // The triangle's orientation: b is on the `side` of a–c.
        let s = -side.signum();
        s1 * s >= 0.0 && s2 * s >= 0.0 && s3 * s >= 0.0
    };
    // A peg stays while the string would otherwise pass between it and its
    // corner (the straight a–c crossing the gap from the peg to the corner).
    let own = corners
        .pegs
        .iter()
        .position(|&peg| peg == Some(b))
        .map(|k| corners.vertices[k]);
    if own.is_some_and(|v| Segment::new(b, v).intersects(&Segment::new(a, c))) {
        return Pull::Stays;
    }
    let mut held: Vec<Point> = Vec::new();
    for (k, &v) in corners.vertices.iter().enumerate() {
        // A convex corner holds the string when it, or its peg, is in the
        // triangle: the string must not pass between a corner and its peg.
        // A reflex corner holds nothing itself: the convex corners of its
        // obstacle do, or the pull below is refused.
        if let Some(peg) = corners.pegs[k] {
            // (b's own peg holds only by its corner.)
            if peg != a && peg != c && (inside(v) || (peg != b && inside(peg))) {
                held.push(peg);
            }
        }
    }
    if held.is_empty() {
        return if obstacles.segment_hits(&Segment::new(a, c)) {
            Pull::Stays
        } else {
            Pull::Drop
        };
    }
    // The convex chain from a to c round the held pegs, on b's side: the
    // upper hull of the points, in the frame of a–c with b "up".
    let axis = c - a;
    let len2 = axis.norm_squared();
    if len2 == 0.0 {
        return Pull::Stays;
    }
    let mut pts: Vec<Point> = held
        .into_iter()
        .filter(|p| cross(axis, p - a) * side.signum() > 0.0)
        .collect();
    pts.sort_by(|p, q| (p - a).dot(&axis).total_cmp(&(q - a).dot(&axis)));
    let mut hull: Vec<Point> = vec![a];
    for p in pts.into_iter().chain(std::iter::once(c)) {
        while hull.len() >= 2 {
            let (u, v) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            // Keep only turns away from b's side (convex toward b).
            if cross(v - u, p - u) * side.signum() >= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(p);
    }
    let chain: Vec<Point> = hull[1..hull.len() - 1].to_vec();
    if chain.len() == 1 && (chain[0] - b).norm() <= 1e-12 * (1.0 + b.coords.norm()) {
        return Pull::Stays;
    }
    if chain.is_empty() {
        return Pull::Stays;
    }
    // Every piece of the new chain must be free.
    let free = hull
        .windows(2)
        .all(|w| !obstacles.segment_hits(&Segment::new(w[0], w[1])));
    if free {
        Pull::Replace(chain)
    } else {
        Pull::Stays
    }
}

#[inline]
fn cross(u: Vector2<f64>, v: Vector2<f64>) -> f64 {
    u.x * v.y - u.y * v.x
}

/// The arm laid along `string` (base first, ending at the target), its
/// spare length taken up by a zigzag or, where a zigzag of depth
/// [`SIGMA_MAX`] is not enough, by a meander of the string first; closed
/// onto the target by damped least squares (then CCD). `None` if the
/// string is longer than the arm, or the gap does not close; otherwise
/// `points` holds the laid arm's joint points. `meanders` keeps the last
/// meander's samples for the next layout ([`MeanderCache`]).
pub(crate) fn lay_along(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    string: &[Point],
    ccd_config: &CcdConfig,
    meanders: &mut MeanderCache,
    points: &mut Vec<Point>,
) -> Option<Vec<f64>> {
    let total = polyline_length(string);
    if total > robot.reach() {
        return None;
    }
    // The string's corners, found once for every carrier tried below, and
    // the zigzag's buffers, refitted to each carrier's length.
    let bends = StringBends::new(string)?;
    let mut shape = ZigzagShape::for_robot(robot);
    // Whether the deepest zigzag along a carrier of this length is short
    // enough for it.
    let mut fits =
        |length: f64| shape.fit(robot, &bends, length) && shape.advance(SIGMA_MAX) <= length;
    if fits(total) {
        return zigzag_along(robot, &bends, &mut shape, string, ccd_config, points);
    }
    // Too much slack for a zigzag alone: the string meanders into the free
    // space beside it first, as little as will do (the amplitude found by
    // bisection; the meander's length grows with it, and is measured
    // without building the carrier).
    let meander = Meander::new(robot, checker, string, meanders);
    if !fits(meander.length_at(string, MAX_MEANDER_LINKS)) {
        let most = meander.at(string, MAX_MEANDER_LINKS);
        return zigzag_along(robot, &bends, &mut shape, &most, ccd_config, points);
    }
    let (mut lo, mut hi) = (0.0_f64, MAX_MEANDER_LINKS);
    for _ in 0..8 {
        let mid = 0.5 * (lo + hi);
        if fits(meander.length_at(string, mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let carrier = meander.at(string, hi);
    zigzag_along(robot, &bends, &mut shape, &carrier, ccd_config, points)
}

/// The length of a polyline.
fn polyline_length(points: &[Point]) -> f64 {
    points.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// `string` made to meander sideways into the free space beside it: a wave
/// of wavelength [`MEANDER_WAVELENGTH_LINKS`] links whose amplitude is at
/// most `amplitude` links (and a slope of 2), and everywhere at
/// most the clearance there less the margin and the zigzag's half-width
/// (so the wave never reaches an obstacle), tapered to nothing at the ends
/// and at the string's corners. The phase runs from the base, so that
/// strings that differ little give meanders that differ little.
///
/// Everything but the amplitude is the string's alone, so it is found once
/// for every amplitude that [`lay_along`]'s bisection tries: the clearance
/// queries were half of a 48-link layout's cost when each meander made its
/// own (docs/performance.md).
struct Meander<'c> {
    /// A link's length.
    link: f64,
    /// Each sample of the string: its point, its normal, the wave's
    /// height there for an amplitude of one (wave × taper), and the room
    /// beside it: the cache's own, which holds this meander's samples
    /// until the next.
    samples: &'c [MeanderSample],
    /// How many of the samples came from the [`MeanderCache`] (for the
    /// tests).
    #[cfg(test)]
    reused: usize,
}

/// The meander's samples of the string laid out last, kept for the next
/// layout: the follower's strings grow from one another (the tip's string
/// extended and pulled taut again from its end), so consecutive strings
/// share the piece from the base to where they part, and so do their
/// samples, which sit at fixed arc lengths from the base. A sample depends
/// only on the string within a link of it (its point and normal), on the
/// corners and the ends within a quarter wavelength (its taper) and on the
/// obstacles (its room), so the samples up to a quarter wavelength (more
/// than a link) before the strings part are taken as they are: the meander is the
/// one made from scratch, to the last bit, at a fraction of the clearance
/// queries.
#[derive(Default)]
pub(crate) struct MeanderCache {
    string: Vec<Point>,
    samples: Vec<MeanderSample>,
}

/// One sample of a meander's string: its point, its normal, the wave's
/// height there for an amplitude of one (wave × taper), and the room beside
/// it.
type MeanderSample = (Point, Vector2<f64>, f64, f64);

impl<'c> Meander<'c> {
    fn new(
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        string: &[Point],
        cache: &'c mut MeanderCache,
    ) -> Self {
        let link = robot.reach() / robot.dof() as f64;
        let cum = cumulative_lengths(string);
        let total = *cum.last().unwrap_or(&0.0);
        if total <= 0.0 {
            return Meander {
                link,
                samples: &[],
                #[cfg(test)]
                reused: 0,
            };
        }
        let wavelength = MEANDER_WAVELENGTH_LINKS * link;
        // Clearance is asked up to the deepest wave's reach and a quarter
        // link more: a farther obstacle changes nothing (the room then
        // exceeds any wave's height).
        let deepest = Self::top(link, MAX_MEANDER_LINKS);
        let ws = checker.workspace();
        let room = |p: Point| {
            let wall = p.x.min(p.y).min(ws.width - p.x).min(ws.height - p.y);
            let obstacle = checker
                .obstacles()
                .point_clearance(p, deepest + (MARGIN_LINKS + 0.75) * link);
            (wall.min(obstacle) - (MARGIN_LINKS + 0.5) * link).max(0.0)
        };
        let corners: Vec<f64> = (1..string.len() - 1).map(|i| cum[i]).collect();
        // Samples every quarter link from the base, and one at the end.
        let step = 0.25 * link;
        let inner = (total / step).ceil() as usize;
        let at = |i: usize| if i < inner { i as f64 * step } else { total };
        // The samples the string shares with the cached one: those a
        // quarter wavelength (the taper's reach) before the last vertex both
        // strings share, to the bit (a vertex prefix: the same points, so
        // the same arc lengths). The normal looks a link either side, so
        // the margin must exceed a link: with a link exactly, rounding could
        // let the walker ahead step past the shared vertex.
        let same =
            |a: &Point, b: &Point| a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits();
        let shared = string
            .iter()
            .zip(&cache.string)
            .take_while(|(a, b)| same(a, b))
            .count();
        let kept = if shared >= 1 {
            debug_assert!(0.25 * wavelength > link);
            let same_until = cum[shared - 1] - 0.25 * wavelength;
            cache
                .samples
                .iter()
                .enumerate()
                .take_while(|&(i, _)| i < inner && at(i) <= same_until)
                .count()
        } else {
            0
        };
        // The cache keeps the shared samples and takes the new ones.
        cache.samples.truncate(kept);
        // (The samples' arc lengths only grow: each point found by walking
        // on along the string.)
        let (mut behind, mut here, mut ahead) = (
            ArcWalker::new(string, &cum),
            ArcWalker::new(string, &cum),
            ArcWalker::new(string, &cum),
        );
        cache.samples.extend((kept..=inner).map(|i| {
            let s = at(i);
            let p = here.at(s);
            // The normal from a tangent over a link either side: it turns
            // smoothly round the string's corners (and is the segment's own
            // where that link either side lies on it).
            let (front, back) = ((s + link).min(total), (s - link).max(0.0));
            let straight = ahead.seek(front) == behind.seek(back);
            let normal = match here.direction().filter(|_| straight) {
                Some(t) => Vector2::new(-t.y, t.x),
                None => {
                    let d = ahead.at(front) - behind.at(back);
                    let length = d.norm();
                    if length > 0.0 {
                        Vector2::new(-d.y, d.x) / length
                    } else {
                        Vector2::new(0.0, 1.0)
                    }
                }
            };
            // Tapered over a wavelength at the ends and at the corners.
            let near = corners
                .iter()
                .map(|&c| (s - c).abs())
                .fold(s.min(total - s), f64::min);
            let taper = (near / (0.25 * wavelength)).min(1.0);
            let wave = scene::sin_cos_fast(std::f64::consts::TAU * s / wavelength).0;
            (p, normal, wave * taper, room(p))
        }));
        cache.string.clear();
        cache.string.extend_from_slice(string);
        Meander {
            link,
            samples: &cache.samples,
            #[cfg(test)]
            reused: kept,
        }
    }

    /// The wave's height for `amplitude` links: waves of a fixed length, no
    /// steeper than a slope of 2 (a chain of links follows them), so deeper
    /// meanders come from more room, not longer waves.
    fn top(link: f64, amplitude: f64) -> f64 {
        (amplitude * link).min(MEANDER_WAVELENGTH_LINKS * link / std::f64::consts::PI)
    }

    /// The meander of at most `amplitude` links (`string` itself for none).
    fn at(&self, string: &[Point], amplitude: f64) -> Vec<Point> {
        match self.wave(amplitude) {
            Some(points) => points.collect(),
            None => string.to_vec(),
        }
    }

    /// The length of [`Self::at`]'s meander, to the last bit, without
    /// building it (a layout's bisection asks for about ten).
    fn length_at(&self, string: &[Point], amplitude: f64) -> f64 {
        let Some(mut points) = self.wave(amplitude) else {
            return polyline_length(string);
        };
        let Some(mut previous) = points.next() else {
            return 0.0;
        };
        let mut length = -0.0;
        for p in points {
            length += (p - previous).norm();
            previous = p;
        }
        length
    }

    /// The meander's points for at most `amplitude` links; `None` where it
    /// is the string itself (no amplitude, or a string of no length).
    fn wave(&self, amplitude: f64) -> Option<impl Iterator<Item = Point> + '_> {
        if amplitude <= 0.0 || self.samples.is_empty() {
            return None;
        }
        let top = Self::top(self.link, amplitude);
        Some(
            self.samples
                .iter()
                .map(move |&(p, normal, wave, room)| p + normal * (wave * top.min(room))),
        )
    }
}

/// The corners of a taut string, as the zigzag's taper needs them: the
/// string's length, and each inner vertex's arc length and how sharply the
/// string turns there (as a share of [`CORNER_TURN`], at most 1).
struct StringBends {
    length: f64,
    bends: Vec<(f64, f64)>,
}

impl StringBends {
    /// `None` for a string of no length.
    fn new(string: &[Point]) -> Option<Self> {
        let cum = cumulative_lengths(string);
        let length = *cum.last()?;
        if string.len() < 2 || length <= 0.0 {
            return None;
        }
        let bends = (1..string.len() - 1)
            .map(|i| {
                let (u, v) = (string[i] - string[i - 1], string[i + 1] - string[i]);
                let turn = cross(u, v).atan2(u.dot(&v)).abs();
                (cum[i], (turn / CORNER_TURN).min(1.0))
            })
            .collect();
        Some(StringBends { length, bends })
    }
}

/// The taper of a zigzag along one carrier: see [`zigzag_along`]. Its
/// buffers are refitted to each carrier a layout tries ([`Self::fit`]).
struct ZigzagShape {
    /// Joint k's offset from the carrier at depth 1, `½ min(l_(k−1), l_k) f_k`
    /// (0 at the base and the end effector): the depth's Newton iteration
    /// asks for the advance some seven times a layout, so the offsets are
    /// found once.
    offset: Vec<f64>,
    /// Each link's length squared.
    squares: Vec<f64>,
    /// Joint k's offset at depth 1 untapered, `½ min(l_(k−1), l_k)`.
    untapered: Vec<f64>,
}

impl ZigzagShape {
    /// Buffers for `robot`'s arm, fitted to no carrier yet.
    fn for_robot(robot: &Robot) -> Self {
        let (links, n) = (robot.links(), robot.dof());
        ZigzagShape {
            offset: Vec::with_capacity(n + 1),
            squares: links.iter().map(|l| l * l).collect(),
            untapered: (0..=n)
                .map(|k| {
                    if k == 0 || k == n {
                        0.0
                    } else {
                        0.5 * links[k - 1].min(links[k])
                    }
                })
                .collect(),
        }
    }

    /// Fits the zigzag's taper to a carrier of length `total` laid over the
    /// taut string whose corners are `string` (the carrier is the string
    /// itself, or a meander of it: the string's corners, not the meander's
    /// waves, flatten the zigzag, at their arc length scaled to the
    /// carrier's). False for a carrier of no length.
    ///
    /// The taper `f_k` is 1, less toward the ends (over [`TAPER_LINKS`]
    /// links) and near each corner (within [`CORNER_LINKS`] links, by as
    /// much as the corner turns and the nearer the more): the least of
    /// these. Each corner lowers only the joints within its reach, so a fit
    /// costs O(n + corners) (the meander's bisection asks for about ten a layout).
    fn fit(&mut self, robot: &Robot, string: &StringBends, total: f64) -> bool {
        let n = robot.dof();
        if total.is_nan() || total <= 0.0 {
            return false;
        }
        let scale = total / string.length;
        let mean = robot.reach() / n as f64;
        let station = |k: usize| total * k as f64 / n as f64;
        let (end_links, corner_links) = (
            TAPER_LINKS.min(n as f64 / 10.0),
            CORNER_LINKS.min(n as f64 / 10.0),
        );
        let reach = corner_links * mean;
        self.offset.clear();
        self.offset
            .extend((0..=n).map(|k| (k.min(n - k) as f64 / end_links).min(1.0)));
        for &(at, depth) in &string.bends {
            let at = at * scale;
            // The stations strictly within `reach` of the corner (one at
            // `reach` or beyond is not lowered), a station either side
            // more for the range's rounding.
            let first = ((at - reach) / total * n as f64).floor() - 1.0;
            let last = ((at + reach) / total * n as f64).ceil() + 1.0;
            for k in (first.max(0.0) as usize)..=(last.max(0.0) as usize).min(n) {
                let s = station(k);
                if (s - at).abs() < reach {
                    let near = 1.0 - (s - at).abs() / reach;
                    let f = &mut self.offset[k];
                    *f = f.min(1.0 - depth * near);
                }
            }
        }
        for (f, untapered) in self.offset.iter_mut().zip(&self.untapered) {
            *f *= untapered;
        }
        true
    }

    /// Joint k's offset from the carrier at depth `sigma`.
    fn half(&self, k: usize, sigma: f64) -> f64 {
        self.offset[k] * sigma
    }

    /// The links' advances along the carrier at depth `sigma`.
    fn link_advances(&self, sigma: f64) -> impl Iterator<Item = f64> + '_ {
        self.squares
            .iter()
            .zip(self.offset.windows(2))
            .map(move |(square, w)| {
                let lateral = w[0] * sigma + w[1] * sigma;
                (square - lateral * lateral).max(0.0).sqrt()
            })
    }

    fn advance(&self, sigma: f64) -> f64 {
        self.link_advances(sigma).sum()
    }

    /// The links' advance at depth `sigma`, and its slope in `sigma`.
    fn advance_and_slope(&self, sigma: f64) -> (f64, f64) {
        let (mut advance, mut slope) = (0.0, 0.0);
        for (square, w) in self.squares.iter().zip(self.offset.windows(2)) {
            let width = w[0] + w[1];
            let lateral = width * sigma;
            let along = (square - lateral * lateral).max(0.0).sqrt();
            advance += along;
            slope -= lateral * width / along;
        }
        (advance, slope)
    }

    /// The depth at which the links advance `total` along the carrier, for
    /// an advance at depth 1 of at most `total`: a safeguarded Newton
    /// iteration (the advance is concave and falls as the depth grows, so
    /// from the deep end Newton's steps never overshoot; a step that leaves
    /// the bracket, as at a link folded flat, bisects instead). About seven
    /// advances where a bisection to the same precision took forty.
    fn depth_for(&self, total: f64) -> f64 {
        let (mut lo, mut hi, mut sigma) = (0.0_f64, 1.0_f64, 1.0_f64);
        for _ in 0..64 {
            let (advance, slope) = self.advance_and_slope(sigma);
            let excess = advance - total;
            if excess > 0.0 {
                lo = sigma;
            } else {
                hi = sigma;
            }
            if excess.abs() <= 1e-13 * total || hi - lo <= 1e-13 {
                break;
            }
            let newton = sigma - excess / slope;
            if newton > lo && newton < hi {
                let moved = (newton - sigma).abs();
                sigma = newton;
                if moved <= 1e-13 {
                    break;
                }
            } else {
                sigma = 0.5 * (lo + hi);
            }
        }
        sigma
    }
}

/// The arm laid along `string` (the taut string whose corners are `taut`,
/// or a meander of it) in a zigzag (see [`lay_along`]).
fn zigzag_along(
    robot: &Robot,
    taut: &StringBends,
    shape: &mut ZigzagShape,
    string: &[Point],
    ccd_config: &CcdConfig,
    points: &mut Vec<Point>,
) -> Option<Vec<f64>> {
    let n = robot.dof();
    let cum = cumulative_lengths(string);
    let total = *cum.last()?;
    let reach = robot.reach();
    if string.len() < 2 || total.is_nan() || total <= 0.0 || total > reach {
        return None;
    }
    // The zigzag: joint k sits `h_k = ½ l_k f_k σ` to alternate sides of
    // the string, tapered to nothing over the first and last links (f_k),
    // so that the end effector comes straight onto the target and the base
    // leaves straight. Link k then advances `√(l_k² − (h_k + h_(k+1))²)`
    // along the string, and σ is chosen (`ZigzagShape::depth_for`: the
    // advance falls as σ grows) so that the links' advances add up to the string's
    // length: the zigzag takes up exactly the length the string does not
    // need.
    // The string's corners (arc length, how sharply it turns there): the
    // zigzag flattens near a sharp one, where the chain could not follow
    // its targets round the turn, by as much as the corner turns (so that a
    // corner the string has just caught changes the layout only a little);
    // it also tapers over the first and last links (`ZigzagShape`).
    let links = robot.links();
    if !shape.fit(robot, taut, total) {
        return None;
    }
    let shape = &*shape;
    let half = |k: usize, sigma: f64| shape.half(k, sigma);
    if shape.advance(1.0) > total {
        // Even the deepest zigzag leaves the arm too long for the string.
        return None;
    }
    let sigma = shape.depth_for(total);
    // The points, at arc lengths that only grow along the arm, each found
    // by walking on; the tangent is their segment's direction (by a
    // central difference on a segment of no length).
    let (mut behind, mut here, mut ahead) = (
        ArcWalker::new(string, &cum),
        ArcWalker::new(string, &cum),
        ArcWalker::new(string, &cum),
    );
    let h = 1e-6 * reach;
    let mut point_and_tangent = |s: f64| {
        let p = here.at(s);
        let t = here.direction().unwrap_or_else(|| {
            let d = ahead.at((s + h).min(total)) - behind.at((s - h).max(0.0));
            let len = d.norm();
            if len > 0.0 {
                d / len
            } else {
                Vector2::new(1.0, 0.0)
            }
        });
        (p, t)
    };
    // The chain pursues its targets with its own link lengths: joint k + 1
    // is link k's length from joint k toward target k + 1 (exact where the
    // string is straight).
    // (The joint points go into `points` as they are placed: the tip's
    // closing starts from them.)
    let mut q = Vec::with_capacity(n);
    let (mut p, mut heading, mut s) = (robot.base(), 0.0_f64, 0.0_f64);
    points.clear();
    points.push(p);
    for (k, (&l, advance)) in links.iter().zip(shape.link_advances(sigma)).enumerate() {
        s = (s + advance).min(total);
        let (on_string, t) = point_and_tangent(s);
        let side = if k % 2 == 0 { 1.0 } else { -1.0 };
        let target = on_string + Vector2::new(-t.y, t.x) * (side * half(k + 1, sigma));
        let d = target - p;
        let length = d.norm();
        let absolute = if length > 0.0 {
            d.y.atan2(d.x)
        } else {
            heading
        };
        q.push(wrap(absolute - heading));
        heading = absolute;
        // (Along d itself: its angle's sine and cosine, without computing
        // them.)
        p += if length > 0.0 {
            d * (l / length)
        } else {
            let (sn, cs) = absolute.sin_cos();
            Vector2::new(cs, sn) * l
        };
        points.push(p);
    }
    let goal = *string.last()?;
    (close_tip(robot, &mut q, goal, ccd_config, points) && robot.within_limits(&q)).then_some(q)
}

/// Closes the small gap between the laid arm's end effector and `target`:
/// damped least-squares steps over every joint (the gap is a fraction of a
/// link, so the correction spreads thinly and Gauss–Newton converges in a
/// few steps, where CCD crawls on a zigzag), then CCD if that stalls.
/// `points` holds the laid arm's joint points as placed (its forward
/// kinematics but for rounding). On success it holds the closed arm's:
/// those same points when the gap was closed already, else the forward
/// kinematics of the closed angles (also after CCD).
fn close_tip(
    robot: &Robot,
    q: &mut [f64],
    target: Point,
    ccd_config: &CcdConfig,
    points: &mut Vec<Point>,
) -> bool {
    let n = robot.dof();
    let tolerance = ccd_config.tolerance;
    for iteration in 0..12 {
        if iteration > 0 {
            robot.joint_points_into(q, points);
        }
        let tip = points[n];
        let e = target - tip;
        if e.norm() < tolerance {
            return true;
        }
        // J Jᵀ of the 2 × n Jacobian: column j is perp(tip − p_j).
        let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
        for p in &points[..n] {
            let r = tip - p;
            a += r.y * r.y;
            b -= r.x * r.y;
            c += r.x * r.x;
        }
        let damping = 1e-9 * (a + c);
        let (a, c) = (a + damping, c + damping);
        let det = a * c - b * b;
        if det.is_nan() || det <= 0.0 {
            break;
        }
        let w = Vector2::new((c * e.x - b * e.y) / det, (a * e.y - b * e.x) / det);
        for (x, p) in q.iter_mut().zip(&points[..n]) {
            let r = tip - p;
            *x = wrap(*x + (-r.y * w.x + r.x * w.y));
        }
    }
    let refine = CcdConfig {
        restarts: 0,
        ..*ccd_config
    };
    let closed = ccd(robot, target, q, &refine) < tolerance;
    robot.joint_points_into(q, points);
    closed
}

/// The arm laid along the taut string of `path` (a free path from the base
/// to a target), if that layout is free: a configuration at the target
/// that the backbone follower starts from (given with its string) without
/// laying it again or settling.
pub(crate) fn laid_on_path(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    path: &[Point],
    ccd_config: &CcdConfig,
) -> Option<LaidArm> {
    let obstacles = checker.obstacles();
    let corners = Corners::for_arm(robot, obstacles);
    let string = Backbone::of_shape(path, &corners, obstacles);
    let mut scratch = LayoutScratch::default();
    let angles = free_layout(robot, checker, &string.points, ccd_config, &mut scratch)?;
    Some(LaidArm { angles, string })
}

/// An arm laid along a taut string ([`laid_on_path`]): its configuration,
/// and the string.
pub(crate) struct LaidArm {
    pub(crate) angles: Vec<f64>,
    pub(crate) string: Backbone,
}

/// What one layout leaves for the next: buffers for the joint points, and
/// the last meander's samples.
#[derive(Default)]
struct LayoutScratch {
    points: Vec<Point>,
    meanders: MeanderCache,
}

/// The arm laid along `string` ([`lay_along`]) if that layout is free.
fn free_layout(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    string: &[Point],
    ccd_config: &CcdConfig,
    scratch: &mut LayoutScratch,
) -> Option<Vec<f64>> {
    // (`lay_along` leaves the laid arm's joint points in `points`, as
    // placed when the tip needed no closing: so the layout is free up to
    // rounding, and the certificate's advancement proves both ends.)
    let points = &mut scratch.points;
    lay_along(
        robot,
        checker,
        string,
        ccd_config,
        &mut scratch.meanders,
        points,
    )
    .filter(|_| !checker.collides(points))
}

/// Follows `path` (from the end effector's start to the goal) from the
/// start configuration `start` with the backbone: the certified chain as far
/// as it got and, if it stopped short, why (at once, with the start alone,
/// where the string the arm would end with is longer than the arm).
///
/// The start configuration need not lie along its own string (a start found
/// by inverse kinematics is bent its own way): the arm is first laid along
/// it, and `settle` connects the start to that layout (hgpp's repair). A
/// start laid along a string already ([`laid_on_path`]) comes with it as
/// `laid_along`, and starts there (laying it again moved it by no more
/// than the IK's tolerance, at the cost of a layout and a motion).
/// `settle` also carries the arm past a stretch of the path where no free
/// layout exists, to the first one beyond.
/// `stop` is asked before each step (the query's deadline, or a lower
/// class having succeeded meanwhile).
#[allow(clippy::too_many_arguments)]
pub(crate) fn follow_backbone(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    start: &[f64],
    laid_along: Option<&Backbone>,
    path: &[Point],
    ccd_config: &CcdConfig,
    stop: &dyn Fn() -> bool,
    settle: &mut dyn FnMut(&mut Chain, Vec<f64>) -> bool,
) -> (Chain, Option<BackboneFailure>) {
    let n = robot.dof();
    let link = robot.reach() / n as f64;
    let obstacles = checker.obstacles();
    let corners = Corners::for_arm(robot, obstacles);
    let mut chain = Chain::new(start.to_vec());
    let mut string = match laid_along {
        Some(string) => string.clone(),
        None => Backbone::of_shape(&robot.joint_points(start), &corners, obstacles),
    };
    // The string the arm would end with: longer than the arm means the
    // class is out of its reach, whatever the follower tries.
    let mut last = string.clone();
    for &p in path.iter().skip(1) {
        last.extend_to(p, &corners, obstacles);
    }
    if last.length() > robot.reach() {
        return (chain, Some(BackboneFailure::OutOfReach));
    }
    let mut scratch = LayoutScratch::default();
    // The start laid along its string, unless it nearly is already.
    if laid_along.is_none()
        && let Some(laid) = free_layout(robot, checker, &string.points, ccd_config, &mut scratch)
    {
        let moved = crate::cspace::metric::distance(robot, start, &laid);
        if moved > 1e-9 && !settle(&mut chain, laid) {
            return (chain, Some(BackboneFailure::Stuck));
        }
    }
    // The path itself pulled taut at the margin: the GPP's path runs through
    // free-link midpoints and may pass a corner closer than the zigzag's
    // half-width.
    let path = &Backbone::of_shape(path, &corners, obstacles).points;
    let cum = cumulative_lengths(path);
    let Some(&total) = cum.last() else {
        return (chain, None);
    };
    let (mut tau, mut step) = (0.0_f64, FIRST_STEP_LINKS * link);
    while tau < total {
        if stop() {
            return (chain, Some(BackboneFailure::Stopped));
        }
        if step < MIN_STEP_LINKS * link {
            // No free layout that certifies here, nor (`lay_ahead`) further
            // on: mostly the last stretch to a goal beside a wall or an
            // obstacle, where the arm's slack has no room to fold into.
            // The end effector is tracked along the rest of the path from
            // the arm as it is instead.
            let failure = track_rest(
                robot, checker, path, &cum, tau, ccd_config, stop, &mut chain,
            );
            return (chain, failure);
        }
        let next = (tau + step).min(total);
        // The string extended by the path's piece from tau to `to`.
        let extend = |to: f64| {
            let mut extended = string.clone();
            for (k, &c) in cum.iter().enumerate() {
                if c > tau && c < to {
                    extended.extend_to(path[k], &corners, obstacles);
                }
            }
            extended.extend_to(point_at(path, &cum, to), &corners, obstacles);
            extended
        };
        let extended = extend(next);
        if extended.length() > robot.reach() {
            return (chain, Some(BackboneFailure::OutOfReach));
        }
        let accepted = free_layout(robot, checker, &extended.points, ccd_config, &mut scratch);
        if accepted.is_none()
            && step <= link
            && let Some((to, ahead, q)) = lay_ahead(
                robot,
                checker,
                next,
                total,
                step,
                &extend,
                ccd_config,
                &mut scratch,
            )
            && settle(&mut chain, q)
        {
            // No free layout here, even a link on: mostly a string far too
            // short for the arm (its end near the base, which no zigzag or
            // meander folds into), or one that passes an obstacle too
            // closely; shorter steps would not change that. The first free
            // layout further on is reached by hgpp's repair instead (a third
            // of the 48-link trials that fell back now finish on the
            // workspace's guidance: docs/performance.md).
            string = ahead;
            tau = to;
            continue;
        }
        // (Both ends are free: the chain's last configuration, and the
        // layout just checked.)
        let certified = accepted.and_then(|q| {
            let certificate = certify_motion_between_free(robot, checker, chain.last(), &q);
            certificate.certified.then_some((q, certificate))
        });
        match certified {
            Some((q, certificate)) => {
                chain.push(q, certificate, Stage::Backbone);
                string = extended;
                tau = next;
                step = (step * 1.5).min(MAX_STEP_LINKS * link);
            }
            None => step *= 0.5,
        }
    }
    (chain, None)
}

/// Tracks the end effector along the rest of `path` (arc lengths `cum`)
/// from `from`, each step a damped least-squares move of every joint from
/// the chain's last configuration onto the next point (the least joint
/// motion that gets there, so the arm keeps its shape where it need not
/// change), kept when it is free and its motion certifies: steps of half a
/// link, grown by half up to [`TRACK_MAX_STEP_LINKS`] links after one that
/// certified, halved after one that did not. `None` once the chain ends
/// at the path's end; stuck when a step falls below the smallest allowed.
#[allow(clippy::too_many_arguments)]
fn track_rest(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    path: &[Point],
    cum: &[f64],
    from: f64,
    ccd_config: &CcdConfig,
    stop: &dyn Fn() -> bool,
    chain: &mut Chain,
) -> Option<BackboneFailure> {
    let link = robot.reach() / robot.dof() as f64;
    let Some(&total) = cum.last() else {
        return Some(BackboneFailure::Stuck);
    };
    let (mut at, mut step) = (from, 0.5 * link);
    // The joint points of the chain's last configuration, placed once for
    // every try from it.
    let mut last_points = robot.joint_points(chain.last());
    let mut points = Vec::with_capacity(robot.dof() + 1);
    while at < total {
        if stop() {
            return Some(BackboneFailure::Stopped);
        }
        if step < MIN_STEP_LINKS * link {
            return Some(BackboneFailure::Stuck);
        }
        let to = (at + step).min(total);
        let mut q = chain.last().to_vec();
        points.clone_from(&last_points);
        let free = close_tip(
            robot,
            &mut q,
            point_at(path, cum, to),
            ccd_config,
            &mut points,
        ) && robot.within_limits(&q)
            && !checker.collides(&points);
        // (Both ends are free: the chain's last configuration, and the one
        // just checked.)
        let certified = free
            .then(|| certify_motion_between_free(robot, checker, chain.last(), &q))
            .filter(|certificate| certificate.certified);
        match certified {
            Some(certificate) => {
                // (`close_tip` left the closed arm's joint points.)
                std::mem::swap(&mut last_points, &mut points);
                chain.push(q, certificate, Stage::Backbone);
                at = to;
                step = (step * 1.5).min(TRACK_MAX_STEP_LINKS * link);
            }
            None => step *= 0.5,
        }
    }
    None
}

/// The first free layout past `from` on the path, at steps doubling from
/// `step` (up to the path's end, `total`), `extend` giving the string at a
/// point of the path: where it is, its string, and the layout; `None` once
/// the string is longer than the arm.
#[allow(clippy::too_many_arguments)]
fn lay_ahead(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    from: f64,
    total: f64,
    step: f64,
    extend: &dyn Fn(f64) -> Backbone,
    ccd_config: &CcdConfig,
    scratch: &mut LayoutScratch,
) -> Option<(f64, Backbone, Vec<f64>)> {
    let mut ahead = step;
    let mut at = from;
    while at < total {
        ahead *= 2.0;
        at = (from + ahead).min(total);
        let string = extend(at);
        if string.length() > robot.reach() {
            return None;
        }
        if let Some(q) = free_layout(robot, checker, &string.points, ccd_config, scratch) {
            return Some((at, string, q));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::{Polygon, pt};

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
        Polygon::rectangle(x0, y0, x1, y1).unwrap()
    }

    /// A string pulled round a box: it wraps the two corners it must pass
    /// (their pegs, a margin out), and lets go of them when the end swings
    /// back.
    #[test]
    fn the_string_wraps_corners_it_must_pass_and_lets_go_of_the_others() {
        let obstacles = ObstacleSet::new(vec![rect(4.0, 0.0, 6.0, 5.0)]);
        let corners = Corners::new(&obstacles, 0.1);
        // Over the box's top from (0, 1) to (10, 1), through (5, 8).
        let mut s = Backbone::of_shape(&[pt(0.0, 1.0), pt(5.0, 8.0)], &corners, &obstacles);
        s.extend_to(pt(10.0, 1.0), &corners, &obstacles);
        assert_eq!(s.points.len(), 4, "{:?}", s.points);
        assert!((s.points[1] - pt(3.9, 5.1)).norm() < 1e-9, "{:?}", s.points);
        assert!((s.points[2] - pt(6.1, 5.1)).norm() < 1e-9, "{:?}", s.points);
        // The end swings back over the top and down the left: the right
        // corner is let go.
        s.extend_to(pt(5.0, 9.0), &corners, &obstacles);
        s.extend_to(pt(1.0, 9.0), &corners, &obstacles);
        assert_eq!(s.points.len(), 2, "{:?}", s.points);
        for w in s.points.windows(2) {
            assert!(!obstacles.segment_hits(&Segment::new(w[0], w[1])));
        }
    }

    /// The meanders of a follower's strings, one after another with the
    /// cache, are the meanders made from scratch, to the last bit, and
    /// a good share of their samples come from the cache: strings round the
    /// narrow-passage scene's obstacles, extended along a path into the
    /// passage and back out round the left block.
    #[test]
    fn a_meander_from_the_cache_is_the_meander_made_from_scratch() {
        let scene = scene::Scene::load(fixtures::scene_file("narrow-passage")).unwrap();
        let reach = scene.robot().reach();
        let robot = Robot::new(scene.robot().base(), vec![reach / 48.0; 48]).unwrap();
        let checker = CollisionChecker::for_robot(&scene, &robot, Default::default());
        let corners = Corners::for_arm(&robot, checker.obstacles());
        let path = [
            pt(24.0, 10.0),
            pt(26.0, 26.5),
            pt(35.0, 26.5),
            pt(45.0, 26.5),
            pt(28.0, 40.0),
            pt(21.0, 44.0),
            pt(10.0, 45.0),
            pt(8.0, 30.0),
        ];
        let mut string =
            Backbone::of_shape(&[robot.base(), path[0]], &corners, checker.obstacles());
        let mut cache = MeanderCache::default();
        // The meander of `points` with the cache, checked against the one
        // made from scratch: how many samples it reused, of how many.
        let check = |points: &[Point], cache: &mut MeanderCache| {
            let cached = Meander::new(&robot, &checker, points, cache);
            let mut scratch = MeanderCache::default();
            let fresh = Meander::new(&robot, &checker, points, &mut scratch);
            assert_eq!(fresh.reused, 0);
            assert_eq!(cached.samples.len(), fresh.samples.len());
            let bits = |&(p, n, w, r): &MeanderSample| [p.x, p.y, n.x, n.y, w, r].map(f64::to_bits);
            for (a, b) in cached.samples.iter().zip(fresh.samples) {
                assert_eq!(bits(a), bits(b), "along {points:?}");
            }
            (cached.reused, cached.samples.len())
        };
        let (mut reused, mut samples) = (0, 0);
        for w in path.windows(2) {
            for i in 1..=8 {
                let p = w[0] + (w[1] - w[0]) * (i as f64 / 8.0);
                string.extend_to(p, &corners, checker.obstacles());
                let (r, n) = check(&string.points, &mut cache);
                reused += r;
                samples += n;
            }
        }
        // Here half of them (4,254 of 8,514); a third is asked.
        assert!(3 * reused > samples, "{reused} of {samples} samples reused");
        // Strings the follower does not make: the same string again (every
        // vertex shared), a prefix of it, and a vertex repeated where the
        // prefix ends.
        let last = string.points.clone();
        assert!(last.len() >= 4, "{last:?}");
        let (again, _) = check(&last, &mut cache);
        assert!(again > 0);
        check(&last[..last.len() - 1], &mut cache);
        let mut repeated = last.clone();
        repeated.insert(2, last[2]);
        check(&last, &mut cache);
        check(&repeated, &mut cache);
    }

    /// The zigzag's depth from the safeguarded Newton iteration is the one
    /// a bisection finds, for equal links (which fold flat at depth 1,
    /// where the advance's slope is infinite) and unequal ones, shallow and
    /// deep, along a string with corners.
    #[test]
    fn the_zigzag_depth_is_the_one_a_bisection_finds() {
        let string = [pt(0.0, 0.0), pt(6.0, 0.0), pt(9.0, 4.0), pt(15.0, 4.0)];
        let bends = StringBends::new(&string).unwrap();
        for links in [
            vec![1.0; 48],
            (0..30).map(|k| 0.5 + 0.05 * k as f64).collect(),
        ] {
            let robot = Robot::new(pt(0.0, 0.0), links).unwrap();
            let mut shape = ZigzagShape::for_robot(&robot);
            for share in [0.3, 0.5, 0.7, 0.9, 0.99, 0.999] {
                let total = share * robot.reach();
                assert!(shape.fit(&robot, &bends, total));
                if shape.advance(1.0) > total {
                    continue;
                }
                let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if shape.advance(mid) > total {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let sigma = shape.depth_for(total);
                assert!(
                    (sigma - 0.5 * (lo + hi)).abs() < 1e-9,
                    "{share}: {sigma} against {lo}"
                );
                assert!(
                    (shape.advance(sigma) - total).abs() < 1e-9 * total,
                    "{share}"
                );
            }
        }
    }

    /// The taper fitted corner by corner is the one found station by
    /// station (each station folding in the corners within reach, as the
    /// layouts did before), to the last bit: for 10 to 60 links, corners
    /// near the ends and near each other, carriers shorter and longer than
    /// the string.
    #[test]
    fn the_taper_fitted_corner_by_corner_is_the_taper_found_station_by_station() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..300 {
            let n = rng.random_range(10..60_usize);
            let links: Vec<f64> = (0..n).map(|_| rng.random_range(0.5..1.5)).collect();
            let robot = Robot::new(pt(0.0, 0.0), links.clone()).unwrap();
            let corners = rng.random_range(0..6);
            let mut string = vec![pt(0.0, 0.0)];
            for _ in 0..=corners {
                let last = *string.last().unwrap();
                let (a, d) = (rng.random_range(-3.0..3.0_f64), rng.random_range(0.05..8.0));
                string.push(last + Vector2::new(a.cos(), a.sin()) * d);
            }
            let bends = StringBends::new(&string).unwrap();
            let total = bends.length * rng.random_range(0.2..1.5);
            let mut shape = ZigzagShape::for_robot(&robot);
            assert!(shape.fit(&robot, &bends, total));
            // Station by station.
            let scale = total / bends.length;
            let mean = robot.reach() / n as f64;
            let scaled: Vec<(f64, f64)> =
                bends.bends.iter().map(|&(at, d)| (at * scale, d)).collect();
            let (end_links, corner_links) = (
                TAPER_LINKS.min(n as f64 / 10.0),
                CORNER_LINKS.min(n as f64 / 10.0),
            );
            let reach = corner_links * mean;
            for k in 0..=n {
                let s = total * k as f64 / n as f64;
                let ends = (k.min(n - k) as f64 / end_links).min(1.0);
                let first = scaled.partition_point(|&(at, _)| at < s - reach);
                let f = scaled[first..]
                    .iter()
                    .take_while(|&&(at, _)| at <= s + reach)
                    .fold(ends, |f, &(at, depth)| {
                        let near = (1.0 - (s - at).abs() / reach).max(0.0);
                        f.min(1.0 - depth * near)
                    });
                let expected = if k == 0 || k == n {
                    0.0
                } else {
                    0.5 * links[k - 1].min(links[k]) * f
                };
                assert_eq!(
                    shape.offset[k], expected,
                    "n {n}, station {k} of {string:?}"
                );
            }
        }
    }
}
