//! The long-arm benchmark: arms of many links, the certified planners side
//! by side, on two kinds of problem.
//!
//! **OMPL's worlds.** The two problems of OMPL's planar-manipulator demo
//! (Ryan Luna's `PlanarManipulator`), as the demo defines them ([`World`]):
//! a unit-length chain of `n` equal links in the box [0, 1.25]², straight
//! along +x at the start (every joint 0; OMPL uses 10⁻⁷), self-collision
//! on, every joint limited to ±π without wrap-around, and a goal *point*
//! for the end effector (orientation free, as OMPL's IK goal), reached
//! within [`GOAL_TOLERANCE`].
//! - [`corridor_scene`]: two blocks fill the world but for a channel of
//!   width `gap = (1/n)(1.1π + ln n / n)` along the floor, a vertical slot
//!   of the same width between them, and the top. The goal is up in the
//!   slot, `((w + gap) · 0.95, min(4 gap, 0.5))` with `w = 0.625 − gap`,
//!   for arms of up to 111 links: from 112 on, the goal is inside the left
//!   block (the demo's definition, not ours), and there is no scene.
//! - [`constricted_scene`]: `gap = 2 log₁₀(n)/n`, `inner = 1/n`; two
//!   blocks [0, 0.5] × [0, 0.5 − inner] and [0, 0.5] × [0.5 + inner, 1.25]
//!   leave a channel 2/n wide from the left wall, and a plate
//!   [0.5 + gap, 1] × [0.5 + gap/2, 0.5 + gap] hangs over the arm's
//!   straight start; the goal `(0.75, 0.5 + 1.5 gap)` is just above it.
//!
//! Two departures from OMPL, both forced by hgpp's scene model. The base
//! sits [`BASE_X`] inside the left wall, at `(10⁻³, gap/2)` in the corridor
//! and `(10⁻³, 0.5)` in the constricted world (the middle of its channel),
//! since a base must lie in free space (OMPL's base is on the wall, and its
//! checker does not look at it). And the joint limit is [`JOINT_LIMIT`],
//! the largest `f64` below π: hgpp reads a limit of π as a free joint that
//! wraps round, OMPL's `[-π, π]` bounds do not wrap.
//!
//! **The paper's scenes, split.** A paper scene's arm cut into more, equal
//! links of the same total length ([`split_arm`]), planned on the paper's
//! random trials ([`run_split`]): the trials are drawn once, with the
//! scene's own arm and the protocol `cargo xtask robustness` uses, so every
//! split plans the same queries (an arm of `6k` links can take every shape
//! of the six-link arm, so every query stays reachable).
//!
//! Runs come back as [`LongArmRun`]s in a fixed order (world or scene, arm,
//! seed or trial, planner), the same for any number of threads.

use std::ops::Range;
use std::time::Duration;

use planner::{
    GppError, Paper, PaperConfig, Plan, PlannerEntry, PlannerOptions, PlanningContext, Point,
    Policy, Polygon, Problem, Query, QueryError, Robot, RobotError, Scene, SceneError, Stop,
    Workspace,
};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde_json::{Value, json};

use crate::run::{PlannerContender, Record};
use crate::summary::Summary;
use crate::trials::{Trial, TrialError, TrialProtocol};
use crate::{Contenders, rerun_trials};

/// The worlds' side.
pub const WORLD: f64 = 1.25;
/// How far inside the left wall the base sits.
pub const BASE_X: f64 = 1e-3;
/// How close to the goal point the end effector must end (OMPL's IK goal).
pub const GOAL_TOLERANCE: f64 = 1e-3;
/// Every joint's limit: the largest `f64` below π (a limit of π would be a
/// free, wrapping joint in hgpp; OMPL's bounds `[-π, π]` do not wrap).
pub const JOINT_LIMIT: f64 = std::f64::consts::PI.next_down();

/// One of OMPL's two planar-manipulator problems.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum World {
    /// The corridor: a channel along the floor, then a slot up.
    Corridor,
    /// The constricted world: a narrow channel from the wall, a plate
    /// over the arm, the goal above the plate.
    Constricted,
}

impl World {
    /// Both worlds.
    pub const ALL: [World; 2] = [World::Corridor, World::Constricted];

