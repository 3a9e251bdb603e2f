//! The local motion planner (paper §II.B, Fig. 6–8).
//!
//! Given an end-effector path from the global planner, the LMP places
//! [intermediate goals](intermediate_goals) along it and solves the inverse
//! kinematics of each with the genetic algorithm of the `ga` crate. The final
//! population of one goal is the initial population of the next (the paper's
//! non-random initial population), so consecutive solutions stay close in
//! joint space. A motion whose swept region holds an obstacle vertex passed
//! through the obstacle and fails the path, as does a goal the arm cannot get
//! within twice the goal spacing of.

use ga::{Domain, GaConfig, Population, Problem};
use geometry::{Point, SweptRegion};
use rand::Rng;

use crate::collision::{CollisionChecker, CollisionOptions};
use crate::scene::{Robot, Scene};

/// The paper's collision penalty `V_max`.
pub const PAPER_V_MAX: f64 = 1000.0;
/// The paper's goal tolerance: a goal is reached when `D_s < 0.1`.
pub const PAPER_GOAL_TOLERANCE: f64 = 0.1;
/// Default mutation rate of the base joint. The paper's best rates lie on the
/// line from (base 0.4, distal 0.9) to (0.9, 0.4) of its Fig. 10; we take the
/// point (0.5, 0.8) on it. With our default Gaussian mutation the landscape
/// is flat (`cargo xtask mutation-sweep`: 57–84% of goals reached over the
/// whole grid, 82% at this point; see docs/reproduction.md).
pub const DEFAULT_BASE_MUTATION: f64 = 0.5;
/// Default mutation rate of the distal joint (see [`DEFAULT_BASE_MUTATION`]).
pub const DEFAULT_DISTAL_MUTATION: f64 = 0.8;
/// Standard deviation (radians) of the default Gaussian mutation step.
///
/// The paper's mutation "gives the gene a new value". Read literally, as a
/// uniformly random new angle, it turns the GA into a random search at the
/// paper's best rates (0.4–0.9 per gene): on the large-obstacle query it
/// reaches 6 of 26 intermediate goals, where the paper reports 96%. A small
/// Gaussian step around the old value reaches all 26 in a tenth of the
/// generations, so it is the default; [`MutationKind::UniformReset`] keeps the
/// literal reading available. See docs/reproduction.md.
pub const DEFAULT_MUTATION_SIGMA: f64 = 0.05;

/// Which mutation operator the LMP's GA uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MutationKind {
    /// A normal step of `sigma` radians (the default, `sigma` 0.05).
    Gaussian {
        /// Standard deviation in radians.
        sigma: f64,
    },
    /// A uniformly random new angle (the paper's text read literally).
    UniformReset,
}

impl MutationKind {
    /// The GA mutation with per-gene `rates`.
    pub fn mutation(self, rates: Vec<f64>) -> ga::Mutation {
        match self {
            MutationKind::Gaussian { sigma } => {
                let n = rates.len();
                ga::Mutation::gaussian(rates, ga::Sigma::PerGene(vec![sigma; n]))
            }
            MutationKind::UniformReset => ga::Mutation::uniform_reset(rates),
        }
    }
}

impl Default for MutationKind {
    fn default() -> Self {
        MutationKind::Gaussian {
            sigma: DEFAULT_MUTATION_SIGMA,
        }
    }
}

/// Parameters of the local motion planner. [`LmpConfig::paper`] gives the
/// paper's values for a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct LmpConfig {
    /// Population size (paper: 100).
    pub population: usize,
    /// The genetic algorithm's operators, budget and target.
    pub ga: GaConfig,
    /// Distance below which the end effector has reached a goal (paper: 0.1).
    pub goal_tolerance: f64,
    /// Largest distance between consecutive intermediate goals
    /// (paper: (w + h) / l, 2.5 on the narrow-passage scene).
    pub spacing: f64,
    /// Collision penalty factor `V_max` of the fitness (paper: 1000).
    pub v_max: f64,
    /// Fail the path when the best end-effector distance to an intermediate
    /// goal exceeds this many spacings (paper: 2).
    pub fail_factor: f64,
    /// Reuse the final population of one goal as the next goal's initial
    /// population (paper: yes). `false` is the conventional GA with a random
    /// initial population at every goal, the baseline of the paper's Fig. 11.
    pub reuse_population: bool,
    /// Reject motions whose swept region contains an obstacle vertex (paper: yes).
    pub swept_region_check: bool,
    /// The collision model (paper: thin links, no self-collision).
    pub collision: CollisionOptions,
    /// Step, in radians of the largest joint change, at which a joint-space
    /// motion is checked for collisions (0.5°).
    pub continuous_step: f64,
    /// Require the straight joint-space motion from one goal's configuration
    /// to the next to be collision-free (checked every `continuous_step`).
    /// When the GA's best fails the check, the fittest member of the
    /// population that passes it and is as close to the goal is taken
    /// instead: the c-space check the paper proposes in its conclusion. Off by
    /// default, as in the paper.
    pub continuous_motion: bool,
}

