//! Certified joint-space motions: a proof, not a sampled check, that the
//! straight interpolation between two configurations (each joint the shorter
//! way round) is collision-free for every t in [0, 1].
//!
//! The proof is conservative advancement. At the current t it takes, for
//! every link k, a lower bound `c_k` on its clearance (to the walls, to the
//! obstacles, and with self-collision on to every non-adjacent link), and an
//! upper bound on how fast any point of link k can move with t. The
//! straight interpolation turns every link's absolute heading at a constant
//! rate, so a point of link k moves no faster than the links' lengths times
//! their heading rates, summed up to k, for the whole motion (the heading
//! bound); and from the current t no faster than its exact velocity there
//! plus what its acceleration, which the same rates bound, adds over the
//! step (the velocity bound; see `SpeedBounds`). No point of link k can
//! then travel `c_k` within the longer of the two steps, so the motion is
//! free up to the earliest such step (for a pair of links j < k, the speed
//! of link k in link j's frame against their distance). It advances by
//! that step until it passes t = 1; if the step falls below [`MIN_STEP`]
//! (the motion grazes an obstacle) or more than [`MAX_STEPS`] are needed,
//! the motion is not certified.
//!
//! Clearances are taken in the collision checker's own terms: a joint within
//! `r + EPS` of a wall collides, a link within `r + EPS` of an obstacle
//! collides (r the link radius; the thin-link tests are fuzzy by a few EPS),
//! so the margins subtract `r + 4 EPS`. Non-finite angles are refused, and
//! the start is wrapped into one turn first.

use geometry::tolerance::EPS;
use geometry::{Point, Segment, Vector2};

use crate::chain_tree::ChainTree;
use crate::collision::{CollisionChecker, PAIRWISE_LINKS};
use scene::Robot;
use scene::wrap;

/// Steps of t below this mean the motion grazes an obstacle: not certified.
pub const MIN_STEP: f64 = 1e-5;
/// At most this many advancement steps per motion, per six joints (a long
/// chain's speed bound grows with its length, so its steps shrink: a
/// 30-link arm gets five times the budget of the paper's six-link one).
pub const MAX_STEPS: usize = 5_000;

/// The step budget of a motion of an arm of `dof` joints.
fn max_steps(dof: usize) -> usize {
    MAX_STEPS * dof.div_ceil(6).max(1)
}

/// The certificate of one joint-space motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionCertificate {
    /// Whether the whole motion is proven collision-free.
    pub certified: bool,
    /// The smallest clearance bound at the configurations where the
    /// advancement stopped (0 when one collides). Between them the arm may
    /// come closer, but by construction never to an obstacle.
    pub min_clearance: f64,
    /// Advancement steps taken.
    pub steps: usize,
}

/// Certifies the straight joint-space motion from `a` to `b`, each joint
/// as [`Robot::joint_step`] moves it: the shorter way round for a free joint,
/// the direct way for a limited one. A configuration beyond a limit is refused.
pub fn certify_motion(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    a: &[f64],
    b: &[f64],
) -> MotionCertificate {
    certify_probed(robot, checker, a, b, Probes::EndsAndInside)
}

/// [`certify_motion`] for a motion whose ends the caller has just found
/// free (a follower that laid its next configuration and checked it): only
/// the probe halfway is kept, the ends skipped. A motion is
/// certified exactly when [`certify_motion`] certifies it, with the same
/// certificate: the probes only find collisions sooner, and the
/// advancement proves the whole motion, ends included, whatever the caller
/// says of them (at a colliding end a bound's clearance is none, and a
/// bound of no clearance gives no step, even for links that do not turn:
/// `regression_a_self_crossing_start_whose_links_do_not_turn_is_refused_by_the_advancement`).
pub fn certify_motion_between_free(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    a: &[f64],
    b: &[f64],
) -> MotionCertificate {
    certify_probed(robot, checker, a, b, Probes::Halfway)
}

/// Where a motion is probed for a collision before the advancement.
#[derive(Clone, Copy)]
enum Probes {
    /// Both ends, and a quarter, half and three quarters of the way.
    EndsAndInside,
    /// Halfway only (the ends are known free).
    Halfway,
}

/// Refuses a motion out of the joint space or one that `probes` find
/// colliding, and advances over the rest.
fn certify_probed(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    a: &[f64],
    b: &[f64],
    probes: Probes,
) -> MotionCertificate {
    if !is_admissible(robot, a, b) {
        return REFUSED;
    }
    let mut motion = Interpolation::new(robot, a, b);
    let collides = match probes {
        Probes::EndsAndInside => motion.probes_collide(checker),
        Probes::Halfway => motion.probe_collides_halfway(checker),
    };
    if collides {
        return REFUSED;
    }
    advance(&mut motion, checker)
}

/// The certificate of a motion refused outright, or found to collide
/// before any advancement step.
const REFUSED: MotionCertificate = MotionCertificate {
    certified: false,
    min_clearance: 0.0,
    steps: 0,
};

/// Whether `a` and `b` are configurations of the arm: one finite angle per
/// joint, each within its limits (outside the joint space is no motion of
/// the arm; within it, the direct interpolation of limited joints stays
/// within their limits).
fn is_admissible(robot: &Robot, a: &[f64], b: &[f64]) -> bool {
    let n = robot.dof();
    if a.len() != n || b.len() != n || a.iter().chain(b).any(|x| !x.is_finite()) {
        return false;
    }
    robot.within_limits(a) && robot.within_limits(b)
}

/// The motion being certified, and the arm at its current t: the joint
/// angles there and the joint points (base first).
struct Interpolation<'r> {
    robot: &'r Robot,
    /// The start, wrapped into one turn.
    start: Vec<f64>,
    /// Each joint's step from the start to the end.
    deltas: Vec<f64>,
    angles: Vec<f64>,
    points: Vec<Point>,
}

impl<'r> Interpolation<'r> {
    /// The motion from `a` to `b`. One turn: huge angles would make the
    /// interpolated arm inexact (limited joints are within one turn
    /// already), so the start is wrapped first.
    fn new(robot: &'r Robot, a: &[f64], b: &[f64]) -> Self {
        let start: Vec<f64> = a.iter().map(|&x| wrap(x)).collect();
        let deltas = robot.joint_steps(&start, b);
        let angles = start.clone();
        Interpolation {
            robot,
            start,
            deltas,
            angles,
            points: Vec::with_capacity(robot.dof() + 1),
        }
    }