    /// Its name (`corridor`, `constricted`, as OMPL's `--problem`).
    pub fn name(self) -> &'static str {
        match self {
            World::Corridor => "corridor",
            World::Constricted => "constricted",
        }
    }

    /// The world of that name.
    pub fn from_name(name: &str) -> Option<World> {
        World::ALL.into_iter().find(|w| w.name() == name)
    }

    /// The world for an arm of `links` links, with its query.
    pub fn scene(self, links: usize) -> Result<Scene, LongArmError> {
        match self {
            World::Corridor => corridor_scene(links),
            World::Constricted => constricted_scene(links),
        }
    }
}

/// The corridor's channel and slot width for an arm of `links` links.
pub fn corridor_gap(links: usize) -> f64 {
    let n = links as f64;
    (1.0 / n) * (1.1 * std::f64::consts::PI + n.ln() / n)
}

/// The constricted world's `gap` (the plate's height, twice its clearance
/// over the straight arm) for an arm of `links` links.
pub fn constricted_gap(links: usize) -> f64 {
    let n = links as f64;
    2.0 * n.log10() / n
}

/// The arm of the worlds: `links` equal links of total length 1 on `base`,
/// every joint within ±[`JOINT_LIMIT`], self-collision on.
fn unit_chain(base: Point, links: usize) -> Result<Robot, LongArmError> {
    if links < 2 {
        return Err(LongArmError::TooFewLinks(links));
    }
    Robot::builder(base, vec![1.0 / links as f64; links])
        .joint_limits(vec![JOINT_LIMIT; links])
        .self_collision(true)
        .build()
        .map_err(LongArmError::Robot)
}

fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Result<Polygon, LongArmError> {
    Polygon::rectangle(x0, y0, x1, y1).map_err(LongArmError::Block)
}

/// A world's scene: its arm, from the straight arm's end effector to `goal`.
fn world_scene(
    name: String,
    robot: Robot,
    obstacles: Vec<Polygon>,
    goal: Point,
) -> Result<Scene, LongArmError> {
    let start = robot.end_effector(&straight(robot.dof()));
    Scene::new(
        name,
        Workspace::new(WORLD, WORLD),
        obstacles,
        robot,
        Some(Query { start, goal }),
    )
    .map_err(LongArmError::Scene)
}

/// OMPL's corridor for an arm of `links` equal links of total length 1,
/// with its query: from the straight arm ([`straight`]) to the goal point
/// in the slot.
///
/// From 112 links on there is no such scene: the demo's goal stays at
/// x = 0.59375 while the slot, `[0.625 − gap, 0.625]`, narrows to its
/// right, so the goal lies inside the left block (OMPL's own problem has
/// no valid goal state there); the scene's validation says so
/// ([`LongArmError::Scene`]).
pub fn corridor_scene(links: usize) -> Result<Scene, LongArmError> {
    let g = corridor_gap(links);
    let w = 0.5 * WORLD - g;
    let (h1, h2) = (g, WORLD - g);
    let robot = unit_chain(Point::new(BASE_X, 0.5 * g), links)?;
    let goal = Point::new((w + g) * 0.95, (4.0 * g).min(0.5));
    world_scene(
        format!("corridor-{links}"),
        robot,
        vec![rectangle(0.0, h1, w, h2)?, rectangle(w + g, h1, WORLD, h2)?],
        goal,
    )
}

/// OMPL's constricted world for an arm of `links` equal links of total
/// length 1, with its query: from the straight arm ([`straight`]) along
/// the channel, under the plate, to the goal point above the plate.
pub fn constricted_scene(links: usize) -> Result<Scene, LongArmError> {
    let g = constricted_gap(links);
    let inner = 1.0 / links.max(1) as f64;
    let robot = unit_chain(Point::new(BASE_X, 0.5), links)?;
    world_scene(
        format!("constricted-{links}"),
        robot,
        vec![
            rectangle(0.0, 0.0, 0.5, 0.5 - inner)?,
            rectangle(0.0, 0.5 + inner, 0.5, WORLD)?,
            rectangle(0.5 + g, 0.5 + 0.5 * g, 1.0, 0.5 + g)?,
        ],
        Point::new(0.75, 0.5 + 1.5 * g),
    )
}

/// The straight start configuration: every joint at 0, the arm along +x.
pub fn straight(links: usize) -> Vec<f64> {
    vec![0.0; links]
}

