//! Random trials as the paper draws them (§III.A).
//!
//! A trial is a random free base, and a start and a goal drawn uniformly in
//! the disc the arm reaches from it, each accepted only when one GA run of
//! the planner's start inverse kinematics reaches it (the paper's
//! reachability test). Trial `i` of a run with seed `s` draws all its
//! randomness from stream `i` of a ChaCha8 generator seeded with `s`, so a
//! trial depends neither on which thread draws it nor on any other trial.

use planner::{Paper, PlannerOptions, Point, Robot, RrtConfig, Scene};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The options `cargo xtask robustness` gives the certified planners on
/// `scene` by default: the command line's ([`PlannerOptions::paper_defaults`])
/// with the c-space searches capped at
/// [`RrtConfig::ITERATIONS_WITHOUT_DEADLINE`] (the cap they had before the
/// planners became time-bounded by default, so the published figures stay
/// comparable: without it, hgpp's and RRT-Connect's unsolved trials spend
/// their whole time limit; seed 1, 100 trials: the run took 54 s instead
/// of 33 s, and 1 to 3 more trials per planner and scene were solved).
pub fn protocol_options(scene: &Scene) -> PlannerOptions {
    PlannerOptions {
        rrt_iterations: Some(RrtConfig::ITERATIONS_WITHOUT_DEADLINE),
        ..PlannerOptions::paper_defaults(scene)
    }
}

/// One random problem: a base, and a start and goal reachable from it.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// Index in the run.
    pub index: usize,
    /// The robot base.
    pub base: Point,
    /// The end-effector start.
    pub start: Point,
    /// The end-effector goal.
    pub goal: Point,
    /// The seed every planner uses on this trial.
    pub plan_seed: u64,
}

impl Trial {
    /// The query of this trial.
    pub fn query(&self) -> planner::Query {
        planner::Query {
            start: self.start,
            goal: self.goal,
        }
    }

    /// `robot` moved to this trial's base.
    pub fn robot(&self, robot: &Robot) -> Robot {
        robot.on_base(self.base)
    }
}

/// Why no trial could be drawn.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrialError {
    /// No base with a reachable start and goal turned up (a scene where the
    /// arm reaches nothing, or almost no free space).
    #[error(
        "{scene}: no trial found: after {bases} random bases, none had a start and a goal the arm reaches"
    )]
    NoTrial {
        /// The scene's name.
        scene: String,
        /// Bases tried.
        bases: usize,
    },
    /// The planner refused a drawn trial (a bug: the protocol draws only
    /// points it checked).
    #[error("trial {index}: the planner refused the query")]
    Refused {
        /// The trial.
        index: usize,
        /// Why.
        #[source]
        source: planner::QueryError,
    },
}

/// How many points to try around one base before drawing another base.
const POINT_ATTEMPTS: usize = 50;
/// How many bases to try before giving up on drawing a trial.
const BASE_ATTEMPTS: usize = 2000;
/// How many uniform draws to make for one free point.
const FREE_POINT_DRAWS: usize = 1000;

/// The paper's protocol on one scene, with the reachability test of one
/// planner (its start-IK settings), for one seed.
#[derive(Clone, Copy, Debug)]
pub struct TrialProtocol<'p> {
    planner: &'p Paper,
    seed: u64,
}

impl<'p> TrialProtocol<'p> {
    /// Trials of `planner`'s scene for `seed`.
    pub fn new(planner: &'p Paper, seed: u64) -> Self {
        TrialProtocol { planner, seed }
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The planner whose reachability test the protocol uses.
    pub fn planner(&self) -> &'p Paper {
        self.planner
    }

    /// Draws trial `index`.
    pub fn draw(&self, index: usize) -> Result<Trial, TrialError> {
        let scene = self.planner.scene();
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(index as u64);
        for _ in 0..BASE_ATTEMPTS {
            let Some(base) = random_free_point(scene, None, &mut rng) else {
                continue;
            };
            let robot = scene.robot().on_base(base);
            let pick = |rng: &mut ChaCha8Rng| {
                (0..POINT_ATTEMPTS).find_map(|_| {
                    let p = random_free_point(scene, Some((base, robot.reach())), rng)?;
                    self.planner
                        .solve_start(&robot, p, 1, rng)
                        .reached
                        .then_some(p)
                })
            };
            let Some(start) = pick(&mut rng) else {
                continue;
            };
            let Some(goal) = pick(&mut rng) else { continue };
            return Ok(Trial {
                index,
                base,
                start,
                goal,
                plan_seed: rng.next_u64(),
            });
        }
        Err(TrialError::NoTrial {
            scene: scene.name().to_string(),
            bases: BASE_ATTEMPTS,
        })
    }
}

/// A uniformly random free point of `scene` inside the disc of radius
/// `radius` around `centre` (the whole workspace when `centre` is `None`).
fn random_free_point<R: Rng>(
    scene: &Scene,
    centre: Option<(Point, f64)>,
    rng: &mut R,
) -> Option<Point> {
    let ws = scene.workspace();
    for _ in 0..FREE_POINT_DRAWS {
        let p = match centre {
            None => Point::new(
                rng.random_range(0.0..ws.width),
                rng.random_range(0.0..ws.height),
            ),
            Some((c, r)) => {
                // Uniform in the disc: radius by the square root.
                let rho = r * rng.random_range(0.0f64..1.0).sqrt();
                let phi = rng.random_range(0.0..std::f64::consts::TAU);
                Point::new(c.x + rho * phi.cos(), c.y + rho * phi.sin())
            }
        };
        if scene.check_free_point(p).is_ok() {
            return Some(p);
        }
    }
    None
}