impl LmpConfig {
    /// The paper's parameters for `scene`, with mutation rates in arithmetic
    /// progression from `base` to `distal` mutation, and mutation operator `kind`.
    pub fn paper(
        scene: &Scene,
        base_mutation: f64,
        distal_mutation: f64,
        kind: MutationKind,
    ) -> Self {
        let dof = scene.robot.dof();
        let mut ga = GaConfig::paper(ga::linear_rates(base_mutation, distal_mutation, dof));
        ga.mutation = kind.mutation(ga.mutation.rates);
        LmpConfig {
            population: GaConfig::PAPER_POPULATION,
            ga,
            goal_tolerance: PAPER_GOAL_TOLERANCE,
            spacing: (scene.workspace.width + scene.workspace.height) / scene.robot.reach(),
            v_max: PAPER_V_MAX,
            fail_factor: 2.0,
            reuse_population: true,
            swept_region_check: true,
            collision: CollisionOptions::default(),
            continuous_step: 0.5_f64.to_radians(),
            continuous_motion: false,
        }
    }

    /// The paper's parameters with the default mutation rates and operator.
    pub fn default_for(scene: &Scene) -> Self {
        Self::paper(
            scene,
            DEFAULT_BASE_MUTATION,
            DEFAULT_DISTAL_MUTATION,
            MutationKind::default(),
        )
    }
}

