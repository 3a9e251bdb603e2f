//! The inverse-kinematics problem of one goal, its fitness (the GA's hot
//! loop, batched), and solving it with the genetic algorithm.

use ga::{Domain, Population, Problem};
use geometry::Point;
use rand::Rng;

use super::{LmpConfig, PAPER_GOAL_TOLERANCE};
use scene::Robot;
use validity::CollisionChecker;

/// The inverse-kinematics objective for one goal: `F = f_collision · D_s`,
/// with `f_collision` 1 for a free configuration and `V_max` otherwise, and
/// `D_s` the distance from the end effector to the goal.
///
/// One refinement: for a colliding configuration `D_s` is taken as at least
/// the goal tolerance. Without it a colliding arm within `1e-4` of the goal
/// scores `1000 · D_s < 0.1`, below the GA's target, so the run stops on a
/// configuration that cannot be used (and a retry stops again at once). With
/// the floor a colliding arm always scores at least `V_max · 0.1 = 100`, worse
/// than any free arm within the fail-early distance; the ranking is otherwise
/// the paper's.
#[derive(Clone, Debug)]
pub struct IkProblem<'a> {
    pub(super) robot: &'a Robot,
    pub(super) checker: CollisionChecker<'a>,
    goal: Point,
    v_max: f64,
    collision_floor: f64,
    domains: Vec<Domain>,
}

/// Arms up to this many joints are evaluated without allocation.
const STACK_JOINTS: usize = 32;

impl<'a> IkProblem<'a> {
    /// The objective of reaching `goal`.
    pub fn new(robot: &'a Robot, checker: CollisionChecker<'a>, goal: Point, v_max: f64) -> Self {
        IkProblem {
            robot,
            checker,
            goal,
            v_max,
            collision_floor: PAPER_GOAL_TOLERANCE,
            // A limited joint's gene has walls at its limits; a free one
            // wraps round, as in the paper.
            domains: (0..robot.dof())
                .map(|k| match robot.joint_limit(k) {
                    l if l.is_finite() => Domain::Interval { lo: -l, hi: l },
                    _ => Domain::ANGLE,
                })
                .collect(),
        }
    }

    /// The objective with another floor for the distance of colliding
    /// configurations (normally the goal tolerance; see the type's docs).
    pub fn with_collision_floor(mut self, floor: f64) -> Self {
        self.collision_floor = floor;
        self
    }

    /// The fitness of a configuration at distance `d`, free or not.
    #[inline]
    fn score(&self, d: f64, free: bool) -> f64 {
        if free {
            d
        } else {
            self.v_max * d.max(self.collision_floor)
        }
    }

    /// The goal.
    pub fn goal(&self) -> Point {
        self.goal
    }

    /// The distance of the end effector to the goal, and whether the
    /// configuration is collision-free.
    pub fn evaluate(&self, angles: &[f64]) -> (f64, bool) {
        let n = self.robot.dof();
        if n < STACK_JOINTS {
            let mut buf = [Point::origin(); STACK_JOINTS];
            let pts = fill_joint_points(self.robot, angles, &mut buf[..=n]);
            ((pts[n] - self.goal).norm(), !self.checker.collides(pts))
        } else {
            let pts = self.robot.joint_points(angles);
            ((pts[n] - self.goal).norm(), !self.checker.collides(&pts))
        }
    }
}

/// Forward kinematics into a caller-provided slice of `dof + 1` points.
#[inline]
fn fill_joint_points<'b>(robot: &Robot, angles: &[f64], out: &'b mut [Point]) -> &'b [Point] {
    robot.walk_joints(angles, |k, p| out[k] = p);
    out
}

