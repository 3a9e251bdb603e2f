//! Proofs that a query has no collision-free motion: when one is found, no
//! planner can solve the query, however long it runs.
//!
//! The cheapest ([`geodesic_from_base`]): a start or goal farther round the
//! obstacles from the base than the arm's reach. Then the cell map:
//!
//! The proof looks at the arm's first two joints only. Every valid
//! configuration keeps links 1 and 2 out of the obstacles and inside the
//! workspace, and the links beyond joint 2 form a free polyline from joint
//! 2's far end `p2` to the end effector, so the shortest way round the
//! obstacles from `p2` to the end effector is at most their length. Cut the
//! torus of (θ1, θ2) into an N × N grid and mark a cell *excluded* when some
//! point of link 1 or 2, at the cell's centre, is inside an obstacle (or
//! outside the workspace) by more than that point can move within the cell:
//! then every configuration of the cell collides. A continuous motion passes
//! through a chain of cells that touch (edge or corner), none excluded. A
//! cell can hold the start only if a point within `p2`'s reach over the cell
//! is close enough to the start round the obstacles
//! ([`geometry::GeodesicField`]), and likewise the goal. If no connected set
//! of non-excluded cells holds both a start cell and a goal cell, there is
//! no motion.
//!
//! Everything errs toward "possible": other links, thickness, joint limits
//! and self-collision are ignored (they only remove configurations), so a
//! proof is sound for every arm the query could use; a query that is not
//! proven infeasible may still be.

use geometry::{GeodesicField, Point, Vector2};

use scene::wrap;
use scene::{Query, Robot, Scene};

/// Cells per joint of the default grid: a cell is 1.4° wide.
pub const DEFAULT_GRID: usize = 512;

/// A proof that a query has no motion, and its figures.
#[derive(Clone, Debug, PartialEq)]
pub struct InfeasibilityProof {
    /// Cells per joint.
    pub grid: usize,
    /// Cells not excluded (some configuration in them may be free).
    pub open_cells: usize,
    /// Connected sets of open cells.
    pub components: usize,
    /// Open cells that may hold the start configuration.
    pub start_cells: usize,
    /// Open cells that may hold a goal configuration.
    pub goal_cells: usize,
}

/// Where along a link its points are sampled for the exclusion test.
const SAMPLES: [f64; 5] = [0.2, 0.4, 0.6, 0.8, 1.0];

/// Tries to prove that `query` (from `start`, a configuration, when given;
/// else from any configuration reaching `query.start`) has no collision-free
/// motion for `robot` in `scene`, on a `grid` × `grid` decomposition of the
/// first two joints, the end effector reaching the start and the goal within
/// `tolerance` (the loosest the caller accepts). `None` when no proof is
/// found (the query may well be feasible), when the arm has fewer than two
/// links, when its base is not free and strictly inside the workspace, or
/// when an obstacle is not convex (the distance bound needs convex
/// obstacles).
pub fn prove_infeasible(
    scene: &Scene,
    robot: &Robot,
    query: &Query,
    start: Option<&[f64]>,
    grid: usize,
    tolerance: f64,
) -> Option<InfeasibilityProof> {
    prove_lazily(&Decomposition::new(
        scene, robot, query, start, grid, tolerance,
    )?)
}

/// Obstacle corners up to which [`geodesic_from_base`] builds its field:
/// the corner graph is dense (corners² × obstacles segment tests), a few
/// milliseconds at this size and microseconds on the paper's scenes.
pub const GEODESIC_MAX_CORNERS: usize = 256;