/// `scene` with its arm cut into `links` equal links of the same total
/// length, on the same base, with the same self-collision setting (and the
/// same width and joint limit on every link, when the arm has one for all
/// its links alike); the scene is renamed `{name}-{links}`.
pub fn split_arm(scene: &Scene, links: usize) -> Result<Scene, LongArmError> {
    let robot = scene.robot();
    if links == 0 {
        return Err(LongArmError::TooFewLinks(links));
    }
    let uniform = |values: &[f64]| -> Result<Vec<f64>, LongArmError> {
        match values.first() {
            None => Ok(Vec::new()),
            Some(&v) if values.iter().all(|&x| x == v) => Ok(vec![v; links]),
            Some(_) => Err(LongArmError::NotUniform(scene.name().to_string())),
        }
    };
    let total: f64 = robot.links().iter().sum();
    let arm = Robot::builder(robot.base(), vec![total / links as f64; links])
        .thickness(uniform(robot.thickness())?)
        .joint_limits(uniform(robot.joint_limits())?)
        .self_collision(robot.self_collision())
        .build()
        .map_err(LongArmError::Robot)?;
    Scene::new(
        format!("{}-{links}", scene.name()),
        scene.workspace(),
        scene.obstacles().polygons().to_vec(),
        arm,
        scene.query(),
    )
    .map_err(LongArmError::Scene)
}

/// One plan of the benchmark: its record and, for a world's run, how close
/// its end effector ended to the goal and its last configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct LongArmRun {
    /// The world (`corridor`, `constricted`) or the paper scene's name.
    pub world: String,
    /// The arm's links.
    pub links: usize,
    /// The record; its trial index is the seed of a world's run.
    pub record: Record,
    /// A solved world run's distance from the end effector's last position
    /// to the goal point (`None` for unsolved runs and the paper's scenes).
    pub goal_error: Option<f64>,
    /// A solved world run's last configuration (`None` otherwise).
    pub goal_configuration: Option<Vec<f64>>,
}

impl LongArmRun {
    /// The JSON line of the run: the record's fields ([`Record::to_json`],
    /// `seed` the run's), and `world`, `links` and `goal_error`.
    pub fn to_json(&self, seed: u64) -> Value {
        let mut line = self.record.to_json(seed);
        line["world"] = json!(self.world);
        line["links"] = json!(self.links);
        line["goal_error"] = json!(self.goal_error);
        line
    }
}

/// The options of a world's planners: `options` with the goal tolerance
/// [`GOAL_TOLERANCE`] unless `options` set one.
pub fn world_options(options: &PlannerOptions) -> PlannerOptions {
    PlannerOptions {
        goal_tolerance: options.goal_tolerance.or(Some(GOAL_TOLERANCE)),
        ..options.clone()
    }
}

/// The plan seed of run `seed` on an arm of `links` links: the same for
/// every planner and both worlds.
pub fn plan_seed(links: usize, seed: u64) -> u64 {
    rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ ((links as u64) << 32)).random::<u64>()
}

/// `entry`'s plan of `world` for an arm of `links` links from the straight
/// start, made with [`world_options`] of `options`, held to `time_limit`,
/// with the plan seed of run `seed` ([`plan_seed`]): what [`run_worlds`]
/// runs, for drawing one of its plans again. Returns the scene and the
/// trial the record describes with the plan.
pub fn plan_world(
    world: World,
    links: usize,
    entry: &PlannerEntry,
    options: &PlannerOptions,
    time_limit: Option<Duration>,
    seed: u64,
) -> Result<(Scene, Trial, Result<Plan, QueryError>), LongArmError> {
    let scene = world.scene(links)?;
    let ctx = PlanningContext::new(scene.clone()).map_err(LongArmError::Planner)?;
    let planner = (entry.make)(&ctx, scene.robot(), &world_options(options));
    let query = scene.query().expect("a world has a query");
    let trial = Trial {
        index: seed as usize,
        base: scene.robot().base(),
        start: query.start,
        goal: query.goal,
        plan_seed: plan_seed(links, seed),
    };
    let problem = Problem::from_configuration(scene.robot().clone(), straight(links), query.goal);
    let stop = time_limit.map_or_else(Stop::never, Stop::after);
    let plan = planner.plan(&problem, &stop, trial.plan_seed);
    Ok((scene, trial, plan))
}

/// The planners a run puts side by side: registry entries, the options
/// they are made with and the time limit of each plan.
#[derive(Clone, Copy, Debug)]
pub struct Lineup<'a> {
    /// The planners, in the order of their records.
    pub planners: &'a [&'static PlannerEntry],
    /// The options each is made with.
    pub options: &'a PlannerOptions,
    /// Each plan's time limit (`None`: none).
    pub time_limit: Option<Duration>,
}