impl Problem for IkProblem<'_> {
    fn domains(&self) -> &[Domain] {
        &self.domains
    }

    fn fitness(&self, genome: &[f64]) -> f64 {
        let (d, free) = self.evaluate(genome);
        self.score(d, free)
    }

    /// Forward kinematics for blocks of `BLOCK` (16) genomes at once, joint by
    /// joint across the block, so the trigonometry runs on several lanes;
    /// then the collision test per genome. Same results as [`Self::fitness`].
    fn fitness_batch(&self, genomes: &[f64], out: &mut [f64]) {
        let n = self.robot.dof();
        if n >= STACK_JOINTS || n == 0 {
            for (g, o) in genomes.chunks_exact(n.max(1)).zip(out.iter_mut()) {
                *o = self.fitness(g);
            }
            return;
        }
        let base = self.robot.base();
        let mut xs = [[0.0f64; BLOCK]; STACK_JOINTS];
        let mut ys = [[0.0f64; BLOCK]; STACK_JOINTS];
        let mut pts = [Point::origin(); STACK_JOINTS];
        let mut theta = [[0.0f64; BLOCK]; STACK_JOINTS];
        for (block, outs) in genomes.chunks(n * BLOCK).zip(out.chunks_mut(BLOCK)) {
            // Transpose the block (joint-major) so the loops below run over
            // contiguous lanes. Only a partial (last) block needs its unused
            // lanes cleared; their results are never read.
            if outs.len() < BLOCK {
                for row in theta.iter_mut().take(n) {
                    row[outs.len()..].fill(0.0);
                }
            }
            for (i, g) in block.chunks_exact(n).enumerate() {
                for (j, &a) in g.iter().enumerate() {
                    theta[j][i] = a;
                }
            }
            let mut heading = [0.0f64; BLOCK];
            let mut x = [base.x; BLOCK];
            let mut y = [base.y; BLOCK];
            for (j, &len) in self.robot.links().iter().enumerate() {
                for i in 0..BLOCK {
                    heading[i] += theta[j][i];
                    let (s, c) = scene::sin_cos_fast(heading[i]);
                    x[i] += len * c;
                    y[i] += len * s;
                }
                xs[j] = x;
                ys[j] = y;
            }
            for (i, o) in outs.iter_mut().enumerate() {
                pts[0] = base;
                for j in 0..n {
                    pts[j + 1] = Point::new(xs[j][i], ys[j][i]);
                }
                let d = (pts[n] - self.goal).norm();
                *o = self.score(d, !self.checker.collides(&pts[..=n]));
            }
        }
    }
}

/// Genomes per block of the batched forward kinematics.
const BLOCK: usize = 16;

/// The result of solving one inverse-kinematics problem.
#[derive(Clone, Debug, PartialEq)]
pub struct IkSolution {
    /// The best configuration found.
    pub angles: Vec<f64>,
    /// Its end-effector distance to the goal.
    pub distance: f64,
    /// Whether it is collision-free.
    pub free: bool,
    /// Whether it is free and within the goal tolerance.
    pub reached: bool,
    /// Generations used.
    pub generations: usize,
    /// Fitness evaluations used.
    pub evaluations: u64,
}

/// Evolves `population` against `problem` until a free configuration is
/// within `tolerance` of the goal or the generation budget is spent.
///
/// The GA stops when the best fitness drops below the goal tolerance. Because
/// [`IkProblem`] floors the distance of colliding arms at the tolerance (see
/// its docs), only a free arm can score below it, so stopping there means the
/// goal is reached.
#[cfg(test)]
pub fn solve_ik<R: Rng + ?Sized>(
    problem: &IkProblem<'_>,
    population: &mut Population,
    config: &LmpConfig,
    rng: &mut R,
) -> IkSolution {
    solve_ik_while(problem, population, config, rng, &mut || true)
}