    /// Puts the arm at `t`.
    fn place(&mut self, t: f64) {
        self.place_links(t, self.robot.dof());
    }

    /// Puts the arm's first `links` links at `t` (`points` then holds
    /// `links + 1` points): a bound of link k needs no joint beyond k + 1.
    fn place_links(&mut self, t: f64, links: usize) {
        for ((x, &start), &d) in self.angles[..links]
            .iter_mut()
            .zip(&self.start)
            .zip(&self.deltas)
        {
            *x = start + t * d;
        }
        self.robot
            .joint_points_of_first(&self.angles[..links], &mut self.points);
    }

    /// Whether the arm collides at `t` (and leaves it there).
    fn collides_at(&mut self, t: f64, checker: &CollisionChecker<'_>) -> bool {
        self.place(t);
        checker.collides(&self.points)
    }

    /// Whether the arm collides at one of a few probes, or at the start;
    /// it is left at the start. A colliding end, or a colliding
    /// configuration halfway, is the common way to fail: a collision found
    /// is a proof of failure, and advancing toward it would take ever
    /// smaller steps. The start must be free (the probes did not look at
    /// it): from a free configuration no link can enter an obstacle without
    /// first closing its clearance, which the advancement forbids.
    fn probes_collide(&mut self, checker: &CollisionChecker<'_>) -> bool {
        [1.0, 0.5, 0.25, 0.75, 0.0]
            .into_iter()
            .any(|t| self.collides_at(t, checker))
    }

    /// Whether the arm collides halfway; it is left at the start. (Of the
    /// motions between free layouts that the three inner probes refused
    /// on the 48-link trials, the middle one found 525 of 599; the other
    /// two cost more on the motions that certify than the advancement
    /// spends finding the rest.)
    fn probe_collides_halfway(&mut self, checker: &CollisionChecker<'_>) -> bool {
        let collides = self.collides_at(0.5, checker);
        self.place(0.0);
        collides
    }
}

/// Conservative advancement of `motion` from its start, which is free, to
/// t = 1.
///
/// One bound per link (against walls and obstacles) and, with
/// self-collision, one per pair of non-adjacent links; each is proven free
/// up to its own `until`. A step goes to the earliest `until` and renews
/// only the bounds that end there: a link far from everything keeps its
/// long certificate while one near an obstacle takes small steps, so a
/// motion costs about one clearance per step, not one per link.
fn advance(motion: &mut Interpolation<'_>, checker: &CollisionChecker<'_>) -> MotionCertificate {
    let n = motion.robot.dof();
    let mut bounds = SpeedBounds::new(motion.robot, &motion.deltas);
    let clearances = Clearances::new(checker, n);
    let mut tree = clearances.self_by_tree.then(ChainTree::default);
    let mut until = vec![0.0_f64; clearances.count()];
    // A long arm's bound is renewed once half its step has passed, not only
    // when it ends: renewing early is sound (the new bound holds from t on), and it
    // keeps the bounds of a long arm in step, so that the arm is placed a
    // few times per motion, not once for each of its links' bounds.
    let mut halfway = vec![0.0_f64; clearances.count()];
    // (Short arms place the whole arm cheaply: they renew a bound only when
    // it ends, which costs fewer clearances.)
    let renewal = if n > PAIRWISE_LINKS { 0.5 } else { 1.0 };
    let mut min_clearance = f64::INFINITY;
    let mut t = 0.0_f64;
    let budget = max_steps(n);
    for steps in 1..=budget {
        // Only the links up to the last bound renewed here need placing.
        let links = halfway
            .iter()
            .enumerate()
            .filter(|&(_, &half)| half <= t)
            .map(|(b, _)| clearances.link_of(b) + 1)
            .max()
            .unwrap_or(0);
        if steps > 1 {
            motion.place_links(t, links);
        }
        if let Some(tree) = &mut tree {
            tree.build(&motion.points, links);
        }
        bounds.moved(&motion.points);
        let remaining = 1.0 - t;
        for (b, (end, half)) in until.iter_mut().zip(&mut halfway).enumerate() {
            if *half > t {
                continue;
            }
            let (c, step) = clearances.bound(b, &motion.points, &bounds, remaining, tree.as_ref());
            min_clearance = min_clearance.min(c);
            if step.is_nan() || step < MIN_STEP || c <= 0.0 {
                // The motion grazes an obstacle here (or the bound is lost).
                return MotionCertificate {
                    certified: false,
                    min_clearance,
                    steps,
                };
            }
            *end = t + step;
            // A bound that holds past the end is never renewed: renewing
            // it would prove nothing the motion needs. (Decided on the
            // stored end: `t + step` may round to 1 for a step just over
            // `remaining`, and such a bound must be renewed.)
            *half = if *end > 1.0 {
                f64::INFINITY
            } else {
                t + renewal * step
            };
        }
        let next = until.iter().fold(f64::INFINITY, |m, &u| m.min(u));
        if next > 1.0 {
            // No bound ends before t = 1 (strictly): free throughout.
            return MotionCertificate {
                certified: true,
                min_clearance,
                steps,
            };
        }
        t = next;
    }
    MotionCertificate {
        certified: false,
        min_clearance,
        steps: budget,
    }
}

/// The clearance bounds of one arm: bound `b < n` is link b's clearance to
/// the walls and obstacles (and, for arms longer than [`PAIRWISE_LINKS`]
/// with self-collision, to the links below it), bound `n + i` that of the
/// i-th pair of non-adjacent links (self-collision on shorter arms).
struct Clearances<'c, 'o> {
    checker: &'c CollisionChecker<'o>,
    /// Each link's margin: the checker's thin-link tests are fuzzy by a
    /// few EPS (inflated boxes, near-collinear touching), so each link's
    /// margin is its radius and 4 EPS.
    margins: Vec<f64>,
    /// The pairs of non-adjacent links (j, k), j < k, of a short arm with
    /// self-collision; none otherwise.
    pairs: Vec<(usize, usize)>,
    /// Whether each link's bound also covers the links `j ≤ k − 2` below
    /// it, through the tree of the links' boxes (long arms, self-collision).
    self_by_tree: bool,
    /// The widest link's radius (the tree's boxes are of bare segments).
    widest: f64,
}