/// Points spaced equally along `path`, at most `spacing` apart, ending at the
/// path's last point; the first point (the start) is not included.
pub fn intermediate_goals(path: &[Point], spacing: f64) -> Vec<Point> {
    let lengths: Vec<f64> = path.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let total: f64 = lengths.iter().sum();
    if path.len() < 2 || total <= 0.0 {
        return path.last().copied().into_iter().collect();
    }
    // Round down a count that is integral up to rounding, so that a path of
    // exactly k spacings gets k goals, not k + 1.
    let count = ((total / spacing) - 1e-9).ceil().max(1.0) as usize;
    let step = total / count as f64;
    let mut goals = Vec::with_capacity(count);
    let (mut seg, mut seg_start) = (0usize, 0.0f64);
    for k in 1..count {
        let s = step * k as f64;
        while seg + 1 < lengths.len() && seg_start + lengths[seg] < s {
            seg_start += lengths[seg];
            seg += 1;
        }
        let t = if lengths[seg] > 0.0 {
            ((s - seg_start) / lengths[seg]).clamp(0.0, 1.0)
        } else {
            0.0
        };
        goals.push(path[seg] + (path[seg + 1] - path[seg]) * t);
    }
    goals.push(*path.last().expect("len >= 2"));
    goals
}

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
    robot: &'a Robot,
    checker: CollisionChecker<'a>,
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
            domains: vec![Domain::ANGLE; robot.dof()],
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

    /// Forward kinematics for blocks of [`BLOCK`] genomes at once, joint by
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
        let base = self.robot.base;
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
            for (j, &len) in self.robot.links.iter().enumerate() {
                for i in 0..BLOCK {
                    heading[i] += theta[j][i];
                    let (s, c) = crate::kinematics::sin_cos_fast(heading[i]);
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
pub fn solve_ik<R: Rng + ?Sized>(
    problem: &IkProblem<'_>,
    population: &mut Population,
    config: &LmpConfig,
    rng: &mut R,
) -> IkSolution {
    let mut ga = config.ga.clone();
    ga.target_fitness = Some(config.goal_tolerance);
    let stats = population
        .evolve(problem, &ga, rng)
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

/// Why the LMP gave up on a path.
#[derive(Clone, Debug, PartialEq)]
pub enum LmpFailure {
    /// The best configuration for intermediate goal `goal` stayed farther
    /// than `fail_factor` spacings from it.
    TooFar {
        /// Index of the goal along the path, from 0.
        goal: usize,
        /// The best distance reached.
        distance: f64,
    },
    /// No collision-free configuration was found for goal `goal`.
    NoFreeConfiguration {
        /// Index of the goal along the path, from 0.
        goal: usize,
    },
    /// The motion to goal `goal` sweeps over obstacle vertex `vertex`.
    SweptObstacle {
        /// Index of the goal along the path, from 0.
        goal: usize,
        /// The obstacle vertex inside the swept region.
        vertex: Point,
    },
    /// With [`LmpConfig::continuous_motion`]: no configuration for goal
    /// `goal` can be reached from the last one by a free joint-space motion.
    BlockedMotion {
        /// Index of the goal along the path, from 0.
        goal: usize,
    },
    /// A retry of a class (see `PlannerConfig::class_attempts`) found no
    /// other start configuration to begin from.
    NoStartConfiguration,
    /// The final goal was not reached within the tolerance.
    GoalNotReached {
        /// The best distance to the final goal.
        distance: f64,
    },
}

impl std::fmt::Display for LmpFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LmpFailure::TooFar { goal, distance } => write!(
                f,
                "intermediate goal {goal}: the end effector stayed {distance:.3} away, more than the allowed distance"
            ),
            LmpFailure::NoFreeConfiguration { goal } => {
                write!(
                    f,
                    "intermediate goal {goal}: no collision-free configuration found"
                )
            }
            LmpFailure::SweptObstacle { goal, vertex } => write!(
                f,
                "intermediate goal {goal}: the motion sweeps over obstacle vertex ({}, {})",
                vertex.x, vertex.y
            ),
            LmpFailure::BlockedMotion { goal } => write!(
                f,
                "intermediate goal {goal}: no configuration found that a free joint-space motion reaches"
            ),
            LmpFailure::NoStartConfiguration => {
                write!(f, "no other start configuration was found for a retry")
            }
            LmpFailure::GoalNotReached { distance } => {
                write!(f, "the final goal was missed by {distance:.3}")
            }
        }
    }
}

impl LmpFailure {
    /// A short machine-friendly name of the failure kind.
    pub fn kind(&self) -> &'static str {
        match self {
            LmpFailure::TooFar { .. } => "too-far",
            LmpFailure::NoFreeConfiguration { .. } => "no-free-configuration",
            LmpFailure::SweptObstacle { .. } => "swept-obstacle",
            LmpFailure::BlockedMotion { .. } => "blocked-motion",
            LmpFailure::NoStartConfiguration => "no-start-configuration",
            LmpFailure::GoalNotReached { .. } => "goal-not-reached",
        }
    }
}

/// What following one path produced.
#[derive(Clone, Debug, PartialEq)]
pub struct LmpRun {
    /// The intermediate goals, the last being the final goal.
    pub goals: Vec<Point>,
    /// Configurations: the start configuration, then one per goal processed.
    pub configurations: Vec<Vec<f64>>,
    /// The end-effector position of each configuration.
    pub end_effector: Vec<Point>,
    /// Generations spent on each goal processed.
    pub generations_per_goal: Vec<usize>,
    /// How many goals were reached within the tolerance.
    pub goals_reached: usize,
    /// Fitness evaluations in all.
    pub evaluations: u64,
    /// `None` when the whole path was followed.
    pub failure: Option<LmpFailure>,
}