/// A lower bound on how far round the obstacles `point` (any point within
/// `tolerance` of it) is from `base`; `None` when no bound is made: an
/// obstacle is not convex, or the scene has more than
/// [`GEODESIC_MAX_CORNERS`] corners.
///
/// Every link of an arm lies in free space, so its whole chain is a free
/// polyline from the base to the end effector, no longer than its reach:
/// a point whose bound exceeds the reach is one no configuration reaches,
/// and a query with that start or goal has no motion, whatever the
/// thickness, limits or self-collision of the arm (the cheapest proof of
/// infeasibility, tried before any inverse kinematics).
pub fn geodesic_from_base(scene: &Scene, base: Point, point: Point, tolerance: f64) -> Option<f64> {
    let polygons = scene.obstacles().polygons();
    let corners: usize = polygons.iter().map(|p| p.vertices().len()).sum();
    if corners > GEODESIC_MAX_CORNERS {
        return None;
    }
    GeodesicField::bound_between(polygons, point, tolerance, base)
}

/// The cell of a `grid` × `grid` decomposition that holds (θ1, θ2), as
/// `i * grid + j`.
fn cell_of(grid: usize, t1: f64, t2: f64) -> usize {
    let cell = std::f64::consts::TAU / grid as f64;
    let index = |a: f64| (((wrap(a) + std::f64::consts::PI) / cell).floor() as usize).min(grid - 1);
    index(t1) * grid + index(t2)
}

/// Whether what a search already found rules out the proof on a `grid` ×
/// `grid` decomposition, so that it need not be tried: `start_side` holds
/// the first two joint angles of free configurations that certified
/// motions join to the start (or to configurations that may hold it),
/// `goal_side` those of free configurations joined to goal configurations.
///
/// A free configuration's cell is open (an excluded cell holds none), and a
/// free motion's first two joints pass through open cells that touch, so
/// every start-side cell lies in a connected set that holds a start cell,
/// and every goal-side cell in one that holds a goal cell. When a goal-side
/// cell is a start-side cell or touches one (edge or corner, on the torus),
/// one connected set holds both, and the proof fails. The check costs
/// microseconds against the proof's milliseconds; a failed search on the
/// narrow-passage scene rules the proof out in most of its unsolved trials
/// (docs/performance.md).
pub fn proof_ruled_out(
    grid: usize,
    start_side: impl IntoIterator<Item = (f64, f64)>,
    goal_side: impl IntoIterator<Item = (f64, f64)>,
) -> bool {
    if grid < 4 {
        return false;
    }
    let mut reached = vec![false; grid * grid];
    let mut any = false;
    for (t1, t2) in start_side {
        reached[cell_of(grid, t1, t2)] = true;
        any = true;
    }
    if !any {
        return false;
    }
    goal_side.into_iter().any(|(t1, t2)| {
        let k = cell_of(grid, t1, t2);
        let (i, j) = (k / grid, k % grid);
        [grid - 1, 0, 1].iter().any(|di| {
            [grid - 1, 0, 1]
                .iter()
                .any(|dj| reached[((i + di) % grid) * grid + (j + dj) % grid])
        })
    })
}

/// What the decomposition says of one cell of the first two joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cell {
    /// Every configuration in it collides.
    Excluded,
    /// Some configuration in it may be free.
    Open {
        /// Its connected set of open cells.
        component: usize,
        /// Whether it may hold the start configuration.
        start: bool,
        /// Whether it may hold a goal configuration.
        goal: bool,
    },
}

/// The decomposition of a query's first two joints: `cells[i * grid + j]`
/// is the cell of θ1 in the i-th and θ2 in the j-th interval of [−π, π).
#[derive(Clone, Debug, PartialEq)]
pub struct CellMap {
    /// Cells per joint.
    pub grid: usize,
    /// The cells, θ1-major.
    pub cells: Vec<Cell>,
    /// Connected sets of open cells.
    pub components: usize,
}

impl CellMap {
    /// The proof the map gives: `Some` when no connected set of open cells
    /// holds both a start and a goal cell.
    pub fn proof(&self) -> Option<InfeasibilityProof> {
        let mut has = vec![(false, false); self.components];
        let (mut open, mut starts, mut goals) = (0, 0, 0);
        for cell in &self.cells {
            if let Cell::Open {
                component,
                start,
                goal,
            } = *cell
            {
                open += 1;
                starts += usize::from(start);
                goals += usize::from(goal);
                has[component].0 |= start;
                has[component].1 |= goal;
            }
        }
        has.iter()
            .all(|&(s, g)| !(s && g))
            .then_some(InfeasibilityProof {
                grid: self.grid,
                open_cells: open,
                components: self.components,
                start_cells: starts,
                goal_cells: goals,
            })
    }
}