impl<'c, 'o> Clearances<'c, 'o> {
    fn new(checker: &'c CollisionChecker<'o>, n: usize) -> Self {
        let margins = (0..n).map(|k| checker.link_radius(k) + 4.0 * EPS).collect();
        let self_collision = checker.options().self_collision;
        let self_by_tree = self_collision && n > PAIRWISE_LINKS;
        let pairs = if self_collision && !self_by_tree {
            (0..n)
                .flat_map(|j| (j + 2..n).map(move |k| (j, k)))
                .collect()
        } else {
            Vec::new()
        };
        Clearances {
            checker,
            margins,
            pairs,
            self_by_tree,
            widest: checker.max_link_radius(),
        }
    }

    /// How many bounds there are.
    fn count(&self) -> usize {
        self.margins.len() + self.pairs.len()
    }

    /// The highest link bound `b` looks at.
    fn link_of(&self, b: usize) -> usize {
        let n = self.margins.len();
        if b < n { b } else { self.pairs[b - n].1 }
    }

    /// Bound `b` at the configuration `points`, `remaining` of the motion
    /// before t = 1: a lower bound on the clearance, and the step of t it
    /// is proven free for. `tree` holds the links' boxes at `points` when
    /// `self_by_tree`.
    fn bound(
        &self,
        b: usize,
        points: &[Point],
        bounds: &SpeedBounds,
        remaining: f64,
        tree: Option<&ChainTree>,
    ) -> (f64, f64) {
        let n = self.margins.len();
        if b < n {
            self.link(b, points, bounds, remaining, tree)
        } else {
            let (j, k) = self.pairs[b - n];
            let c = self.pair_distance(j, k, points);
            (c, bounds.pair_step(j, k, points, c, remaining))
        }
    }

    /// Link k against the walls and the obstacles (and, with a tree, the
    /// links below it).
    fn link(
        &self,
        k: usize,
        points: &[Point],
        bounds: &SpeedBounds,
        remaining: f64,
        tree: Option<&ChainTree>,
    ) -> (f64, f64) {
        let ws = self.checker.workspace();
        let link = Segment::new(points[k], points[k + 1]);
        let margin = self.margins[k];
        // Walls: the workspace is convex, so a link whose end points are
        // inside (by its radius) is inside; both move no faster than the
        // link. (The base of link 0 is fixed, and a thin link's checker
        // tests only its far joint, so the near one counts only for
        // capsules.)
        let wall_of = |p: Point| p.x.min(p.y).min(ws.width - p.x).min(ws.height - p.y);
        let tip = points[k + 1];
        let wall = if margin > 4.0 * EPS {
            wall_of(tip).min(wall_of(points[k]))
        } else {
            wall_of(tip)
        };
        // Obstacles farther than this link can travel in the rest of the
        // motion, or than the nearest wall, need no exact distance (the
        // clearance is the least of the two).
        let reach = bounds.link_heading(k) * remaining + margin;
        let obstacle = self
            .checker
            .obstacles()
            .segment_clearance(&link, (reach + 1.0).min(wall));
        let clearance = wall.min(obstacle) - margin;
        let step = bounds.link_step(k, points, clearance, remaining);
        let Some(tree) = tree else {
            return (clearance, step);
        };
        // Links j ≤ k − 2 against link k, each pair by its own relative
        // speed (`SpeedBounds::pair_step`), the nearest in time found
        // through the tree: a node of links from `lo` on is no sooner than
        // its box distance at the fastest heading bound of its pairs, the
        // pair (lo, k)'s (it sums over the links between the two).
        let r_k = self.checker.link_radius(k);
        let slack = r_k + self.widest + EPS;
        let mut nearest = f64::INFINITY;
        let query = tree.link_box(k);
        // Pair steps beyond the rest of the motion change nothing, so the
        // search is capped just past it (a step of at least `remaining`
        // carries t past 1): nodes no sooner than that are not opened.
        // Every value below is a proven step and every floor at most the
        // values of its node, so the minimum stays a proven step. (Never
        // below `MIN_STEP`: the cap is returned where no pair is sooner,
        // and a step below it fails the motion.)
        let cap = step.min((remaining * (1.0 + 1e-6)).max(MIN_STEP));
        let pair_step = tree.min_below(
            k,
            &query,
            cap,
            &mut |lo, d| bounds.pair_floor(lo, k, d - slack),
            &mut |j| {
                let c = self.pair_distance(j, k, points);
                nearest = nearest.min(c);
                bounds.pair_step(j, k, points, c, remaining)
            },
        );
        (clearance.min(nearest), step.min(pair_step))
    }

    /// The clearance between links j < k.
    fn pair_distance(&self, j: usize, k: usize, points: &[Point]) -> f64 {
        geometry::segment_distance(
            &Segment::new(points[j], points[j + 1]),
            &Segment::new(points[k], points[k + 1]),
        ) - self.checker.link_radius(j)
            - self.checker.link_radius(k)
            - EPS
    }
}

/// The root h of `now · h + growth · h² / 2 = c`: the longest step over
/// which a point whose speed is `now`, and grows at most at `growth`,
/// travels at most `c`.
fn growing_step(now: f64, growth: f64, c: f64) -> f64 {
    if c <= 0.0 {
        // No clearance: no step, even for points at rest.
        0.0
    } else if growth > 0.0 {
        2.0 * c / (now + (now * now + 2.0 * growth * c).sqrt())
    } else if now > 0.0 {
        c / now
    } else {
        f64::INFINITY
    }
}

/// Rounding allowance of the bounds' sums (relative).
const SUM_SLACK: f64 = 1e-9;