/// Plans every world and arm of `arms` with every planner of `lineup`
/// (made with [`world_options`] of its options), each plan held to its
/// time limit, once per seed of `seeds`, in parallel on the current rayon
/// pool. One run per plan, in the order of `arms`, then seed, then planner,
/// the same for any number of threads. Every scene is built before any
/// plan starts; the first that is not valid is the error (see
/// [`corridor_scene`]: OMPL's corridor has its goal inside a block from 112
/// links).
pub fn run_worlds(
    arms: &[(World, usize)],
    lineup: &Lineup<'_>,
    seeds: Range<u64>,
) -> Result<Vec<LongArmRun>, LongArmError> {
    for &(world, n) in arms {
        world.scene(n)?;
    }
    let mut runs = Vec::new();
    for &(world, n) in arms {
        for seed in seeds.clone() {
            for &entry in lineup.planners {
                runs.push((world, n, seed, entry));
            }
        }
    }
    runs.into_par_iter()
        .map(|(world, n, seed, entry)| {
            let (scene, trial, plan) =
                plan_world(world, n, entry, lineup.options, lineup.time_limit, seed)?;
            let last = plan
                .as_ref()
                .ok()
                .filter(|p| p.solved())
                .and_then(|p| p.configurations.last().cloned());
            let goal_error = last
                .as_ref()
                .map(|q| (scene.robot().end_effector(q) - trial.goal).norm());
            Ok(LongArmRun {
                world: world.name().to_string(),
                links: n,
                record: Record::of_plan(&trial, entry.name, plan),
                goal_error,
                goal_configuration: last,
            })
        })
        .collect()
}

/// The paper planner whose start IK is the reachability test of the trials
/// on `scene`, configured as `cargo xtask robustness` configures it by
/// default (so the same seed draws the same trials).
pub fn protocol_planner(scene: &Scene) -> Result<Paper, LongArmError> {
    let options = PlannerOptions::paper_defaults(scene);
    let config =
        PaperConfig::for_robot(scene, scene.robot(), Policy::AllClasses).with_options(&options);
    let ctx = PlanningContext::new(scene.clone()).map_err(LongArmError::Planner)?;
    Ok(Paper::new(ctx, config))
}

/// Draws trials `0..trials` of the paper's protocol on `scene` with `seed`
/// (its own arm's reachability test, [`protocol_planner`]), then plans each
/// with every planner of `lineup` for the arm split into each of `splits` links
/// ([`split_arm`]), in parallel on the current rayon pool; `progress` is
/// called once per trial planned on one split. One run per plan, in the
/// order split, trial, planner, the same for any number of threads.
pub fn run_split(
    scene: &Scene,
    splits: &[usize],
    lineup: &Lineup<'_>,
    trials: Range<usize>,
    seed: u64,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<LongArmRun>, LongArmError> {
    let paper = protocol_planner(scene)?;
    let protocol = TrialProtocol::new(&paper, seed);
    let drawn = trials
        .into_par_iter()
        .map(|i| protocol.draw(i))
        .collect::<Result<Vec<Trial>, TrialError>>()
        .map_err(LongArmError::Trial)?;
    let mut runs = Vec::new();
    for &links in splits {
        let split = split_arm(scene, links)?;
        let ctx = PlanningContext::new(split.clone()).map_err(LongArmError::Planner)?;
        let mut contender = Contenders::new();
        for entry in lineup.planners {
            let planner = (entry.make)(&ctx, split.robot(), lineup.options);
            contender = contender.with(PlannerContender::new(planner, lineup.time_limit));
        }
        let outcomes = rerun_trials(&Progress(&contender, progress), &drawn);
        runs.extend(
            outcomes
                .into_iter()
                .flat_map(|o| o.records)
                .map(|record| LongArmRun {
                    world: scene.name().to_string(),
                    links,
                    record,
                    goal_error: None,
                    goal_configuration: None,
                }),
        );
    }
    Ok(runs)
}

/// A contender that reports each trial it planned.
struct Progress<'a>(&'a dyn crate::Contender, &'a (dyn Fn() + Sync));

impl crate::Contender for Progress<'_> {
    fn planners(&self) -> Vec<String> {
        self.0.planners()
    }

    fn run(&self, trial: &Trial) -> Vec<Record> {
        let records = self.0.run(trial);
        (self.1)();
        records
    }
}