/// [`solve_ik`], cut short before any generation at which `go_on()` is
/// false (the query's deadline).
pub fn solve_ik_while<R: Rng + ?Sized>(
    problem: &IkProblem<'_>,
    population: &mut Population,
    config: &LmpConfig,
    rng: &mut R,
    go_on: &mut dyn FnMut() -> bool,
) -> IkSolution {
    let mut ga = config.ga.clone();
    ga.target_fitness = Some(config.goal_tolerance);
    let stats = population
        .evolve_while(problem, &ga, rng, go_on)
        .expect("the planner builds the population and configuration consistently");
    let (best, _) = population.best().expect("evaluated");
    let (distance, free) = problem.evaluate(best);
    IkSolution {
        angles: best.to_vec(),
        distance,
        free,
        reached: free && distance < config.goal_tolerance,
        generations: stats.generations,
        evaluations: stats.evaluations,
    }
}

#[cfg(test)]
mod fitness_tests {
    use super::*;
    use crate::lmp::PAPER_V_MAX;
    use geometry::{Polygon, Workspace, pt};
    use rand::SeedableRng;
    use scene::Scene;
    use validity::CollisionOptions;

    /// Pins the bug where a colliding arm within 1e-4 of the goal scored
    /// below the GA's target (1000 · D_s < 0.1) and `solve_ik` restarted the
    /// GA forever on it.
    #[test]
    fn regression_colliding_arm_at_the_goal_never_scores_below_the_target() {
        let scene = Scene::new(
            "wall",
            Workspace::new(20.0, 20.0),
            vec![Polygon::rectangle(9.0, 0.0, 11.0, 8.0).unwrap()],
            Robot::new(pt(5.0, 2.0), vec![6.0, 6.0]).unwrap(),
            None,
        )
        .unwrap();
        // Straight along +x: the first link crosses the obstacle.
        let angles = [0.0, 0.0];
        let tip = scene.robot().end_effector(&angles);
        let checker = CollisionChecker::new(&scene, CollisionOptions::default());
        let problem = IkProblem::new(scene.robot(), checker, tip, PAPER_V_MAX)
            .with_collision_floor(PAPER_GOAL_TOLERANCE);
        let (d, free) = problem.evaluate(&angles);
        assert!(d < 1e-12 && !free);
        assert!(problem.fitness(&angles) >= PAPER_V_MAX * PAPER_GOAL_TOLERANCE);
        // The batch path agrees with the scalar one.
        let mut out = [0.0];
        problem.fitness_batch(&angles, &mut out);
        assert_eq!(out[0], problem.fitness(&angles));
    }

    /// Pins the GA stall: a goal that only a colliding arm reaches exactly must
    /// end the run within its budget, unreached, instead of stopping on (or
    /// restarting forever from) the colliding arm.
    #[test]
    fn regression_a_goal_reached_only_through_an_obstacle_is_not_reported_reached() {
        // A wall the arm cannot pass, and a goal right behind it.
        let scene = Scene::new(
            "wall",
            Workspace::new(40.0, 40.0),
            vec![Polygon::rectangle(10.0, 0.0, 12.0, 39.0).unwrap()],
            Robot::new(pt(5.0, 5.0), vec![4.0, 4.0]).unwrap(),
            None,
        )
        .unwrap();
        let goal: Point = pt(12.5, 5.0);
        let checker = CollisionChecker::new(&scene, CollisionOptions::default());
        let problem = IkProblem::new(scene.robot(), checker, goal, PAPER_V_MAX)
            .with_collision_floor(PAPER_GOAL_TOLERANCE);
        let mut config = LmpConfig::default_for(&scene);
        config.ga.max_generations = 200;
        config.ga.mutation.rates = vec![0.5, 0.8];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut population = Population::random(problem.domains(), 100, &mut rng).unwrap();
        let sol = solve_ik(&problem, &mut population, &config, &mut rng);
        assert!(!sol.reached);
        assert!(sol.generations <= 200);
        // Independently: the returned arm, if it is close, must be in collision.
        let tip = scene.robot().end_effector(&sol.angles);
        if (tip - goal).norm() < PAPER_GOAL_TOLERANCE {
            assert!(!sol.free);
        }
    }
}