/// Follows `path` (end-effector points, from the start to the goal) with
/// `robot` (the scene's, or one on another base) from the configuration
/// `start` with initial population `population`.
pub fn follow_path<R: Rng + ?Sized>(
    scene: &Scene,
    robot: &Robot,
    path: &[Point],
    start: &[f64],
    mut population: Population,
    config: &LmpConfig,
    rng: &mut R,
) -> LmpRun {
    let checker = CollisionChecker::new(scene, config.collision);
    let goals = intermediate_goals(path, config.spacing);
    let mut run = LmpRun {
        goals: goals.clone(),
        configurations: vec![start.to_vec()],
        end_effector: vec![robot.end_effector(start)],
        generations_per_goal: Vec::with_capacity(goals.len()),
        goals_reached: 0,
        evaluations: 0,
        failure: None,
    };
    let mut previous_points = robot.joint_points(start);
    let last = goals.len() - 1;
    for (k, &goal) in goals.iter().enumerate() {
        let problem = IkProblem::new(robot, checker, goal, config.v_max)
            .with_collision_floor(config.goal_tolerance);
        if !config.reuse_population {
            population = Population::random(problem.domains(), config.population, rng)
                .expect("valid domains and size");
        }
        let sol = solve_ik(&problem, &mut population, config, rng);
        run.generations_per_goal.push(sol.generations);
        run.evaluations += sol.evaluations;
        if sol.reached {
            run.goals_reached += 1;
        }
        let failure = if !sol.free {
            Some(LmpFailure::NoFreeConfiguration { goal: k })
        } else if sol.distance > config.fail_factor * config.spacing {
            Some(LmpFailure::TooFar {
                goal: k,
                distance: sol.distance,
            })
        } else {
            None
        };
        if let Some(f) = failure {
            run.failure = Some(f);
            return run;
        }
        let mut sol = sol;
        if config.continuous_motion {
            let previous = run.configurations.last().expect("starts with the start");
            if !motion_is_free(
                robot,
                &checker,
                previous,
                &sol.angles,
                config.continuous_step,
            ) {
                match continuous_alternative(&problem, &population, previous, &sol, config) {
                    Some((angles, distance)) => {
                        sol.angles = angles;
                        sol.distance = distance;
                    }
                    None => {
                        run.failure = Some(LmpFailure::BlockedMotion { goal: k });
                        return run;
                    }
                }
            }
        }
        let points = robot.joint_points(&sol.angles);
        if config.swept_region_check {
            let region = SweptRegion::new(&previous_points, &points);
            if let Some(v) = scene.obstacles.vertices().find(|&v| region.contains(v)) {
                run.failure = Some(LmpFailure::SweptObstacle { goal: k, vertex: v });
                return run;
            }
        }
        run.end_effector.push(points[points.len() - 1]);
        run.configurations.push(sol.angles);
        previous_points = points;
        if k == last && !sol.reached {
            run.failure = Some(LmpFailure::GoalNotReached {
                distance: sol.distance,
            });
        }
    }
    run
}

/// The fittest member of `population` that is free, as good as `sol` by the
/// goal test (reached if `sol` reached, else within the fail-early distance),
/// and reachable from `previous` by a free joint-space motion.
fn continuous_alternative(
    problem: &IkProblem<'_>,
    population: &Population,
    previous: &[f64],
    sol: &IkSolution,
    config: &LmpConfig,
) -> Option<(Vec<f64>, f64)> {
    let fitness = population.fitness()?;
    let mut order: Vec<usize> = (0..population.len()).collect();
    order.sort_by(|&a, &b| fitness[a].total_cmp(&fitness[b]).then(a.cmp(&b)));
    let limit = if sol.reached {
        config.goal_tolerance
    } else {
        config.fail_factor * config.spacing
    };
    order.into_iter().find_map(|i| {
        let genome = population.genome(i)?;
        let (distance, free) = problem.evaluate(genome);
        (free
            && distance <= limit
            && motion_is_free(
                problem.robot,
                &problem.checker,
                previous,
                genome,
                config.continuous_step,
            ))
        .then(|| (genome.to_vec(), distance))
    })
}

/// Whether the straight joint-space motion from `a` to `b`, each joint the
/// shorter way round, is collision-free when checked at steps of at most
/// `step` radians of the largest joint change (both ends included).
pub fn motion_is_free(
    robot: &Robot,
    checker: &CollisionChecker<'_>,
    a: &[f64],
    b: &[f64],
    step: f64,
) -> bool {
    let deltas: Vec<f64> = a
        .iter()
        .zip(b)
        .map(|(&x, &y)| angle_difference(x, y))
        .collect();
    let largest = deltas.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
    let steps = ((largest / step.max(1e-6)).ceil() as usize).max(1);
    let mut angles = vec![0.0; a.len()];
    let mut pts = Vec::with_capacity(a.len() + 1);
    (0..=steps).all(|i| {
        let t = i as f64 / steps as f64;
        for ((x, &start), &d) in angles.iter_mut().zip(a).zip(&deltas) {
            *x = start + t * d;
        }
        robot.joint_points_into(&angles, &mut pts);
        !checker.collides(&pts)
    })
}