/// The speed bounds of one motion, whose joints turn at the constant rates
/// `Δθ_i` (relative angles, so turning joint i turns everything beyond it
/// about joint point p_i).
///
/// **Heading bound** (for the whole motion): link j points along the
/// absolute heading `φ_j = θ_1 + … + θ_j`, which the straight joint-space
/// motion turns at the constant rate `Φ_j = Δθ_1 + … + Δθ_j`, signs
/// included. Joint point `p_k = base + Σ_{j<k} l_j (cos φ_j, sin φ_j)`
/// therefore moves at most at `V_k = Σ_{j<k} l_j |Φ_j|`, and every point of
/// link k at most at `V_(k+1)`, for the whole motion. It is never above the
/// lever-arm bound `Σ_{i ≤ k} |Δθ_i| R_ik` (`|Φ_j| ≤ Σ_{i ≤ j} |Δθ_i|`), and
/// where the joints turn against each other (a chain sliding along
/// itself, a zigzag opening) the headings barely turn and it is far below.
/// Two links j < k move relative to each other at most at
/// `Σ_{j ≤ m ≤ k} l_m |Φ_m|` (the difference of their points is a sum of
/// those links' vectors), `V_(k+1) − V_j`, which grows as j falls.
///
/// **Velocity bound** (from the current t, O(1) a bound after O(n) a
/// placement): the joint points' velocities there are exact,
/// `v_0 = 0`, `v_(m+1) = v_m + Φ_m · J(p_(m+1) − p_m)` (J the quarter turn),
/// and a point of a link moves affinely in the link's parameter, so the
/// fastest point of link k is one of its ends: `max(|v_k|, |v_(k+1)|)`. Its
/// acceleration is `−Σ l_m Φ_m² u(φ_m)`, at most `A_k = Σ_{m ≤ k} l_m Φ_m²`,
/// so over a step h its speed is at most `max(|v_k|, |v_(k+1)|) + h A_k`.
/// Relative to link j < k, in link j's frame (where link j stands still
/// and distances are the world's), a point P of link k moves at
/// `|v_P − v_(j+1) − Φ_j · J(P − p_(j+1))|`, again largest at an end of
/// link k, and accelerates at most at `Σ_{j < m ≤ k} l_m (Φ_m − Φ_j)²`.
/// Where the chain's shape changes little (sliding along itself, turning
/// rigidly about a joint) the exact velocities are far below every sum
/// of absolute rates. (It replaced a lever-arm bound over the distances
/// from every joint to every link, O(n²) a placement, which certified the
/// same 8,000 robustness plans with no step it made longer:
/// docs/performance.md.)
struct SpeedBounds {
    /// `heading[k] = V_(k+1) = Σ_{j ≤ k} l_j |Φ_j|` (with its rounding
    /// allowance): link k's speed for the whole motion.
    heading: Vec<f64>,
    /// `Φ_k`, signed.
    turn: Vec<f64>,
    /// `[k]`: `(Σ_{m < k} l_m Φ_m², Σ_{m < k} l_m Φ_m, Σ_{m < k} l_m)`, the
    /// prefix sums of the velocity bound's accelerations.
    sums: Vec<[f64; 3]>,
    /// The joint points' velocities at the current configuration (as many
    /// as it has points).
    velocity: Vec<Vector2<f64>>,
}

impl SpeedBounds {
    fn new(robot: &Robot, deltas: &[f64]) -> Self {
        let n = robot.dof();
        let mut heading = Vec::with_capacity(n);
        let mut turns = Vec::with_capacity(n);
        let mut sums = Vec::with_capacity(n + 1);
        let (mut turn, mut speed) = (0.0_f64, 0.0_f64);
        let mut sum = [0.0_f64; 3];
        sums.push(sum);
        for (&l, &d) in robot.links().iter().zip(deltas) {
            turn += d;
            speed += l * turn.abs();
            heading.push(speed * (1.0 + SUM_SLACK));
            turns.push(turn);
            sum = [sum[0] + l * turn * turn, sum[1] + l * turn, sum[2] + l];
            sums.push(sum);
        }
        SpeedBounds {
            heading,
            turn: turns,
            sums,
            velocity: Vec::with_capacity(n + 1),
        }
    }

    /// The arm moved to `points` (base first, as many links as were
    /// placed): the velocities are taken again.
    fn moved(&mut self, points: &[Point]) {
        self.velocity.clear();
        let mut v = Vector2::zeros();
        self.velocity.push(v);
        for (m, w) in points.windows(2).enumerate() {
            let r = w[1] - w[0];
            v += self.turn[m] * Vector2::new(-r.y, r.x);
            self.velocity.push(v);
        }
    }

    /// Link k's speed against the world over the whole motion.
    fn link_heading(&self, k: usize) -> f64 {
        self.heading[k]
    }

    /// The heading bound of links j < k relative to each other.
    fn pair_heading(&self, j: usize, k: usize) -> f64 {
        let below = if j == 0 { 0.0 } else { self.heading[j - 1] };
        (self.heading[k] - below) * (1.0 + SUM_SLACK)
    }

    /// The velocity bound of link k's points from joints i to k (see the
    /// type's notes): against the world (i = 0) or in the frame of link
    /// i − 1; their speed now and how fast it can grow, each with its
    /// rounding allowance.
    fn velocity_bound(&self, i: usize, k: usize, points: &[Point]) -> (f64, f64) {
        let v = &self.velocity;
        // The velocities are sums of up to k + 1 terms, each at most
        // l_m |Φ_m|: their rounding is far below this share of V_(k+1).
        let slack = SUM_SLACK * self.heading[k];
        let (a, b) = (self.sums[i], self.sums[k + 1]);
        if i == 0 {
            let now = v[k].norm().max(v[k + 1].norm());
            return (now + slack, b[0] * (1.0 + SUM_SLACK));
        }
        let j = i - 1;
        let phi = self.turn[j];
        let (o, vo) = (points[j + 1], v[j + 1]);
        let relative = |p: usize| {
            let r = points[p] - o;
            ((v[p] - vo) - phi * Vector2::new(-r.y, r.x)).norm() + SUM_SLACK * phi.abs() * r.norm()
        };
        let now = relative(k).max(relative(k + 1));
        // Σ_{j < m ≤ k} l_m (Φ_m − Φ_j)², expanded over the prefix sums;
        // the expansion cancels where the headings turn together, so its
        // allowance is a share of the terms' magnitudes.
        // The differences of prefix sums round at a share of the sums
        // themselves (`Σ l_m |Φ_m|` bounds every `|Σ l_m Φ_m|`).
        let (s2, s1, s0) = (b[0] - a[0], b[1] - a[1], b[2] - a[2]);
        let growth = s2 - 2.0 * phi * s1 + phi * phi * s0;
        let magnitude = b[0] + 2.0 * phi.abs() * self.heading[k] + phi * phi * b[2];
        (now + slack, growth.max(0.0) + SUM_SLACK * magnitude)
    }