/// The cell decomposition behind [`prove_infeasible`], for pictures and for
/// callers that want more than the verdict; `None` as there.
pub fn cell_map(
    scene: &Scene,
    robot: &Robot,
    query: &Query,
    start: Option<&[f64]>,
    grid: usize,
    tolerance: f64,
) -> Option<CellMap> {
    Some(Decomposition::new(scene, robot, query, start, grid, tolerance)?.map())
}

/// The verdict of the cell map without all of it: a connected set's cells
/// are asked whether they may hold the start, then the goal, only until one
/// does (the distance bounds are most of a proof's cost), and the first set
/// that may hold both ends the attempt. Only a proof maps every cell, for
/// its figures, so the answer is [`CellMap::proof`]'s.
fn prove_lazily(d: &Decomposition) -> Option<InfeasibilityProof> {
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); d.components];
    for (k, &c) in d.component.iter().enumerate() {
        if c != usize::MAX {
            members[c].push(k);
        }
    }
    let both = |set: &Vec<usize>| {
        set.iter().any(|&k| d.may_hold_start(k)) && set.iter().any(|&k| d.may_hold_goal(k))
    };
    if members.iter().any(both) {
        return None;
    }
    d.map().proof()
}

/// The open cells of a query's first two joints and their connected sets,
/// with what it takes to ask a cell whether it may hold the start or the
/// goal.
struct Decomposition {
    grid: usize,
    /// Each cell's connected set, `usize::MAX` for an excluded cell.
    component: Vec<usize>,
    components: usize,
    /// The cell of the start configuration, when there is one.
    start_cell: Option<usize>,
    to_start: GeodesicField,
    to_goal: GeodesicField,
    /// Joint 2 (the far end of link 1) at each θ1 cell's centre.
    p1: Vec<Point>,
    /// The direction of link 2 at each cell's centre, by `(i + j + 1) mod
    /// grid`.
    directions: Vec<Vector2<f64>>,
    /// Link 2's length.
    l2: f64,
    /// How far `p2` moves within a cell.
    p2_radius: f64,
    /// The links beyond joint 2, in all.
    rest: f64,
}

