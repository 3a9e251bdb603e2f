//! Following one end-effector path: intermediate goals, one IK per goal with
//! population reuse, early failure, the swept-region check, and the optional
//! joint-space motion requirement.

use ga::{Population, Problem};
use geometry::Point;
use rand::Rng;

use super::LmpConfig;
use super::ik::{IkProblem, IkSolution, solve_ik_while};
use scene::{Robot, Scene};
use validity::CollisionChecker;
use validity::{MotionValidator, Sampled, motion_is_free, swept_vertex};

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

/// Why the LMP gave up on a path.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LmpFailure {
    /// The best configuration for intermediate goal `goal` stayed farther
    /// than `fail_factor` spacings from it.
    #[error(
        "intermediate goal {goal}: the end effector stayed {distance:.3} away, more than the allowed distance"
    )]
    TooFar {
        /// Index of the goal along the path, from 0.
        goal: usize,
        /// The best distance reached.
        distance: f64,
    },
    /// No collision-free configuration was found for goal `goal`.
    #[error("intermediate goal {goal}: no collision-free configuration found")]
    NoFreeConfiguration {
        /// Index of the goal along the path, from 0.
        goal: usize,
    },
    /// The motion to goal `goal` sweeps over obstacle vertex `vertex`.
    #[error(
        "intermediate goal {goal}: the motion sweeps over obstacle vertex ({}, {})",
        vertex.x,
        vertex.y
    )]
    SweptObstacle {
        /// Index of the goal along the path, from 0.
        goal: usize,
        /// The obstacle vertex inside the swept region.
        vertex: Point,
    },
    /// With [`LmpConfig::continuous_motion`]: no configuration for goal
    /// `goal` can be reached from the last one by a free joint-space motion.
    #[error(
        "intermediate goal {goal}: no configuration found that a free joint-space motion reaches"
    )]
    BlockedMotion {
        /// Index of the goal along the path, from 0.
        goal: usize,
    },
    /// The backbone follower (long arms): at goal `goal` the shortest curve
    /// from the base in the arm's class grew longer than the arm, so the
    /// arm cannot follow this path any farther.
    #[error("intermediate goal {goal}: the path leads out of the arm's reach in its class")]
    OutOfReach {
        /// Index of the goal along the path, from 0.
        goal: usize,
    },
    /// The query's deadline passed while goal `goal` was being solved.
    #[error("intermediate goal {goal}: the time limit was reached")]
    TimeLimit {
        /// Index of the goal along the path, from 0.
        goal: usize,
    },
    /// A retry of a class (see `PlannerConfig::class_attempts`) found no
    /// other start configuration to begin from.
    #[error("no other start configuration was found for a retry")]
    NoStartConfiguration,
    /// The final goal was not reached within the tolerance.
    #[error("the final goal was missed by {distance:.3}")]
    GoalNotReached {
        /// The best distance to the final goal.
        distance: f64,
    },
}

impl LmpFailure {
    /// A short machine-friendly name of the failure kind.
    pub fn kind(&self) -> &'static str {
        match self {
            LmpFailure::TooFar { .. } => "too-far",
            LmpFailure::NoFreeConfiguration { .. } => "no-free-configuration",
            LmpFailure::SweptObstacle { .. } => "swept-obstacle",
            LmpFailure::BlockedMotion { .. } => "blocked-motion",
            LmpFailure::OutOfReach { .. } => "out-of-reach",
            LmpFailure::TimeLimit { .. } => "time-limit",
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

impl LmpRun {
    /// The mean absolute change of each joint per goal (the paper's joint
    /// variation, Fig. 11); empty for fewer than two configurations.
    pub fn joint_variation(&self) -> Vec<f64> {
        validity::mean_joint_variation(&self.configurations)
    }
}

/// Follows `path` (end-effector points, from the start to the goal) with
/// `robot` (the scene's, or one on another base) from the configuration
/// `start` with initial population `population`.
pub fn follow_path<R: Rng + ?Sized>(
    scene: &Scene,
    robot: &Robot,
    path: &[Point],
    start: &[f64],
    population: Population,
    config: &LmpConfig,
    rng: &mut R,
) -> LmpRun {
    follow_path_while(
        scene,
        robot,
        path,
        start,
        population,
        config,
        rng,
        &mut || true,
    )
}

/// [`follow_path`], cut short (failing with [`LmpFailure::TimeLimit`]) once
/// `go_on()` is false: it is asked before every GA generation, so a run that
/// is never cut is exactly `follow_path`'s.
#[allow(clippy::too_many_arguments)]
pub fn follow_path_while<R: Rng + ?Sized>(
    scene: &Scene,
    robot: &Robot,
    path: &[Point],
    start: &[f64],
    mut population: Population,
    config: &LmpConfig,
    rng: &mut R,
    go_on: &mut dyn FnMut() -> bool,
) -> LmpRun {
    let checker = CollisionChecker::for_robot(scene, robot, config.collision);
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
        let mut stopped = false;
        let sol = solve_ik_while(&problem, &mut population, config, rng, &mut || {
            let more = go_on();
            stopped |= !more;
            more
        });
        if stopped && !sol.reached {
            run.generations_per_goal.push(sol.generations);
            run.evaluations += sol.evaluations;
            run.failure = Some(LmpFailure::TimeLimit { goal: k });
            return run;
        }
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
            let sampled = Sampled {
                step: config.continuous_step,
            };
            if !sampled
                .check_motion(robot, &checker, previous, &sol.angles)
                .valid
            {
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
            // The paper's criterion (`validity::SweptRegion`), by the vertex
            // it finds, which the failure names.
            if let Some(v) = swept_vertex(&checker, &previous_points, &points) {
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

    /// Issue 20 item 7: the paper's local planner ran its GA to the end of
    /// every goal whatever the deadline. Cut before its first generation, a
    /// run fails with the time limit at goal 0; never cut, it is exactly
    /// `follow_path`'s run.
    #[test]
    fn thick_links_time_limit_the_local_planner_stops_at_the_deadline() {
        use crate::problem::Stop;
        use rand::SeedableRng;
        let scene = Scene::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/narrow-passage.ron"
        ))
        .unwrap();
        let robot = scene.robot();
        let config = LmpConfig::default_for(&scene);
        let checker = CollisionChecker::for_robot(&scene, robot, config.collision);
        let query = scene.query().unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let start = crate::cspace::ik::sampled_ik(
            robot,
            &checker,
            query.start,
            3000,
            1e-6,
            &Stop::never(),
            &mut rng,
        )
        .expect("a free start");
        let goal_problem = IkProblem::new(robot, checker, query.goal, config.v_max);
        let population =
            Population::random(goal_problem.domains(), config.population, &mut rng).unwrap();
        let path = [query.start, query.goal];
        let run = |go_on: &mut dyn FnMut() -> bool| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
            follow_path_while(
                &scene,
                robot,
                &path,
                &start,
                population.clone(),
                &config,
                &mut rng,
                go_on,
            )
        };
        let cut = run(&mut || false);
        assert_eq!(cut.failure, Some(LmpFailure::TimeLimit { goal: 0 }));
        assert_eq!(cut.configurations, vec![start.clone()]);
        assert_eq!(cut.generations_per_goal, vec![0]);
        let mut asked = 0;
        let uncut = run(&mut || {
            asked += 1;
            true
        });
        assert!(asked > 0, "the deadline is asked about");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        let plain = follow_path(
            &scene,
            robot,
            &path,
            &start,
            population.clone(),
            &config,
            &mut rng,
        );
        assert_eq!(uncut, plain);
    }
}