    /// A step over which link k, against the world, travels less than `c`,
    /// `remaining` of the motion left.
    fn link_step(&self, k: usize, points: &[Point], c: f64, remaining: f64) -> f64 {
        self.step(0, k, self.link_heading(k), points, c, remaining)
    }

    /// A step over which links j < k approach each other by less than `c`.
    fn pair_step(&self, j: usize, k: usize, points: &[Point], c: f64, remaining: f64) -> f64 {
        self.step(j + 1, k, self.pair_heading(j, k), points, c, remaining)
    }

    /// A step no longer than that of any pair (j, k) with j ≥ `lo` whose
    /// clearance is at least `c` (`ChainTree::min_below`'s floor): the
    /// heading bound alone, which falls as j grows (the velocity bound
    /// need not).
    fn pair_floor(&self, lo: usize, k: usize, c: f64) -> f64 {
        heading_step(self.pair_heading(lo, k), c)
    }

    /// The longer of the steps that the heading and the velocity bounds of
    /// link k's points from joints i to k give for the clearance `c`: both
    /// are proven steps. The velocity bound is skipped where the heading
    /// bound carries past the rest of the motion (`remaining`).
    fn step(
        &self,
        i: usize,
        k: usize,
        heading: f64,
        points: &[Point],
        c: f64,
        remaining: f64,
    ) -> f64 {
        let step = heading_step(heading, c);
        if step > remaining {
            return step;
        }
        let (now, growth) = self.velocity_bound(i, k, points);
        step.max(growing_step(now, growth, c))
    }
}