impl Decomposition {
    fn new(
        scene: &Scene,
        robot: &Robot,
        query: &Query,
        start: Option<&[f64]>,
        grid: usize,
        tolerance: f64,
    ) -> Option<Self> {
        let n = robot.dof();
        if n < 2 || grid < 4 {
            return None;
        }
        let polygons = scene.obstacles().polygons();
        let ws = scene.workspace();
        // The argument needs the base free and strictly inside the workspace
        // (then a link point outside means a joint outside); the planner checks
        // it (`Planner::check_query`), a caller of this function may not have.
        if !ws.contains_strictly(robot.base()) || scene.obstacles().contains(robot.base()) {
            return None;
        }
        // The end effector is within `tolerance` of the targets: their disks.
        let to_goal = GeodesicField::around(polygons, query.goal, tolerance)?;
        let to_start = GeodesicField::around(polygons, query.start, tolerance)?;
        let (l1, l2) = (robot.links()[0], robot.links()[1]);
        let rest: f64 = robot.links()[2..].iter().sum::<f64>();
        let cell = std::f64::consts::TAU / grid as f64;
        let half = 0.5 * cell;
        // How far a point can move within a cell: |Δθ1|, |Δθ2| ≤ half, a point
        // of link 1 at fraction s moves at most s·l1·half, one of link 2 at
        // most l1·half + s·l2·2·half (θ2 is relative, so link 2 turns by both).
        let far1 = |s: f64| s * l1 * half;
        let far2 = |s: f64| l1 * half + s * l2 * 2.0 * half;
        let centre = |i: usize| -std::f64::consts::PI + (i as f64 + 0.5) * cell;
        // Each obstacle as its box and the inward normal lines of its
        // edges: inside a convex polygon the distance to the boundary is the
        // least distance to an edge's line, so a point costs a box test and
        // a few products. (For a non-convex one the least signed distance is
        // at most the true depth, and at most 0 outside it: an exclusion it
        // gives is still sound, only weaker.)
        let lines: Vec<_> = polygons
            .iter()
            .map(|o| {
                let edges: Vec<(f64, f64, f64)> = o
                    .edges()
                    .map(|e| {
                        let d = e.b - e.a;
                        let n = Vector2::new(-d.y, d.x) / d.norm();
                        (n.x, n.y, n.x * e.a.x + n.y * e.a.y)
                    })
                    .collect();
                (o.aabb(), edges)
            })
            .collect();
        let depth = |p: Point| -> f64 {
            // Outside the workspace counts as inside an obstacle, by the
            // distance to it; inside an obstacle, by the distance to its edge.
            let outside = (-p.x).max(p.x - ws.width).max(-p.y).max(p.y - ws.height);
            if outside > 0.0 {
                return outside;
            }
            let mut deepest = 0.0_f64;
            for (aabb, edges) in &lines {
                if p.x < aabb.min.x || p.x > aabb.max.x || p.y < aabb.min.y || p.y > aabb.max.y {
                    continue;
                }
                let inside = edges
                    .iter()
                    .map(|&(nx, ny, c)| nx * p.x + ny * p.y - c)
                    .fold(f64::INFINITY, f64::min);
                deepest = deepest.max(inside);
            }
            deepest
        };
        let mut open = vec![false; grid * grid];
        let start_cell = start.map(|q| cell_of(grid, q[0], q[1]));
        // θ1 + θ2 at cell (i, j)'s centre is (i + j + 1) cells less 2π: one
        // table of directions instead of a sine and cosine per cell.
        let directions: Vec<Vector2<f64>> = (0..grid)
            .map(|m| {
                let a = m as f64 * cell;
                Vector2::new(a.cos(), a.sin())
            })
            .collect();
        let mut p1s = Vec::with_capacity(grid);
        for i in 0..grid {
            let t1 = centre(i);
            let u1 = Vector2::new(t1.cos(), t1.sin());
            let p1 = robot.base() + u1 * l1;
            p1s.push(p1);
            let link1_in = SAMPLES
                .iter()
                .any(|&s| depth(robot.base() + u1 * (s * l1)) > far1(s) + 1e-9 * l1);
            if link1_in {
                continue;
            }
            for j in 0..grid {
                let k = i * grid + j;
                let u2 = directions[(i + j + 1) % grid];
                let excluded = SAMPLES
                    .iter()
                    .any(|&s| depth(p1 + u2 * (s * l2)) > far2(s) + 1e-9 * l2);
                if !excluded {
                    open[k] = true;
                }
            }
        }
        // Connected sets of open cells, 8-neighbours on the torus.
        let mut component = vec![usize::MAX; grid * grid];
        let mut components = 0;
        let mut stack = Vec::new();
        for k0 in 0..grid * grid {
            if !open[k0] || component[k0] != usize::MAX {
                continue;
            }
            component[k0] = components;
            stack.push(k0);
            while let Some(k) = stack.pop() {
                let (i, j) = (k / grid, k % grid);
                for di in [grid - 1, 0, 1] {
                    for dj in [grid - 1, 0, 1] {
                        let m = ((i + di) % grid) * grid + (j + dj) % grid;
                        if open[m] && component[m] == usize::MAX {
                            component[m] = components;
                            stack.push(m);
                        }
                    }
                }
            }
            components += 1;
        }
        Some(Decomposition {
            grid,
            component,
            components,
            start_cell,
            to_start,
            to_goal,
            p1: p1s,
            directions,
            l2,
            // The reach of p2 over a cell, for the distance bounds.
            p2_radius: far2(1.0),
            rest,
        })
    }