/// What every planner did on one world (or scene) and arm.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmSummary {
    /// The world or scene.
    pub world: String,
    /// The arm's links.
    pub links: usize,
    /// One summary per planner, in the order given. Its times are over
    /// every run, an unsolved run counted at the time it stopped.
    pub planners: Vec<Summary>,
    /// Per planner: whether its median run (nearest rank, by time) is an
    /// unsolved one, so that the median time is only a lower bound.
    pub median_unsolved: Vec<bool>,
}

impl ArmSummary {
    /// As JSON: world, links, and per planner its [`Summary::to_json`] with
    /// `median_unsolved`.
    pub fn to_json(&self) -> Value {
        let planners: Vec<Value> = self
            .planners
            .iter()
            .zip(&self.median_unsolved)
            .map(|(s, &m)| {
                let mut v = s.to_json();
                v["median_unsolved"] = json!(m);
                v
            })
            .collect();
        json!({ "world": self.world, "links": self.links, "planners": planners })
    }
}

/// The summaries of `runs` per world and arm (in the order they first
/// appear), one per planner of `planners`.
pub fn summarize(runs: &[LongArmRun], planners: &[&str]) -> Vec<ArmSummary> {
    let mut keys: Vec<(&str, usize)> = Vec::new();
    for r in runs {
        let key = (r.world.as_str(), r.links);
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    keys.into_iter()
        .map(|(world, links)| {
            let of_arm: Vec<&Record> = runs
                .iter()
                .filter(|r| r.world == world && r.links == links)
                .map(|r| &r.record)
                .collect();
            ArmSummary {
                world: world.to_string(),
                links,
                planners: planners.iter().map(|p| Summary::of(p, &of_arm)).collect(),
                median_unsolved: planners
                    .iter()
                    .map(|p| median_unsolved(&of_arm, p))
                    .collect(),
            }
        })
        .collect()
}

/// Whether `planner`'s median record by time (nearest rank) is unsolved.
fn median_unsolved(records: &[&Record], planner: &str) -> bool {
    let mut mine: Vec<&Record> = records
        .iter()
        .copied()
        .filter(|r| r.planner == planner)
        .collect();
    if mine.is_empty() {
        return false;
    }
    mine.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let rank = mine.len().div_ceil(2);
    !mine[rank - 1].solved
}

/// Per world and arm of `runs` (in the order they first appear), the last
/// configuration of `planner`'s solved plan of the lowest seed, with that
/// seed: a goal configuration for another planner (such as OMPL) to be
/// given instead of a goal point.
pub fn goal_configurations(
    runs: &[LongArmRun],
    planner: &str,
) -> Vec<(String, usize, u64, Vec<f64>)> {
    let mut out: Vec<(String, usize, u64, Vec<f64>)> = Vec::new();
    for r in runs.iter().filter(|r| r.record.planner == planner) {
        let Some(q) = &r.goal_configuration else {
            continue;
        };
        let seed = r.record.trial.index as u64;
        match out
            .iter_mut()
            .find(|(w, n, _, _)| *w == r.world && *n == r.links)
        {
            Some(best) if seed < best.2 => *best = (r.world.clone(), r.links, seed, q.clone()),
            Some(_) => {}
            None => out.push((r.world.clone(), r.links, seed, q.clone())),
        }
    }
    out
}

/// Why the benchmark could not run.
#[derive(Debug, thiserror::Error)]
pub enum LongArmError {
    /// A world's arm needs two links or more to bend; a split arm one.
    #[error("too few links: {0}")]
    TooFewLinks(usize),
    /// An arm's parameters are invalid (too many links, say).
    #[error("the arm")]
    Robot(#[source] RobotError),
    /// A block of a world is not a valid polygon.
    #[error("a block of the world")]
    Block(#[source] planner::PolygonError),
    /// A scene failed validation.
    #[error("the scene")]
    Scene(#[source] SceneError),
    /// The arm to split has links of different widths or joint limits.
    #[error("{0}: the arm's links differ in width or joint limit, so it cannot be split evenly")]
    NotUniform(String),
    /// The planner could not be built for the scene.
    #[error("the global planner")]
    Planner(#[source] GppError),
    /// No trials could be drawn.
    #[error("drawing the trials")]
    Trial(#[source] TrialError),
}