/// The step over which points no faster than `heading` travel at most `c`.
fn heading_step(heading: f64, c: f64) -> f64 {
    if c <= 0.0 {
        // No clearance: no step, even for links that do not turn (whose
        // node of the chain tree must then be opened, not pruned).
        0.0
    } else if heading > 0.0 {
        c / heading
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::CollisionOptions;
    use geometry::{Polygon, Workspace, pt};
    use scene::Scene;

    fn checker_scene(obstacles: Vec<Polygon>, links: Vec<f64>) -> Scene {
        Scene::new(
            "certify",
            Workspace::new(40.0, 40.0),
            obstacles,
            Robot::new(pt(20.0, 20.0), links).unwrap(),
            None,
        )
        .unwrap()
    }

    /// A square world of side `side` with `obstacles`, and an arm of
    /// `links` on `base` with self-collision on (`limits` empty: every joint
    /// free).
    fn self_colliding_scene(
        side: f64,
        obstacles: Vec<Polygon>,
        base: geometry::Point,
        links: Vec<f64>,
        limits: Vec<f64>,
    ) -> Scene {
        Scene::new(
            "certify",
            Workspace::new(side, side),
            obstacles,
            Robot::builder(base, links)
                .self_collision(true)
                .joint_limits(limits)
                .build()
                .unwrap(),
            None,
        )
        .unwrap()
    }

    #[test]
    fn a_motion_in_empty_space_is_certified_in_few_steps() {
        let s = checker_scene(vec![], vec![5.0, 5.0, 5.0]);
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let cert = certify_motion(s.robot(), &c, &[0.0, 0.0, 0.0], &[1.0, -0.5, 0.5]);
        assert!(cert.certified, "{cert:?}");
        assert!(cert.steps < 10, "{cert:?}");
        assert!(cert.min_clearance > 1.0, "{cert:?}");
    }

    /// The velocity bounds against the motion itself: over random steps of
    /// random motions of 40-link chains (random shapes, zigzags, chains
    /// sliding along themselves, whose joints turn against each other, and
    /// straight chains flapping, at rest where the speed grows fastest), no
    /// point of a link moves farther than `now · h + growth · h² / 2`
    /// allows, nor faster than `now + growth · h`, against the world and
    /// relative to every non-adjacent link in that link's frame (a speed or
    /// growth understated by 40% fails it); and on the sliding
    /// chains the bound is far below the lever-arm bound at the same shape,
    /// `Σ_{m ≤ k} |Δθ_m| · max |P − p_m|` (the tightest sum of absolute
    /// rates, which an earlier bound took in O(n²) a placement).
    #[test]
    fn the_velocity_bounds_hold_over_a_step_and_see_a_sliding_chain_barely_move() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let n: usize = 40;
        let (mut velocity, mut lever) = (0.0, 0.0);
        for round in 0..40 {
            let links: Vec<f64> = (0..n).map(|_| rng.random_range(0.02..0.05)).collect();
            let robot = Robot::new(pt(0.0, 0.0), links).unwrap();
            let t0 = rng.random_range(0.0..0.7);
            let sliding = round % 4 == 2;
            let spread = rng.random_range(0.01..1.5);
            let (a, d): (Vec<f64>, Vec<f64>) = match round % 4 {
                0 => (
                    (0..n).map(|_| rng.random_range(-3.0..3.0)).collect(),
                    (0..n).map(|_| rng.random_range(-spread..spread)).collect(),
                ),
                1 => (
                    (0..n)
                        .map(|k| if k % 2 == 0 { 2.5 } else { -2.5 })
                        .collect(),
                    (0..n).map(|_| rng.random_range(-spread..spread)).collect(),
                ),
                2 => {
                    // Each joint takes over its predecessor's angle a
                    // little: the shape moves along itself.
                    let a: Vec<f64> = (0..n).map(|_| rng.random_range(-0.3..0.3)).collect();
                    let d = (0..n)
                        .map(|k| 0.2 * (if k == 0 { 0.0 } else { a[k - 1] } - a[k]))
                        .collect();
                    (a, d)
                }
                _ => {
                    // Flapping: straight at t0, the headings turning
                    // alternately ±ω, so the end effector is at rest there
                    // and accelerates as fast as the growth allows.
                    let d: Vec<f64> = (0..n)
                        .map(|k| match k {
                            0 => spread,
                            _ if k % 2 == 1 => -2.0 * spread,
                            _ => 2.0 * spread,
                        })
                        .collect();
                    (d.iter().map(|x| -t0 * x).collect(), d)
                }
            };
            let at = |t: f64| -> Vec<Point> {
                let q: Vec<f64> = a.iter().zip(&d).map(|(x, dx)| x + t * dx).collect();
                robot.joint_points(&q)
            };
            let local = |p: &[Point], t: f64, j: Option<usize>, k: usize, u: f64| -> Point {
                let x = p[k] + (p[k + 1] - p[k]) * u;
                let Some(j) = j else { return x };
                let heading: f64 = (0..=j).map(|i| a[i] + t * d[i]).sum();
                let (s, c) = heading.sin_cos();
                let v = x - p[j + 1];
                pt(c * v.x + s * v.y, -s * v.x + c * v.y)
            };
            let p0 = at(t0);
            let mut bounds = SpeedBounds::new(&robot, &d);
            bounds.moved(&p0);
            for k in 0..n {
                for j in std::iter::once(None).chain((0..k.saturating_sub(1)).map(Some)) {
                    let i = j.map_or(0, |j| j + 1);
                    let (now, growth) = bounds.velocity_bound(i, k, &p0);
                    if sliding && j.is_none() {
                        velocity += now;
                        lever += (0..=k)
                            .map(|m| {
                                let far = (p0[k] - p0[m]).norm().max((p0[k + 1] - p0[m]).norm());
                                d[m].abs() * far
                            })
                            .sum::<f64>();
                    }
                    for h in [1e-4, 1e-3, 1e-2, 0.03, 0.1, 0.3] {
                        let p1 = at(t0 + h);
                        let allowed = now * h + growth * h * h / 2.0;
                        for u in [0.0, 0.3, 0.7, 1.0] {
                            let moved =
                                (local(&p1, t0 + h, j, k, u) - local(&p0, t0, j, k, u)).norm();
                            assert!(
                                moved <= allowed + 1e-12,
                                "link {k} against {j:?}: moved {moved} > {allowed} in {h}"
                            );
                            // The speed itself, by central differences,
                            // within `now + growth · h` (a test of the
                            // growth that chords, well inside their
                            // allowance, would not be).
                            let dt = 1e-6;
                            let (ahead, behind) = (at(t0 + h + dt), at(t0 + h - dt));
                            let speed = (local(&ahead, t0 + h + dt, j, k, u)
                                - local(&behind, t0 + h - dt, j, k, u))
                            .norm()
                                / (2.0 * dt);
                            assert!(
                                speed <= now + growth * h + 1e-6,
                                "link {k} against {j:?}: speed {speed} > {} at {h}",
                                now + growth * h
                            );
                        }
                    }
                }
            }
        }
        assert!(velocity < 0.25 * lever, "{velocity} against {lever}");
    }

    /// Regression: the self-clearance search of a long arm was capped at
    /// the rest of the motion, and returns its cap where no pair is
    /// sooner; a renewal within `MIN_STEP` of the end then "grazed" and
    /// failed a free motion. A free 30-link arm with self-collision, its
    /// bounds renewed with a hair of the motion left, gets a step that
    /// carries it past the end.
    #[test]
    fn regression_a_long_arm_renewed_just_short_of_the_end_is_not_failed_by_the_search_cap() {
        let n = 30;
        let s = checker_scene(vec![], vec![0.5; n]);
        let c = CollisionChecker::new(
            &s,
            CollisionOptions {
                self_collision: true,
                ..CollisionOptions::default()
            },
        );
        let a = vec![0.02; n];
        let d = vec![1e-3; n];
        let points = s.robot().joint_points(&a);
        let clearances = Clearances::new(&c, n);
        assert!(clearances.self_by_tree, "the premise: a tree's search");
        let mut bounds = SpeedBounds::new(s.robot(), &d);
        bounds.moved(&points);
        let mut tree = ChainTree::default();
        tree.build(&points, n);
        for remaining in [1e-7, 1e-12, 0.0] {
            for k in 2..n {
                let (clearance, step) =
                    clearances.link(k, &points, &bounds, remaining, Some(&tree));
                assert!(clearance > 0.0);
                assert!(
                    step >= MIN_STEP && step > remaining,
                    "link {k}, {remaining} left: step {step}"
                );
            }
        }
    }

    /// The heading bounds against the motion itself: over random steps of
    /// random motions of 100-link
    /// chains (random shapes and zigzags, joints turning with or against
    /// each other), no point of a link moves farther than `V_(k+1) · h`, and
    /// the distance between two points of links j < k changes by at most
    /// `(V_(k+1) − V_j) · h`.
    #[test]
    fn the_heading_speed_bounds_hold_for_chains_of_a_hundred_links() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let n: usize = 100;
        for round in 0..20 {
            let links: Vec<f64> = (0..n).map(|_| rng.random_range(0.005..0.02)).collect();
            let robot = Robot::new(pt(0.0, 0.0), links).unwrap();
            let a: Vec<f64> = (0..n)
                .map(|k| match round % 3 {
                    0 => rng.random_range(-3.0..3.0),
                    1 => {
                        if k % 2 == 0 {
                            1.2
                        } else {
                            -1.2
                        }
                    }
                    _ => rng.random_range(-0.1..0.1),
                })
                .collect();
            let spread = rng.random_range(0.001..0.5);
            // Joints turning against each other (alternating) or at random.
            let d: Vec<f64> = (0..n)
                .map(|k| {
                    if round % 2 == 0 {
                        if k % 2 == 0 { spread } else { -spread }
                    } else {
                        rng.random_range(-spread..spread)
                    }
                })
                .collect();
            let at = |t: f64| -> Vec<Point> {
                let q: Vec<f64> = a.iter().zip(&d).map(|(x, dx)| x + t * dx).collect();
                robot.joint_points(&q)
            };
            let bounds = SpeedBounds::new(&robot, &d);
            let t0 = rng.random_range(0.0..0.7);
            let p0 = at(t0);
            let point = |p: &[Point], k: usize, u: f64| p[k] + (p[k + 1] - p[k]) * u;
            for h in [1e-3, 1e-2, 0.1, 0.3] {
                let p1 = at(t0 + h);
                for k in (0..n).step_by(7) {
                    let v = bounds.link_heading(k);
                    for u in [0.0, 0.5, 1.0] {
                        let moved = (point(&p1, k, u) - point(&p0, k, u)).norm();
                        assert!(moved <= v * h + 1e-12, "link {k}: {moved} > {}", v * h);
                    }
                    for j in (0..k.saturating_sub(1)).step_by(5) {
                        let w = bounds.pair_heading(j, k);
                        for (u, x) in [(0.0, 1.0), (0.5, 0.5), (1.0, 0.0)] {
                            let before = (point(&p0, k, u) - point(&p0, j, x)).norm();
                            let after = (point(&p1, k, u) - point(&p1, j, x)).norm();
                            assert!(
                                (after - before).abs() <= w * h + 1e-12,
                                "links {j}, {k}: {} > {}",
                                (after - before).abs(),
                                w * h
                            );
                        }
                    }
                }
            }
        }
    }

    /// Long arms in a narrow channel, self-collision on: every motion the
    /// certificate proves is free at 2,000 sampled configurations by the
    /// checker; and a zigzag opening (joints turning against each other,
    /// which the heading bound sees barely move the links) certifies in few
    /// steps at 300 links.
    #[test]
    fn certified_long_arm_motions_are_free_when_sampled_densely() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for n in [40_usize, 300] {
            let l = 1.0 / n as f64;
            // A channel 4 links high along the floor of a 1.25 box.
            let roof = Polygon::rectangle(0.0, 4.0 * l, 1.25, 1.25).unwrap();
            let s = self_colliding_scene(1.25, vec![roof], pt(1e-3, 2.0 * l), vec![l; n], vec![]);
            let c = CollisionChecker::for_robot(&s, s.robot(), CollisionOptions::default());
            let zigzag = |amp: f64| -> Vec<f64> {
                (0..n)
                    .map(|k| match k {
                        0 => amp / 2.0,
                        _ if k % 2 == 1 => -amp,
                        _ => amp,
                    })
                    .collect()
            };
            let a = zigzag(0.2);
            let b = zigzag(0.3);
            assert!(!c.collides(&s.robot().joint_points(&a)));
            assert!(!c.collides(&s.robot().joint_points(&b)));
            let cert = certify_motion(s.robot(), &c, &a, &b);
            assert!(cert.certified, "n {n}: {cert:?}");
            assert!(cert.steps < 50, "n {n}: {cert:?}");
            // Random small motions from the zigzag: whatever is certified
            // is free when sampled.
            let mut certified = 0;
            for _ in 0..30 {
                let spread = rng.random_range(0.05..2.0) / n as f64;
                let q: Vec<f64> = a
                    .iter()
                    .map(|x| x + rng.random_range(-spread..spread))
                    .collect();
                if !certify_motion(s.robot(), &c, &a, &q).certified {
                    continue;
                }
                certified += 1;
                for i in 0..=2000 {
                    let t = i as f64 / 2000.0;
                    let m: Vec<f64> = a.iter().zip(&q).map(|(x, y)| x + t * (y - x)).collect();
                    assert!(!c.collides(&s.robot().joint_points(&m)), "n {n}, t {t}");
                }
            }
            assert!(certified > 0, "n {n}: some random motion certifies");
        }
    }

    /// A folded 30-link arm in an empty world moving a little: certified in
    /// far fewer steps than the straight-arm bounds needed.
    #[test]
    fn a_folded_long_arm_certifies_in_few_steps() {
        let n = 30;
        let s = Scene::new(
            "folded",
            Workspace::new(40.0, 40.0),
            vec![],
            Robot::new(pt(20.0, 20.0), vec![0.5; n]).unwrap(),
            None,
        )
        .unwrap();
        let c = CollisionChecker::new(
            &s,
            CollisionOptions {
                self_collision: true,
                ..CollisionOptions::default()
            },
        );
        // A zigzag: alternate links nearly fold back.
        let a: Vec<f64> = (0..n)
            .map(|k| if k % 2 == 0 { 2.6 } else { -2.6 })
            .collect();
        let b: Vec<f64> = a.iter().map(|x| x + 0.05).collect();
        let cert = certify_motion(s.robot(), &c, &a, &b);
        assert!(cert.certified, "{cert:?}");
        // 83 steps with the straight-arm bounds alone, 16 with the shape
        // bounds the velocity bound replaced, 2 with it.
        assert!(cert.steps <= 4, "{cert:?}");
    }

    #[test]
    fn a_motion_between_identical_configurations_is_certified_at_once() {
        let s = checker_scene(vec![], vec![5.0, 5.0]);
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let cert = certify_motion(s.robot(), &c, &[0.3, 0.2], &[0.3, 0.2]);
        assert_eq!((cert.certified, cert.steps), (true, 1));
    }

    /// A speck of 0.05 that only the last 0.05 of the arm passes, between
    /// two free configurations 10° apart: the arm covers it for 0.29°, so a
    /// check every 1° (or 0.5°) misses it; the certificate does not.
    #[test]
    fn regression_a_speck_between_one_degree_samples_is_caught_by_the_certificate() {
        // At radius 9.98 and 0.25° from the base at (20, 20).
        let (r, phi) = (9.98_f64, 0.25_f64.to_radians());
        let (cx, cy) = (20.0 + r * phi.cos(), 20.0 + r * phi.sin());
        let speck = Polygon::rectangle(cx - 0.025, cy - 0.025, cx + 0.025, cy + 0.025).unwrap();
        let s = checker_scene(vec![speck], vec![10.0]);
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let (a, b) = ([0.0], [10.0_f64.to_radians()]);
        let sampled = |step_deg: f64| {
            crate::motion::motion_is_free(s.robot(), &c, &a, &b, step_deg.to_radians())
        };
        assert!(
            sampled(1.0) && sampled(0.5),
            "the samples should miss the speck"
        );
        assert!(!sampled(0.05), "a fine check sees it");
        let cert = certify_motion(s.robot(), &c, &a, &b);
        assert!(!cert.certified, "{cert:?}");
    }

    /// A sliver obstacle that the arm sweeps across between two
    /// configurations, both free: the certificate refuses the motion.
    #[test]
    fn a_motion_through_an_obstacle_between_free_ends_is_not_certified() {
        // Link of length 10 from (20, 20); the sliver stands at x in [27, 27.01]
        // above y = 21, which the tip crosses when rotating from -30° to 60°.
        let sliver = Polygon::rectangle(27.0, 21.0, 27.01, 40.0 - 1.0).unwrap();
        let s = checker_scene(vec![sliver], vec![10.0]);
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        let (a, b) = ([(-30.0f64).to_radians()], [60.0f64.to_radians()]);
        assert!(!c.collides(&s.robot().joint_points(&a)));
        assert!(!c.collides(&s.robot().joint_points(&b)));
        let cert = certify_motion(s.robot(), &c, &a, &b);
        assert!(!cert.certified, "{cert:?}");
    }

    #[test]
    fn regression_non_finite_angles_are_never_certified() {
        let s = checker_scene(vec![], vec![5.0, 5.0]);
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        for (a, b) in [
            ([f64::NAN, 0.0], [0.0, 0.0]),
            ([0.0, 0.0], [0.0, f64::NAN]),
            ([0.0, 0.0], [f64::INFINITY, 0.0]),
        ] {
            assert!(!certify_motion(s.robot(), &c, &a, &b).certified);
        }
    }

    /// A thin link whose tip passes within a few EPS of an obstacle corner,
    /// where the checker's thin-link tests (inflated boxes) already report a
    /// collision: a certified motion never has a sampled configuration the
    /// checker calls colliding.
    #[test]
    fn regression_certified_motions_agree_with_the_checker_at_eps_scale() {
        let eps = geometry::tolerance::EPS;
        let corner = pt(10.0, 10.0);
        let square = Polygon::rectangle(10.0, 10.0, 12.0, 12.0).unwrap();
        let diagonal = std::f64::consts::FRAC_PI_4;
        let base = corner - geometry::Vector2::new(1.0, 1.0) * ((10.0 + 1.28 * eps) / 2f64.sqrt());
        let s = Scene::new(
            "corner",
            Workspace::new(40.0, 40.0),
            vec![square],
            Robot::new(base, vec![10.0]).unwrap(),
            None,
        )
        .unwrap();
        let c = CollisionChecker::new(&s, CollisionOptions::default());
        for k in 0..200 {
            let (da, db) = (k as f64 * 1.3e-11 - 1.1e-9, 1.0e-9 - k as f64 * 0.7e-11);
            let (a, b) = ([diagonal + da], [diagonal + db]);
            if certify_motion(s.robot(), &c, &a, &b).certified {
                for i in 0..=100 {
                    let q = [a[0] + (b[0] - a[0]) * i as f64 / 100.0];
                    assert!(
                        !c.collides(&s.robot().joint_points(&q)),
                        "motion {k}, sample {i}"
                    );
                }
            }
        }
    }

    /// Skipping the probes at the ends changes no verdict: over random
    /// motions of 6- and 40-link arms among obstacles (self-collision on),
    /// many of them with an end in collision, `certify_motion_between_free`
    /// certifies exactly the motions `certify_motion` certifies, with the
    /// same certificate, and never one with a colliding end.
    #[test]
    fn skipping_the_end_probes_changes_no_verdict_even_for_colliding_ends() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for n in [6_usize, 40] {
            let obstacles = vec![
                Polygon::rectangle(26.0, 18.0, 30.0, 30.0).unwrap(),
                Polygon::rectangle(8.0, 6.0, 14.0, 12.0).unwrap(),
            ];
            let links = vec![12.0 / n as f64; n];
            let s = self_colliding_scene(40.0, obstacles, pt(20.0, 20.0), links, vec![]);
            let c = CollisionChecker::for_robot(&s, s.robot(), CollisionOptions::default());
            let (mut certified, mut colliding_ends) = (0, 0);
            for _ in 0..400 {
                let a: Vec<f64> = (0..n).map(|_| rng.random_range(-0.6..0.6)).collect();
                let b: Vec<f64> = a.iter().map(|x| x + rng.random_range(-0.3..0.3)).collect();
                let full = certify_motion(s.robot(), &c, &a, &b);
                let skipped = certify_motion_between_free(s.robot(), &c, &a, &b);
                assert_eq!(full.certified, skipped.certified, "n {n}: {a:?} → {b:?}");
                let ends_collide = c.collides(&s.robot().joint_points(&a))
                    || c.collides(&s.robot().joint_points(&b));
                if ends_collide {
                    colliding_ends += 1;
                    assert!(!skipped.certified, "n {n}: a colliding end certified");
                }
                if skipped.certified {
                    certified += 1;
                    assert_eq!(full, skipped, "n {n}");
                }
            }
            assert!(
                certified > 20 && colliding_ends > 20,
                "n {n}: {certified} certified, {colliding_ends} with a colliding end"
            );
        }
    }

    /// The advancement alone refuses a self-crossing start of a long arm
    /// (the bounds through the chain tree, with no probe), even where the
    /// crossing links keep their headings: the chain's first joint turns
    /// and its second turns back, so links 1 to 29 only translate, and a
    /// node of them has no relative heading at all. (Its floor was
    /// infinite whatever the clearance, so the node was never opened and
    /// the crossing never seen: the probes alone had refused such a
    /// motion.)
    #[test]
    fn regression_a_self_crossing_start_whose_links_do_not_turn_is_refused_by_the_advancement() {
        let n = 30;
        // (Limited joints step by b − a exactly, so the first two joints'
        // turns cancel exactly beyond them.)
        let s = self_colliding_scene(40.0, vec![], pt(10.0, 20.0), vec![1.0; n], vec![3.0; n]);
        let c = CollisionChecker::for_robot(&s, s.robot(), CollisionOptions::default());
        // Ten links right, four up and back at 150°, the rest straight
        // down: link 16 crosses link 6.
        let mut a = vec![0.0; n];
        a[10] = 150_f64.to_radians();
        a[14] = 120_f64.to_radians();
        let mut b = a.clone();
        b[0] += 0.3;
        b[1] -= 0.3;
        assert!(
            c.collides(&s.robot().joint_points(&a)),
            "the premise: a crossing"
        );
        assert!(
            Clearances::new(&c, n).self_by_tree,
            "the premise: a tree's search"
        );
        let mut motion = Interpolation::new(s.robot(), &a, &b);
        motion.place(0.0);
        let certificate = advance(&mut motion, &c);
        assert!(!certificate.certified, "{certificate:?}");
        assert!(!certify_motion_between_free(s.robot(), &c, &a, &b).certified);
    }
}