    /// The whole map: every open cell asked whether it may hold the start
    /// and the goal.
    fn map(&self) -> CellMap {
        let cells = (0..self.grid * self.grid)
            .map(|k| match self.component[k] {
                usize::MAX => Cell::Excluded,
                component => Cell::Open {
                    component,
                    start: self.may_hold_start(k),
                    goal: self.may_hold_goal(k),
                },
            })
            .collect();
        CellMap {
            grid: self.grid,
            cells,
            components: self.components,
        }
    }

    /// `p2` (the far end of link 2) at cell `k`'s centre.
    fn p2(&self, k: usize) -> Point {
        let (i, j) = (k / self.grid, k % self.grid);
        self.p1[i] + self.directions[(i + j + 1) % self.grid] * self.l2
    }

    /// Whether open cell `k` may hold the start configuration.
    fn may_hold_start(&self, k: usize) -> bool {
        match self.start_cell {
            Some(c) => c == k,
            None => self.to_start.within(self.p2(k), self.p2_radius, self.rest),
        }
    }

    /// Whether open cell `k` may hold a goal configuration.
    fn may_hold_goal(&self, k: usize) -> bool {
        self.to_goal.within(self.p2(k), self.p2_radius, self.rest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The angle at the centre of cell `i` of a `grid`-cell circle.
    fn centre(grid: usize, i: usize) -> f64 {
        -std::f64::consts::PI + (i as f64 + 0.5) * std::f64::consts::TAU / grid as f64
    }

    fn ruled_out(grid: usize, start: (usize, usize), goal: (usize, usize)) -> bool {
        let at = |(i, j): (usize, usize)| (centre(grid, i), centre(grid, j));
        proof_ruled_out(grid, [at(start)], [at(goal)])
    }

    /// Cells that are the same or touch (edge or corner, across ±π on
    /// either joint) rule the proof out; cells two apart, or nothing on a
    /// side, do not.
    #[test]
    fn only_cells_that_touch_rule_the_proof_out() {
        let g = 64;
        assert!(ruled_out(g, (10, 20), (10, 20)));
        for (di, dj) in [(1, 0), (0, 1), (1, 1), (63, 1), (1, 63), (63, 63)] {
            assert!(
                ruled_out(g, (10, 20), ((10 + di) % g, (20 + dj) % g)),
                "{di} {dj}"
            );
        }
        // Across the seam at ±π, in θ1 and in θ2.
        assert!(ruled_out(g, (0, 5), (63, 5)));
        assert!(ruled_out(g, (5, 63), (6, 0)));
        assert!(ruled_out(g, (0, 0), (63, 63)));
        for (di, dj) in [(2, 0), (0, 2), (2, 2), (62, 0), (0, 62), (32, 32)] {
            assert!(
                !ruled_out(g, (10, 20), ((10 + di) % g, (20 + dj) % g)),
                "{di} {dj}"
            );
        }
        assert!(!proof_ruled_out(g, [], [(0.0, 0.0)]));
        assert!(!proof_ruled_out(g, [(0.0, 0.0)], []));
        // Angles beyond one turn are wrapped as the decomposition wraps them.
        let t = centre(g, 7);
        assert!(proof_ruled_out(
            g,
            [(t, t)],
            [(t + std::f64::consts::TAU, t - 2.0 * std::f64::consts::TAU)]
        ));
    }

    /// `cell_of` is the decomposition's indexing: θ1-major, each joint's
    /// cell `floor((θ + π) / cell)` of [−π, π).
    #[test]
    fn cells_are_indexed_as_the_decomposition_lays_them_out() {
        let g = 256;
        for i in [0, 1, 100, 255] {
            for j in [0, 7, 128, 255] {
                assert_eq!(cell_of(g, centre(g, i), centre(g, j)), i * g + j);
            }
        }
        assert_eq!(cell_of(g, -std::f64::consts::PI, 0.0) / g, 0);
        assert_eq!(cell_of(g, std::f64::consts::PI - 1e-12, 0.0) / g, g - 1);
    }
}