/// The smallest signed difference `b − a` of two angles, in `(−π, π]`.
pub fn angle_difference(a: f64, b: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let d = (b - a).rem_euclid(tau);
    if d > std::f64::consts::PI { d - tau } else { d }
}

/// The mean absolute change of each joint between consecutive configurations
/// (the paper's "joint variation", Fig. 11). Empty for fewer than two.
pub fn mean_joint_variation(configurations: &[Vec<f64>]) -> Vec<f64> {
    let Some(first) = configurations.first() else {
        return Vec::new();
    };
    let steps = configurations.len().saturating_sub(1);
    if steps == 0 {
        return Vec::new();
    }
    let mut sum = vec![0.0; first.len()];
    for w in configurations.windows(2) {
        for (j, s) in sum.iter_mut().enumerate() {
            *s += angle_difference(w[0][j], w[1][j]).abs();
        }
    }
    sum.iter().map(|s| s / steps as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::pt;

    #[test]
    fn goals_are_equally_spaced_and_end_at_the_goal() {
        let path = [pt(0.0, 0.0), pt(3.0, 0.0), pt(3.0, 4.0)];
        let goals = intermediate_goals(&path, 2.5);
        // Length 7 → 3 steps of 7/3.
        assert_eq!(goals.len(), 3);
        assert!((goals[0] - pt(7.0 / 3.0, 0.0)).norm() < 1e-12);
        assert!((goals[1] - pt(3.0, 14.0 / 3.0 - 3.0)).norm() < 1e-12);
        assert_eq!(goals[2], pt(3.0, 4.0));
    }

    #[test]
    fn a_path_of_whole_spacings_gets_one_goal_per_spacing() {
        let goals = intermediate_goals(&[pt(0.0, 0.0), pt(5.0, 0.0)], 2.5);
        assert_eq!(goals, vec![pt(2.5, 0.0), pt(5.0, 0.0)]);
    }

    #[test]
    fn angle_difference_takes_the_shorter_way_round() {
        let tau = std::f64::consts::TAU;
        assert!((angle_difference(0.1, tau - 0.1) + 0.2).abs() < 1e-12);
        assert!((angle_difference(tau - 0.1, 0.1) - 0.2).abs() < 1e-12);
    }
}

#[cfg(test)]
mod fitness_tests {
    use super::*;
    use crate::collision::CollisionOptions;
    use geometry::{ObstacleSet, Polygon, Workspace, pt};

    /// Pins the bug where a colliding arm within 1e-4 of the goal scored
    /// below the GA's target (1000 · D_s < 0.1) and `solve_ik` restarted the
    /// GA forever on it.
    #[test]
    fn regression_colliding_arm_at_the_goal_never_scores_below_the_target() {
        let scene = Scene {
            name: "wall".into(),
            workspace: Workspace::new(20.0, 20.0),
            obstacles: ObstacleSet::new(vec![Polygon::rectangle(9.0, 0.0, 11.0, 8.0).unwrap()]),
            robot: Robot {
                base: pt(5.0, 2.0),
                links: vec![6.0, 6.0],
            },
            query: None,
        };
        // Straight along +x: the first link crosses the obstacle.
        let angles = [0.0, 0.0];
        let tip = scene.robot.end_effector(&angles);
        let checker = CollisionChecker::new(&scene, CollisionOptions::default());
        let problem = IkProblem::new(&scene.robot, checker, tip, PAPER_V_MAX)
            .with_collision_floor(PAPER_GOAL_TOLERANCE);
        let (d, free) = problem.evaluate(&angles);
        assert!(d < 1e-12 && !free);
        assert!(problem.fitness(&angles) >= PAPER_V_MAX * PAPER_GOAL_TOLERANCE);
        // The batch path agrees with the scalar one.
        let mut out = [0.0];
        problem.fitness_batch(&angles, &mut out);
        assert_eq!(out[0], problem.fitness(&angles));
    }
}
